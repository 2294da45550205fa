#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>

namespace st {

// A bounded single-producer single-consumer queue that never blocks its producer:
// pushing into a full queue drops the oldest queued item and hands it back to the
// producer (which, for a camera frame, gives its buffer back to the driver). A
// real-time pipeline would rather lose an old frame than add a frame period of latency.
//
// Lock-free, and nothing is allocated after construction. Items live in a pool of
// capacity + 2 entries; the ring holds pool indices. Both ends take items off the ring
// with a compare-and-swap on the tail (the consumer to use an item, the producer to
// drop one), so whoever wins owns that pool entry exclusively before reading it; the
// consumer then returns the entry to the producer through a second, plain SPSC ring.
// The producer never writes a pool entry that is in the ring or held by the consumer.
template <typename T>
class DropOldestQueue {
public:
    // capacity: 1..65536 items (rounded up to a power of two).
    explicit DropOldestQueue(size_t capacity) {
        if (capacity < 1 || capacity > 65536)
            throw std::invalid_argument("DropOldestQueue capacity must be 1..65536");
        capacity_ = 1;
        while (capacity_ < capacity) capacity_ <<= 1;
        poolSize_ = capacity_ + 2;
        freeCapacity_ = 1;
        while (freeCapacity_ < poolSize_) freeCapacity_ <<= 1;
        pool_ = std::make_unique<T[]>(poolSize_);
        ring_ = std::make_unique<std::atomic<uint32_t>[]>(capacity_);
        free_ = std::make_unique<std::atomic<uint32_t>[]>(freeCapacity_);
        for (uint32_t i = 0; i < poolSize_; ++i) free_[i].store(i, std::memory_order_relaxed);
        freeHead_.store(poolSize_, std::memory_order_relaxed);
    }

    DropOldestQueue(const DropOldestQueue&) = delete;
    DropOldestQueue& operator=(const DropOldestQueue&) = delete;

    size_t capacity() const { return capacity_; }

    // Producer only. Returns the item dropped to make room, if the queue was full.
    std::optional<T> push(const T& item) {
        std::optional<T> dropped;
        uint64_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= capacity_) {
            uint32_t index;
            if (takeTail(index)) {
                dropped = pool_[index];
                spare_ = index;
                drops_.fetch_add(1, std::memory_order_relaxed);
            }
        }
        const uint32_t index = takeFree();
        pool_[index] = item;
        ring_[head & (capacity_ - 1)].store(index, std::memory_order_relaxed);
        head_.store(head + 1, std::memory_order_release);
        return dropped;
    }

    // Consumer only. False when the queue is empty.
    bool pop(T& out) {
        uint32_t index;
        if (!takeTail(index)) return false;
        out = pool_[index];
        const uint64_t h = freeHead_.load(std::memory_order_relaxed);
        free_[h & (freeCapacity_ - 1)].store(index, std::memory_order_relaxed);
        freeHead_.store(h + 1, std::memory_order_release);
        return true;
    }

    // Approximate (either end may be moving); for status reports.
    size_t size() const {
        const uint64_t h = head_.load(std::memory_order_acquire);
        const uint64_t t = tail_.load(std::memory_order_acquire);
        return h > t ? size_t(h - t) : 0;
    }
    uint64_t drops() const { return drops_.load(std::memory_order_relaxed); }

private:
    // Either end: claims the oldest item in the ring. The slot is read before the CAS;
    // if the other end moved the tail meanwhile the CAS fails and the read is discarded.
    bool takeTail(uint32_t& index) {
        uint64_t tail = tail_.load(std::memory_order_acquire);
        for (;;) {
            if (tail >= head_.load(std::memory_order_acquire)) return false;
            index = ring_[tail & (capacity_ - 1)].load(std::memory_order_relaxed);
            if (tail_.compare_exchange_weak(tail, tail + 1, std::memory_order_acq_rel,
                                            std::memory_order_acquire))
                return true;
        }
    }

    // Producer only: a pool entry nobody else holds. One always exists: at most
    // capacity entries are in the ring and one is held by the consumer.
    uint32_t takeFree() {
        if (spare_ != kNone) {
            const uint32_t index = spare_;
            spare_ = kNone;
            return index;
        }
        const uint64_t t = freeTail_;
        // The consumer publishes returned entries with release; acquire pairs with it so
        // the consumer's read of the entry happens before we overwrite it.
        while (freeHead_.load(std::memory_order_acquire) == t) {
        }
        freeTail_ = t + 1;
        return free_[t & (freeCapacity_ - 1)].load(std::memory_order_relaxed);
    }

    static constexpr uint32_t kNone = UINT32_MAX;

    size_t capacity_ = 0;
    uint32_t poolSize_ = 0;
    size_t freeCapacity_ = 0;
    std::unique_ptr<T[]> pool_;
    std::unique_ptr<std::atomic<uint32_t>[]> ring_;
    std::unique_ptr<std::atomic<uint32_t>[]> free_;

    alignas(64) std::atomic<uint64_t> head_{0};  // written by the producer
    alignas(64) std::atomic<uint64_t> tail_{0};  // advanced by either end (CAS)
    alignas(64) std::atomic<uint64_t> freeHead_{0};  // written by the consumer
    alignas(64) uint64_t freeTail_ = 0;              // producer-private
    uint32_t spare_ = kNone;                         // producer-private
    std::atomic<uint64_t> drops_{0};
};

}  // namespace st
