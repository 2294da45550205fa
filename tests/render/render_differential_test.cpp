// The renderer against OpenCV for the same rig: its rays, its ground truth, the images
// themselves (centroids of tiny rendered spheres) and its calibration file.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>

#include "render/ray_table.h"
#include "render/stereo_renderer.h"
#include "render/truth_io.h"

namespace st::render {
namespace {

cv::Matx33d cameraMatrix(const CameraIntrinsics& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }
std::vector<double> distortion(const CameraIntrinsics& c) { return {c.dist.begin(), c.dist.end()}; }

// cv::projectPoints for camera 0 (left, identity pose) or 1 (right, R T of the rig).
std::vector<cv::Point2d> opencvProject(const StereoRig& rig, int cam, const std::vector<cv::Point3d>& pts) {
    cv::Vec3d rvec(0, 0, 0), tvec(0, 0, 0);
    if (cam == 1) {
        const cv::Matx33d R(rig.leftToRight.R.data());
        cv::Rodrigues(R, rvec);
        tvec = cv::Vec3d(rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]);
    }
    const CameraIntrinsics& c = cam ? rig.right : rig.left;
    std::vector<cv::Point2d> out;
    cv::projectPoints(pts, rvec, tvec, cameraMatrix(c), distortion(c), out);
    return out;
}

TEST(RenderVsOpenCv, EveryPixelsRayProjectsBackOntoThePixelThroughProjectPoints) {
    const StereoRig rig = defaultRig();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> depth(0.4, 6.0);
    for (int cam = 0; cam < 2; ++cam) {
        const CameraIntrinsics& c = cam ? rig.right : rig.left;
        const RayTable table(c);
        std::vector<cv::Point3d> pts;
        std::vector<cv::Point2d> pixels;
        for (int y = 0; y < c.height; y += 7)
            for (int x = 0; x < c.width; x += 5) {
                double rx, ry;
                ASSERT_TRUE(table.ray(x, y, rx, ry));
                const double z = depth(rng);
                // A point on the ray in this camera's frame, expressed in the left frame.
                cv::Vec3d p(rx * z, ry * z, z);
                if (cam == 1) {
                    const cv::Matx33d R(rig.leftToRight.R.data());
                    const cv::Vec3d T(rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]);
                    p = R.t() * (p - T);
                }
                pts.emplace_back(p[0], p[1], p[2]);
                pixels.emplace_back(x, y);
            }
        const auto projected = opencvProject(rig, cam, pts);
        double worst = 0;
        for (size_t i = 0; i < pts.size(); ++i)
            worst = std::max(worst, cv::norm(projected[i] - pixels[i]));
        EXPECT_LT(worst, 1e-4) << "camera " << cam;
    }
}

