#pragma once

#include <algorithm>
#include <cstdint>
#include <type_traits>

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

// Byte offsets of R and B in a Bayer 2x2 cell (row * 2 + column).
constexpr int bayerRedSite(PixelFormat f) {
    return f == PixelFormat::kBayerRggb ? 0 : f == PixelFormat::kBayerBggr ? 3 : f == PixelFormat::kBayerGrbg ? 1 : 2;
}
constexpr int bayerBlueSite(PixelFormat f) { return 3 - bayerRedSite(f); }

// Colour at (x, y) for a format known at compile time (inside the image, hasColour()).
template <PixelFormat F>
inline Rgb pixelColourOf(const ImageView& image, int x, int y) {
    const uint8_t* p = image.row(y);
    if constexpr (F == PixelFormat::kGrey) {
        return Rgb{p[x], p[x], p[x]};
    } else if constexpr (F == PixelFormat::kRgb24) {
        return Rgb{p[3 * x], p[3 * x + 1], p[3 * x + 2]};
    } else if constexpr (F == PixelFormat::kBgr24) {
        return Rgb{p[3 * x + 2], p[3 * x + 1], p[3 * x]};
    } else if constexpr (F == PixelFormat::kYuyv) {
        const uint8_t* pair = p + 4 * (x / 2);
        return yuvToRgb(p[2 * x], pair[1], pair[3]);
    } else if constexpr (F == PixelFormat::kUyvy) {
        const uint8_t* pair = p + 4 * (x / 2);
        return yuvToRgb(p[2 * x + 1], pair[0], pair[2]);
    } else if constexpr (F == PixelFormat::kNv12) {
        const uint8_t* uv = image.row1(y / 2) + 2 * (x / 2);
        return yuvToRgb(p[x], uv[0], uv[1]);
    } else {
        const uint8_t* r0 = image.row(y & ~1) + (x & ~1);
        const uint8_t* r1 = r0 + image.stride;
        const uint8_t cell[4] = {r0[0], r0[1], r1[0], r1[1]};
        constexpr int ri = bayerRedSite(F), bi = bayerBlueSite(F);
        // The two greens are the cell's other two samples.
        const int g = (cell[0] + cell[1] + cell[2] + cell[3] - cell[ri] - cell[bi] + 1) >> 1;
        return Rgb{cell[ri], uint8_t(g), cell[bi]};
    }
}

// Calls f(std::integral_constant<PixelFormat, F>) for the image's format.
template <class Fn>
decltype(auto) withFormat(PixelFormat f, Fn&& fn) {
    using enum PixelFormat;
    switch (f) {
        case kGrey: return fn(std::integral_constant<PixelFormat, kGrey>{});
        case kRgb24: return fn(std::integral_constant<PixelFormat, kRgb24>{});
        case kBgr24: return fn(std::integral_constant<PixelFormat, kBgr24>{});
        case kYuyv: return fn(std::integral_constant<PixelFormat, kYuyv>{});
        case kUyvy: return fn(std::integral_constant<PixelFormat, kUyvy>{});
        case kNv12: return fn(std::integral_constant<PixelFormat, kNv12>{});
        case kBayerRggb: return fn(std::integral_constant<PixelFormat, kBayerRggb>{});
        case kBayerBggr: return fn(std::integral_constant<PixelFormat, kBayerBggr>{});
        case kBayerGrbg: return fn(std::integral_constant<PixelFormat, kBayerGrbg>{});
        default: return fn(std::integral_constant<PixelFormat, kBayerGbrg>{});
    }
}

// Colour at (x, y), which must lie inside the image (and hasColour()).
inline Rgb pixelColour(const ImageView& image, int x, int y) {
    return withFormat(image.format, [&](auto f) { return pixelColourOf<decltype(f)::value>(image, x, y); });
}

}  // namespace st
