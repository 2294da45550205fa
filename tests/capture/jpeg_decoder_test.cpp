// JpegDecoder on pictures encoded here with libjpeg-turbo's encoder: colour blocks on
// the 8x8/16x16 grid survive JPEG nearly exactly, so decoded values are checked with
// a stated tolerance. No device needed.
#include <turbojpeg.h>

#include <cerrno>
#include <vector>

#include <gtest/gtest.h>

#include "capture/jpeg_decoder.h"

namespace st {
namespace {

// A W x H RGB picture of 16x16 blocks with distinct colours, as a JPEG (4:2:2, like
// most UVC cameras' MJPEG).
std::vector<uint8_t> encodeBlocks(int w, int h, std::vector<uint8_t>& rgb) {
    rgb.assign(size_t(w) * h * 3, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &rgb[(size_t(y) * w + x) * 3];
            const int bx = x / 16, by = y / 16;
            p[0] = uint8_t(40 + 50 * (bx % 4));
            p[1] = uint8_t(60 + 60 * (by % 3));
            p[2] = uint8_t(200 - 45 * ((bx + by) % 4));
        }
    tjhandle enc = tjInitCompress();
    unsigned char* jpeg = nullptr;
    unsigned long size = 0;
    EXPECT_EQ(tjCompress2(enc, rgb.data(), w, w * 3, h, TJPF_RGB, &jpeg, &size, TJSAMP_422, 95, 0), 0);
    std::vector<uint8_t> out(jpeg, jpeg + size);
    tjFree(jpeg);
    tjDestroy(enc);
    return out;
}

TEST(JpegDecoder, DecodesIntoThePreallocatedImage) {
    std::vector<uint8_t> rgb;
    const auto jpeg = encodeBlocks(320, 176, rgb);
    JpegDecoder dec;
    int w = 0, h = 0;
    ASSERT_EQ(dec.peekSize(jpeg.data(), jpeg.size(), w, h), 0);
    EXPECT_EQ(w, 320);
    EXPECT_EQ(h, 176);
    Image out(320, 176, PixelFormat::kRgb24);
    const uint8_t* storage = out.view().data;
    ASSERT_EQ(dec.decode(jpeg.data(), jpeg.size(), out), 0);
    EXPECT_EQ(out.view().data, storage);  // written in place
    int worst = 0;
    for (int y = 2; y < 176; y += 16)  // block interiors, away from the 4:2:2 edges
        for (int x = 4; x < 320; x += 16)
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(int(out.view().row(y + 6)[(x + 4) * 3 + c]) -
                                                 int(rgb[(size_t(y + 6) * 320 + x + 4) * 3 + c])));
    EXPECT_LE(worst, 6);
}

TEST(JpegDecoder, RejectsCorruptDataAndAWrongTarget) {
    std::vector<uint8_t> rgb;
    auto jpeg = encodeBlocks(64, 48, rgb);
    JpegDecoder dec;
    Image wrongSize(32, 48, PixelFormat::kRgb24);
    EXPECT_EQ(dec.decode(jpeg.data(), jpeg.size(), wrongSize), -EINVAL);
    Image wrongFormat(64, 48, PixelFormat::kGrey);
    EXPECT_EQ(dec.decode(jpeg.data(), jpeg.size(), wrongFormat), -EINVAL);
    Image out(64, 48, PixelFormat::kRgb24);
    std::vector<uint8_t> garbage(200, 0x55);
    EXPECT_EQ(dec.decode(garbage.data(), garbage.size(), out), -EBADMSG);
    EXPECT_EQ(dec.decode(jpeg.data(), 0, out), -EBADMSG);
    // a frame cut short in transfer (USB) is reported, not decoded as garbage silently
    EXPECT_EQ(dec.decode(jpeg.data(), 20, out), -EBADMSG);
    EXPECT_EQ(dec.decode(jpeg.data(), jpeg.size() / 2, out), -EBADMSG);
    // padding after the end-of-image marker, as some cameras send, is fine
    jpeg.resize(jpeg.size() + 100, 0);
    EXPECT_EQ(dec.decode(jpeg.data(), jpeg.size(), out), 0);
}

}  // namespace
}  // namespace st
