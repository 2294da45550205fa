#pragma once
// Real images from Debian's opencv-doc (scripts/deps/base.txt); a test skips when the
// package is absent (CI installs it, so nothing skips there).
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/image.h"

namespace st::servo::testing {

inline cv::Mat loadSample(const std::string& name, int flags = cv::IMREAD_GRAYSCALE) {
    const std::string path = std::string(STEREOTRACK_OPENCV_SAMPLES) + "/" + name;
    if (!std::filesystem::exists(path)) return {};
    return cv::imread(path, flags);
}

#define ST_LOAD_SAMPLE_OR_SKIP(var, name, ...)                                   \
    const cv::Mat var = ::st::servo::testing::loadSample(name, ##__VA_ARGS__);   \
    if (var.empty()) GTEST_SKIP() << "opencv-doc sample " << name << " not installed"

inline ImageView greyView(const cv::Mat& m) {
    return ImageView{m.data, m.cols, m.rows, int(m.step), PixelFormat::kGrey, nullptr, 0};
}
inline PlaneView planeView(cv::Mat& m) { return PlaneView{m.data, m.cols, m.rows, int(m.step)}; }

}  // namespace st::servo::testing
