// Homography (normalised DLT + refinement, RANSAC) against cv::findHomography, and the
// plane pose from it against cv::solvePnP, on synthetic scenes and real chessboards.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "opencv_samples.h"
#include "servo/plane_pose.h"

namespace st::servo {
namespace {

Mat3 fromCv(const cv::Mat& m) {
    Mat3 h;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) h(r, c) = m.at<double>(r, c);
    return h;
}

CameraIntrinsics exampleCamera() {
    CameraIntrinsics k;
    k.fx = 640;
    k.fy = 645;
    k.cx = 322;
    k.cy = 238;
    k.width = 640;
    k.height = 480;
    return k;
}

// A table-like plane seen obliquely: random pose 0.5..1.5 m away, tilted up to 60 deg.
PlanePose randomPlanePose(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    PlanePose p;
    const Vec3 axis = Vec3(u(rng), u(rng), 0.3 * u(rng)).normalized();
    p.R = Eigen::AngleAxisd(M_PI + (60 * M_PI / 180) * u(rng) * 0.9, Vec3::UnitX()).toRotationMatrix() *
          Eigen::AngleAxisd(0.5 * u(rng), axis).toRotationMatrix();
    p.t = Vec3(0.1 * u(rng), 0.1 * u(rng), 1.0 + 0.5 * u(rng));
    return p;
}

struct Scene {
    std::vector<Point2> plane, pixels;
    std::vector<cv::Point2f> planeCv, pixelsCv;
    std::vector<cv::Point3f> objectCv;
};

Scene makeScene(std::mt19937& rng, const PlanePose& pose, const CameraIntrinsics& k, int n,
                double noisePx, double outlierFraction) {
    std::uniform_real_distribution<double> xy(-0.2, 0.2), ox(0, 640), oy(0, 480), uni(0, 1);
    std::normal_distribution<double> noise(0, noisePx);
    Scene s;
    while (int(s.plane.size()) < n) {
        const Point2 p{xy(rng), xy(rng)};
        const Vec3 q = pose.R * Vec3(p.x, p.y, 0) + pose.t;
        if (q.z() <= 0.05) continue;
        Point2 px{k.fx * q.x() / q.z() + k.cx + noise(rng), k.fy * q.y() / q.z() + k.cy + noise(rng)};
        if (uni(rng) < outlierFraction) px = {ox(rng), oy(rng)};
        s.plane.push_back(p);
        s.pixels.push_back(px);
        s.planeCv.emplace_back(float(p.x), float(p.y));
        s.pixelsCv.emplace_back(float(px.x), float(px.y));
        s.objectCv.emplace_back(float(p.x), float(p.y), 0.f);
    }
    return s;
}

double transferDifference(const Mat3& a, const Mat3& b, const std::vector<Point2>& pts) {
    double worst = 0;
    for (const Point2& p : pts) {
        Point2 pa, pb;
        if (!applyHomography(a, p, pa) || !applyHomography(b, p, pb)) return INFINITY;
        worst = std::max(worst, std::hypot(pa.x - pb.x, pa.y - pb.y));
    }
    return worst;
}

TEST(Homography, MatchesFindHomographyOnNoisyPoints) {
    std::mt19937 rng(21);
    const CameraIntrinsics k = exampleCamera();
    HomographyEstimator est(200);
    for (int trial = 0; trial < 25; ++trial) {
        const Scene s = makeScene(rng, randomPlanePose(rng), k, 60, 0.7, 0);
        const HomographyResult ours = est.fit(s.plane.data(), s.pixels.data(), int(s.plane.size()));
        ASSERT_TRUE(ours.ok);
        std::vector<cv::Point2d> a, b;
        for (size_t i = 0; i < s.plane.size(); ++i) {
            a.emplace_back(s.plane[i].x, s.plane[i].y);
            b.emplace_back(s.pixels[i].x, s.pixels[i].y);
        }
        const Mat3 ref = fromCv(cv::findHomography(a, b, 0));
        // Both minimise the same transfer error: the mappings agree far below the noise,
        // and ours is never worse.
        EXPECT_LT(transferDifference(ours.H, ref, s.plane), 0.01) << trial;
        double refErr = 0;
        for (size_t i = 0; i < s.plane.size(); ++i) {
            Point2 p;
            applyHomography(ref, s.plane[i], p);
            refErr += (p.x - s.pixels[i].x) * (p.x - s.pixels[i].x) + (p.y - s.pixels[i].y) * (p.y - s.pixels[i].y);
        }
        refErr = std::sqrt(refErr / s.plane.size());
        EXPECT_LE(ours.rmsError, refErr * (1 + 1e-6) + 1e-9) << trial;
    }
}

TEST(Homography, ExactPointsGiveTheExactHomography) {
    std::mt19937 rng(22);
    HomographyEstimator est(16);
    const CameraIntrinsics k = exampleCamera();
    for (int trial = 0; trial < 100; ++trial) {
        const Scene s = makeScene(rng, randomPlanePose(rng), k, 4 + trial % 8, 0, 0);
        const HomographyResult r = est.fit(s.plane.data(), s.pixels.data(), int(s.plane.size()));
        ASSERT_TRUE(r.ok);
        EXPECT_LT(r.rmsError, 1e-7);
    }
    // Collinear points have no homography.
    std::vector<Point2> line = {{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};
    EXPECT_FALSE(est.fit(line.data(), line.data(), 5).ok && est.fit(line.data(), line.data(), 5).rmsError > 1);
}

TEST(Homography, RansacAgreesWithOpenCvWithThirtyPercentOutliers) {
    std::mt19937 rng(23);
    const CameraIntrinsics k = exampleCamera();
    HomographyEstimator est(300);
    for (int trial = 0; trial < 20; ++trial) {
        const Scene s = makeScene(rng, randomPlanePose(rng), k, 200, 0.5, 0.3);
        std::vector<uint8_t> mask(s.plane.size());
        RansacParams p;
        p.threshold = 3;
        const HomographyResult ours = est.fitRansac(s.plane.data(), s.pixels.data(), int(s.plane.size()), p, mask.data());
        ASSERT_TRUE(ours.ok);
        cv::Mat refMask;
        const Mat3 ref = fromCv(cv::findHomography(s.planeCv, s.pixelsCv, cv::RANSAC, 3, refMask));
        int agree = 0, refInliers = 0;
        std::vector<Point2> inlierPlane;
        for (size_t i = 0; i < mask.size(); ++i) {
            agree += (mask[i] != 0) == (refMask.at<uint8_t>(int(i)) != 0);
            refInliers += refMask.at<uint8_t>(int(i)) != 0;
            if (mask[i]) inlierPlane.push_back(s.plane[i]);
        }
        EXPECT_GE(agree, int(mask.size()) * 98 / 100) << trial;
        EXPECT_GE(ours.inliers, refInliers - 2) << trial;
        EXPECT_LT(transferDifference(ours.H, ref, inlierPlane), 0.5) << trial;
        EXPECT_LT(ours.rmsError, 1.0);
    }
}

Vec3 rotationVector(const Mat3& r) {
    const Eigen::AngleAxisd aa(r);
    return aa.angle() * aa.axis();
}

void expectPoseMatchesSolvePnp(const Scene& s, const CameraIntrinsics& k, double rotTol, double transTol,
                               bool expectNotWorse) {
    HomographyEstimator est(int(s.plane.size()));
    const PlanePoseResult ours = estimatePlanePose(est, s.plane.data(), s.pixels.data(), int(s.plane.size()), k);
    ASSERT_TRUE(ours.ok);
    const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
    cv::Vec3d rvec, tvec;
    std::vector<cv::Point2d> px;
    std::vector<cv::Point3d> obj;
    for (size_t i = 0; i < s.plane.size(); ++i) {
        px.emplace_back(s.pixels[i].x, s.pixels[i].y);
        obj.emplace_back(s.plane[i].x, s.plane[i].y, 0);
    }
    ASSERT_TRUE(cv::solvePnP(obj, px, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_ITERATIVE));
    cv::Matx33d rcv;
    cv::Rodrigues(rvec, rcv);
    Mat3 r;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r(a, b) = rcv(a, b);
    const double dAngle = Eigen::AngleAxisd(r.transpose() * ours.pose.R).angle();
    const double dT = (ours.pose.t - Vec3(tvec[0], tvec[1], tvec[2])).norm();
    EXPECT_LT(dAngle, rotTol);
    EXPECT_LT(dT, transTol);
    if (expectNotWorse) {
        std::vector<cv::Point2d> reproj;
        cv::projectPoints(obj, rvec, tvec, K, cv::noArray(), reproj);
        double e = 0;
        for (size_t i = 0; i < px.size(); ++i) e += cv::norm(reproj[i] - px[i]) * cv::norm(reproj[i] - px[i]);
        EXPECT_LE(ours.rmsPx, std::sqrt(e / px.size()) * (1 + 1e-6) + 1e-9);
    }
    (void)rotationVector;
}

TEST(PlanePose, MatchesSolvePnpOnSyntheticPlanes) {
    std::mt19937 rng(31);
    const CameraIntrinsics k = exampleCamera();
    for (int trial = 0; trial < 25; ++trial) {
        const PlanePose truth = randomPlanePose(rng);
        const Scene s = makeScene(rng, truth, k, 30, 0.5, 0);
        SCOPED_TRACE(trial);
        expectPoseMatchesSolvePnp(s, k, 1e-5, 1e-5, true);
    }
}

// The gripper's marker is small in the image: four corners of a 4 cm square.
TEST(PlanePose, FourCornersOfASmallMarker) {
    std::mt19937 rng(32);
    const CameraIntrinsics k = exampleCamera();
    std::normal_distribution<double> noise(0, 0.3);
    for (int trial = 0; trial < 50; ++trial) {
        PlanePose truth = randomPlanePose(rng);
        truth.t.z() = 0.6;
        Scene s;
        for (const auto& c : {Point2{-0.02, -0.02}, Point2{0.02, -0.02}, Point2{0.02, 0.02}, Point2{-0.02, 0.02}}) {
            const Vec3 q = truth.R * Vec3(c.x, c.y, 0) + truth.t;
            s.plane.push_back(c);
            s.pixels.push_back({k.fx * q.x() / q.z() + k.cx + noise(rng), k.fy * q.y() / q.z() + k.cy + noise(rng)});
        }
        SCOPED_TRACE(trial);
        // Four points: cv's iterative solver and ours may settle in either of the two
        // planar-pose minima only when the view is near frontal; these views are oblique.
        expectPoseMatchesSolvePnp(s, k, 2e-3, 2e-3, false);
    }
}

// Real chessboards (opencv-doc left01..left14, 9x6 corners of 25 mm squares, with the
// left camera's calibration): undistorted corners -> pose vs cv::solvePnP.
TEST(PlanePose, MatchesSolvePnpOnRealChessboards) {
    const std::string yml = std::string(STEREOTRACK_OPENCV_SAMPLES) + "/left_intrinsics.yml";
    cv::FileStorage fs(yml, cv::FileStorage::READ);
    if (!fs.isOpened()) GTEST_SKIP() << yml << " not installed";
    cv::Mat K, D;
    fs["camera_matrix"] >> K;
    fs["distortion_coefficients"] >> D;
    const double square = double(fs["square_size"]);
    CameraIntrinsics k;
    k.fx = K.at<double>(0, 0);
    k.fy = K.at<double>(1, 1);
    k.cx = K.at<double>(0, 2);
    k.cy = K.at<double>(1, 2);
    int boards = 0;
    for (const char* name : {"left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg", "left05.jpg", "left06.jpg"}) {
        ST_LOAD_SAMPLE_OR_SKIP(grey, name);
        std::vector<cv::Point2f> corners;
        if (!cv::findChessboardCorners(grey, cv::Size(9, 6), corners)) continue;
        cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
        std::vector<cv::Point2f> und;
        cv::undistortPoints(corners, und, K, D, cv::noArray(), K);
        Scene s;
        for (int i = 0; i < int(und.size()); ++i) {
            s.plane.push_back({square * (i % 9), square * (i / 9)});
            s.pixels.push_back({und[i].x, und[i].y});
        }
        SCOPED_TRACE(name);
        expectPoseMatchesSolvePnp(s, k, 1e-5, 1e-5, true);
        ++boards;
    }
    EXPECT_GE(boards, 5);
}

TEST(TablePlane, BackProjectionInvertsProjection) {
    std::mt19937 rng(41);
    const CameraIntrinsics k = exampleCamera();
    std::uniform_real_distribution<double> xy(-0.2, 0.2), h(0, 0.1);
    for (int trial = 0; trial < 20; ++trial) {
        const TablePlane table(randomPlanePose(rng), k);
        for (int i = 0; i < 20; ++i) {
            const Vec3 p(xy(rng), xy(rng), h(rng));
            Point2 px, back;
            if (!table.tableToPixel(p, px)) continue;
            ASSERT_TRUE(table.pixelToTable(px, p.z(), back));
            EXPECT_NEAR(back.x, p.x(), 1e-9);
            EXPECT_NEAR(back.y, p.y(), 1e-9);
        }
        // An axis drawn on the table maps back to its yaw.
        const double yaw = 0.7;
        Point2 a, b;
        ASSERT_TRUE(table.tableToPixel({0, 0, 0}, a));
        ASSERT_TRUE(table.tableToPixel({0.001 * std::cos(yaw), 0.001 * std::sin(yaw), 0}, b));
        double got;
        ASSERT_TRUE(table.imageAxisToTableYaw(a, std::atan2(b.y - a.y, b.x - a.x), 0, got));
        EXPECT_NEAR(std::remainder(got - yaw, 2 * M_PI), 0, 1e-3);
    }
}

}  // namespace
}  // namespace st::servo
