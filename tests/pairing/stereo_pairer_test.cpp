#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "capture/stereo_pairer.h"

namespace st {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr StereoSide L = StereoSide::kLeft;
constexpr StereoSide R = StereoSide::kRight;

Frame frameAt(int64_t tNs, uint64_t seq) {
    Frame f;
    f.timestampNs = tNs;
    f.sequence = seq;
    f.bufferId = int(seq % 1000);
    return f;
}

Frame triggered(int64_t tNs, uint64_t seq, uint32_t trigger) {
    Frame f = frameAt(tNs, seq);
    f.triggerCount = trigger;
    f.hasTriggerCount = true;
    return f;
}

struct Returned {
    StereoSide side;
    uint64_t sequence;
};

class PairerTest : public ::testing::Test {
protected:
    StereoPairer make(PairingConfig c) {
        return StereoPairer(c, [this](StereoSide s, const Frame& f) {
            returned.push_back({s, f.sequence});
        });
    }
    std::vector<StereoPair> drain(StereoPairer& p) {
        std::vector<StereoPair> out;
        StereoPair pair;
        while (p.popPair(pair)) out.push_back(pair);
        return out;
    }
    std::vector<Returned> returned;
};

TEST_F(PairerTest, PairsFramesWithinTheTolerance) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(L, frameAt(100 * kMs, 1));
    EXPECT_EQ(drain(p).size(), 0u);
    p.push(R, frameAt(101 * kMs, 11));
    const auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].left.sequence, 1u);
    EXPECT_EQ(pairs[0].right.sequence, 11u);
    EXPECT_EQ(pairs[0].skewNs, 1 * kMs);
    EXPECT_FALSE(pairs[0].byTrigger);
    EXPECT_EQ(p.skew().count(), 1u);
    EXPECT_EQ(p.skew().maxNs(), 1 * kMs);
    EXPECT_TRUE(returned.empty());
}

TEST_F(PairerTest, ToleranceIsInclusive) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(L, frameAt(100 * kMs, 1));
    p.push(R, frameAt(102 * kMs, 2));
    EXPECT_EQ(drain(p).size(), 1u);
    p.push(L, frameAt(200 * kMs, 3));
    p.push(R, frameAt(202 * kMs + 1, 4));
    EXPECT_EQ(drain(p).size(), 0u);
    // No right frame at or before 202 ms can come any more: left 3 is given back.
    EXPECT_EQ(p.queued(L), 0);
    EXPECT_EQ(p.counters().unpaired[0], 1u);
    EXPECT_EQ(p.queued(R), 1);
}

TEST_F(PairerTest, FrameWhosePartnerWasDroppedIsGivenBackOnceNoPartnerCanArrive) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(L, frameAt(0, 1));
    p.push(L, frameAt(33 * kMs, 2));  // its right partner never comes
    p.push(R, frameAt(0, 101));
    ASSERT_EQ(drain(p).size(), 1u);
    EXPECT_EQ(p.queued(L), 1);  // a right frame near 33 ms may still come
    p.push(R, frameAt(66 * kMs, 103));
    ASSERT_EQ(returned.size(), 1u);
    EXPECT_EQ(returned[0].side, L);
    EXPECT_EQ(returned[0].sequence, 2u);
    EXPECT_EQ(p.counters().unpaired[0], 1u);
    EXPECT_EQ(p.counters().unpaired[1], 0u);
    p.push(L, frameAt(66 * kMs + kMs, 3));
    EXPECT_EQ(drain(p).size(), 1u);
}

TEST_F(PairerTest, PicksTheNearestCandidate) {
    PairingConfig c;
    c.toleranceNs = 10 * kMs;
    c.queueDepth = 4;
    StereoPairer p = make(c);
    p.push(L, frameAt(100 * kMs, 1));
    p.push(L, frameAt(108 * kMs, 2));
    p.push(R, frameAt(107 * kMs, 10));
    const auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].left.sequence, 2u);
}

