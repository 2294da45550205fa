// Properties of the sparse geometry that need no oracle: inverses invert, Jacobians match
// finite differences, rectified correspondences share a row.
#include <gtest/gtest.h>

#include <random>

#include "stereo/rectification.h"
#include "stereo/undistort.h"
#include "stereo_test_util.h"

namespace st {
namespace {

TEST(Geometry, RotationVectorRoundTrip) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 500; ++i) {
        Vec3 axis{u(rng), u(rng), u(rng)};
        const double n = norm(axis);
        // Angles from tiny to just below pi, where the formula changes branch.
        const double angle = i < 100 ? 1e-9 * (i + 1) : i < 200 ? M_PI - 1e-7 * (i - 99) : M_PI * std::fabs(u(rng));
        const Vec3 w{axis[0] / n * angle, axis[1] / n * angle, axis[2] / n * angle};
        const Mat3 R = rotationFromVector(w);
        EXPECT_LT(orthonormalityError(R), 1e-14);
        EXPECT_NEAR(determinant(R), 1, 1e-14);
        const Vec3 back = vectorFromRotation(R);
        EXPECT_LT(rotationAngleBetween(R, rotationFromVector(back)), 1e-9) << "angle " << angle;
    }
}

TEST(Undistort, ExactInvertsTheDistortionOverTheImage) {
    const StereoRig rig = test::makeRig();
    for (const CameraIntrinsics* cam : {&rig.left, &rig.right}) {
        for (double v = 0; v <= 479; v += 479.0 / 12)
            for (double u = 0; u <= 639; u += 639.0 / 16) {
                const UndistortResult r = undistortExact(*cam, {u, v});
                ASSERT_TRUE(r.converged) << u << "," << v;
                double pu = 0, pv = 0;
                ASSERT_TRUE(cam->project({r.normalized.x, r.normalized.y, 1.0}, pu, pv));
                EXPECT_NEAR(pu, u, 1e-8);
                EXPECT_NEAR(pv, v, 1e-8);
            }
    }
}

TEST(Undistort, JacobianMatchesFiniteDifferences) {
    const StereoRig rig = test::makeRig();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 639), v(0, 479);
    for (int i = 0; i < 200; ++i) {
        const Point2 p{u(rng), v(rng)};
        const UndistortResult r = undistortExact(rig.left, p);
        const double h = 1e-4;
        const UndistortResult px = undistortExact(rig.left, {p.x + h, p.y});
        const UndistortResult mx = undistortExact(rig.left, {p.x - h, p.y});
        const UndistortResult py = undistortExact(rig.left, {p.x, p.y + h});
        const UndistortResult my = undistortExact(rig.left, {p.x, p.y - h});
        const double scale = 1.0 / rig.left.fx;
        EXPECT_NEAR(r.jacobian[0], (px.normalized.x - mx.normalized.x) / (2 * h), 1e-6 * scale);
        EXPECT_NEAR(r.jacobian[1], (py.normalized.x - my.normalized.x) / (2 * h), 1e-6 * scale);
        EXPECT_NEAR(r.jacobian[2], (px.normalized.y - mx.normalized.y) / (2 * h), 1e-6 * scale);
        EXPECT_NEAR(r.jacobian[3], (py.normalized.y - my.normalized.y) / (2 * h), 1e-6 * scale);
    }
}

// Worst distance (px) between OpenCV's five fixed-point iterations and the converged
// solution over the image; `iterations` more of them must reach the converged one.
double worstFiveIterationErrorPx(const CameraIntrinsics& cam, int iterations) {
    double worst = 0;
    for (double v = 0; v <= cam.height - 1; v += (cam.height - 1) / 12.0)
        for (double u = 0; u <= cam.width - 1; u += (cam.width - 1) / 16.0) {
            const UndistortResult exact = undistortExact(cam, {u, v});
            EXPECT_TRUE(exact.converged);
            const Point2 five = undistortOpenCv(cam, {u, v});
            const Point2 many = undistortOpenCv(cam, {u, v}, nullptr, iterations);
            worst = std::max(worst, std::hypot(five.x - exact.normalized.x, five.y - exact.normalized.y) * cam.fx);
            EXPECT_NEAR(many.x, exact.normalized.x, 1e-12);
            EXPECT_NEAR(many.y, exact.normalized.y, 1e-12);
        }
    return worst;
}

