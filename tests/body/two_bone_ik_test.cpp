#include <gtest/gtest.h>

#include <random>

#include "body/two_bone_ik.h"

namespace st::body {
namespace {

Vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// Any limb configuration is recovered exactly when the pole points at the true bend.
TEST(TwoBoneIk, RecoversMiddleJointGivenItsBendDirection) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> len(0.2, 0.5), flex(1.0, 149.0);
    for (int trial = 0; trial < 2000; ++trial) {
        const double a = len(rng), b = len(rng);
        const Vec3 root = randomUnit(rng);
        const Vec3 upperDir = randomUnit(rng);
        Vec3 hinge = upperDir.cross(randomUnit(rng)).normalized();
        const double f = flex(rng) * M_PI / 180;
        // Rotate the upper direction about the hinge by the flexion to get the lower one.
        const Vec3 lowerDir = Eigen::AngleAxisd(-f, hinge) * upperDir;
        const Vec3 mid = root + a * upperDir, end = mid + b * lowerDir;
        TwoBoneProblem p{root, end, a, b, mid - root, Vec3::UnitX(), 150, 0.04};
        const TwoBoneSolution s = solveTwoBone(p);
        ASSERT_LT((s.middle - mid).norm(), 1e-9) << trial;
        EXPECT_LT((s.end - end).norm(), 1e-12);
        EXPECT_NEAR(s.flexionDeg, f * 180 / M_PI, 1e-6);
        EXPECT_FALSE(s.unreachable || s.flexionLimit || s.degenerate);
        EXPECT_NEAR((s.middle - root).norm(), a, 1e-12);
        EXPECT_NEAR((s.end - s.middle).norm(), b, 1e-12);
        EXPECT_NEAR(s.hingeAxis.norm(), 1, 1e-12);
        EXPECT_NEAR(s.hingeAxis.dot(s.middle - root), 0, 1e-9);  // hinge is normal to the limb plane
    }
}

TEST(TwoBoneIk, UnreachableTargetIsClampedAndFlaggedBeyondTolerance) {
    TwoBoneProblem p{Vec3::Zero(), Vec3(1.0, 0, 0), 0.3, 0.3, Vec3(0, 1, 0), Vec3::UnitZ(), 150, 0.04};
    TwoBoneSolution s = solveTwoBone(p);
    EXPECT_TRUE(s.unreachable);
    EXPECT_NEAR(s.end.x(), 0.6, 1e-12);
    EXPECT_NEAR(s.residual, 0.4, 1e-12);
    EXPECT_NEAR(s.flexionDeg, 0, 1e-6);
    // Within tolerance: clamped (a straight limb) but not flagged.
    p.target = Vec3(0.62, 0, 0);
    s = solveTwoBone(p);
    EXPECT_FALSE(s.unreachable);
    EXPECT_NEAR(s.residual, 0.02, 1e-12);
}

TEST(TwoBoneIk, FlexionLimitHolds) {
    // Target at the root's side: would need ~170 degrees of flexion, the limit is 150.
    TwoBoneProblem p{Vec3::Zero(), Vec3(0.05, 0, 0), 0.3, 0.3, Vec3(0, 1, 0), Vec3::UnitZ(), 150, 0.04};
    TwoBoneSolution s = solveTwoBone(p);
    EXPECT_TRUE(s.flexionLimit);
    EXPECT_NEAR(s.flexionDeg, 150, 1e-6);
    EXPECT_GT(s.middle.y(), 0);  // bent towards the pole
    // Inside the limit: exact.
    p.target = Vec3(0.3, 0, 0);
    s = solveTwoBone(p);
    EXPECT_FALSE(s.flexionLimit);
    EXPECT_NEAR(s.flexionDeg, 120, 1e-6);
    EXPECT_LT(s.residual, 1e-12);
}

TEST(TwoBoneIk, PoleAlongTheLimbUsesTheFallback) {
    TwoBoneProblem p{Vec3::Zero(), Vec3(0, 0.4, 0), 0.3, 0.3, Vec3(0, 2, 0), Vec3(0, 0, 1), 150, 0.04};
    const TwoBoneSolution s = solveTwoBone(p);
    EXPECT_GT(s.middle.z(), 0.1);
    EXPECT_NEAR(s.middle.x(), 0, 1e-12);
    // Target at the root: reported, still a valid skeleton.
    p.target = Vec3::Zero();
    const TwoBoneSolution d = solveTwoBone(p);
    EXPECT_TRUE(d.degenerate);
    EXPECT_NEAR((d.middle - p.root).norm(), 0.3, 1e-12);
    EXPECT_TRUE(d.middle.allFinite() && d.end.allFinite());
}

}  // namespace
}  // namespace st::body
