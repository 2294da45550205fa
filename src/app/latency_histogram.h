#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace st {

// Latency distribution with 1 us resolution up to 4 ms and 12.5 % steps beyond (to
// about 70 s), in fixed storage. One thread records (the output thread); others may
// read percentiles at any time: counters are relaxed atomics, so a reader sees a
// consistent-enough snapshot for status reports without stopping the writer.
class LatencyHistogram {
public:
    static constexpr int kLinearBuckets = 4096;  // 0..4095 us, 1 us wide
    static constexpr int kLogBuckets = 128;      // 8 per octave above 4096 us
    static constexpr int kBuckets = kLinearBuckets + kLogBuckets;

    void record(int64_t ns) {
        buckets_[bucketOf(ns)].fetch_add(1, std::memory_order_relaxed);
        count_.fetch_add(1, std::memory_order_relaxed);
        int64_t m = max_.load(std::memory_order_relaxed);
        while (ns > m && !max_.compare_exchange_weak(m, ns, std::memory_order_relaxed)) {
        }
    }

    uint64_t count() const { return count_.load(std::memory_order_relaxed); }
    int64_t maxNs() const { return max_.load(std::memory_order_relaxed); }

    // The upper edge (ns) of the bucket holding the q-quantile (0 < q <= 1); 0 when empty.
    int64_t quantileNs(double q) const {
        uint64_t total = 0;
        std::array<uint64_t, kBuckets> snap;
        for (int i = 0; i < kBuckets; ++i) total += snap[i] = buckets_[i].load(std::memory_order_relaxed);
        if (total == 0) return 0;
        const uint64_t rank = uint64_t(q * double(total) + 0.999999);
        uint64_t seen = 0;
        for (int i = 0; i < kBuckets; ++i) {
            seen += snap[i];
            if (seen >= rank) return upperEdgeNs(i);
        }
        return upperEdgeNs(kBuckets - 1);
    }

    // Not safe against a concurrent record(); call from the recording thread.
    void reset() {
        for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
        count_.store(0, std::memory_order_relaxed);
        max_.store(0, std::memory_order_relaxed);
    }

    static int bucketOf(int64_t ns) {
        if (ns < 0) ns = 0;
        const int64_t us = ns / 1000;
        if (us < kLinearBuckets) return int(us);
        // octave above 4096 us and 3 bits of mantissa
        const int octave = 63 - __builtin_clzll(uint64_t(us)) - 12;
        const int mantissa = int((us >> (octave + 12 - 3)) & 7);
        const int b = kLinearBuckets + octave * 8 + mantissa;
        return b < kBuckets ? b : kBuckets - 1;
    }
    static int64_t upperEdgeNs(int bucket) {
        if (bucket < kLinearBuckets) return int64_t(bucket + 1) * 1000;
        const int octave = (bucket - kLinearBuckets) / 8, mantissa = (bucket - kLinearBuckets) % 8;
        return ((int64_t(8 + mantissa + 1) << (octave + 12 - 3))) * 1000;
    }

private:
    std::array<std::atomic<uint64_t>, kBuckets> buckets_{};
    std::atomic<uint64_t> count_{0};
    std::atomic<int64_t> max_{0};
};

}  // namespace st
