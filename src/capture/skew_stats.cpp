#include "capture/skew_stats.h"

#include <bit>
#include <cmath>

namespace st {

int SkewStats::bucketOf(uint64_t absNs) {
    if (absNs < 4) return int(absNs);
    const int octave = 63 - std::countl_zero(absNs);  // >= 2
    const int sub = int(absNs >> (octave - 2)) & 3;
    const int bucket = 4 * (octave - 1) + sub;
    return bucket < kBuckets ? bucket : kBuckets - 1;
}

uint64_t SkewStats::bucketUpperEdge(int bucket) {
    if (bucket < 4) return uint64_t(bucket);
    const int octave = bucket / 4 + 1;
    const uint64_t sub = uint64_t(bucket % 4);
    const uint64_t lower = (4 + sub) << (octave - 2);
    return lower + (uint64_t(1) << (octave - 2)) - 1;
}

void SkewStats::record(int64_t skewNs) {
    if (count_ == 0 || skewNs < min_) min_ = skewNs;
    if (count_ == 0 || skewNs > max_) max_ = skewNs;
    last_ = skewNs;
    ++count_;
    const double delta = double(skewNs) - mean_;
    mean_ += delta / double(count_);
    m2_ += delta * (double(skewNs) - mean_);
    const uint64_t magnitude = skewNs < 0 ? uint64_t(0) - uint64_t(skewNs) : uint64_t(skewNs);
    ++histogram_[bucketOf(magnitude)];
}

double SkewStats::stddevNs() const {
    return count_ > 1 ? std::sqrt(m2_ / double(count_ - 1)) : 0.0;
}

int64_t SkewStats::absPercentileNs(double q) const {
    if (count_ == 0) return 0;
    uint64_t rank = uint64_t(std::ceil(q * double(count_)));
    if (rank < 1) rank = 1;
    if (rank > count_) rank = count_;
    uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
        seen += histogram_[b];
        if (seen >= rank) return int64_t(bucketUpperEdge(b));
    }
    return int64_t(bucketUpperEdge(kBuckets - 1));
}

}  // namespace st
