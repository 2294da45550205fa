// The per-frame stereo stage: association by identity, gates, frames, counters, health,
// accuracy on projected noisy centroids, and no heap allocation per frame.
#include <gtest/gtest.h>

#include <random>

#include "stereo/stereo_triangulator.h"
#include "support/allocation_counter.h"
#include "stereo_test_util.h"

namespace st {
namespace {

struct Scene {
    StereoCalibration calibration = test::makeCalibration();
    const StereoRig& rig() const { return calibration.rig; }

    // Ideal centroids of a 3-D point (left camera frame) in both cameras.
    std::pair<Point2, Point2> project(const Vec3& p) const {
        double ul = 0, vl = 0, ur = 0, vr = 0;
        EXPECT_TRUE(rig().left.project({p[0], p[1], p[2]}, ul, vl));
        EXPECT_TRUE(rig().right.project(rig().leftToRight.apply({p[0], p[1], p[2]}), ur, vr));
        return {{ul, vl}, {ur, vr}};
    }
};

TEST(StereoTriangulator, PairsByIdentityAndReportsTheRest) {
    Scene s;
    StereoTriangulator st(s.calibration);
    const Vec3 p2{0.1, -0.05, 1.5}, p3{-0.2, 0.1, 2.5};
    const auto [l2, r2] = s.project(p2);
    const auto [l3, r3] = s.project(p3);
    const TargetObservation left[] = {{1, {100, 100}, 0.1}, {2, l2, 0.1}, {3, l3, 0.1}};
    const TargetObservation right[] = {{3, r3, 0.1}, {4, {50, 50}, 0.1}, {2, r2, 0.1}};
    StereoTarget out[8];
    ASSERT_EQ(st.process(left, right, out), 4u);
    EXPECT_EQ(out[0].id, 1u);
    EXPECT_EQ(out[0].status, MatchStatus::kNoPartner);
    EXPECT_EQ(out[1].id, 2u);
    ASSERT_EQ(out[1].status, MatchStatus::kOk);
    EXPECT_EQ(out[2].id, 3u);
    ASSERT_EQ(out[2].status, MatchStatus::kOk);
    EXPECT_EQ(out[3].id, 4u);
    EXPECT_EQ(out[3].status, MatchStatus::kNoPartner);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(out[1].position[k], p2[k], 1e-9);
        EXPECT_NEAR(out[2].position[k], p3[k], 1e-9);
    }
    EXPECT_NEAR(out[1].rowErrorPx, 0, 1e-8);
    EXPECT_EQ(st.counters().triangulated, 2u);
    EXPECT_EQ(st.counters().noPartner, 2u);
    EXPECT_EQ(st.health().stats().window, 2u);
}

TEST(StereoTriangulator, GatesRejectWrongPairs) {
    Scene s;
    StereoOptions o;
    o.maxRowErrorPx = 1.5;
    o.minDepthM = 0.5;
    o.maxDepthM = 5;
    StereoTriangulator st(s.calibration, o);
    const auto [la, ra] = s.project({-0.1, -0.2, 1.0});
    const auto [lb, rb] = s.project({-0.1, 0.2, 1.0});
    const auto [lf, rf] = s.project({0, 0, 9.0});
    const auto [ln, rn] = s.project({0, 0, 0.3});
    // 1, 2: identities swapped in the right camera (different rows); 3: too far; 4: too
    // near; 5: rows 3 px apart; 6: duplicated in the left camera.
    const TargetObservation left[] = {{1, la, 0.1}, {2, lb, 0.1}, {3, lf, 0.1}, {4, ln, 0.1},
                                      {5, la, 0.1}, {6, la, 0.1}, {6, lb, 0.1}};
    const TargetObservation right[] = {{1, rb, 0.1}, {2, ra, 0.1}, {3, rf, 0.1}, {4, rn, 0.1},
                                       {5, {ra.x, ra.y + 3}, 0.1}, {6, ra, 0.1}};
    StereoTarget out[8];
    ASSERT_EQ(st.process(left, right, out), 6u);
    EXPECT_EQ(out[0].status, MatchStatus::kEpipolarGate);
    EXPECT_EQ(out[1].status, MatchStatus::kEpipolarGate);
    EXPECT_EQ(out[2].status, MatchStatus::kDisparityRange);
    EXPECT_EQ(out[3].status, MatchStatus::kDisparityRange);
    EXPECT_EQ(out[4].status, MatchStatus::kEpipolarGate);
    EXPECT_NEAR(out[4].rowErrorPx, -3, 0.3);  // 3 raw px, scaled by the lens
    EXPECT_EQ(out[5].status, MatchStatus::kDuplicateId);
    EXPECT_EQ(st.counters().epipolarRejected, 3u);
    EXPECT_EQ(st.counters().disparityRejected, 2u);
    EXPECT_EQ(st.counters().duplicateIds, 1u);
    EXPECT_STREQ(name(MatchStatus::kEpipolarGate), "epipolar-gate");
    // Output space is respected and overflow counted.
    EXPECT_EQ(st.process(left, right, std::span<StereoTarget>(out, 2)), 2u);
    EXPECT_EQ(st.counters().truncated, 4u);
}

TEST(StereoTriangulator, BaseFrameTransformsPositionAndCovariance) {
    Scene s;
    StereoOptions o;
    RigidTransform base;
    base.R = rotationFromVector({-M_PI / 2, 0, 0});  // camera looking along the base's +y
    base.T = {0.5, -0.2, 1.0};
    o.baseFromCamera = base;
    StereoTriangulator inBase(s.calibration, o);
    StereoTriangulator inCamera(s.calibration);
    const Vec3 p{0.2, 0.1, 2.0};
    const auto [l, r] = s.project(p);
    const TargetObservation left[] = {{7, l, 0.2}}, right[] = {{7, r, 0.2}};
    StereoTarget a[1], b[1];
    ASSERT_EQ(inBase.process(left, right, a), 1u);
    ASSERT_EQ(inCamera.process(left, right, b), 1u);
    const auto expected = base.apply({p[0], p[1], p[2]});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[0].position[k], expected[k], 1e-9);
    const Mat3 rotated = congruence(base.R, b[0].covariance);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(a[0].covariance[k], rotated[k], 1e-15);
    // Depth uncertainty of the camera frame is along the base's +y now.
    EXPECT_NEAR(a[0].covariance[4], b[0].covariance[8], 1e-15);
    o.baseFromCamera->R[0] = 2;
    EXPECT_THROW(StereoTriangulator(s.calibration, o), std::invalid_argument);
}

