// Acceptance 1: differential tests against OpenCV 4.6 (and the floating-point models) on
// random images and on Debian's opencv-doc sample images.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <random>

#include "float_reference.h"
#include "sample_images.h"
#include "test_images.h"
#include "vision/classifier.h"
#include "vision/hsv.h"
#include "vision/labeler.h"
#include "vision/morphology.h"
#include "vision/pixel_colour.h"

namespace st {
namespace {

// Optimised builds sweep every colour; the sanitizer build a subset (it checks memory).
#ifdef NDEBUG
constexpr int kSparse = 1;
#else
constexpr int kSparse = 8;
#endif

int hueLsb(int a, int b) { return std::abs(hueDifference(a, b)); }

// The 2^24 colours as one RGB image (4096 x 4096), fewer in the sanitizer build.
cv::Mat allColours() {
    const int side = 4096 / kSparse;
    cv::Mat m(side, side, CV_8UC3);
    for (int i = 0; i < side * side; ++i) {
        const int c = i * kSparse * kSparse;
        m.at<cv::Vec3b>(i / side, i % side) = cv::Vec3b(uint8_t(c >> 16), uint8_t(c >> 8), uint8_t(c));
    }
    return m;
}

void expectHsvMatchesOpenCv(const cv::Mat& rgb, const char* what) {
    cv::Mat hsv;
    cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV_FULL);
    int64_t hOff = 0, sOff = 0, n = 0;
    int hWorst = 0, sWorst = 0;
    for (int y = 0; y < rgb.rows; ++y)
        for (int x = 0; x < rgb.cols; ++x) {
            const cv::Vec3b c = rgb.at<cv::Vec3b>(y, x);
            const cv::Vec3b cv = hsv.at<cv::Vec3b>(y, x);
            const Hsv h = toHsv(Rgb{c[0], c[1], c[2]});
            const int dh = hueLsb(h.h, cv[0]), ds = std::abs(h.s - cv[1]);
            hWorst = std::max(hWorst, dh), sWorst = std::max(sWorst, ds);
            hOff += dh != 0, sOff += ds != 0, ++n;
            ASSERT_EQ(h.v, cv[2]);
        }
    EXPECT_LE(hWorst, 1) << what;
    EXPECT_LE(sWorst, 1) << what;
    std::printf("%s: %lld pixels, H differs by 1 LSB at %lld, S at %lld (never more)\n", what,
                (long long)n, (long long)hOff, (long long)sOff);
}

TEST(VsOpenCv, HueAndSaturationWithinOneLsbOfCvtColor) {
    expectHsvMatchesOpenCv(allColours(), "all colours");
    for (const char* name : {"smarties.png", "fruits.jpg", "baboon.jpg"}) {
        const cv::Mat bgr = test::loadSample(name);
        if (bgr.empty()) GTEST_SKIP() << "opencv-doc sample " << name << " not installed";
        cv::Mat rgb;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        expectHsvMatchesOpenCv(rgb, name);
    }
}

const ColourModel kModels[] = {
    HueWindow{250, 10, 60},          HueWindow{80, 90, 1},           HueWindow{40, 200, 30, 50, 220},
    HueWindow{128, 128, 1},          HueWindow{100, 99, 200},        HueWindow{0, 127, 10},
    HueWindow{200, 72, 90},          HueSatRadius{8, 105, 50},       HueSatRadius{250, 200, 20, 60, 255},
    HueSatRadius{170, 30, 120},      RgbBox{{100, 0, 0}, {255, 80, 90}}, RgbDistance{{30, 200, 40}, 60},
};

// Every decision equals the floating-point model's except within 1 LSB of a threshold:
// all 2^24 colours, through the SIMD kernels (as an image) and the reference.
TEST(VsFloatReference, EveryColourEveryModel) {
    const cv::Mat rgb = allColours();
    const ImageView view = test::viewOf(rgb, PixelFormat::kRgb24);
    for (const ColourModel& m : kModels) {
        const ColourModel one[] = {m};
        const Classifier c(one);
        ClassMask mask(rgb.cols, rgb.rows, 1);
        ASSERT_EQ(c.classify(view, mask), 0);
        int64_t mismatches = 0, near = 0;
        for (int y = 0; y < rgb.rows; ++y)
            for (int x = 0; x < rgb.cols; ++x) {
                const cv::Vec3b p = rgb.at<cv::Vec3b>(y, x);
                const test::Decision d = test::decide(m, Rgb{p[0], p[1], p[2]});
                if (d.nearThreshold) {
                    ++near;
                    continue;
                }
                mismatches += mask.test(0, x, y) != d.member;
            }
        EXPECT_EQ(mismatches, 0) << describe(m);
        std::printf("%-40s decisions equal on all but %lld colours within 1 LSB of a threshold\n",
                    describe(m).c_str(), (long long)near);
    }
}

// The same hue windows through cv::inRange on OpenCV's own HSV (what a user of OpenCV
// would write): equal except where OpenCV's rounded H or S sits within 1 LSB of a limit.
TEST(VsOpenCv, HueWindowsEqualInRangeOnRealImages) {
    const HueWindow windows[] = {{245, 8, 120}, {70, 110, 100}, {145, 175, 80, 40, 250}, {12, 24, 150}};
    for (const char* name : {"smarties.png", "fruits.jpg"}) {
        const cv::Mat bgr = test::loadSample(name);
        if (bgr.empty()) GTEST_SKIP() << name << " not installed";
        cv::Mat hsv;
        cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
        for (const HueWindow& w : windows) {
            const ColourModel one[] = {w};
            const Classifier c(one);
            ClassMask mask(bgr.cols, bgr.rows, 1);
            ASSERT_EQ(c.classify(test::viewOf(bgr, PixelFormat::kBgr24), mask), 0);
            cv::Mat in;
            if (w.hueLo <= w.hueHi) {
                cv::inRange(hsv, cv::Scalar(w.hueLo, w.satMin, w.valMin), cv::Scalar(w.hueHi, 255, w.valMax), in);
            } else {
                cv::Mat a, b;
                cv::inRange(hsv, cv::Scalar(w.hueLo, w.satMin, w.valMin), cv::Scalar(255, 255, w.valMax), a);
                cv::inRange(hsv, cv::Scalar(0, w.satMin, w.valMin), cv::Scalar(w.hueHi, 255, w.valMax), b);
                in = a | b;
            }
            int64_t differ = 0, members = 0;
            for (int y = 0; y < bgr.rows; ++y)
                for (int x = 0; x < bgr.cols; ++x) {
                    const bool ours = mask.test(0, x, y), theirs = in.at<uint8_t>(y, x) != 0;
                    members += ours;
                    if (ours == theirs) continue;
                    const cv::Vec3b h = hsv.at<cv::Vec3b>(y, x);
                    const bool near = hueLsb(h[0], w.hueLo) <= 1 || hueLsb(h[0], w.hueHi) <= 1 ||
                                      std::abs(h[1] - w.satMin) <= 1 || h[1] == 0;
                    ASSERT_TRUE(near) << name << " " << describe(ColourModel(w)) << " at " << x << "," << y
                                      << " H" << int(h[0]) << " S" << int(h[1]) << " V" << int(h[2]);
                    ++differ;
                }
            EXPECT_GT(members, 0) << name << " " << describe(ColourModel(w));
            std::printf("%s %s: %lld members, %lld pixels differ from inRange, all at a limit\n", name,
                        describe(ColourModel(w)).c_str(), (long long)members, (long long)differ);
        }
    }
}

TEST(VsOpenCv, YuvDecodingWithinOneLsbOfCvtColor) {
    std::mt19937 rng(5);
    cv::Mat yuyv(64, 256, CV_8UC2), nv12(96, 256, CV_8UC1);
    for (int y = 0; y < yuyv.rows; ++y)
        for (int x = 0; x < yuyv.cols * 2; ++x) yuyv.ptr<uint8_t>(y)[x] = uint8_t(rng());
    for (int y = 0; y < nv12.rows; ++y)
        for (int x = 0; x < nv12.cols; ++x) nv12.ptr<uint8_t>(y)[x] = uint8_t(rng());
    cv::Mat a, b;
    cv::cvtColor(yuyv, a, cv::COLOR_YUV2RGB_YUYV);
    cv::cvtColor(nv12, b, cv::COLOR_YUV2RGB_NV12);
    const ImageView vy = test::viewOf(yuyv, PixelFormat::kYuyv);
    ImageView vn{nv12.data, 256, 64, int(nv12.step[0]), PixelFormat::kNv12, nv12.ptr<uint8_t>(64),
                 int(nv12.step[0])};
    int worst = 0;
    int64_t off = 0;
    for (auto [view, rgb] : {std::pair{vy, a}, {vn, b}})
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 256; ++x) {
                const Rgb c = pixelColour(view, x, y);
                const cv::Vec3b o = rgb.at<cv::Vec3b>(y, x);
                for (int i = 0; i < 3; ++i) {
                    const int d = std::abs(int((&c.r)[i]) - o[i]);
                    worst = std::max(worst, d);
                    off += d != 0;
                }
            }
    EXPECT_LE(worst, 1);
    std::printf("YUV decode: %lld of %d channel values differ from OpenCV by 1 LSB\n", (long long)off,
                2 * 64 * 256 * 3);
}