TEST_F(PairerTest, LateFrameIsGivenBackAtOnce) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(R, frameAt(100 * kMs, 10));
    p.push(L, frameAt(50 * kMs, 1));  // right has moved on by 50 ms
    ASSERT_EQ(returned.size(), 1u);
    EXPECT_EQ(returned[0].sequence, 1u);
    EXPECT_EQ(p.counters().late[0], 1u);
    EXPECT_EQ(p.counters().unpaired[0], 1u);
    EXPECT_EQ(p.queued(L), 0);
}

TEST_F(PairerTest, ReorderAllowanceKeepsFramesForLateArrivals) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    c.reorderNs = 40 * kMs;
    StereoPairer p = make(c);
    p.push(L, frameAt(0, 1));
    p.push(R, frameAt(33 * kMs, 12));  // right frame 0 ms still on its way
    EXPECT_TRUE(returned.empty());
    p.push(R, frameAt(1 * kMs, 11));
    const auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].right.sequence, 11u);
    EXPECT_EQ(p.counters().clockResets[1], 0u);
}

TEST_F(PairerTest, QueueNeverGrowsBeyondItsDepth) {
    PairingConfig c;
    c.queueDepth = 3;
    c.toleranceNs = 1 * kMs;
    StereoPairer p = make(c);
    for (int i = 0; i < 10; ++i) {
        p.push(L, frameAt(i * 33 * kMs, uint64_t(i)));
        EXPECT_LE(p.queued(L), 3);
    }
    EXPECT_EQ(p.counters().overflow[0], 7u);
    EXPECT_EQ(p.counters().unpaired[0], 7u);
    ASSERT_EQ(returned.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(returned[i].sequence, uint64_t(i));  // oldest first
    p.flush();
    EXPECT_EQ(p.counters().unpaired[0], 10u);
    EXPECT_EQ(p.queued(L), 0);
}

TEST_F(PairerTest, UnpoppedPairsAreDroppedOldestFirstWhenFull) {
    PairingConfig c;
    c.queueDepth = 2;
    StereoPairer p = make(c);
    for (int i = 0; i < 5; ++i) {
        p.push(L, frameAt(i * 33 * kMs, uint64_t(i)));
        p.push(R, frameAt(i * 33 * kMs, uint64_t(100 + i)));
    }
    EXPECT_EQ(p.counters().pairs, 5u);
    EXPECT_EQ(p.counters().pairsDropped, 3u);
    EXPECT_EQ(returned.size(), 6u);
    const auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_EQ(pairs[0].left.sequence, 3u);
    EXPECT_EQ(pairs[1].left.sequence, 4u);
}

TEST_F(PairerTest, TriggerCountsPairDespiteLargeSkew) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    // The first pair is matched by timestamp and teaches the counter offset (7).
    p.push(L, triggered(0, 1, 107));
    p.push(R, triggered(1 * kMs, 1, 100));
    auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_FALSE(pairs[0].byTrigger);
    EXPECT_EQ(p.counters().triggerOffset, 7);
    // Now timestamps 12 ms apart (transfer jitter) still pair by count.
    p.push(L, triggered(33 * kMs, 2, 108));
    p.push(R, triggered(45 * kMs, 2, 101));
    pairs = drain(p);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_TRUE(pairs[0].byTrigger);
    EXPECT_EQ(pairs[0].skewNs, 12 * kMs);
    EXPECT_EQ(p.counters().pairsByTrigger, 1u);
}

TEST_F(PairerTest, TriggerCountGapMeansTheFrameIsLost) {
    PairingConfig c;
    StereoPairer p = make(c);
    p.push(L, triggered(0, 1, 5));
    p.push(R, triggered(0, 1, 5));
    ASSERT_EQ(drain(p).size(), 1u);
    p.push(L, triggered(33 * kMs, 2, 6));  // right 6 lost on the wire
    p.push(R, triggered(66 * kMs, 3, 7));
    EXPECT_EQ(p.counters().unpaired[0], 1u);
    p.push(L, triggered(66 * kMs, 3, 7));
    EXPECT_EQ(drain(p).size(), 1u);
}

