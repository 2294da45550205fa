// Acceptance 3 (smarties.png, one click per colour) and 4 (centroid accuracy on rendered
// discs). Figures are printed for docs/ACCURACY.md.
#include <gtest/gtest.h>

#include <random>

#include "sample_images.h"
#include "test_images.h"
#include "vision/segmenter.h"
#include "vision/teach.h"

namespace st {
namespace {

// One click per candy colour. Counted by eye on the image (413 x 356): four red, three
// green, three blue, two orange, two brown; one green and one brown are cut by the
// bottom edge, a red and a brown candy touch. Centres measured by eye (+-5 px).
struct Candy {
    const char* colour;
    std::pair<int, int> click;
    std::vector<std::pair<int, int>> centres;
};
const Candy kCandies[] = {
    {"red", {33, 228}, {{33, 228}, {98, 259}, {287, 213}, {219, 306}}},
    {"green", {268, 117}, {{268, 117}, {386, 170}, {13, 344}}},
    {"blue", {377, 81}, {{377, 80}, {347, 237}, {294, 320}}},
    {"orange", {205, 211}, {{205, 211}, {134, 327}}},
    {"brown", {152, 272}, {{152, 272}, {77, 348}}},
};

TEST(Smarties, OneClickPerColourFindsEveryCandyOfThatColourAndNoOthers) {
    const cv::Mat bgr = test::loadSample("smarties.png");
    if (bgr.empty()) GTEST_SKIP() << "opencv-doc smarties.png not installed";
    const Image img = test::toRgb24(bgr);
    std::vector<std::pair<int, int>> clicks;
    for (const Candy& c : kCandies) clicks.push_back(c.click);
    // The empty table: a few clicks on the background.
    std::vector<Rgb> scene;
    for (auto [x, y] : {std::pair{50, 50}, {200, 40}, {100, 150}, {390, 300}}) {
        const auto s = samplesAround(img.view(), x, y, 3);
        scene.insert(scene.end(), s.begin(), s.end());
    }
    const auto taught = teachFromClicks(img.view(), clicks, scene);
    SegmenterConfig config;
    config.maxWidth = img.width(), config.maxHeight = img.height();
    config.openKernel = 5;
    // The shaded bottom of one orange candy is pure red (H 0, S 255, V 230..250, the same
    // as the red candies): no colour test can tell, but it shares a long edge with the
    // orange top of the same candy, which is what this option uses.
    config.mergeTouchingFraction = 0.25;
    for (size_t i = 0; i < taught.size(); ++i) {
        EXPECT_TRUE(taught[i].separates) << kCandies[i].colour << ": " << describe(taught[i].model);
        std::printf("%-6s click (%d,%d) -> %s\n", kCandies[i].colour, kCandies[i].click.first,
                    kCandies[i].click.second, describe(taught[i].model).c_str());
        config.classes.push_back({taught[i].model, {400, false}});
    }
    Segmenter seg(config);
    BlobList blobs(64);
    ASSERT_EQ(seg.process(img.view(), Rect{}, blobs), 0);
    // Every candy of each colour is found once, by a blob of that colour within 12 px of
    // its centre (blobs may cover part of a shaded candy), and no blob is left over.
    std::vector<bool> used(blobs.size());
    for (size_t k = 0; k < std::size(kCandies); ++k) {
        for (auto [x, y] : kCandies[k].centres) {
            int found = 0;
            for (size_t i = 0; i < blobs.size(); ++i)
                if (blobs[i].cls == int(k) && std::hypot(blobs[i].cx - x, blobs[i].cy - y) < 12) {
                    ++found;
                    used[i] = true;
                }
            EXPECT_EQ(found, 1) << kCandies[k].colour << " candy at " << x << "," << y;
        }
        for (const Blob& b : blobs)
            if (b.cls == int(k))
                std::printf("  %-6s blob area %5lld at (%.1f, %.1f)\n", kCandies[k].colour, (long long)b.area,
                            b.cx, b.cy);
    }
    for (size_t i = 0; i < blobs.size(); ++i)
        EXPECT_TRUE(used[i]) << kCandies[blobs[i].cls].colour << " blob at " << blobs[i].cx << "," << blobs[i].cy
                             << " is no candy of its colour";
    EXPECT_EQ(blobs.size(), 14u);
}

// Discs rendered with area sampling (anti-aliased edges) at random sub-pixel centres,
// segmented with a hue window; RMS of centroid minus true centre.
struct AccuracyRow {
    double radius, sigma, rms, worst;
};

AccuracyRow centroidAccuracy(double radius, double sigma, PixelFormat format, int trials) {
    std::mt19937 rng(unsigned(radius * 100 + sigma * 7 + int(format)));
    std::uniform_real_distribution<double> sub(0, 1);
    std::normal_distribution<double> noise(0, sigma);
    const int size = int(2 * radius + 16) & ~1;
    SegmenterConfig c;
    // Foreground (200, 40, 40) over (90, 90, 90): the hue never changes along the blend,
    // saturation rises with coverage; S >= 100 sits near half coverage.
    c.classes = {{HueWindow{240, 16, 100}, {1, true}}};
    c.maxWidth = size, c.maxHeight = size;
    c.openKernel = sigma > 0 ? 3 : 1;
    Segmenter seg(c);
    double sum2 = 0, worst = 0;
    for (int t = 0; t < trials; ++t) {
        const double cx = size / 2.0 + sub(rng) - 0.5, cy = size / 2.0 + sub(rng) - 0.5;
        test::Scene s{size, size, std::vector<Rgb>(size_t(size) * size, Rgb{90, 90, 90})};
        test::renderDisc(s, cx, cy, radius, Rgb{200, 40, 40});
        if (sigma > 0)
            for (Rgb& p : s.px)
                p = Rgb{test::clampByte(p.r + noise(rng)), test::clampByte(p.g + noise(rng)),
                        test::clampByte(p.b + noise(rng))};
        const Image img = test::encode(s, format);
        BlobList out(4);
        EXPECT_EQ(seg.process(img.view(), Rect{}, out), 0);
        if (out.size() != 1) {
            ADD_FAILURE() << "no blob for r=" << radius;
            continue;
        }
        const double e2 = (out[0].cx - cx) * (out[0].cx - cx) + (out[0].cy - cy) * (out[0].cy - cy);
        sum2 += e2, worst = std::max(worst, std::sqrt(e2));
    }
    return {radius, sigma, std::sqrt(sum2 / trials), worst};
}

TEST(CentroidAccuracy, RenderedDiscs) {
    std::printf("format  radius  noise sigma  RMS error (px)  worst (px)\n");
    for (PixelFormat f : {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kBayerRggb})
        for (double sigma : {0.0, 3.0})
            for (double r : {4.0, 6.0, 10.0, 16.0, 25.0}) {
                const AccuracyRow a = centroidAccuracy(r, sigma, f, 200);
                std::printf("%-7s %6.0f  %11.0f  %14.4f  %10.4f\n", name(f).data(), a.radius, a.sigma, a.rms,
                            a.worst);
                // The acceptance bounds on full-colour and Bayer pixels; 4:2:2 shares one
                // chroma sample between two pixels, which leaves up to 0.085 px on small
                // discs without noise (docs/ACCURACY.md), so it is held to 0.1 there.
                const double bound = sigma > 0 ? 0.2 : f == PixelFormat::kYuyv ? 0.1 : 0.05;
                EXPECT_LE(a.rms, bound) << name(f) << " r=" << r << " sigma=" << sigma;
            }
}

}  // namespace
}  // namespace st
