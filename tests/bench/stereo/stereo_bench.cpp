// The stereo stage per frame pair against OpenCV doing the same sparse work
// (cv::undistortPoints with R1/P1, cv::triangulatePoints), in one process.
// Run: build/release/tests/bench/stereo/stereo_bench (docs/PERFORMANCE.md, Stereo).
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <random>

#include "stereo/calibration_file.h"
#include "stereo/stereo_triangulator.h"
#include "stereo/triangulation.h"

namespace st {
namespace {

StereoCalibration rigCalibration() {
    StereoCalibration c;
    c.rig.left = CameraIntrinsics{702.5, 700.1, 321.3, 238.7, {-0.21, 0.09, 0.0011, -0.0007, -0.012, 0, 0, 0}, 640, 480};
    c.rig.right = CameraIntrinsics{698.2, 697.4, 317.9, 242.2, {-0.19, 0.07, -0.0004, 0.0009, -0.008, 0, 0, 0}, 640, 480};
    c.rig.leftToRight.R = rotationFromVector({0.004, -0.012, 0.003});
    const Vec3 t = multiply(c.rig.leftToRight.R, Vec3{0.12, 0.002, -0.001});
    c.rig.leftToRight.T = {-t[0], -t[1], -t[2]};
    c.rectification = computeRectification(c.rig);
    return c;
}

struct Targets {
    std::vector<TargetObservation> left, right;
    explicit Targets(const StereoRig& rig, int n) {
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> z(0.5, 4), u(-0.25, 0.25);
        for (int i = 0; i < n; ++i) {
            const double d = z(rng);
            const std::array<double, 3> p{u(rng) * d, u(rng) * d, d};
            double ul = 0, vl = 0, ur = 0, vr = 0;
            rig.left.project(p, ul, vl);
            rig.right.project(rig.leftToRight.apply(p), ur, vr);
            left.push_back({uint32_t(i), {ul, vl}, 0.1});
            right.push_back({uint32_t(i), {ur, vr}, 0.1});
        }
    }
};

void BM_StereoStage(benchmark::State& state, TriangulationMethod method, UndistortMethod undistort) {
    const StereoCalibration c = rigCalibration();
    StereoOptions o;
    o.method = method;
    o.undistort = undistort;
    StereoTriangulator st(c, o);
    const Targets t(c.rig, int(state.range(0)));
    std::vector<StereoTarget> out(t.left.size());
    for (auto _ : state) benchmark::DoNotOptimize(st.process(t.left, t.right, out));
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK_CAPTURE(BM_StereoStage, rectified_exact, TriangulationMethod::kRectified, UndistortMethod::kExact)->Arg(1)->Arg(6)->Arg(16);
BENCHMARK_CAPTURE(BM_StereoStage, rectified_opencv5, TriangulationMethod::kRectified, UndistortMethod::kOpenCv)->Arg(6);
BENCHMARK_CAPTURE(BM_StereoStage, linear, TriangulationMethod::kLinear, UndistortMethod::kExact)->Arg(6);
BENCHMARK_CAPTURE(BM_StereoStage, midpoint, TriangulationMethod::kMidpoint, UndistortMethod::kExact)->Arg(6);

// OpenCV doing the same work for the same targets: rectify both sides' centroids, then
// triangulate with P1/P2 (no covariance, no matching, no health).
void BM_OpenCvSameWork(benchmark::State& state) {
    const StereoCalibration c = rigCalibration();
    const Targets t(c.rig, int(state.range(0)));
    const cv::Matx33d K1(c.rig.left.fx, 0, c.rig.left.cx, 0, c.rig.left.fy, c.rig.left.cy, 0, 0, 1);
    const cv::Matx33d K2(c.rig.right.fx, 0, c.rig.right.cx, 0, c.rig.right.fy, c.rig.right.cy, 0, 0, 1);
    const std::vector<double> D1(c.rig.left.dist.begin(), c.rig.left.dist.end());
    const std::vector<double> D2(c.rig.right.dist.begin(), c.rig.right.dist.end());
    const cv::Matx33d R1(c.rectification->R1.data()), R2(c.rectification->R2.data());
    const cv::Matx34d P1(c.rectification->P1.data()), P2(c.rectification->P2.data());
    std::vector<cv::Point2d> l, r, lr, rr;
    for (size_t i = 0; i < t.left.size(); ++i) {
        l.emplace_back(t.left[i].pixel.x, t.left[i].pixel.y);
        r.emplace_back(t.right[i].pixel.x, t.right[i].pixel.y);
    }
    cv::Mat X;
    for (auto _ : state) {
        cv::undistortPoints(l, lr, K1, D1, R1, P1);
        cv::undistortPoints(r, rr, K2, D2, R2, P2);
        cv::triangulatePoints(P1, P2, lr, rr, X);
        benchmark::DoNotOptimize(X.data);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_OpenCvSameWork)->Arg(1)->Arg(6)->Arg(16);

void BM_LoadCalibration(benchmark::State& state) {
    const std::string text = serializeStereoCalibration(rigCalibration(), StorageFormat::kYaml);
    for (auto _ : state) benchmark::DoNotOptimize(parseStereoCalibration(parseFileStorage(text, "bench.yml")));
}
BENCHMARK(BM_LoadCalibration);

}  // namespace
}  // namespace st

BENCHMARK_MAIN();
