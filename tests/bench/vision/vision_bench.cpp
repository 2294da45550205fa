// Vision pipeline benchmark: classify + 3x3 opening + labelling + blob stats, ours vs.
// an OpenCV pipeline (cvtColor to HSV, inRange, morphologyEx open,
// connectedComponentsWithStats) in the same process, one thread, on identical VGA frames
// made from smarties.png. Run with --benchmark_repetitions and compare medians; see
// docs/PERFORMANCE.md for the command and figures.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "vision/classify_kernels.h"
#include "vision/segmenter.h"
#include "vision/subpixel.h"

namespace st {
namespace {

constexpr int kW = 640, kH = 480;

// Hue windows for the candies (HSV_FULL units, see colour_model.h) and the same
// ranges for cv::inRange on COLOR_BGR2HSV_FULL.
const HueWindow kRed{245, 8, 120, 60, 255};
const HueWindow kClasses[4] = {kRed, {70, 110, 120, 60, 255}, {145, 175, 120, 60, 255}, {12, 24, 150, 150, 255}};

struct Frames {
    cv::Mat bgr;   // OpenCV's order
    Image rgb24;   // what a camera would deliver
    Image yuyv;
    cv::Mat yuyvMat;
};

const Frames& frames() {
    static const Frames f = [] {
        Frames out;
        cv::Mat src = cv::imread(STEREOTRACK_OPENCV_SAMPLES "/smarties.png", cv::IMREAD_COLOR);
        if (src.empty()) throw std::runtime_error("cannot read " STEREOTRACK_OPENCV_SAMPLES "/smarties.png");
        cv::resize(src, out.bgr, cv::Size(kW, kH), 0, 0, cv::INTER_LINEAR);
        out.rgb24 = Image(kW, kH, PixelFormat::kRgb24);
        out.yuyv = Image(kW, kH, PixelFormat::kYuyv);
        // BT.601 limited range, chroma averaged over each pair (what a UVC camera sends).
        auto clamp = [](double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); };
        for (int y = 0; y < kH; ++y) {
            const uint8_t* b = out.bgr.ptr<uint8_t>(y);
            uint8_t* r = out.rgb24.mutableRow(y);
            uint8_t* p = out.yuyv.mutableRow(y);
            for (int x = 0; x < kW; x += 2) {
                double u = 0, v = 0;
                for (int i = 0; i < 2; ++i) {
                    const double B = b[3 * (x + i)], G = b[3 * (x + i) + 1], R = b[3 * (x + i) + 2];
                    r[3 * (x + i)] = uint8_t(R), r[3 * (x + i) + 1] = uint8_t(G), r[3 * (x + i) + 2] = uint8_t(B);
                    p[2 * (x + i)] = clamp(16 + 0.256788 * R + 0.504129 * G + 0.097906 * B);
                    u += 128 - 0.148223 * R - 0.290993 * G + 0.439216 * B;
                    v += 128 + 0.439216 * R - 0.367788 * G - 0.071427 * B;
                }
                p[2 * x + 1] = clamp(u / 2), p[2 * x + 3] = clamp(v / 2);
            }
        }
        out.yuyvMat = cv::Mat(kH, kW, CV_8UC2, out.yuyv.mutableData(), size_t(out.yuyv.stride()));
        return out;
    }();
    return f;
}

const Rect kWindows[4] = {{100, 80, 64, 64}, {300, 200, 64, 64}, {480, 60, 64, 64}, {200, 380, 64, 64}};

SegmenterConfig config(int classes, int w, int h, bool subpixel) {
    SegmenterConfig c;
    // The OpenCV pipeline's centroids are those of the binary mask: compare like with
    // like, and time the sub-pixel refinement separately.
    c.refineCentroids = subpixel;
    for (int k = 0; k < classes; ++k) c.classes.push_back({kClasses[k], {20, false}});
    c.maxWidth = w, c.maxHeight = h;
    c.openKernel = 3;
    c.connectivity = Connectivity::k8;
    return c;
}

void ours(benchmark::State& state, PixelFormat format, int classes, bool windows, bool subpixel = false) {
    const Frames& f = frames();
    const ImageView frame = format == PixelFormat::kYuyv ? f.yuyv.view() : f.rgb24.view();
    Segmenter seg(windows ? config(classes, 64, 64, subpixel) : config(classes, kW, kH, subpixel));
    BlobList blobs(1024);
    for (auto _ : state) {
        blobs.clear();
        const int rc = windows ? seg.process(frame, kWindows, blobs) : seg.process(frame, Rect{}, blobs);
        if (rc) state.SkipWithError("process failed");
        benchmark::DoNotOptimize(blobs.size());
    }
    const int64_t px = windows ? 4 * 64 * 64 : int64_t(kW) * kH;
    state.SetItemsProcessed(state.iterations() * px);
    state.counters["blobs"] = double(blobs.size());
    state.SetLabel(kernels::simdTargetName());
}

void opencv(benchmark::State& state, bool yuyv, int classes, bool windows) {
    cv::setNumThreads(1);
    const Frames& f = frames();
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
    cv::Mat bgr, hsv, mask, opened, labels, stats, centroids;
    size_t blobs = 0;
    auto run = [&](const cv::Mat& src) {
        if (yuyv) {
            cv::cvtColor(src, bgr, cv::COLOR_YUV2BGR_YUYV);
            cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
        } else {
            cv::cvtColor(src, hsv, cv::COLOR_BGR2HSV_FULL);
        }
        for (int k = 0; k < classes; ++k) {
            const HueWindow& w = kClasses[k];
            if (w.hueLo <= w.hueHi) {
                cv::inRange(hsv, cv::Scalar(w.hueLo, w.satMin, w.valMin), cv::Scalar(w.hueHi, 255, w.valMax), mask);
            } else {  // wraps through red: two ranges
                cv::Mat hi;
                cv::inRange(hsv, cv::Scalar(w.hueLo, w.satMin, w.valMin), cv::Scalar(255, 255, w.valMax), mask);
                cv::inRange(hsv, cv::Scalar(0, w.satMin, w.valMin), cv::Scalar(w.hueHi, 255, w.valMax), hi);
                cv::bitwise_or(mask, hi, mask);
            }
            cv::morphologyEx(mask, opened, cv::MORPH_OPEN, kernel);
            const int n = cv::connectedComponentsWithStats(opened, labels, stats, centroids, 8, CV_32S);
            for (int i = 1; i < n; ++i) blobs += stats.at<int>(i, cv::CC_STAT_AREA) >= 20;
        }
    };
    for (auto _ : state) {
        blobs = 0;
        const cv::Mat& src = yuyv ? f.yuyvMat : f.bgr;
        if (windows) {
            for (const Rect& r : kWindows) run(src(cv::Rect(r.x, r.y, r.width, r.height)));
        } else {
            run(src);
        }
        benchmark::DoNotOptimize(blobs);
    }
    const int64_t px = windows ? 4 * 64 * 64 : int64_t(kW) * kH;
    state.SetItemsProcessed(state.iterations() * px);
    state.counters["blobs"] = double(blobs);
}

// Where our time goes on the headline path (RGB24, 1 class, full frame).
void stage(benchmark::State& state, int which) {
    const Frames& f = frames();
    const ColourModel models[] = {kRed};
    const Classifier c(models);
    ClassMask mask(kW, kH, 1), opened(kW, kH, 1), scratch(kW, kH, 1);
    Labeler labeler(kW, kH);
    BlobList blobs(1024);
    if (c.classify(f.rgb24.view(), mask)) state.SkipWithError("classify failed");
    morphology(MorphOp::kOpen, 3, mask, opened, scratch);
    for (auto _ : state) {
        blobs.clear();
        switch (which) {
            case 0: benchmark::DoNotOptimize(c.classify(f.rgb24.view(), mask)); break;
            case 1: morphology(MorphOp::kOpen, 3, mask, opened, scratch); break;
            case 2: labeler.label(opened, 0, Connectivity::k8, {20, false}, blobs); break;
            default:
                labeler.label(opened, 0, Connectivity::k8, {20, false}, blobs);
                for (Blob& b : blobs.mutableBlobs()) refineCentroid(f.rgb24.view(), opened, 0, 0, 0, b);
                break;
        }
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kW * kH);
}
BENCHMARK_CAPTURE(stage, classify_rgb24_1class, 0)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage, open3x3_1class, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage, label_stats_1class, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stage, label_stats_subpixel_1class, 3)->Unit(benchmark::kMicrosecond);