TEST(Undistort, FiveIterationsSufficeForMildLensesNotForWideOnes) {
    CameraIntrinsics cam = test::makeRig().left;
    EXPECT_LT(worstFiveIterationErrorPx(cam, 100), 1e-3);
    // A wide-angle lens: five iterations are off by a large fraction of a pixel in the
    // corners, which is why the stage uses the converged solution by default.
    cam.dist = {-0.42, 0.18, 0, 0, -0.03, 0, 0, 0};
    const double wide = worstFiveIterationErrorPx(cam, 400);
    EXPECT_GT(wide, 0.05);
    std::printf("five-iteration error, wide lens: %.3f px\n", wide);
}

TEST(Rectification, CorrespondencesShareARowAndDisparityGivesDepth) {
    const StereoRig rig = test::makeRig();
    const Rectification rect = computeRectification(rig);
    EXPECT_LT(orthonormalityError(rect.R1), 1e-14);
    EXPECT_LT(orthonormalityError(rect.R2), 1e-14);
    EXPECT_LT(rotationAngleBetween(rect.R1, multiply(rect.R2, rig.leftToRight.R)), 1e-12);
    const SparseRectifier rectifier(rig, rect);
    const RectifiedGeometry& g = rectifier.geometry();
    EXPECT_NEAR(g.baseline, norm(Vec3{rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]}), 1e-12);
    EXPECT_EQ(g.cxLeft, g.cxRight);  // CALIB_ZERO_DISPARITY
    std::mt19937 rng(11);
    for (int i = 0; i < 300; ++i) {
        const Vec3 p = test::randomVisiblePoint(rng, rig, 0.5, 6);
        double ul = 0, vl = 0, ur = 0, vr = 0;
        ASSERT_TRUE(rig.left.project({p[0], p[1], p[2]}, ul, vl));
        ASSERT_TRUE(rig.right.project(rig.leftToRight.apply({p[0], p[1], p[2]}), ur, vr));
        Point2 l, r;
        std::array<double, 4> J;
        ASSERT_TRUE(rectifier.rectify(0, {ul, vl}, l, &J));
        ASSERT_TRUE(rectifier.rectify(1, {ur, vr}, r));
        EXPECT_NEAR(l.y, r.y, 1e-8);
        const Vec3 pr = multiply(rect.R1, p);
        EXPECT_NEAR(g.fx * g.baseline / ((l.x - g.cxLeft) - (r.x - g.cxRight)), pr[2], 1e-9 * pr[2]);
        const Point2 back = rectifier.unrectify(0, l);
        EXPECT_NEAR(back.x, ul, 1e-8);
        EXPECT_NEAR(back.y, vl, 1e-8);
        // The rectification Jacobian against finite differences.
        Point2 lx, ly;
        ASSERT_TRUE(rectifier.rectify(0, {ul + 1e-4, vl}, lx));
        ASSERT_TRUE(rectifier.rectify(0, {ul, vl + 1e-4}, ly));
        EXPECT_NEAR(J[0], (lx.x - l.x) / 1e-4, 1e-4);
        EXPECT_NEAR(J[2], (lx.y - l.y) / 1e-4, 1e-4);
        EXPECT_NEAR(J[1], (ly.x - l.x) / 1e-4, 1e-4);
        EXPECT_NEAR(J[3], (ly.y - l.y) / 1e-4, 1e-4);
    }
}

TEST(Rectification, VerticalRigIsRefusedByTheGeometry) {
    StereoRig rig = test::makeRig();
    rig.leftToRight.R = kIdentity3;
    rig.leftToRight.T = {0, -0.12, 0};
    const Rectification rect = computeRectification(rig);
    EXPECT_THROW(rectifiedGeometry(rect), std::invalid_argument);
}

}  // namespace
}  // namespace st
