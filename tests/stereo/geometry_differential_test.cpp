// Sparse geometry against OpenCV on random cameras and points: cv::undistortPoints
// (<= 1e-3 px), cv::triangulatePoints (<= 1e-6 relative), cv::stereoRectify.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "stereo/rectification.h"
#include "stereo/triangulation.h"
#include "stereo/undistort.h"
#include "stereo_test_util.h"

namespace st {
namespace {

CameraIntrinsics randomCamera(std::mt19937& rng, bool rational) {
    std::uniform_real_distribution<double> u(-1, 1);
    CameraIntrinsics c;
    c.width = 640;
    c.height = 480;
    c.fx = 650 + 100 * u(rng);
    c.fy = c.fx * (1 + 0.01 * u(rng));
    c.cx = 320 + 15 * u(rng);
    c.cy = 240 + 15 * u(rng);
    c.dist = {-0.25 + 0.1 * u(rng), 0.1 * u(rng), 0.002 * u(rng), 0.002 * u(rng), 0.02 * u(rng), 0, 0, 0};
    if (rational) {
        c.dist[5] = 0.05 * u(rng);
        c.dist[6] = 0.02 * u(rng);
        c.dist[7] = 0.01 * u(rng);
    }
    return c;
}

cv::Matx33d cameraMatrix(const CameraIntrinsics& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }
std::vector<double> distortion(const CameraIntrinsics& c) { return {c.dist.begin(), c.dist.end()}; }
cv::Matx33d mat33(const Mat3& m) { return cv::Matx33d(m.data()); }

TEST(GeometryDifferential, UndistortMatchesCvUndistortPoints) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> px(0, 639), py(0, 479), u(-1, 1);
    double worstPlain = 0, worstRectified = 0, worstExact = 0;
    int noSolution = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const CameraIntrinsics cam = randomCamera(rng, trial % 2 == 1);
        const Mat3 R = rotationFromVector({0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)});
        const Mat3 P{600 + 50 * u(rng), 0, 310 + 10 * u(rng), 0, 600 + 50 * u(rng), 250 + 10 * u(rng), 0, 0, 1};
        std::vector<cv::Point2d> src;
        for (int i = 0; i < 200; ++i) src.emplace_back(px(rng), py(rng));
        std::vector<cv::Point2d> plain, rectified, converged;
        cv::undistortPoints(src, plain, cameraMatrix(cam), distortion(cam));
        cv::undistortPoints(src, rectified, cameraMatrix(cam), distortion(cam), mat33(R), mat33(P));
        // OpenCV iterated until its reprojection error is below 1e-10 px.
        cv::undistortPoints(src, converged, cameraMatrix(cam), distortion(cam), cv::noArray(), cameraMatrix(cam),
                            cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 1000, 1e-10));
        const PointTransform t{R, P};
        const PointTransform toPixels{kIdentity3, {cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1}};
        for (size_t i = 0; i < src.size(); ++i) {
            const Point2 a = undistortOpenCv(cam, {src[i].x, src[i].y});
            worstPlain = std::max(worstPlain, std::hypot(a.x - plain[i].x, a.y - plain[i].y) * cam.fx);
            const Point2 b = undistortOpenCv(cam, {src[i].x, src[i].y}, &t);
            worstRectified = std::max(worstRectified, std::hypot(b.x - rectified[i].x, b.y - rectified[i].y));
            const UndistortResult e = undistortExact(cam, {src[i].x, src[i].y});
            if (!e.converged) {
                // Only where no solution exists (the random lens folds over in a corner):
                // OpenCV's iteration must not have found one either.
                double u = 0, v = 0;
                cam.project({(converged[i].x - cam.cx) / cam.fx, (converged[i].y - cam.cy) / cam.fy, 1.0}, u, v);
                EXPECT_GT(std::hypot(u - src[i].x, v - src[i].y), 1e-3) << "trial " << trial;
                ++noSolution;
                continue;
            }
            const Point2 ep = applyPointTransform(toPixels, e.normalized);
            worstExact = std::max(worstExact, std::hypot(ep.x - converged[i].x, ep.y - converged[i].y));
        }
    }
    std::printf("undistortPoints differences: plain %.2e px, with R,P %.2e px, converged %.2e px "
                "(%d of 8000 points have no solution)\n",
                worstPlain, worstRectified, worstExact, noSolution);
    EXPECT_LT(noSolution, 80);
    EXPECT_LE(worstPlain, 1e-3);
    EXPECT_LE(worstRectified, 1e-3);
    EXPECT_LE(worstExact, 1e-3);
    // In fact they agree to rounding: the same arithmetic in the same order.
    EXPECT_LE(worstPlain, 1e-9);
    EXPECT_LE(worstRectified, 1e-9);
}

