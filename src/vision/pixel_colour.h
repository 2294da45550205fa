#pragma once

#include <algorithm>
#include <cstdint>

#include "core/image.h"
#include "vision/colour_model.h"

namespace st {

// The colour every classifier path sees at a pixel, per native format. Nothing is
// converted frame-wide: the kernels apply the same arithmetic in registers.
//  - RGB24/BGR24: the pixel; GREY: (Y, Y, Y).
//  - YUYV/UYVY/NV12: BT.601 limited range (as OpenCV's COLOR_YUV2RGB_*), chroma shared
//    by the 4:2:2 pair / 4:2:0 quad, in the 16-bit fixed point below.
//  - Bayer: one colour per 2x2 cell (R, mean of the two G, B) for all four pixels, so the
//    mask keeps full resolution and an unbiased centroid. An incomplete cell at an odd
//    right/bottom edge has no colour: it is never classified.

// Fixed point for YUV -> RGB, kept to 16-bit lanes: products are (x * c) >> 8 of an 8-bit
// sample and a 16-bit coefficient (coefficient * 2^14), sums in Q6 with rounding. Within
// 1 LSB of OpenCV (tested). The B sum can exceed int16 where B clamps to 255 anyway; the
// kernels saturate there and the reference matches by clamping.
namespace yuv {
inline constexpr int kCy = 19077;   // 1.164383 * 2^14
inline constexpr int kCrv = 26150;  // 1.596027 * 2^14
inline constexpr int kCgu = 6419;   // 0.391762 * 2^14
inline constexpr int kCgv = 13320;  // 0.812968 * 2^14
inline constexpr int kCbu = 33050;  // 2.017232 * 2^14
// Offsets in Q6: -16*Cy and -128*C for each chroma coefficient, rounded.
inline constexpr int kOffY = -1192;
inline constexpr int kOffR = -13075;
inline constexpr int kOffG = 3210 + 6660;
inline constexpr int kOffB = -16525;
constexpr uint8_t clampQ6(int q6) { return uint8_t(std::clamp((q6 + 32) >> 6, 0, 255)); }
}  // namespace yuv

constexpr Rgb yuvToRgb(uint8_t y, uint8_t u, uint8_t v) {
    using namespace yuv;
    const int yq = ((y > 16 ? y : 16) * kCy >> 8) + kOffY;
    Rgb c;
    c.r = clampQ6(yq + (v * kCrv >> 8) + kOffR);
    c.g = clampQ6(yq - (u * kCgu >> 8) - (v * kCgv >> 8) + kOffG);
    c.b = clampQ6(yq + (u * kCbu >> 8) + kOffB);
    return c;
}

// Whether (x, y) of the image has a colour (false only for incomplete Bayer cells).
inline bool hasColour(const ImageView& image, int x, int y) {
    if (!isBayer(image.format)) return true;
    return (x | 1) < image.width && (y | 1) < image.height;
}

// Colour at (x, y), which must lie inside the image (and hasColour()).
Rgb pixelColour(const ImageView& image, int x, int y);

}  // namespace st
