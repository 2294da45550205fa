#include "stereo/epipolar_health.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace st {

EpipolarHealth::EpipolarHealth(size_t window, double driftThresholdPx, size_t minSamples)
    : ring_(window), scratch_(window), driftThresholdPx_(driftThresholdPx), minSamples_(minSamples) {
    if (window == 0) throw std::invalid_argument("EpipolarHealth: window must hold at least one sample");
}

void EpipolarHealth::add(double e) {
    if (!std::isfinite(e)) return;
    ring_[next_] = e;
    next_ = (next_ + 1) % ring_.size();
    count_ = std::min(count_ + 1, ring_.size());
    ++total_;
}

void EpipolarHealth::reset() {
    next_ = count_ = 0;
    total_ = 0;
}

EpipolarStats EpipolarHealth::stats() const {
    EpipolarStats s;
    s.total = total_;
    s.window = count_;
    if (count_ == 0) return s;
    double sum = 0, sq = 0, maxAbs = 0;
    for (size_t i = 0; i < count_; ++i) {
        const double e = ring_[i];
        sum += e;
        sq += e * e;
        maxAbs = std::max(maxAbs, std::fabs(e));
        scratch_[i] = e;
    }
    s.mean = sum / double(count_);
    s.rms = std::sqrt(sq / double(count_));
    s.maxAbs = maxAbs;
    auto median = [&](size_t n) {
        const auto mid = scratch_.begin() + ptrdiff_t(n / 2);
        std::nth_element(scratch_.begin(), mid, scratch_.begin() + ptrdiff_t(n));
        double m = *mid;
        if (n % 2 == 0) m = 0.5 * (m + *std::max_element(scratch_.begin(), mid));
        return m;
    };
    s.median = median(count_);
    for (size_t i = 0; i < count_; ++i) scratch_[i] = std::fabs(ring_[i] - s.median);
    s.sigma = 1.4826 * median(count_);
    s.drift = count_ >= minSamples_ &&
              (std::fabs(s.median) > driftThresholdPx_ || s.sigma > driftThresholdPx_);
    return s;
}

std::string formatEpipolarStats(const EpipolarStats& s) {
    if (s.window == 0) return "epipolar: no matched targets yet";
    char b[160];
    std::snprintf(b, sizeof b,
                  "epipolar bias %+.2f px, sigma %.2f px, rms %.2f px, max %.2f px over %zu (drift: %s)",
                  s.median, s.sigma, s.rms, s.maxAbs, s.window, s.drift ? "SUSPECTED" : "no");
    return b;
}

}  // namespace st
