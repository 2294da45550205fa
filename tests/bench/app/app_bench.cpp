// The daemon's processing stage per frame pair (what sits between capture handover and
// the outputs): colour segmentation of every target in both VGA images - in search
// windows around the last positions once the targets are found - plus triangulation.
// Baseline in the same process: the straightforward OpenCV way of doing the same job on
// the same frames (YUYV -> RGB, per target an inRange mask of the whole frame, the
// largest connected component's centroid, cv::triangulatePoints).
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "app/stages.h"
#include "app/test_pattern_source.h"

namespace st {
namespace {

Config rig(int targets) {
    Config c;
    c.file = "(bench)";
    for (auto& cam : c.cameras) cam.kind = CameraKind::kTestPattern;
    for (int i = 0; i < targets; ++i) {
        TargetConfig t;
        t.name = "t" + std::to_string(i);
        const auto rgb = TestPatternSource::discColour(i);
        t.colour.rgb = {rgb[0], rgb[1], rgb[2]};
        c.targets.push_back(t);
    }
    return c;
}

struct Frames {
    explicit Frames(int targets) {
        TestPatternSource::Options o;
        o.fps = 0;
        o.discs = targets;
        o.buffers = 2;
        left = std::make_unique<TestPatternSource>(o);
        o.right = true;
        right = std::make_unique<TestPatternSource>(o);
        (void)left->start();
        (void)right->start();
        if (left->next(l, 100) != 0 || right->next(r, 100) != 0) throw std::runtime_error("test pattern");
    }
    std::unique_ptr<TestPatternSource> left, right;
    Frame l, r;
};

void BM_ProcessPair(benchmark::State& state) {
    const int targets = int(state.range(0));
    Frames f(targets);
    std::string error;
    auto processor = makeProcessor(rig(targets), error);
    PoseBatch batch;
    processor->process(f.l, f.r, batch);  // the first pair finds the targets in whole frames
    int fixes = 0;
    for (auto _ : state) {
        processor->process(f.l, f.r, batch);
        benchmark::DoNotOptimize(batch);
    }
    for (int i = 0; i < batch.count; ++i) fixes += batch.targets[size_t(i)].hasPosition;
    state.counters["fixes"] = fixes;
    state.counters["ns_per_pixel"] = benchmark::Counter(2.0 * 640 * 480, benchmark::Counter::kIsIterationInvariantRate |
                                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_ProcessPair)->Arg(5)->Arg(8);

void BM_OpenCvFullFramePair(benchmark::State& state) {
    const int targets = int(state.range(0));
    Frames f(targets);
    const double fx = 640 * TestPatternSource::kFocalFactor;
    const cv::Matx34d P1(fx, 0, 320, 0, 0, fx, 240, 0, 0, 0, 1, 0);
    const cv::Matx34d P2(fx, 0, 320, -fx * TestPatternSource::kBaselineM, 0, fx, 240, 0, 0, 0, 1, 0);
    cv::Mat rgb, mask, labels, stats, centroids;
    cv::Mat pl(2, 1, CV_64F), pr(2, 1, CV_64F), x4;
    int fixes = 0;
    for (auto _ : state) {
        fixes = 0;
        std::array<cv::Point2d, 2> c[8];
        bool seen[8][2] = {};
        for (int side = 0; side < 2; ++side) {
            const Frame& fr = side ? f.r : f.l;
            const cv::Mat yuyv(fr.image.height, fr.image.width, CV_8UC2, const_cast<uint8_t*>(fr.image.data),
                               size_t(fr.image.stride));
            cv::cvtColor(yuyv, rgb, cv::COLOR_YUV2RGB_YUYV);
            for (int t = 0; t < targets; ++t) {
                const auto k = TestPatternSource::discColour(t);
                const cv::Scalar lo(k[0] - 24, k[1] - 24, k[2] - 24), hi(k[0] + 24, k[1] + 24, k[2] + 24);
                cv::inRange(rgb, lo, hi, mask);
                const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
                int best = 0;
                for (int i = 1; i < n; ++i)
                    if (!best || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
                if (best) {
                    seen[t][side] = true;
                    c[t][size_t(side)] = {centroids.at<double>(best, 0), centroids.at<double>(best, 1)};
                }
            }
        }
        for (int t = 0; t < targets; ++t) {
            if (!seen[t][0] || !seen[t][1]) continue;
            pl.at<double>(0) = c[t][0].x, pl.at<double>(1) = c[t][0].y;
            pr.at<double>(0) = c[t][1].x, pr.at<double>(1) = c[t][1].y;
            cv::triangulatePoints(P1, P2, pl, pr, x4);
            benchmark::DoNotOptimize(x4.data);
            ++fixes;
        }
    }
    state.counters["fixes"] = fixes;
    state.counters["ns_per_pixel"] = benchmark::Counter(2.0 * 640 * 480, benchmark::Counter::kIsIterationInvariantRate |
                                                                              benchmark::Counter::kInvert);
}
BENCHMARK(BM_OpenCvFullFramePair)->Arg(5)->Arg(8);

}  // namespace
}  // namespace st
BENCHMARK_MAIN();
