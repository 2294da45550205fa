// The vision demo (scripts/demo.sh): teaches one colour class per click on a real image,
// segments it and prints the blobs, with the time per frame. Until `stereotrack demo`
// exists this is the README's main job.
//
//   stereotrack-vision-demo [image] [x,y ...] [--out annotated.png]
// Defaults: Debian's opencv-doc smarties.png and one click per candy colour.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "vision/classify_kernels.h"
#include "vision/segmenter.h"
#include "vision/teach.h"

namespace {

constexpr const char* kDefaultImage = "/usr/share/doc/opencv-doc/examples/data/smarties.png";

int usage() {
    std::fprintf(stderr, "usage: stereotrack-vision-demo [image] [x,y ...] [--out annotated.png]\n");
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace st;
    std::string path = kDefaultImage, out;
    std::vector<std::pair<int, int>> clicks;
    for (int i = 1; i < argc; ++i) {
        int x, y;
        if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
            out = argv[++i];
        } else if (std::sscanf(argv[i], "%d,%d", &x, &y) == 2) {
            clicks.emplace_back(x, y);
        } else if (argv[i][0] == '-') {
            return usage();
        } else {
            path = argv[i];
        }
    }
    if (clicks.empty()) clicks = {{33, 228}, {268, 117}, {377, 81}, {205, 211}, {152, 272}};
    cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
        std::fprintf(stderr, "%s: cannot read image (expected a PNG/JPEG file)\n", path.c_str());
        return 1;
    }
    const ImageView frame{bgr.data, bgr.cols, bgr.rows, int(bgr.step[0]), PixelFormat::kBgr24, nullptr, 0};
    for (auto [x, y] : clicks)
        if (x < 0 || y < 0 || x >= frame.width || y >= frame.height) {
            std::fprintf(stderr, "click %d,%d: outside the %dx%d image\n", x, y, frame.width, frame.height);
            return 1;
        }
    // The empty table: the image's corners stand for the scene.
    std::vector<Rgb> scene;
    for (auto [x, y] : {std::pair{5, 5}, {frame.width - 6, 5}}) {
        const auto s = samplesAround(frame, x, y, 3);
        scene.insert(scene.end(), s.begin(), s.end());
    }
    const auto taught = teachFromClicks(frame, clicks, scene);
    SegmenterConfig config;
    config.maxWidth = frame.width, config.maxHeight = frame.height;
    config.openKernel = 5;
    config.mergeTouchingFraction = 0.25;
    std::printf("image %s (%dx%d), SIMD target %s\n", path.c_str(), frame.width, frame.height,
                kernels::simdTargetName());
    for (size_t k = 0; k < taught.size(); ++k) {
        std::printf("class %zu: click (%d,%d) mean rgb (%d,%d,%d) -> %s%s\n", k, clicks[k].first, clicks[k].second,
                    taught[k].mean.r, taught[k].mean.g, taught[k].mean.b, describe(taught[k].model).c_str(),
                    taught[k].separates ? "" : " (does not separate from the other clicks)");
        config.classes.push_back({taught[k].model, {400, false}});
    }
    Segmenter seg(config);
    BlobList blobs(256);
    constexpr int kRuns = 200;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kRuns; ++i) {
        blobs.clear();
        if (seg.process(frame, Rect{}, blobs)) {
            std::fprintf(stderr, "segmentation failed\n");
            return 1;
        }
    }
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / kRuns;
    std::printf("%zu blobs (%.0f us per frame, classify + open 5x5 + label + sub-pixel centroids):\n",
                blobs.size(), us);
    std::printf("class   area   centroid (x, y)    bbox (x y w h)      orientation  elongation\n");
    for (const Blob& b : blobs)
        std::printf("%5d %6lld   (%7.2f, %7.2f)   %4d %4d %4d %4d   %8.1f deg  %9.2f\n", b.cls, (long long)b.area,
                    b.cx, b.cy, b.bbox.x, b.bbox.y, b.bbox.width, b.bbox.height, b.orientation * 57.29578,
                    b.elongation);
    if (!out.empty()) {
        cv::Mat vis = bgr.clone();
        for (const Blob& b : blobs) {
            cv::rectangle(vis, cv::Rect(b.bbox.x, b.bbox.y, b.bbox.width, b.bbox.height), cv::Scalar(0, 0, 0), 1);
            cv::drawMarker(vis, cv::Point(int(b.cx + 0.5), int(b.cy + 0.5)), cv::Scalar(255, 255, 255),
                           cv::MARKER_CROSS, 9, 2);
            cv::putText(vis, std::to_string(b.cls), cv::Point(b.bbox.x, b.bbox.y - 2), cv::FONT_HERSHEY_SIMPLEX,
                        0.4, cv::Scalar(0, 0, 0));
        }
        if (!cv::imwrite(out, vis)) {
            std::fprintf(stderr, "%s: cannot write\n", out.c_str());
            return 1;
        }
        std::printf("annotated image: %s\n", out.c_str());
    }
    return 0;
}
