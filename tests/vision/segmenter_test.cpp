#include <gtest/gtest.h>

#include "test_images.h"
#include "vision/segmenter.h"
#include "vision/teach.h"

namespace st {
namespace {

struct Disc {
    double x, y, r;
    int cls;
};

constexpr Rgb kColours[] = {{220, 30, 40}, {40, 190, 60}, {40, 70, 210}, {235, 200, 30}};

test::Scene discScene(int w, int h, std::span<const Disc> discs) {
    test::Scene s{w, h, std::vector<Rgb>(size_t(w) * h, Rgb{128, 128, 128})};
    for (const Disc& d : discs) test::renderDisc(s, d.x, d.y, d.r, kColours[d.cls]);
    return s;
}

SegmenterConfig fourClasses(int w, int h) {
    SegmenterConfig c;
    c.classes = {{HueWindow{245, 10, 100}, {20}},
                 {HueWindow{70, 110, 100}, {20}},
                 {HueWindow{150, 180, 100}, {20}},
                 {HueWindow{25, 50, 100}, {20}}};
    c.maxWidth = w, c.maxHeight = h;
    return c;
}

const Disc kDiscs[] = {{40.3, 30.7, 12, 0}, {100.5, 35.2, 9, 1}, {160.1, 80.9, 15, 2},
                       {60.8, 100.4, 10, 3}, {200.2, 20.6, 8, 0}, {230.7, 100.1, 11, 1}};

TEST(Segmenter, FindsEachDiscOnceInEveryFormat) {
    const test::Scene s = discScene(256, 128, kDiscs);
    Segmenter seg(fourClasses(256, 128));
    for (PixelFormat f : {PixelFormat::kRgb24, PixelFormat::kBgr24, PixelFormat::kYuyv, PixelFormat::kUyvy,
                          PixelFormat::kNv12, PixelFormat::kBayerRggb, PixelFormat::kBayerBggr,
                          PixelFormat::kBayerGrbg, PixelFormat::kBayerGbrg}) {
        const Image img = test::encode(s, f);
        BlobList out(64);
        ASSERT_EQ(seg.process(img.view(), Rect{}, out), 0);
        ASSERT_EQ(out.size(), std::size(kDiscs)) << name(f);
        // Chroma subsampling and Bayer cells halve the colour resolution at the edges.
        const double tolerance = f == PixelFormat::kRgb24 || f == PixelFormat::kBgr24 ? 0.2 : 1.0;
        for (const Disc& d : kDiscs) {
            int found = 0;
            for (const Blob& b : out)
                if (b.cls == d.cls && std::hypot(b.cx - d.x, b.cy - d.y) < tolerance) ++found;
            EXPECT_EQ(found, 1) << name(f) << " disc at " << d.x << "," << d.y;
        }
    }
}

TEST(Segmenter, SearchWindowsReportFrameCoordinates) {
    const test::Scene s = discScene(256, 128, kDiscs);
    const Image img = test::encode(s, PixelFormat::kYuyv);
    Segmenter seg(fourClasses(64, 64));
    const Rect windows[] = {{8, -2, 64, 64}, {129, 49, 64, 64}, {200, 90, 64, 64}};
    BlobList out(16);
    ASSERT_EQ(seg.process(img.view(), windows, out), 0);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].window, 0);
    EXPECT_NEAR(out[0].cx, 40.3, 0.5);
    EXPECT_NEAR(out[0].cy, 30.7, 0.5);
    EXPECT_EQ(out[1].window, 1);
    EXPECT_EQ(out[1].cls, 2);
    EXPECT_NEAR(out[1].cx, 160.1, 0.5);
    EXPECT_EQ(out[2].window, 2);
    EXPECT_EQ(out[2].cls, 1);
    // The disc at x = 230.7 is cut by the frame edge, not by the window.
    EXPECT_EQ(seg.lastWindow(), (Rect{200, 90, 56, 38}));
    BlobList big(4);
    EXPECT_EQ(seg.process(img.view(), Rect{0, 0, 100, 64}, big), -E2BIG);
    EXPECT_EQ(seg.process(ImageView{}, Rect{}, big), -EINVAL);
}

TEST(Segmenter, OpeningRemovesSpeckleAndLargestOnlyKeepsOne) {
    test::Scene s = discScene(128, 64, std::span<const Disc>(kDiscs, 1));
    std::mt19937 rng(4);
    for (int i = 0; i < 200; ++i) s.at(int(rng() % 128), int(rng() % 64)) = kColours[0];
    const Image img = test::encode(s, PixelFormat::kRgb24);
    SegmenterConfig c = fourClasses(128, 64);
    c.classes.resize(1);
    c.classes[0].filter = {1, false};
    c.openKernel = 1;
    BlobList out(512);
    {
        Segmenter raw(c);
        ASSERT_EQ(raw.process(img.view(), Rect{}, out), 0);
        EXPECT_GT(out.size(), 50u);
    }
    c.openKernel = 3;
    out.clear();
    Segmenter opened(c);
    ASSERT_EQ(opened.process(img.view(), Rect{}, out), 0);
    EXPECT_EQ(out.size(), 1u);
    c.openKernel = 1;
    c.classes[0].filter.largestOnly = true;
    out.clear();
    Segmenter largest(c);
    ASSERT_EQ(largest.process(img.view(), Rect{}, out), 0);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_NEAR(out[0].cx, 40.3, 0.5);
}

