// Servo profile per frame, each with its OpenCV baseline in the same process:
// corners on a blob ROI, corner selection in a blob mask, homography, plane pose,
// shape descriptor.
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "servo/corners.h"
#include "servo/plane_pose.h"
#include "servo/shape.h"

namespace st::servo {
namespace {

const cv::Mat& image() {
    static const cv::Mat img = [] {
        cv::Mat m = cv::imread(std::string(STEREOTRACK_OPENCV_SAMPLES) + "/left01.jpg", cv::IMREAD_GRAYSCALE);
        if (m.empty()) {  // keep the benchmark runnable without opencv-doc
            m = cv::Mat(480, 640, CV_8U);
            cv::randu(m, 0, 255);
        }
        return m;
    }();
    return img;
}
ImageView view(const cv::Mat& m) { return {m.data, m.cols, m.rows, int(m.step), PixelFormat::kGrey, nullptr, 0}; }

// A blob-sized ROI near the image centre (arg: side in pixels).
Rect roiOf(int side) {
    const cv::Mat& m = image();
    return Rect{(m.cols - side) / 2, (m.rows - side) / 2, side, side};
}

void BM_MinEigenRoi_Ours(benchmark::State& state) {
    const Rect roi = roiOf(int(state.range(0)));
    CornerDetector det(roi.width, roi.height);
    std::vector<float> out(size_t(roi.width) * roi.height);
    for (auto _ : state) {
        benchmark::DoNotOptimize(det.response(view(image()), roi, CornerMeasure::kMinEigen, 0.04, out.data(), roi.width));
        benchmark::ClobberMemory();
    }
    state.counters["ns_per_px"] = benchmark::Counter(double(roi.area()) * state.iterations(),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void BM_MinEigenRoi_OpenCv(benchmark::State& state) {
    const Rect roi = roiOf(int(state.range(0)));
    const cv::Mat sub = image()(cv::Rect(roi.x, roi.y, roi.width, roi.height));
    cv::Mat out;
    for (auto _ : state) {
        cv::cornerMinEigenVal(sub, out, 3, 3);
        benchmark::DoNotOptimize(out.data);
    }
    state.counters["ns_per_px"] = benchmark::Counter(double(roi.area()) * state.iterations(),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MinEigenRoi_Ours)->Arg(64)->Arg(160)->Arg(400);
BENCHMARK(BM_MinEigenRoi_OpenCv)->Arg(64)->Arg(160)->Arg(400);

void BM_HarrisRoi_Ours(benchmark::State& state) {
    const Rect roi = roiOf(int(state.range(0)));
    CornerDetector det(roi.width, roi.height);
    std::vector<float> out(size_t(roi.width) * roi.height);
    for (auto _ : state) {
        benchmark::DoNotOptimize(det.response(view(image()), roi, CornerMeasure::kHarris, 0.04, out.data(), roi.width));
        benchmark::ClobberMemory();
    }
}
void BM_HarrisRoi_OpenCv(benchmark::State& state) {
    const Rect roi = roiOf(int(state.range(0)));
    const cv::Mat sub = image()(cv::Rect(roi.x, roi.y, roi.width, roi.height));
    cv::Mat out;
    for (auto _ : state) {
        cv::cornerHarris(sub, out, 3, 3, 0.04);
        benchmark::DoNotOptimize(out.data);
    }
}
BENCHMARK(BM_HarrisRoi_Ours)->Arg(160);
BENCHMARK(BM_HarrisRoi_OpenCv)->Arg(160);

// Shi-Tomasi selection in an elliptic blob mask of a 640x480 frame: OpenCV evaluates
// the whole frame (its mask only filters), ours only the blob's bounding box.
cv::Mat blobMask() {
    cv::Mat mask = cv::Mat::zeros(image().size(), CV_8U);
    cv::ellipse(mask, cv::Point(320, 240), cv::Size(80, 50), 30, 0, 360, cv::Scalar(255), cv::FILLED);
    return mask;
}
void BM_GoodFeaturesInBlob_Ours(benchmark::State& state) {
    cv::Mat mask = blobMask();
    const cv::Rect bb = cv::boundingRect(mask);
    CornerDetector det(bb.width, bb.height);
    GoodFeaturesParams p;
    p.maxCorners = 20;
    p.minDistance = 5;
    Corner out[32];
    const PlaneView mv{mask.data, mask.cols, mask.rows, int(mask.step)};
    for (auto _ : state)
        benchmark::DoNotOptimize(det.goodFeatures(view(image()), mv, Rect{bb.x, bb.y, bb.width, bb.height}, p, out, 32));
}
void BM_GoodFeaturesInBlob_OpenCv(benchmark::State& state) {
    const cv::Mat mask = blobMask();
    std::vector<cv::Point2f> out;
    for (auto _ : state) {
        cv::goodFeaturesToTrack(image(), out, 20, 0.01, 5, mask, 3, false);
        benchmark::DoNotOptimize(out.data());
    }
}
// The fair OpenCV variant: the caller crops the blob's box first.
void BM_GoodFeaturesInBlob_OpenCvCropped(benchmark::State& state) {
    const cv::Mat mask = blobMask();
    const cv::Rect bb = cv::boundingRect(mask);
    const cv::Mat sub = image()(bb), subMask = mask(bb);
    std::vector<cv::Point2f> out;
    for (auto _ : state) {
        cv::goodFeaturesToTrack(sub, out, 20, 0.01, 5, subMask, 3, false);
        benchmark::DoNotOptimize(out.data());
    }
}
BENCHMARK(BM_GoodFeaturesInBlob_Ours);
BENCHMARK(BM_GoodFeaturesInBlob_OpenCv);
BENCHMARK(BM_GoodFeaturesInBlob_OpenCvCropped);

struct Correspondences {
    std::vector<Point2> plane, px;
    std::vector<cv::Point2d> planeCv, pxCv;
    std::vector<cv::Point3d> objCv;
};
CameraIntrinsics camera() {
    CameraIntrinsics k;
    k.fx = k.fy = 640;
    k.cx = 320;
    k.cy = 240;
    return k;
}
Correspondences correspondences(int n, double outliers) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> xy(-0.2, 0.2), u(0, 1);
    std::normal_distribution<double> noise(0, 0.5);
    const Mat3 R = Eigen::AngleAxisd(M_PI - 0.5, Vec3::UnitX()).toRotationMatrix();
    const Vec3 t(0.02, -0.01, 1.0);
    const CameraIntrinsics k = camera();
    Correspondences c;
    for (int i = 0; i < n; ++i) {
        const Point2 p{xy(rng), xy(rng)};
        const Vec3 q = R * Vec3(p.x, p.y, 0) + t;
        Point2 px{k.fx * q.x() / q.z() + k.cx + noise(rng), k.fy * q.y() / q.z() + k.cy + noise(rng)};
        if (u(rng) < outliers) px = {640 * u(rng), 480 * u(rng)};
        c.plane.push_back(p);
        c.px.push_back(px);
        c.planeCv.emplace_back(p.x, p.y);
        c.pxCv.emplace_back(px.x, px.y);
        c.objCv.emplace_back(p.x, p.y, 0);
    }
    return c;
}

void BM_Homography_Ours(benchmark::State& state) {
    const auto c = correspondences(int(state.range(0)), 0);
    HomographyEstimator est(int(c.plane.size()));
    for (auto _ : state) benchmark::DoNotOptimize(est.fit(c.plane.data(), c.px.data(), int(c.plane.size())));
}
void BM_Homography_OpenCv(benchmark::State& state) {
    const auto c = correspondences(int(state.range(0)), 0);
    for (auto _ : state) benchmark::DoNotOptimize(cv::findHomography(c.planeCv, c.pxCv, 0));
}
BENCHMARK(BM_Homography_Ours)->Arg(4)->Arg(20)->Arg(100);
BENCHMARK(BM_Homography_OpenCv)->Arg(4)->Arg(20)->Arg(100);

void BM_HomographyRansac_Ours(benchmark::State& state) {
    const auto c = correspondences(200, 0.3);
    HomographyEstimator est(200);
    std::vector<uint8_t> mask(200);
    for (auto _ : state)
        benchmark::DoNotOptimize(est.fitRansac(c.plane.data(), c.px.data(), 200, RansacParams{}, mask.data()));
}
void BM_HomographyRansac_OpenCv(benchmark::State& state) {
    const auto c = correspondences(200, 0.3);
    cv::Mat mask;
    for (auto _ : state) benchmark::DoNotOptimize(cv::findHomography(c.planeCv, c.pxCv, cv::RANSAC, 3, mask));
}
BENCHMARK(BM_HomographyRansac_Ours);
BENCHMARK(BM_HomographyRansac_OpenCv);

void BM_PlanePose_Ours(benchmark::State& state) {
    const auto c = correspondences(int(state.range(0)), 0);
    HomographyEstimator est(int(c.plane.size()));
    const CameraIntrinsics k = camera();
    for (auto _ : state) benchmark::DoNotOptimize(estimatePlanePose(est, c.plane.data(), c.px.data(), int(c.plane.size()), k));
}
void BM_PlanePose_OpenCvSolvePnp(benchmark::State& state) {
    const auto c = correspondences(int(state.range(0)), 0);
    const cv::Matx33d K(640, 0, 320, 0, 640, 240, 0, 0, 1);
    cv::Vec3d r, t;
    for (auto _ : state) {
        cv::solvePnP(c.objCv, c.pxCv, K, cv::noArray(), r, t, false, cv::SOLVEPNP_ITERATIVE);
        benchmark::DoNotOptimize(t);
    }
}
BENCHMARK(BM_PlanePose_Ours)->Arg(4)->Arg(54);
BENCHMARK(BM_PlanePose_OpenCvSolvePnp)->Arg(4)->Arg(54);

void BM_ShapeDescriptor(benchmark::State& state) {
    cv::Mat mask = cv::Mat::zeros(200, 200, CV_8U);
    cv::ellipse(mask, cv::Point(100, 100), cv::Size(60, 30), 30, 0, 360, cv::Scalar(255), cv::FILLED);
    ShapeAnalyzer a(200);
    ShapeDescriptor d;
    const PlaneView mv{mask.data, mask.cols, mask.rows, int(mask.step)};
    for (auto _ : state) benchmark::DoNotOptimize(a.describe(mv, Rect{0, 0, 200, 200}, 0xff, d));
}
void BM_ShapeDescriptor_OpenCvMomentsMinAreaRect(benchmark::State& state) {
    cv::Mat mask = cv::Mat::zeros(200, 200, CV_8U);
    cv::ellipse(mask, cv::Point(100, 100), cv::Size(60, 30), 30, 0, 360, cv::Scalar(255), cv::FILLED);
    std::vector<std::vector<cv::Point>> contours;
    for (auto _ : state) {
        const cv::Moments m = cv::moments(mask, true);
        cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
        benchmark::DoNotOptimize(cv::minAreaRect(contours[0]));
        benchmark::DoNotOptimize(m.m00);
    }
}
BENCHMARK(BM_ShapeDescriptor);
BENCHMARK(BM_ShapeDescriptor_OpenCvMomentsMinAreaRect);

}  // namespace
}  // namespace st::servo

BENCHMARK_MAIN();