TEST(GeometryDifferential, TriangulateMatchesCvTriangulatePoints) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    std::normal_distribution<double> noise(0, 0.5);
    double worst = 0;
    for (int trial = 0; trial < 30; ++trial) {
        // Two general projection matrices K [R | t].
        const StereoRig rig = test::makeRig(0.08 + 0.1 * std::fabs(u(rng)));
        const cv::Matx33d K1 = cameraMatrix(rig.left), K2 = cameraMatrix(rig.right);
        const cv::Matx33d R = mat33(rig.leftToRight.R);
        const cv::Vec3d T(rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]);
        cv::Matx34d P1, P2;
        cv::hconcat(K1, cv::Vec3d(0, 0, 0), P1);
        cv::hconcat(K2 * R, K2 * T, P2);
        std::vector<cv::Point2d> x1, x2;
        for (int i = 0; i < 100; ++i) {
            const Vec3 p = test::randomVisiblePoint(rng, rig, 0.3, 10);
            const cv::Vec3d a = K1 * cv::Vec3d(p[0], p[1], p[2]);
            const cv::Vec3d b = K2 * (R * cv::Vec3d(p[0], p[1], p[2]) + T);
            // Noisy measurements, so that the least-squares part of the DLT matters.
            x1.emplace_back(a[0] / a[2] + noise(rng), a[1] / a[2] + noise(rng));
            x2.emplace_back(b[0] / b[2] + noise(rng), b[1] / b[2] + noise(rng));
        }
        cv::Mat X;
        cv::triangulatePoints(P1, P2, x1, x2, X);
        X.convertTo(X, CV_64F);
        std::array<double, 12> p1, p2;
        for (int i = 0; i < 12; ++i) {
            p1[i] = P1.val[i];
            p2[i] = P2.val[i];
        }
        for (int i = 0; i < 100; ++i) {
            const auto ours = triangulateLinear(p1, p2, {x1[i].x, x1[i].y}, {x2[i].x, x2[i].y});
            const cv::Vec3d ref(X.at<double>(0, i) / X.at<double>(3, i), X.at<double>(1, i) / X.at<double>(3, i),
                                X.at<double>(2, i) / X.at<double>(3, i));
            const cv::Vec3d mine(ours[0] / ours[3], ours[1] / ours[3], ours[2] / ours[3]);
            worst = std::max(worst, cv::norm(mine - ref) / cv::norm(ref));
        }
    }
    std::printf("triangulatePoints relative difference: %.2e\n", worst);
    EXPECT_LE(worst, 1e-6);
}

TEST(GeometryDifferential, RectificationMatchesCvStereoRectify) {
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 20; ++trial) {
        StereoRig rig;
        rig.left = randomCamera(rng, trial % 3 == 0);
        rig.right = randomCamera(rng, trial % 3 == 1);
        rig.leftToRight.R = rotationFromVector({0.03 * u(rng), 0.1 * u(rng), 0.03 * u(rng)});
        rig.leftToRight.T = {-(0.06 + 0.1 * std::fabs(u(rng))), 0.005 * u(rng), 0.005 * u(rng)};
        cv::Mat R1, R2, P1, P2, Q;
        cv::stereoRectify(cameraMatrix(rig.left), distortion(rig.left), cameraMatrix(rig.right),
                          distortion(rig.right), cv::Size(640, 480), mat33(rig.leftToRight.R),
                          cv::Vec3d(rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]), R1, R2,
                          P1, P2, Q, cv::CALIB_ZERO_DISPARITY, -1);
        const Rectification ours = computeRectification(rig);
        for (int i = 0; i < 9; ++i) {
            EXPECT_NEAR(ours.R1[i], R1.at<double>(i / 3, i % 3), 1e-12);
            EXPECT_NEAR(ours.R2[i], R2.at<double>(i / 3, i % 3), 1e-12);
        }
        // OpenCV centres the rectified image with float arithmetic; 1e-3 px is the target.
        for (int i = 0; i < 12; ++i) {
            EXPECT_NEAR(ours.P1[i], P1.at<double>(i / 4, i % 4), 1e-3) << "P1 " << i;
            EXPECT_NEAR(ours.P2[i], P2.at<double>(i / 4, i % 4), 1e-3) << "P2 " << i;
        }
        for (int i = 0; i < 16; ++i) EXPECT_NEAR(ours.Q[i], Q.at<double>(i / 4, i % 4), 1e-3 * std::max(1.0, std::fabs(ours.Q[i])));

        // Rectifying sparse points with OpenCV's own R1/P1 gives OpenCV's points.
        Rectification theirs;
        for (int i = 0; i < 9; ++i) {
            theirs.R1[i] = R1.at<double>(i / 3, i % 3);
            theirs.R2[i] = R2.at<double>(i / 3, i % 3);
        }
        for (int i = 0; i < 12; ++i) {
            theirs.P1[i] = P1.at<double>(i / 4, i % 4);
            theirs.P2[i] = P2.at<double>(i / 4, i % 4);
        }
        const SparseRectifier compat(rig, theirs, UndistortMethod::kOpenCv);
        std::vector<cv::Point2d> src, ref;
        for (int i = 0; i < 50; ++i) src.emplace_back(20 + 600 * std::fabs(u(rng)), 20 + 440 * std::fabs(u(rng)));
        cv::undistortPoints(src, ref, cameraMatrix(rig.right), distortion(rig.right), R2, P2);
        for (size_t i = 0; i < src.size(); ++i) {
            Point2 r;
            ASSERT_TRUE(compat.rectify(1, {src[i].x, src[i].y}, r));
            EXPECT_NEAR(r.x, ref[i].x, 1e-9);
            EXPECT_NEAR(r.y, ref[i].y, 1e-9);
        }
    }
}

}  // namespace
}  // namespace st