TEST_F(PairerTest, TriggerCounterRestartIsLearnedAgain) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    std::vector<StereoPair> pairs;
    for (uint32_t i = 0; i < 5; ++i) {
        p.push(L, triggered(i * 33 * kMs, i, 1000 + i));
        p.push(R, triggered(i * 33 * kMs, i, 2000 + i));
        for (const StereoPair& pair : drain(p)) pairs.push_back(pair);
    }
    EXPECT_EQ(pairs.size(), 5u);
    EXPECT_EQ(p.counters().triggerOffsetLearned, 1u);
    // The right camera reconnects: its counter starts again at 0.
    pairs.clear();
    for (uint32_t i = 5; i < 10; ++i) {
        p.push(L, triggered(i * 33 * kMs, i, 1000 + i));
        p.push(R, triggered(i * 33 * kMs + kMs, i, i - 5));
        for (const StereoPair& pair : drain(p)) pairs.push_back(pair);
    }
    ASSERT_EQ(pairs.size(), 5u);
    for (const StereoPair& pair : pairs) EXPECT_EQ(pair.left.sequence, pair.right.sequence);
    EXPECT_EQ(p.counters().triggerOffsetLearned, 2u);
    EXPECT_EQ(p.counters().triggerOffset, 1005);
    EXPECT_EQ(p.counters().unpaired[0] + p.counters().unpaired[1], 0u);
}

TEST_F(PairerTest, TimestampModeIgnoresTriggerCounts) {
    PairingConfig c;
    c.mode = PairingMode::kTimestamp;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(L, triggered(0, 1, 5));
    p.push(R, triggered(1 * kMs, 1, 900));
    p.push(L, triggered(33 * kMs, 2, 6));
    p.push(R, triggered(34 * kMs, 2, 7));
    const auto pairs = drain(p);
    ASSERT_EQ(pairs.size(), 2u);
    EXPECT_FALSE(pairs[1].byTrigger);
    EXPECT_EQ(p.counters().triggerOffsetLearned, 0u);
}

TEST_F(PairerTest, ClockStepBackIsCountedAndDoesNotStallPairing) {
    PairingConfig c;
    c.toleranceNs = 2 * kMs;
    StereoPairer p = make(c);
    p.push(L, frameAt(1000 * kMs, 1));
    p.push(R, frameAt(1000 * kMs, 1));
    ASSERT_EQ(drain(p).size(), 1u);
    // Both cameras restarted with a new clock epoch.
    p.push(L, frameAt(5 * kMs, 2));
    p.push(R, frameAt(5 * kMs, 2));
    EXPECT_EQ(drain(p).size(), 1u);
    // The left step is noticed; it also makes the right's old watermark meaningless.
    EXPECT_EQ(p.counters().clockResets[0], 1u);
    EXPECT_EQ(p.counters().unpaired[0] + p.counters().unpaired[1], 0u);
}

TEST_F(PairerTest, BadConfigurationIsRefusedWithTheKeyName) {
    PairingConfig c;
    c.queueDepth = 0;
    try {
        make(c);
        FAIL() << "queue depth 0 accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("queue_depth"), std::string::npos);
    }
    c.queueDepth = StereoPairer::kMaxQueueDepth + 1;
    EXPECT_THROW(make(c), std::invalid_argument);
    c.queueDepth = 4;
    c.toleranceNs = -1;
    EXPECT_THROW(make(c), std::invalid_argument);
}

TEST_F(PairerTest, FlushGivesBackEverythingHeld) {
    PairingConfig c;
    StereoPairer p = make(c);
    p.push(L, frameAt(0, 1));
    p.push(R, frameAt(0, 2));
    p.push(L, frameAt(33 * kMs, 3));
    p.flush();
    EXPECT_EQ(returned.size(), 3u);
    EXPECT_EQ(p.counters().pairsDropped, 1u);
    EXPECT_EQ(p.counters().unpaired[0], 1u);
    StereoPair pair;
    EXPECT_FALSE(p.popPair(pair));
}

}  // namespace
}  // namespace st