std::vector<uint8_t> bytesOf(const cv::Mat& m) {
    std::vector<uint8_t> v(size_t(m.total()));
    for (int y = 0; y < m.rows; ++y) std::memcpy(&v[size_t(y) * m.cols], m.ptr<uint8_t>(y), size_t(m.cols));
    return v;
}

// Masks: random at several densities, and the classes of the sample images.
std::vector<std::pair<std::string, cv::Mat>> testMasks() {
    std::vector<std::pair<std::string, cv::Mat>> out;
    std::mt19937 rng(11);
    for (double density : {0.2, 0.5, 0.8})
        for (cv::Size s : {cv::Size(1, 1), cv::Size(63, 17), cv::Size(64, 64), cv::Size(333, 97)}) {
            cv::Mat m(s, CV_8UC1);
            std::bernoulli_distribution bit(density);
            for (int y = 0; y < s.height; ++y)
                for (int x = 0; x < s.width; ++x) m.at<uint8_t>(y, x) = bit(rng) ? 255 : 0;
            out.push_back({"random " + std::to_string(s.width) + "x" + std::to_string(s.height), m});
        }
    for (const char* name : {"smarties.png", "fruits.jpg"}) {
        const cv::Mat bgr = test::loadSample(name);
        if (bgr.empty()) continue;
        cv::Mat hsv, m;
        cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
        cv::inRange(hsv, cv::Scalar(0, 120, 0), cv::Scalar(40, 255, 255), m);
        out.push_back({name, m});
    }
    return out;
}