TEST(Segmenter, RejectsBadConfiguration) {
    SegmenterConfig c = fourClasses(64, 64);
    c.openKernel = 4;
    EXPECT_THROW(Segmenter{c}, std::invalid_argument);
    c = fourClasses(64, 64);
    c.classes.clear();
    EXPECT_THROW(Segmenter{c}, std::invalid_argument);
}

TEST(Teach, AClickOffTheImageIsRefusedByItsPosition) {
    const test::Scene s = discScene(256, 128, kDiscs);
    const Image img = test::encode(s, PixelFormat::kRgb24);
    const std::pair<int, int> clicks[] = {{40, 30}, {-6, 35}};
    try {
        (void)teachFromClicks(img.view(), clicks);
        FAIL() << "taught from a click off the image";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("(-6, 35)"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("256x128"), std::string::npos) << e.what();
    }
}

TEST(Teach, OneClickPerColourSeparatesTheDiscs) {
    const test::Scene s = discScene(256, 128, kDiscs);
    const Image img = test::encode(s, PixelFormat::kRgb24);
    const std::pair<int, int> clicks[] = {{40, 30}, {100, 35}, {160, 81}, {61, 100}};
    const std::vector<Rgb> scene = samplesAround(img.view(), 5, 5, 3);
    const auto taught = teachFromClicks(img.view(), clicks, scene);
    ASSERT_EQ(taught.size(), 4u);
    SegmenterConfig c;
    c.maxWidth = 256, c.maxHeight = 128;
    for (const TeachResult& t : taught) {
        EXPECT_TRUE(t.separates) << describe(t.model);
        EXPECT_TRUE(std::holds_alternative<HueWindow>(t.model)) << describe(t.model);
        c.classes.push_back({t.model, {20}});
    }
    Segmenter seg(c);
    BlobList out(32);
    ASSERT_EQ(seg.process(img.view(), Rect{}, out), 0);
    EXPECT_EQ(out.size(), std::size(kDiscs));
    for (const Blob& b : out) {
        bool ok = false;
        for (const Disc& d : kDiscs) ok |= d.cls == b.cls && std::hypot(b.cx - d.x, b.cy - d.y) < 1;
        EXPECT_TRUE(ok) << b.cls << " at " << b.cx << "," << b.cy;
    }
}

TEST(Teach, ChoosesRgbWhenHueDoesNotSeparate) {
    // Target and background share a hue and differ only in brightness and saturation
    // beyond what value limits can split: pale pink vs. saturated red of the same hue
    // would separate by saturation, so use grey-ish targets instead.
    std::vector<Rgb> target, background;
    std::mt19937 rng(2);
    for (int i = 0; i < 100; ++i) {
        const int n = int(rng() % 7) - 3;
        target.push_back(Rgb{uint8_t(120 + n), uint8_t(122 + n), uint8_t(118 + n)});  // grey cloth
        background.push_back(Rgb{uint8_t(200 + n), uint8_t(202 + n), uint8_t(198 + n)});
    }
    const TeachResult t = teachFromSamples(target, background);
    EXPECT_TRUE(std::holds_alternative<RgbBox>(t.model)) << describe(t.model);
    EXPECT_TRUE(t.separates);
    EXPECT_EQ(t.targetSamples, 100);
    EXPECT_EQ(t.backgroundAccepted, 0);

    // Saturated samples whose hue overlaps the background's: hue alone accepts the
    // background, so value limits or RGB take over; either way it separates.
    target.clear(), background.clear();
    for (int i = 0; i < 100; ++i) {
        const int n = int(rng() % 9) - 4;
        target.push_back(Rgb{uint8_t(90 + n), uint8_t(30 + n / 2), uint8_t(20)});     // brown
        background.push_back(Rgb{uint8_t(230 + n), uint8_t(75 + n), uint8_t(50)});   // red-orange
    }
    const TeachResult u = teachFromSamples(target, background);
    EXPECT_FALSE(std::holds_alternative<HueWindow>(u.model) &&
                 std::get<HueWindow>(u.model).valMax == 255)
        << describe(u.model);
    EXPECT_TRUE(u.separates) << describe(u.model);
}

}  // namespace
}  // namespace st
