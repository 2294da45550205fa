// Acceptance 2: every SIMD target compiled in is bit-identical to the scalar reference,
// for every format, odd widths and ROIs at the image edges. No OpenCV: this also runs
// under qemu-aarch64 for the NEON target.
#include <gtest/gtest.h>

#include <hwy/targets.h>

#include <random>

#include "test_images.h"
#include "vision/classifier.h"
#include "vision/classify_kernels.h"

namespace st {
namespace {

ColourModel randomModel(std::mt19937& rng) {
    auto byte = [&] { return uint8_t(rng()); };
    switch (rng() % 4) {
        case 0: {
            const uint8_t a = byte(), b = byte();
            return HueWindow{byte(), byte(), uint8_t(rng() % 4 ? byte() : 1), std::min(a, b), std::max(a, b)};
        }
        case 1: {
            const uint8_t a = byte(), b = byte();
            return HueSatRadius{byte(), byte(), byte(), std::min(a, b), std::max(a, b)};
        }
        case 2: {
            Rgb lo{byte(), byte(), byte()}, hi{byte(), byte(), byte()};
            if (lo.r > hi.r) std::swap(lo.r, hi.r);
            if (lo.g > hi.g) std::swap(lo.g, hi.g);
            if (lo.b > hi.b) std::swap(lo.b, hi.b);
            return RgbBox{lo, hi};
        }
        default: return RgbDistance{{byte(), byte(), byte()}, uint16_t(rng() % 450)};
    }
}

// Smooth colour gradients with noise, so that hue windows see both sides of their ends
// (random bytes alone are mostly unsaturated noise).
Image gradientImage(int w, int h, PixelFormat f, uint32_t seed) {
    std::mt19937 rng(seed);
    test::Scene s{w, h, std::vector<Rgb>(size_t(w) * h)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double t = (x + 3.0 * y) / (w + 3.0 * h);
            const int n = int(rng() % 9) - 4;
            s.at(x, y) = Rgb{test::clampByte(128 + 127 * std::sin(6.3 * t) + n),
                             test::clampByte(128 + 127 * std::sin(6.3 * t + 2.1) + n),
                             test::clampByte(128 + 127 * std::sin(6.3 * t + 4.2) + n)};
        }
    return test::encode(s, f);
}

constexpr PixelFormat kFormats[] = {
    PixelFormat::kGrey,      PixelFormat::kRgb24,     PixelFormat::kBgr24,
    PixelFormat::kYuyv,      PixelFormat::kUyvy,      PixelFormat::kNv12,
    PixelFormat::kBayerRggb, PixelFormat::kBayerBggr, PixelFormat::kBayerGrbg,
    PixelFormat::kBayerGbrg,
};

// Compares the two kernels on every row (pair) of image.roi(r).
void compareRows(const Classifier& c, const ImageView& image, const Rect& r, const char* target) {
    const ImageView v = image.roi(r);
    std::vector<uint64_t> a(size_t(kMaxClasses) * 64), b(size_t(kMaxClasses) * 64);
    uint64_t* outA[kMaxClasses];
    uint64_t* outB[kMaxClasses];
    for (int k = 0; k < kMaxClasses; ++k) outA[k] = &a[size_t(k) * 64], outB[k] = &b[size_t(k) * 64];
    const bool bayer = isBayer(v.format);
    for (int y = 0; y + (bayer ? 1 : 0) < v.height; y += bayer ? 2 : 1) {
        kernels::RowInput in{v.format, v.row(y), nullptr, v.width};
        if (v.format == PixelFormat::kNv12) in.row1 = v.row1(y / 2);
        if (bayer) in.row1 = v.row(y + 1);
        std::fill(a.begin(), a.end(), 0x5555555555555555u);  // garbage the kernels must overwrite
        std::fill(b.begin(), b.end(), 0xAAAAAAAAAAAAAAAAu);
        std::vector<CompiledClass> cc;
        for (int k = 0; k < c.classes(); ++k) cc.push_back(c.compiled(k));
        kernels::classifyRowScalar(cc.data(), c.classes(), in, outA);
        kernels::classifyRowSimd(cc.data(), c.classes(), in, outB);
        const int words = (v.width + 63) / 64;
        for (int k = 0; k < c.classes(); ++k)
            for (int i = 0; i < words; ++i)
                ASSERT_EQ(outA[k][i], outB[k][i])
                    << target << " " << name(v.format) << " roi " << r.x << "," << r.y << " " << r.width
                    << "x" << r.height << " row " << y << " class " << k << " word " << i;
    }
}

void compareAllFormats(const char* target) {
    std::mt19937 rng(1234);
    const int widths[] = {1, 2, 3, 7, 8, 15, 16, 17, 31, 32, 33, 47, 63, 64, 65, 95, 127, 128, 129, 200, 641};
    for (PixelFormat f : kFormats)
        for (int w : widths) {
            std::vector<ColourModel> models;
            const int n = 1 + int(rng() % kMaxClasses);
            for (int k = 0; k < n; ++k) models.push_back(randomModel(rng));
            const Classifier c(models);
            for (int kind = 0; kind < 2; ++kind) {
                const int h = 5;
                const Image img = kind ? gradientImage(w, h, f, rng()) : test::randomImage(w, h, f, rng());
                compareRows(c, img.view(), img.view().bounds(), target);
                // ROIs touching the right and bottom edges, starting at odd columns where
                // the format allows it.
                for (int x0 : {1, 2, 3, w / 2}) {
                    const Rect r = clipWindow(img.view(), Rect{x0, 1, w, h});
                    if (!r.empty()) compareRows(c, img.view(), r, target);
                }
            }
        }
}

TEST(Simd, EveryCompiledTargetMatchesTheScalarReference) {
    const int64_t targets = kernels::compiledTargets() & hwy::SupportedTargets();
    std::vector<std::string> tested;
    for (int64_t t = targets; t; t &= t - 1) {
        const int64_t target = t & -t;
        hwy::SetSupportedTargetsForTest(target);
        ASSERT_STREQ(kernels::simdTargetName(), hwy::TargetName(target));
        compareAllFormats(hwy::TargetName(target));
        tested.push_back(hwy::TargetName(target));
    }
    hwy::SetSupportedTargetsForTest(0);
    std::string list;
    for (const auto& t : tested) list += t + " ";
    std::printf("SIMD targets compared with the scalar reference: %s(dispatch default: %s)\n",
                list.c_str(), kernels::simdTargetName());
    EXPECT_GE(tested.size(), 1u);
#if defined(__x86_64__)
    EXPECT_NE(list.find("AVX2"), std::string::npos);
#elif defined(__aarch64__)
    EXPECT_NE(list.find("NEON"), std::string::npos);
#endif
}

}  // namespace
}  // namespace st
