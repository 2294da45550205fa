#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "body/body_solver.h"

namespace st::body {
namespace {

constexpr int64_t kFrameNs = 33'333'333;  // 30 fps

// A fixed exponential filter with the same smoothing at rest: the baseline the
// adaptive filter must beat on a moving marker.
double emaAlphaFor(double cutoffHz, double dt) {
    const double tau = 1.0 / (2 * M_PI * cutoffHz);
    return 1.0 / (1.0 + tau / dt);
}

TEST(OneEuroFilter, SmoothsJitterAtRestAndFollowsMotionWithLessLagThanAFixedFilter) {
    const OneEuroFilter::Params params = BodySolver::Options{}.filter;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 0.005);  // 5 mm marker jitter
    // 2 s at rest, then a 1 Hz, 0.3 m swing (peak speed ~1.9 m/s), then rest again.
    auto truth = [](int i) {
        const double t = i / 30.0;
        return (t > 2 && t < 5) ? 0.3 * std::sin(2 * M_PI * (t - 2)) : 0.0;
    };
    OneEuroFilter oneEuro(params);
    double ema = 0;
    const double alpha = emaAlphaFor(params.minCutoffHz, 1 / 30.0);
    double restRaw = 0, restOneEuro = 0, moveRaw = 0, moveOneEuro = 0, moveEma = 0;
    int restN = 0, moveN = 0;
    for (int i = 0; i < 210; ++i) {
        const double x = truth(i), z = x + noise(rng);
        const double f = oneEuro.filter(z, int64_t(i) * kFrameNs);
        ema = i == 0 ? z : ema + alpha * (z - ema);
        const double t = i / 30.0;
        if (t > 0.5 && t < 2) {
            restRaw += (z - x) * (z - x);
            restOneEuro += (f - x) * (f - x);
            ++restN;
        } else if (t > 2.2 && t < 5) {
            moveRaw += (z - x) * (z - x);
            moveOneEuro += (f - x) * (f - x);
            moveEma += (ema - x) * (ema - x);
            ++moveN;
        }
    }
    const double rmsRestRaw = std::sqrt(restRaw / restN), rmsRest = std::sqrt(restOneEuro / restN);
    const double rmsMove = std::sqrt(moveOneEuro / moveN), rmsEma = std::sqrt(moveEma / moveN);
    std::printf("rest jitter %.2f -> %.2f mm; moving error one-euro %.1f mm, fixed %.1f mm, raw %.1f mm\n",
                rmsRestRaw * 1e3, rmsRest * 1e3, rmsMove * 1e3, rmsEma * 1e3,
                std::sqrt(moveRaw / moveN) * 1e3);
    EXPECT_LT(rmsRest, rmsRestRaw / 1.5);  // at rest: at least 1.5x less jitter
    EXPECT_LT(rmsMove, rmsEma / 5);        // moving: far less lag than the fixed filter
    EXPECT_LT(rmsMove, 0.025);
}

TEST(OneEuroFilter, FirstSampleAndRepeatedTimestampsAreSafe) {
    OneEuroFilter f;
    EXPECT_EQ(f.filter(1.25, 100), 1.25);
    const double v = f.filter(2.0, 100);  // same timestamp: no division by zero
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, 1.25);
    EXPECT_LE(v, 2.0);
    f.reset();
    EXPECT_EQ(f.filter(-3.0, 0), -3.0);
}

}  // namespace
}  // namespace st::body
