// Acceptance 6: after set-up, segmenting frames and search windows allocates nothing.
// This binary replaces the global operator new to count every heap allocation.
#include <gtest/gtest.h>

#include "support/allocation_counter.h"
#include "test_images.h"
#include "vision/segmenter.h"

namespace st {
namespace {

TEST(NoAllocation, SegmentingFramesAndWindowsAfterSetUp) {
    // Set-up: frames in every format the pipeline sees, a segmenter, a blob list.
    test::Scene s{320, 240, std::vector<Rgb>(320 * 240, Rgb{128, 128, 128})};
    for (int i = 0; i < 12; ++i)
        test::renderDisc(s, 20 + 25.3 * i, 40 + 13.7 * i, 8 + i % 4, i % 2 ? Rgb{220, 30, 40} : Rgb{40, 190, 60});
    std::vector<Image> frames;
    for (PixelFormat f : {PixelFormat::kRgb24, PixelFormat::kYuyv, PixelFormat::kNv12, PixelFormat::kBayerGbrg,
                          PixelFormat::kGrey})
        frames.push_back(test::encode(s, f));
    SegmenterConfig c;
    c.classes = {{HueWindow{245, 10, 100}, {10}}, {HueWindow{70, 110, 100}, {10}},
                 {HueSatRadius{0, 200, 60}, {10}}, {RgbBox{{0, 0, 0}, {60, 60, 60}}, {10}}};
    c.maxWidth = 320, c.maxHeight = 240;
    c.closeKernel = 3;
    c.mergeTouchingFraction = 0.3;
    Segmenter seg(c);
    BlobList blobs(256);
    const Rect windows[] = {{10, 10, 64, 64}, {100, 50, 64, 64}, {290, 200, 64, 64}, {-20, -20, 64, 64}};

    const uint64_t before = test::allocations.load();
    size_t found = 0;
    for (int frame = 0; frame < 3; ++frame)
        for (const Image& img : frames) {
            blobs.clear();
            ASSERT_EQ(seg.process(img.view(), Rect{}, blobs), 0);
            found += blobs.size();
            blobs.clear();
            ASSERT_EQ(seg.process(img.view(), windows, blobs), 0);
            found += blobs.size();
        }
    const uint64_t during = test::allocations.load() - before;
    EXPECT_EQ(during, 0u) << "heap allocations while segmenting";
    EXPECT_GT(found, 3u * 4 * 12);  // it did real work
    // The counter works: an allocation is seen.
    auto* p = new int(3);
    EXPECT_EQ(test::allocations.load() - before, 1u);
    delete p;
}

}  // namespace
}  // namespace st
