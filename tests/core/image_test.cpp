#include <gtest/gtest.h>

#include "core/image.h"

namespace st {
namespace {

TEST(Rect, IntersectUniteInflate) {
    const Rect a{10, 20, 30, 40};
    const Rect b{25, 50, 30, 30};
    EXPECT_EQ(intersect(a, b), (Rect{25, 50, 15, 10}));
    EXPECT_TRUE(intersect(a, Rect{100, 100, 5, 5}).empty());
    EXPECT_EQ(unite(a, b), (Rect{10, 20, 45, 60}));
    EXPECT_EQ(unite(Rect{}, b), b);
    EXPECT_EQ(inflate(a, 2), (Rect{8, 18, 34, 44}));
    EXPECT_TRUE(a.contains(10, 20));
    EXPECT_FALSE(a.contains(40, 20));
    EXPECT_EQ(a.area(), 1200);
}

TEST(Rect, AlignOutwardsKeepsMacropixels) {
    EXPECT_EQ(alignOutwards(Rect{3, 5, 4, 4}, 2, 2), (Rect{2, 4, 6, 6}));
    EXPECT_EQ(alignOutwards(Rect{-3, -1, 4, 2}, 2, 2), (Rect{-4, -2, 6, 4}));
    EXPECT_EQ(alignOutwards(Rect{4, 4, 2, 2}, 2, 2), (Rect{4, 4, 2, 2}));
}

TEST(Image, RowsAlignedAndPadded) {
    Image img(641, 3, PixelFormat::kRgb24);
    EXPECT_EQ(img.stride() % kRowAlignment, 0);
    EXPECT_GE(img.stride(), 641 * 3);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(img.mutableData()) % kRowAlignment, 0u);
    const ImageView v = img.view();
    EXPECT_EQ(v.width, 641);
    EXPECT_EQ(v.row(2), img.mutableData() + 2 * img.stride());
}

TEST(Image, RoiAddressesTheSamePixels) {
    Image img(64, 32, PixelFormat::kYuyv);
    img.mutableRow(10)[2 * 8] = 77;
    const ImageView r = img.view().roi(Rect{8, 10, 16, 4});
    EXPECT_EQ(r.width, 16);
    EXPECT_EQ(r.row(0)[0], 77);
}

TEST(Image, Nv12RoiMovesTheChromaPlane) {
    Image img(32, 16, PixelFormat::kNv12);
    ASSERT_NE(img.view().plane1, nullptr);
    img.mutablePlane1()[3 * img.stride1() + 6] = 99;  // chroma row 3 = luma rows 6..7
    const ImageView r = img.view().roi(Rect{6, 6, 8, 4});
    EXPECT_EQ(r.row1(0)[0], 99);
}

TEST(Plane, RoiView) {
    Plane p(100, 50);
    const PlaneView v = p.view().roi(Rect{10, 5, 20, 20});
    v.at(0, 0) = 5;
    EXPECT_EQ(p.view().at(10, 5), 5);
}

}  // namespace
}  // namespace st