TEST(StereoTriangulator, MethodsAgreeAndCovariancesMatch) {
    Scene s;
    StereoOptions lin, mid;
    lin.method = TriangulationMethod::kLinear;
    mid.method = TriangulationMethod::kMidpoint;
    StereoTriangulator rect(s.calibration), linear(s.calibration, lin), midpoint(s.calibration, mid);
    std::mt19937 rng(9);
    for (int i = 0; i < 100; ++i) {
        const Vec3 p = test::randomVisiblePoint(rng, s.rig(), 0.5, 4);
        const auto [l, r] = s.project(p);
        const TargetObservation left[] = {{1, l, 0.1}}, right[] = {{1, r, 0.1}};
        StereoTarget a[1], b[1], c[1];
        ASSERT_EQ(rect.process(left, right, a), 1u);
        ASSERT_EQ(linear.process(left, right, b), 1u);
        ASSERT_EQ(midpoint.process(left, right, c), 1u);
        ASSERT_EQ(b[0].status, MatchStatus::kOk);
        ASSERT_EQ(c[0].status, MatchStatus::kOk);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(b[0].position[k], p[k], 1e-9);
            EXPECT_NEAR(c[0].position[k], p[k], 1e-9);
        }
        // The analytic (rectified) and numeric covariances describe the same scatter:
        // the rectified form averages the two rows, so compare the depth variance.
        EXPECT_NEAR(a[0].covariance[8], b[0].covariance[8], 0.05 * a[0].covariance[8]);
        EXPECT_LT(c[0].rayGapM, 1e-9);
    }
}

// Acceptance 4 before the renderer: centroids with 0.1 px noise, 3-D error <= 1% of the
// distance (RMSE) from 0.5 m to 4 m, and it follows the theoretical Z^2 sigma_d / (f B).
TEST(StereoTriangulator, AccuracyOnNoisyProjectedCentroids) {
    Scene s;
    StereoTriangulator st(s.calibration);
    const double sigma = 0.1;
    std::mt19937 rng(21);
    std::normal_distribution<double> noise(0, sigma);
    const double fB = st.rectifier().geometry().fx * st.rectifier().geometry().baseline;
    std::printf("centroid sigma %.2f px per axis, f*B = %.2f px*m\n  Z (m)   RMSE (mm)   bound (mm)   RMSE/Z   worst/Z\n",
                sigma, fB);
    for (double z = 0.5; z <= 4.0; z += 0.5) {
        double sq = 0, worst = 0;
        const int n = 400;
        for (int i = 0; i < n; ++i) {
            Vec3 p = test::randomVisiblePoint(rng, s.rig(), z, z);
            auto [l, r] = s.project(p);
            const TargetObservation left[] = {{1, {l.x + noise(rng), l.y + noise(rng)}, sigma}};
            const TargetObservation right[] = {{1, {r.x + noise(rng), r.y + noise(rng)}, sigma}};
            StereoTarget out[1];
            ASSERT_EQ(st.process(left, right, out), 1u);
            ASSERT_EQ(out[0].status, MatchStatus::kOk);
            const double e = norm(Vec3{out[0].position[0] - p[0], out[0].position[1] - p[1], out[0].position[2] - p[2]});
            sq += e * e;
            worst = std::max(worst, e / norm(p));
        }
        const double rmse = std::sqrt(sq / n);
        const double bound = z * z * std::sqrt(2.0) * sigma / fB;  // depth term dominates
        std::printf("  %4.1f   %8.2f    %8.2f    %6.3f%%   %6.3f%%\n", z, rmse * 1e3, bound * 1e3, 100 * rmse / z,
                    100 * worst);
        EXPECT_LT(rmse, 0.01 * z) << "z " << z;
        EXPECT_LT(worst, 5 * bound / z) << "z " << z;
        EXPECT_LT(rmse, 1.25 * bound) << "z " << z;
        EXPECT_GT(rmse, 0.8 * bound) << "z " << z;
    }
}

