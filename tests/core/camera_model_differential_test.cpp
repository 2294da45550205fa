// The projection every stage shares must be OpenCV's, coefficient for coefficient.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "core/camera_model.h"

namespace st {
namespace {

TEST(CameraModel, ProjectMatchesOpenCvProjectPoints) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> xy(-1.0, 1.0), z(0.5, 4.0), k(-0.3, 0.3),
        small(-0.01, 0.01);
    for (int trial = 0; trial < 50; ++trial) {
        CameraIntrinsics cam;
        cam.fx = 700 + 50 * xy(rng);
        cam.fy = cam.fx * (1 + 0.01 * xy(rng));
        cam.cx = 320 + 10 * xy(rng);
        cam.cy = 240 + 10 * xy(rng);
        cam.dist = {k(rng), 0.2 * k(rng), small(rng), small(rng), 0.1 * k(rng),
                    0.1 * k(rng), 0.05 * k(rng), 0.02 * k(rng)};
        std::vector<cv::Point3d> pts;
        for (int i = 0; i < 100; ++i) {
            const double zz = z(rng);
            pts.emplace_back(0.5 * xy(rng) * zz, 0.4 * xy(rng) * zz, zz);
        }
        const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
        const std::vector<double> D(cam.dist.begin(), cam.dist.end());
        std::vector<cv::Point2d> ref;
        cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, ref);
        for (size_t i = 0; i < pts.size(); ++i) {
            double u, v;
            ASSERT_TRUE(cam.project({pts[i].x, pts[i].y, pts[i].z}, u, v));
            EXPECT_NEAR(u, ref[i].x, 1e-9);
            EXPECT_NEAR(v, ref[i].y, 1e-9);
        }
    }
}

TEST(CameraModel, BehindCameraIsRejected) {
    CameraIntrinsics cam{700, 700, 320, 240, {}, 640, 480};
    double u, v;
    EXPECT_FALSE(cam.project({0, 0, -1}, u, v));
    EXPECT_FALSE(cam.project({0, 0, 0}, u, v));
}

}  // namespace
}  // namespace st
