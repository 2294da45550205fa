#pragma once

// Loading Debian's opencv-doc sample images (some installs ship them gzip-compressed).

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"

namespace st::test {

#ifndef STEREOTRACK_OPENCV_SAMPLES
#define STEREOTRACK_OPENCV_SAMPLES "/usr/share/doc/opencv-doc/examples/data"
#endif

// BGR image of the sample `name`, or empty if neither name nor name.gz exists.
inline cv::Mat loadSample(const std::string& name) {
    const std::string path = std::string(STEREOTRACK_OPENCV_SAMPLES) + "/" + name;
    if (std::filesystem::exists(path)) return cv::imread(path, cv::IMREAD_COLOR);
    if (!std::filesystem::exists(path + ".gz")) return {};
    std::vector<uint8_t> bytes;
    if (FILE* p = popen(("gzip -dc '" + path + ".gz'").c_str(), "r")) {
        uint8_t buf[65536];
        for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
        pclose(p);
    }
    return cv::imdecode(bytes, cv::IMREAD_COLOR);
}

// An owned RGB24 copy of a BGR cv::Mat (what a camera would deliver).
inline Image toRgb24(const cv::Mat& bgr) {
    Image img(bgr.cols, bgr.rows, PixelFormat::kRgb24);
    for (int y = 0; y < bgr.rows; ++y) {
        const uint8_t* s = bgr.ptr<uint8_t>(y);
        uint8_t* d = img.mutableRow(y);
        for (int x = 0; x < bgr.cols; ++x)
            d[3 * x] = s[3 * x + 2], d[3 * x + 1] = s[3 * x + 1], d[3 * x + 2] = s[3 * x];
    }
    return img;
}

// A view of a cv::Mat (no copy).
inline ImageView viewOf(const cv::Mat& m, PixelFormat f) {
    return ImageView{m.data, m.cols, m.rows, int(m.step[0]), f, nullptr, 0};
}

}  // namespace st::test