TEST(StereoTriangulator, HealthFlagsAMovedCamera) {
    Scene s;
    StereoTriangulator healthy(s.calibration);
    // The right camera has since turned by 0.2 degrees about the baseline (knocked).
    StereoCalibration moved = s.calibration;
    moved.rig.leftToRight.R = multiply(rotationFromVector({0.0035, 0, 0}), moved.rig.leftToRight.R);
    Scene truth{moved};
    StereoTriangulator drifting(s.calibration);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 0.1);
    for (int i = 0; i < 300; ++i) {
        const Vec3 p = test::randomVisiblePoint(rng, s.rig(), 0.6, 3);
        auto [l, r] = s.project(p);
        auto [lm, rm] = truth.project(p);
        const TargetObservation left[] = {{1, {l.x + noise(rng), l.y + noise(rng)}, 0.1}};
        const TargetObservation right[] = {{1, {r.x + noise(rng), r.y + noise(rng)}, 0.1}};
        const TargetObservation rightMoved[] = {{1, {rm.x + noise(rng), rm.y + noise(rng)}, 0.1}};
        StereoTarget out[1];
        healthy.process(left, right, out);
        drifting.process(left, rightMoved, out);
    }
    const EpipolarStats good = healthy.health().stats();
    const EpipolarStats bad = drifting.health().stats();
    EXPECT_FALSE(good.drift) << formatEpipolarStats(good);
    EXPECT_LT(std::fabs(good.median), 0.05);
    EXPECT_NEAR(good.sigma, 0.1 * std::sqrt(2.0), 0.03);
    EXPECT_TRUE(bad.drift) << formatEpipolarStats(bad);
    EXPECT_GT(std::fabs(bad.median), 2.0);
    EXPECT_EQ(bad.window, 300u);
    EXPECT_NE(formatEpipolarStats(bad).find("SUSPECTED"), std::string::npos);
}

TEST(StereoTriangulator, ProcessAllocatesNothing) {
    Scene s;
    StereoTriangulator st(s.calibration);
    std::vector<TargetObservation> left, right;
    std::mt19937 rng(2);
    for (uint32_t id = 0; id < 16; ++id) {
        auto [l, r] = s.project(test::randomVisiblePoint(rng, s.rig(), 0.5, 4));
        left.push_back({id, l, 0.1});
        if (id % 5) right.push_back({id, r, 0.1});
    }
    std::vector<StereoTarget> out(32);
    const uint64_t before = test::threadAllocations;
    size_t n = 0;
    for (int frame = 0; frame < 100; ++frame) n = st.process(left, right, out);
    EXPECT_EQ(test::threadAllocations - before, 0u);
    EXPECT_EQ(n, 16u);
    (void)st.health().stats();
}

TEST(EpipolarHealth, RobustStatisticsOverAWindow) {
    EpipolarHealth h(5, 0.5, 3);
    EXPECT_EQ(h.stats().window, 0u);
    for (double e : {0.1, -0.1, 0.2, 0.0, 100.0, 0.1, -0.2}) h.add(e);  // window: 0.2 0 100 0.1 -0.2
    const EpipolarStats s = h.stats();
    EXPECT_EQ(s.total, 7u);
    EXPECT_EQ(s.window, 5u);
    EXPECT_DOUBLE_EQ(s.median, 0.1);
    EXPECT_DOUBLE_EQ(s.maxAbs, 100.0);
    EXPECT_NEAR(s.mean, 100.1 / 5, 1e-12);
    EXPECT_FALSE(s.drift);  // one outlier does not move the median
    h.add(std::nan(""));
    EXPECT_EQ(h.stats().total, 7u);
    h.reset();
    EXPECT_EQ(h.stats().window, 0u);
}

}  // namespace
}  // namespace st