TEST(RenderVsOpenCv, RayTableAgreesWithUndistortPointsIterated) {
    const CameraIntrinsics c = defaultRig().left;
    const RayTable table(c);
    std::vector<cv::Point2d> pixels, normalised;
    for (int y = 0; y < c.height; y += 16)
        for (int x = 0; x < c.width; x += 16) pixels.emplace_back(x, y);
    cv::undistortPoints(pixels, normalised, cameraMatrix(c), distortion(c), cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
    for (size_t i = 0; i < pixels.size(); ++i) {
        double x, y;
        ASSERT_TRUE(table.ray(pixels[i].x, pixels[i].y, x, y));
        EXPECT_NEAR(x, normalised[i].x, 2e-7);
        EXPECT_NEAR(y, normalised[i].y, 2e-7);
    }
}

TEST(RenderVsOpenCv, GroundTruthProjectionsAreProjectPoints) {
    const Scenario s = makeScenario("tpose_hands_cross_face");
    const StereoRenderer r(s);
    for (int f : {0, 50, 100, 150}) {
        const FrameTruth t = r.truth(f);
        std::vector<cv::Point3d> pts;
        for (const ObjectTruth& o : t.objects) pts.emplace_back(o.centre.x(), o.centre.y(), o.centre.z());
        for (int cam = 0; cam < 2; ++cam) {
            const auto ref = opencvProject(s.rig, cam, pts);
            for (size_t i = 0; i < pts.size(); ++i) {
                EXPECT_NEAR(t.objects[i].camera[cam].u, ref[i].x, 1e-8);
                EXPECT_NEAR(t.objects[i].camera[cam].v, ref[i].y, 1e-8);
            }
        }
    }
}

// A grid of 5 mm white spheres on black, flat lit, densely supersampled: the
// intensity-weighted centroid of each is where OpenCV projects its centre.
TEST(RenderVsOpenCv, RenderedSpheresLandWhereProjectPointsPutsThem) {
    Scenario s;
    s.name = "sphere_grid";
    s.rig = defaultRig();
    s.frameCount = 1;
    s.exposure = 0;
    s.scene.background.albedo = {0, 0, 0};
    s.scene.lighting.ambient = 1;
    s.scene.lighting.diffuse = 0;
    std::vector<cv::Point3d> centres;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> jitter(-0.02, 0.02), depth(1.0, 3.0);
    for (int gy = -2; gy <= 2; ++gy)
        for (int gx = -3; gx <= 2; ++gx) {
            const double z = depth(rng);
            const cv::Point3d c((gx * 0.13 + jitter(rng)) * z, (gy * 0.13 + jitter(rng)) * z, z);
            centres.push_back(c);
            SceneObject o;
            o.name = "s";
            o.shape.radius = 0.005 * z;  // about 3.5 px radius everywhere
            o.albedo = {1, 1, 1};
            o.motion = [c](double) { return Pose{Eigen::Vector3d(c.x, c.y, c.z)}; };
            s.scene.objects.push_back(o);
        }
    RenderOptions options;
    options.noiseSigma = 0;
    options.samplesPerPixel = 64;
    const StereoRenderer r(s, options);
    Image left, right;
    r.render(0, left, right);
    for (int cam = 0; cam < 2; ++cam) {
        const Image& img = cam ? right : left;
        const auto ref = opencvProject(s.rig, cam, centres);
        double worst = 0;
        int measured = 0;
        for (const cv::Point2d& p : ref) {
            if (p.x < 10 || p.y < 10 || p.x > img.width() - 11 || p.y > img.height() - 11) continue;
            ++measured;
            double sx = 0, sy = 0, sw = 0;
            for (int y = int(p.y) - 8; y <= int(p.y) + 8; ++y)
                for (int x = int(p.x) - 8; x <= int(p.x) + 8; ++x) {
                    if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
                    const double w = img.view().row(y)[3 * x];
                    sx += w * x, sy += w * y, sw += w;
                }
            ASSERT_GT(sw, 0);
            worst = std::max(worst, std::hypot(sx / sw - p.x, sy / sw - p.y));
        }
        EXPECT_GT(measured, 20);
        std::printf("camera %d: %d spheres, worst centroid offset from projectPoints %.4f px\n", cam, measured, worst);
        // 8-bit quantisation of 64-sample coverage and the sphere's perspective image
        // bound the agreement.
        EXPECT_LT(worst, 0.05) << "camera " << cam;
    }
}

TEST(RenderVsOpenCv, CalibrationFileLoadsInFileStorageBitExactly) {
    const StereoRig rig = defaultRig();
    std::ostringstream text;
    writeCalibrationYaml(text, rig);
    cv::FileStorage fs(text.str(), cv::FileStorage::READ | cv::FileStorage::MEMORY);
    ASSERT_TRUE(fs.isOpened());
    cv::Mat K1, D1, K2, D2, R, T;
    fs["K1"] >> K1;
    fs["D1"] >> D1;
    fs["K2"] >> K2;
    fs["D2"] >> D2;
    fs["R"] >> R;
    fs["T"] >> T;
    EXPECT_EQ(int(fs["image_width"]), 640);
    EXPECT_EQ(int(fs["image_height"]), 480);
    ASSERT_EQ(K1.size(), cv::Size(3, 3));
    ASSERT_EQ(D1.total(), 5u);
    ASSERT_EQ(R.size(), cv::Size(3, 3));
    ASSERT_EQ(T.total(), 3u);
    EXPECT_EQ(K1.at<double>(0, 0), rig.left.fx);
    EXPECT_EQ(K1.at<double>(1, 2), rig.left.cy);
    EXPECT_EQ(K2.at<double>(0, 2), rig.right.cx);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(D1.at<double>(i), rig.left.dist[i]);
        EXPECT_EQ(D2.at<double>(i), rig.right.dist[i]);
    }
    for (int i = 0; i < 9; ++i) EXPECT_EQ(R.at<double>(i / 3, i % 3), rig.leftToRight.R[i]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(T.at<double>(i), rig.leftToRight.T[i]);
}

}  // namespace
}  // namespace st::render
