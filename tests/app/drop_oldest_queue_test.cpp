#include "app/drop_oldest_queue.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace st {
namespace {

TEST(DropOldestQueue, KeepsOrderAndDropsTheOldestWhenFull) {
    DropOldestQueue<int> q(4);
    for (int i = 0; i < 4; ++i) EXPECT_FALSE(q.push(i).has_value());
    auto dropped = q.push(4);
    ASSERT_TRUE(dropped.has_value());
    EXPECT_EQ(*dropped, 0);
    dropped = q.push(5);
    ASSERT_TRUE(dropped.has_value());
    EXPECT_EQ(*dropped, 1);
    EXPECT_EQ(q.drops(), 2u);
    int v;
    for (int want = 2; want <= 5; ++want) {
        ASSERT_TRUE(q.pop(v));
        EXPECT_EQ(v, want);
    }
    EXPECT_FALSE(q.pop(v));
    EXPECT_EQ(q.size(), 0u);
}

TEST(DropOldestQueue, CapacityRoundsUpToPowerOfTwo) {
    DropOldestQueue<int> q(3);
    EXPECT_EQ(q.capacity(), 4u);
    EXPECT_THROW(DropOldestQueue<int>(0), std::invalid_argument);
}

TEST(DropOldestQueue, CapacityOneAlwaysHoldsTheNewest) {
    DropOldestQueue<int> q(1);
    for (int i = 0; i < 10; ++i) {
        auto d = q.push(i);
        EXPECT_EQ(d.has_value(), i > 0);
        if (d) {
            EXPECT_EQ(*d, i - 1);
        }
    }
    int v;
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, 9);
}

// Producer and consumer on two threads: every item is either consumed or handed back
// as dropped, exactly once, and the consumer sees strictly increasing values.
TEST(DropOldestQueue, ConcurrentEveryItemAccountedForOnce) {
    constexpr int kItems = 200000;
    DropOldestQueue<uint64_t> q(8);
    std::vector<uint8_t> seen(kItems, 0);
    std::atomic<bool> done{false};
    uint64_t consumed = 0;
    bool ordered = true;
    std::thread consumer([&] {
        uint64_t v, last = 0;
        bool first = true;
        for (;;) {
            if (q.pop(v)) {
                if (!first && v <= last) ordered = false;
                first = false;
                last = v;
                ++seen[v];
                ++consumed;
            } else if (done.load(std::memory_order_acquire)) {
                if (!q.pop(v)) break;
                ++seen[v];
                ++consumed;
            }
        }
    });
    uint64_t dropped = 0;
    for (uint64_t i = 0; i < kItems; ++i) {
        if (auto d = q.push(i)) {
            ++seen[*d];
            ++dropped;
        }
    }
    done.store(true, std::memory_order_release);
    consumer.join();
    EXPECT_TRUE(ordered);
    EXPECT_EQ(consumed + dropped, uint64_t(kItems));
    EXPECT_EQ(dropped, q.drops());
    for (int i = 0; i < kItems; ++i) ASSERT_EQ(seen[i], 1) << "item " << i;
}

}  // namespace
}  // namespace st