#define ST_PAIR(name, fmt, yuyv, classes, windows)                                               \
    BENCHMARK_CAPTURE(ours, name, fmt, classes, windows)->Unit(benchmark::kMicrosecond);       \
    BENCHMARK_CAPTURE(opencv, name, yuyv, classes, windows)->Unit(benchmark::kMicrosecond)

ST_PAIR(rgb24_1class_frame, PixelFormat::kRgb24, false, 1, false);
ST_PAIR(rgb24_4class_frame, PixelFormat::kRgb24, false, 4, false);
ST_PAIR(yuyv_1class_frame, PixelFormat::kYuyv, true, 1, false);
ST_PAIR(yuyv_4class_frame, PixelFormat::kYuyv, true, 4, false);
ST_PAIR(rgb24_1class_4windows, PixelFormat::kRgb24, false, 1, true);
ST_PAIR(rgb24_4class_4windows, PixelFormat::kRgb24, false, 4, true);
ST_PAIR(yuyv_1class_4windows, PixelFormat::kYuyv, true, 1, true);
ST_PAIR(yuyv_4class_4windows, PixelFormat::kYuyv, true, 4, true);
BENCHMARK_CAPTURE(ours, rgb24_1class_frame_subpixel, PixelFormat::kRgb24, 1, false, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(ours, rgb24_1class_4windows_subpixel, PixelFormat::kRgb24, 1, true, true)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace st

BENCHMARK_MAIN();
