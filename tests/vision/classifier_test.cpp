#include <gtest/gtest.h>

#include "float_reference.h"
#include "test_images.h"
#include "vision/classifier.h"
#include "vision/classify_kernels.h"
#include "vision/hsv.h"
#include "vision/pixel_colour.h"

namespace st {
namespace {

// Sweeps cover every value in optimised builds; the sanitizer (debug) build checks memory
// and UB, for which a sparser sweep suffices and keeps it quick.
#ifdef NDEBUG
constexpr int kSparse = 1;
#else
constexpr int kSparse = 4;
#endif

// Every 8-bit colour, visited with a stride on R and G (1 = exhaustive).
template <class F>
void forEachColour(int step, F&& f) {
    for (int r = 0; r < 256; r += step)
        for (int g = 0; g < 256; g += step)
            for (int b = 0; b < 256; ++b) f(Rgb{uint8_t(r), uint8_t(g), uint8_t(b)});
}

TEST(Hsv, IsTheExactlyRoundedFormulaForEveryColour) {
    int worst = 0;
    forEachColour(kSparse, [&](Rgb c) {
        const Hsv h = toHsv(c);
        const test::HsvF f = test::hsvFloat(c);
        // Exactly rounded (half up): |integer - real| <= 1/2, modulo the hue circle.
        ASSERT_LE(test::hueDistance(h.h, f.h), 0.5 + 1e-9) << int(c.r) << "," << int(c.g) << "," << int(c.b);
        ASSERT_LE(std::fabs(h.s - f.s), 0.5 + 1e-9);
        ASSERT_EQ(h.v, f.v);
        worst = std::max(worst, int(h.h));
    });
    EXPECT_GE(worst, 250);
}

const ColourModel kModels[] = {
    HueWindow{250, 10, 60},              // red, wrapping
    HueWindow{80, 90, 1},                // narrow green
    HueWindow{40, 200, 30, 50, 220},     // wider than half a turn, value limits
    HueWindow{128, 128, 1},              // a single hue bin
    HueWindow{100, 99, 200},             // whole circle, saturation only
    HueWindow{0, 127, 10},               // exactly half a turn
    HueSatRadius{8, 105, 50},            // paper 2's gripper colour and radius
    HueSatRadius{250, 200, 20, 60, 255},
    RgbBox{{100, 0, 0}, {255, 80, 90}},
    RgbDistance{{30, 200, 40}, 60},
};

// Acceptance 1: every decision equals the floating-point model's, except within 1 LSB
// of a threshold. Every blue level of every third red and green level here (all 2^24
// colours in the differential test, which takes longer).
TEST(Classifier, DecisionsEqualFloatingPointReference) {
    for (const ColourModel& m : kModels) {
        const ColourModel one[] = {m};
        const Classifier c(one);
        int64_t mismatches = 0, near = 0, members = 0;
        forEachColour(3 * kSparse, [&](Rgb px) {
            const test::Decision d = test::decide(m, px);
            const bool got = c.classBits(px) & 1;
            members += got;
            if (d.nearThreshold) {
                ++near;
                return;
            }
            mismatches += got != d.member;
        });
        EXPECT_EQ(mismatches, 0) << describe(m);
        EXPECT_GT(members, 0) << describe(m);
        EXPECT_LT(near, int64_t(1) << 19) << describe(m);  // the tolerance band stays thin
    }
}

TEST(Classifier, AchromaticPixelsNeverMatchAHueWindow) {
    const ColourModel all[] = {HueWindow{0, 255, 1}};
    const Classifier c(all);
    for (int v = 0; v < 256; ++v) EXPECT_EQ(c.classBits(Rgb{uint8_t(v), uint8_t(v), uint8_t(v)}), 0);
    EXPECT_EQ(c.classBits(Rgb{255, 254, 254}), 1);
}

TEST(Classifier, EightClassesAreEightIndependentBits) {
    std::vector<ColourModel> models;
    for (int k = 0; k < 8; ++k) models.push_back(HueWindow{uint8_t(k * 32), uint8_t(k * 32 + 40), 50});
    const Classifier c(models);
    std::vector<Classifier> single;
    for (const ColourModel& m : models) single.emplace_back(std::span<const ColourModel>(&m, 1));
    forEachColour(7 * kSparse, [&](Rgb px) {
        uint8_t expect = 0;
        for (int k = 0; k < 8; ++k) expect |= uint8_t((single[size_t(k)].classBits(px) & 1) << k);
        ASSERT_EQ(c.classBits(px), expect);
    });
    models.push_back(RgbBox{});
    EXPECT_THROW(Classifier{models}, std::invalid_argument);
}

TEST(Classifier, GreyIntervalsMatchTheGenericTest) {
    for (const ColourModel& m : kModels) {
        const CompiledClass c = compileModel(m);
        for (int y = 0; y < 256; ++y) {
            const uint8_t v = uint8_t(y);
            EXPECT_EQ(kernels::classBits(&c, 1, Rgb{v, v, v}) != 0, y >= c.greyLo && y <= c.greyHi)
                << describe(m) << " Y=" << y;
        }
    }
}

TEST(PixelColour, YuvDecoderIsWithinOneLsbOfTheFormula) {
    int worst = 0;
    for (int y = 0; y < 256; y += 3 * kSparse)
        for (int u = 0; u < 256; ++u)
            for (int v = 0; v < 256; ++v) {
                const Rgb c = yuvToRgb(uint8_t(y), uint8_t(u), uint8_t(v));
                const double yy = 1.164383 * (std::max(y, 16) - 16);
                const double r = yy + 1.596027 * (v - 128);
                const double g = yy - 0.391762 * (u - 128) - 0.812968 * (v - 128);
                const double b = yy + 2.017232 * (u - 128);
                for (auto [got, want] : {std::pair{c.r, r}, {c.g, g}, {c.b, b}}) {
                    const double e = std::fabs(got - std::clamp(want, 0.0, 255.0));
                    worst = std::max(worst, int(std::ceil(e - 1e-9)));
                    ASSERT_LT(e, 1.0) << y << " " << u << " " << v;
                }
            }
    EXPECT_LE(worst, 1);
}

constexpr PixelFormat kFormats[] = {
    PixelFormat::kGrey,      PixelFormat::kRgb24,     PixelFormat::kBgr24,
    PixelFormat::kYuyv,      PixelFormat::kUyvy,      PixelFormat::kNv12,
    PixelFormat::kBayerRggb, PixelFormat::kBayerBggr, PixelFormat::kBayerGrbg,
    PixelFormat::kBayerGbrg,
};

// The mask is the per-pixel test applied to the decoded colour, for every format, odd
// sizes and ROIs touching every edge.
TEST(Classifier, MaskIsThePerPixelTestInEveryFormat) {
    const Classifier c(std::span<const ColourModel>(kModels, 8));
    ClassMask mask(200, 64, 8);
    for (PixelFormat f : kFormats) {
        const Image img = test::randomImage(131, 37, f, 7 + unsigned(f));
        const ImageView full = img.view();
        for (Rect want : {Rect{0, 0, 131, 37}, Rect{0, 0, 1, 1}, Rect{64, 3, 67, 34},
                          Rect{1, 1, 129, 35}, Rect{100, 30, 50, 50}}) {
            const Rect r = clipWindow(full, want);
            const ImageView v = full.roi(r);
            ASSERT_EQ(c.classify(v, mask), 0);
            ASSERT_EQ(mask.width(), r.width);
            for (int y = 0; y < v.height; ++y)
                for (int x = 0; x < v.width; ++x) {
                    const uint8_t expect = hasColour(v, x, y) ? c.classBits(pixelColour(v, x, y)) : 0;
                    for (int k = 0; k < 8; ++k)
                        ASSERT_EQ(mask.test(k, x, y), bool(expect >> k & 1))
                            << name(f) << " roi " << r.x << "," << r.y << " px " << x << "," << y;
                }
            // Padding bits past the width stay clear.
            for (int k = 0; k < 8; ++k)
                for (int y = 0; y < v.height; ++y)
                    ASSERT_EQ(mask.row(k, y)[mask.words() - 1] & ~mask.lastWordMask(), 0u);
        }
    }
}

TEST(Classifier, SearchWindowsClassifyOnlyInsideThem) {
    const Classifier c(std::span<const ColourModel>(kModels, 4));
    for (PixelFormat f : {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kNv12, PixelFormat::kBayerGrbg}) {
        const Image img = test::randomImage(300, 90, f, 99);
        ClassMask all(300, 90, 4), some(300, 90, 4);
        ASSERT_EQ(c.classify(img.view(), all), 0);
        const Rect windows[] = {{-10, -5, 40, 30}, {70, 20, 64, 64}, {101, 21, 64, 64},
                                {250, 60, 100, 100}, {2000, 0, 5, 5}};
        ASSERT_EQ(c.classify(img.view(), windows, some), 0);
        for (int y = 0; y < 90; ++y)
            for (int x = 0; x < 300; ++x) {
                bool inside = false;
                for (const Rect& w : windows) inside |= clipWindow(img.view(), w).contains(x, y);
                for (int k = 0; k < 4; ++k)
                    ASSERT_EQ(some.test(k, x, y), inside && all.test(k, x, y)) << name(f) << " " << x << "," << y;
            }
    }
}

TEST(Classifier, RejectsAMaskThatIsTooSmall) {
    const Classifier c(std::span<const ColourModel>(kModels, 4));
    const Image img = test::randomImage(64, 64, PixelFormat::kRgb24, 1);
    ClassMask small(32, 64, 4), few(64, 64, 2);
    EXPECT_EQ(c.classify(img.view(), small), -EINVAL);
    EXPECT_EQ(c.classify(img.view(), few), -EINVAL);
}

}  // namespace
}  // namespace st
