#include <gtest/gtest.h>

#include "core/pixel_format.h"

namespace st {
namespace {

TEST(PixelFormat, NamesAndFourccRoundTrip) {
    for (int i = 0; i < kPixelFormatCount; ++i) {
        const auto f = static_cast<PixelFormat>(i);
        EXPECT_EQ(parsePixelFormat(name(f)), f) << name(f);
        EXPECT_EQ(fromV4l2Fourcc(v4l2Fourcc(f)), f) << name(f);
    }
    EXPECT_FALSE(parsePixelFormat("rgb32").has_value());
    EXPECT_EQ(v4l2Fourcc(PixelFormat::kYuyv), 0x56595559u);  // 'YUYV' in videodev2.h
}

TEST(PixelFormat, Geometry) {
    EXPECT_EQ(bytesPerPixel(PixelFormat::kRgb24), 3);
    EXPECT_EQ(bytesPerPixel(PixelFormat::kUyvy), 2);
    EXPECT_EQ(bytesPerPixel(PixelFormat::kNv12), 1);
    EXPECT_EQ(xAlignment(PixelFormat::kBayerGbrg), 2);
    EXPECT_EQ(yAlignment(PixelFormat::kYuyv), 1);
    EXPECT_EQ(yAlignment(PixelFormat::kNv12), 2);
}

}  // namespace
}  // namespace st
