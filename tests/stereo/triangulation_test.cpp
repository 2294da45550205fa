// Triangulation on projected points: exact without noise, unbiased with noise to first
// order, and a covariance that predicts the scatter (Monte Carlo).
#include <gtest/gtest.h>

#include <random>

#include "stereo/triangulation.h"
#include "stereo/undistort.h"
#include "stereo_test_util.h"

namespace st {
namespace {

TEST(Triangulation, RectifiedIsExactOnProjectedPoints) {
    const StereoRig rig = test::makeRig();
    const SparseRectifier rectifier(rig, computeRectification(rig));
    const RectifiedGeometry& g = rectifier.geometry();
    std::mt19937 rng(1);
    for (int i = 0; i < 500; ++i) {
        const Vec3 p = test::randomVisiblePoint(rng, rig, 0.3, 8);
        double ul = 0, vl = 0, ur = 0, vr = 0;
        rig.left.project({p[0], p[1], p[2]}, ul, vl);
        rig.right.project(rig.leftToRight.apply({p[0], p[1], p[2]}), ur, vr);
        Point2 l, r;
        ASSERT_TRUE(rectifier.rectify(0, {ul, vl}, l));
        ASSERT_TRUE(rectifier.rectify(1, {ur, vr}, r));
        const Triangulated t = triangulateRectified(g, l, r, {}, {});
        ASSERT_TRUE(t.valid);
        const Vec3 back = multiply(transpose(g.R1), t.position);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], p[k], 1e-9 * p[2]);
    }
    EXPECT_FALSE(triangulateRectified(g, {300, 200}, {300 + 1e-9, 200}, {}, {}).valid);
}

TEST(Triangulation, LinearAndMidpointAgreeWithTheTruthWithoutNoise) {
    const StereoRig rig = test::makeRig();
    const auto& R = rig.leftToRight.R;
    const auto& T = rig.leftToRight.T;
    const std::array<double, 12> P1{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    const std::array<double, 12> P2{R[0], R[1], R[2], T[0], R[3], R[4], R[5], T[1], R[6], R[7], R[8], T[2]};
    std::mt19937 rng(2);
    for (int i = 0; i < 500; ++i) {
        const Vec3 p = test::randomVisiblePoint(rng, rig, 0.3, 8);
        const auto pr = rig.leftToRight.apply({p[0], p[1], p[2]});
        const Point2 nl{p[0] / p[2], p[1] / p[2]}, nr{pr[0] / pr[2], pr[1] / pr[2]};
        const auto X = triangulateLinear(P1, P2, nl, nr);
        const MidpointResult m = triangulateMidpoint(rig.leftToRight, nl, nr);
        ASSERT_TRUE(m.valid);
        EXPECT_LT(m.gap, 1e-12);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(X[k] / X[3], p[k], 1e-9 * p[2]);
            EXPECT_NEAR(m.position[k], p[k], 1e-9 * p[2]);
        }
    }
}

// Depth error follows Z^2 * sigma_d / (f * B), and the propagated covariance predicts the
// empirical one (within sampling error) in every direction.
TEST(Triangulation, CovarianceMatchesMonteCarloScatter) {
    const StereoRig rig = test::makeRig(0.12, false);
    const SparseRectifier rectifier(rig, computeRectification(rig));
    const RectifiedGeometry& g = rectifier.geometry();
    const double sigma = 0.15;  // px per axis in each rectified image
    const std::array<double, 4> cov{sigma * sigma, 0, 0, sigma * sigma};
    std::mt19937 rng(4);
    std::normal_distribution<double> noise(0, sigma);
    for (double z : {0.5, 1.0, 2.0, 4.0}) {
        // A point in the rectified frame, off-centre so that X and Y are correlated with Z.
        const Vec3 pr{0.3 * z / 2, -0.2 * z / 2, z};
        const Point2 l{g.fx * pr[0] / z + g.cxLeft, g.fy * pr[1] / z + g.cy};
        const Point2 r{g.fx * (pr[0] - g.baseline) / z + g.cxRight, l.y};
        const Triangulated nominal = triangulateRectified(g, l, r, cov, cov);
        const int n = 20000;
        double mean[3] = {}, c[3][3] = {};
        std::vector<Vec3> samples(n);
        for (int i = 0; i < n; ++i) {
            const Point2 ln{l.x + noise(rng), l.y + noise(rng)}, rn{r.x + noise(rng), r.y + noise(rng)};
            samples[i] = triangulateRectified(g, ln, rn, cov, cov).position;
            for (int k = 0; k < 3; ++k) mean[k] += samples[i][k] / n;
        }
        for (const Vec3& s : samples)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) c[a][b] += (s[a] - mean[a]) * (s[b] - mean[b]) / (n - 1);
        // First order: the theoretical bound with sigma_d = sqrt(2) sigma.
        const double sigmaZ = z * z * std::sqrt(2.0) * sigma / (g.fx * g.baseline);
        EXPECT_NEAR(std::sqrt(nominal.covariance[8]), sigmaZ, 1e-12 * z);
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(mean[a], pr[a], 4 * std::sqrt(nominal.covariance[a * 4]) / std::sqrt(n) + 2 * sigmaZ * sigmaZ / z)
                << "z " << z << " axis " << a;
            // 2% sampling error on variances at n = 20000, plus second-order terms.
            EXPECT_NEAR(c[a][a], nominal.covariance[a * 4], 0.06 * nominal.covariance[a * 4]) << "z " << z;
        }
        const double corrXZ = c[0][2] / std::sqrt(c[0][0] * c[2][2]);
        const double predicted = nominal.covariance[2] / std::sqrt(nominal.covariance[0] * nominal.covariance[8]);
        EXPECT_NEAR(corrXZ, predicted, 0.03);
    }
}

}  // namespace
}  // namespace st