TEST(VsOpenCv, MorphologyIdenticalToErodeDilate) {
    for (const auto& [what, m] : testMasks())
        for (int k : {3, 5, 7}) {
            const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
            const ClassMask src = test::toClassMask(bytesOf(m / 255), m.cols, m.rows, 1);
            ClassMask dst(m.cols, m.rows, 1), scratch(m.cols, m.rows, 1);
            const std::pair<MorphOp, int> ops[] = {{MorphOp::kErode, cv::MORPH_ERODE}, {MorphOp::kDilate, cv::MORPH_DILATE},
                                                   {MorphOp::kOpen, cv::MORPH_OPEN}, {MorphOp::kClose, cv::MORPH_CLOSE}};
            for (auto [ours, theirs] : ops) {
                cv::Mat want;
                cv::morphologyEx(m, want, theirs, kernel);  // default border, as cv::erode / cv::dilate
                morphology(ours, k, src, dst, scratch);
                ASSERT_EQ(test::toBytes(dst), bytesOf(want / 255)) << what << " k" << k << " op" << int(ours);
            }
            cv::Mat e, d;
            cv::erode(m, e, kernel);
            cv::dilate(m, d, kernel);
            morphology(MorphOp::kErode, k, src, dst, scratch);
            ASSERT_EQ(test::toBytes(dst), bytesOf(e / 255)) << what;
            morphology(MorphOp::kDilate, k, src, dst, scratch);
            ASSERT_EQ(test::toBytes(dst), bytesOf(d / 255)) << what;
        }
}

TEST(VsOpenCv, ComponentsIdenticalToConnectedComponentsWithStats) {
    for (const auto& [what, m] : testMasks())
        for (int conn : {4, 8}) {
            cv::Mat labels, stats, centroids;
            const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, conn, CV_32S);
            const ClassMask mask = test::toClassMask(bytesOf(m / 255), m.cols, m.rows, 1);
            Labeler labeler(m.cols, m.rows);
            BlobList blobs(size_t(m.total()));
            labeler.label(mask, 0, conn == 8 ? Connectivity::k8 : Connectivity::k4, {}, blobs);
            ASSERT_EQ(int(blobs.size()), n - 1) << what << " conn " << conn;
            // Match by bounding box and area (label order is not part of either contract).
            std::vector<bool> used(blobs.size());
            for (int i = 1; i < n; ++i) {
                const Rect box{stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                               stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)};
                const int64_t area = stats.at<int>(i, cv::CC_STAT_AREA);
                bool found = false;
                for (size_t j = 0; j < blobs.size() && !found; ++j) {
                    const Blob& b = blobs[j];
                    if (used[j] || b.bbox != box || b.area != area) continue;
                    if (std::fabs(b.cx - centroids.at<double>(i, 0)) > 1e-6 ||
                        std::fabs(b.cy - centroids.at<double>(i, 1)) > 1e-6)
                        continue;
                    used[j] = found = true;
                }
                ASSERT_TRUE(found) << what << " conn " << conn << " component " << i << " area " << area;
            }
        }
}

}  // namespace
}  // namespace st
