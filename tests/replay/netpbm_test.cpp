#include <gtest/gtest.h>

#include <cerrno>
#include <fstream>

#include "capture/netpbm.h"
#include "temp_folder.h"

namespace st {
namespace {

using testing::TempFolder;

TEST(Netpbm, GreyAndColourRoundTripIntoPaddedRows) {
    TempFolder dir;
    for (PixelFormat f : {PixelFormat::kGrey, PixelFormat::kRgb24}) {
        const std::string path = dir / "a.pnm";
        testing::writePatternFile(path, 3, 37, 5, f);  // odd width: rows are padded
        NetpbmInfo info;
        std::string error;
        ASSERT_EQ(readNetpbmHeader(path, info, error), 0) << error;
        EXPECT_EQ(info.width, 37);
        EXPECT_EQ(info.height, 5);
        EXPECT_EQ(info.format, f);
        Image img(37, 5, f);
        ASSERT_GT(img.stride(), 37 * bytesPerPixel(f));
        ASSERT_EQ(readNetpbmPixels(path, info, img.mutableData(), img.stride(), error), 0) << error;
        EXPECT_TRUE(testing::holdsPattern(img.view(), 3));
    }
}

TEST(Netpbm, BgrIsWrittenAsRgb) {
    TempFolder dir;
    Image bgr(2, 1, PixelFormat::kBgr24);
    const uint8_t px[6] = {1, 2, 3, 4, 5, 6};
    std::copy(px, px + 6, bgr.mutableRow(0));
    std::string error;
    ASSERT_EQ(writeNetpbm(dir / "c.ppm", bgr.view(), error), 0);
    NetpbmInfo info;
    ASSERT_EQ(readNetpbmHeader(dir / "c.ppm", info, error), 0);
    Image rgb(2, 1, PixelFormat::kRgb24);
    ASSERT_EQ(readNetpbmPixels(dir / "c.ppm", info, rgb.mutableData(), rgb.stride(), error), 0);
    const uint8_t want[6] = {3, 2, 1, 6, 5, 4};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(rgb.mutableRow(0)[i], want[i]);
}

TEST(Netpbm, HeaderCommentsAreSkipped) {
    TempFolder dir;
    std::ofstream(dir / "c.pgm", std::ios::binary) << "P5\n# made by hand\n2 1 # size\n255\n\x07\x09";
    NetpbmInfo info;
    std::string error;
    ASSERT_EQ(readNetpbmHeader(dir / "c.pgm", info, error), 0) << error;
    Image img(2, 1, PixelFormat::kGrey);
    ASSERT_EQ(readNetpbmPixels(dir / "c.pgm", info, img.mutableData(), img.stride(), error), 0);
    EXPECT_EQ(img.mutableRow(0)[0], 7);
    EXPECT_EQ(img.mutableRow(0)[1], 9);
}

TEST(Netpbm, BadFilesAreRefusedWithTheFileNamed) {
    TempFolder dir;
    NetpbmInfo info;
    std::string error;
    EXPECT_EQ(readNetpbmHeader(dir / "missing.pgm", info, error), -ENOENT);
    EXPECT_NE(error.find("missing.pgm"), std::string::npos);

    std::ofstream(dir / "ascii.pgm") << "P2\n2 2\n255\n1 2 3 4\n";
    EXPECT_EQ(readNetpbmHeader(dir / "ascii.pgm", info, error), -EINVAL);
    EXPECT_NE(error.find("ascii.pgm"), std::string::npos);
    EXPECT_NE(error.find("P5"), std::string::npos);

    std::ofstream(dir / "deep.pgm", std::ios::binary) << "P5\n2 2\n65535\n12345678";
    EXPECT_EQ(readNetpbmHeader(dir / "deep.pgm", info, error), -EINVAL);
    EXPECT_NE(error.find("65535"), std::string::npos);

    std::ofstream(dir / "short.pgm", std::ios::binary) << "P5\n4 4\n255\n123";
    ASSERT_EQ(readNetpbmHeader(dir / "short.pgm", info, error), 0);
    Image img(4, 4, PixelFormat::kGrey);
    EXPECT_EQ(readNetpbmPixels(dir / "short.pgm", info, img.mutableData(), img.stride(), error),
              -EIO);
    EXPECT_NE(error.find("truncated"), std::string::npos);
}

TEST(Netpbm, OnlyGreyAndColourCanBeWritten) {
    TempFolder dir;
    Image yuyv(4, 2, PixelFormat::kYuyv);
    std::string error;
    EXPECT_EQ(writeNetpbm(dir / "y.pgm", yuyv.view(), error), -EINVAL);
    EXPECT_EQ(writeNetpbm(dir.path() + "/no/such/dir/y.pgm",
                          Image(2, 2, PixelFormat::kGrey).view(), error),
              -EIO);
}

}  // namespace
}  // namespace st
