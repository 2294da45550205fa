#pragma once

// Calibration-drift indicator: the rectified row difference (y_left - y_right) of matched
// targets. With a good calibration it is centroid noise around zero; a camera that has
// moved shows up as a bias (rotation about the baseline) or a growing spread.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace st {

struct EpipolarStats {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    uint64_t total = 0;     // samples since start
    size_t window = 0;      // samples the figures below are computed over (latest ones)
    double mean = kNaN;     // px, signed
    double rms = kNaN;      // px
    double median = kNaN;   // px, signed: the robust bias
    double sigma = kNaN;    // px, robust spread: 1.4826 * median |e - median|
    double maxAbs = kNaN;   // px
    bool drift = false;     // bias or spread above the threshold over a full enough window
};

// A fixed window of the latest samples; storage is allocated once, in the constructor.
// Not thread-safe: call from the thread that feeds it (or copy stats() out).
class EpipolarHealth {
public:
    // drift: |median| > driftThresholdPx or sigma > driftThresholdPx, with at least
    // minSamples samples in the window.
    explicit EpipolarHealth(size_t window = 512, double driftThresholdPx = 0.5,
                            size_t minSamples = 50);

    void add(double rowErrorPx);
    EpipolarStats stats() const;
    size_t minSamples() const { return minSamples_; }  // fewer in the window: no verdict
    void reset();

private:
    std::vector<double> ring_;
    mutable std::vector<double> scratch_;
    size_t next_ = 0;
    size_t count_ = 0;
    uint64_t total_ = 0;
    double driftThresholdPx_;
    size_t minSamples_;
};

// One line for status output, e.g. "epipolar bias +0.03 px, sigma 0.08 px, rms 0.09 px
// over 512 (drift: no)".
std::string formatEpipolarStats(const EpipolarStats& s);

}  // namespace st
