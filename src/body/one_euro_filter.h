#pragma once

#include <cmath>
#include <cstdint>

namespace st::body {

// The One Euro filter (Casiez, Roussel, Vogel, CHI 2012): a first-order low-pass whose
// cutoff rises with the signal's speed, so a marker at rest is smoothed strongly while
// a fast hand is followed with little lag - the trade-off a fixed moving average or
// exponential filter cannot make. One scalar channel; no allocation.
class OneEuroFilter {
public:
    struct Params {
        double minCutoffHz = 1.0;  // cutoff at rest: lower = less jitter
        double beta = 0.5;         // cutoff increase per (unit/s) of speed: higher = less lag
        double derivativeCutoffHz = 1.0;
    };
    OneEuroFilter() = default;
    explicit OneEuroFilter(const Params& p) : p_(p) {}

    void reset() { initialised_ = false; }
    bool initialised() const { return initialised_; }

    double filter(double x, int64_t timestampNs) {
        if (!initialised_) {
            initialised_ = true;
            x_ = x;
            dx_ = 0;
            lastNs_ = timestampNs;
            return x;
        }
        double dt = double(timestampNs - lastNs_) * 1e-9;
        lastNs_ = timestampNs;
        if (!(dt > 0)) dt = 1e-3;  // repeated timestamp: treat as a very short step
        const double dxRaw = (x - x_) / dt;
        dx_ += alpha(p_.derivativeCutoffHz, dt) * (dxRaw - dx_);
        const double cutoff = p_.minCutoffHz + p_.beta * std::abs(dx_);
        x_ += alpha(cutoff, dt) * (x - x_);
        return x_;
    }
    double value() const { return x_; }
    double velocity() const { return dx_; }

private:
    static double alpha(double cutoffHz, double dt) {
        const double tau = 1.0 / (2 * 3.14159265358979323846 * cutoffHz);
        return 1.0 / (1.0 + tau / dt);
    }
    Params p_{};
    bool initialised_ = false;
    double x_ = 0, dx_ = 0;
    int64_t lastNs_ = 0;
};

}  // namespace st::body
