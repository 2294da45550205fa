#pragma once

#include <array>
#include <cstdint>

namespace st {

// Running statistics of the left/right timestamp skew of paired frames (right minus
// left, nanoseconds): exact count, min, max, mean and standard deviation, and
// percentiles of |skew| from a fixed log-linear histogram (four buckets per octave,
// so a percentile is reported as the upper edge of a bucket at most 25 % wide).
// Fixed size, no allocation: updated once per pair on the capture path.
class SkewStats {
public:
    void record(int64_t skewNs);
    void reset() { *this = SkewStats{}; }

    uint64_t count() const { return count_; }
    int64_t minNs() const { return count_ ? min_ : 0; }
    int64_t maxNs() const { return count_ ? max_ : 0; }
    int64_t lastNs() const { return last_; }
    double meanNs() const { return mean_; }
    double stddevNs() const;
    // Smallest bucket edge e with at least fraction q (0..1] of |skew| values <= e.
    int64_t absPercentileNs(double q) const;

    // Buckets: values 0..3 exactly, then four per power of two up to 2^41 ns (~37 min);
    // larger values land in the last bucket.
    static constexpr int kBuckets = 4 + 4 * 40;
    static int bucketOf(uint64_t absNs);
    static uint64_t bucketUpperEdge(int bucket);

private:
    uint64_t count_ = 0;
    int64_t min_ = 0;
    int64_t max_ = 0;
    int64_t last_ = 0;
    double mean_ = 0;
    double m2_ = 0;  // Welford's sum of squared deviations
    std::array<uint64_t, kBuckets> histogram_{};
};

}  // namespace st
