#pragma once

#include <cstdint>

#include "vision/colour_model.h"

namespace st {

// Hue, saturation, value on the COLOR_RGB2HSV_FULL scale (see colour_model.h).
struct Hsv {
    uint8_t h = 0, s = 0, v = 0;
    constexpr bool operator==(const Hsv&) const = default;
};

// Integer HSV, each of H and S the exactly rounded (half up) value of the real formula,
// so within 1 LSB of cv::cvtColor(..., COLOR_RGB2HSV_FULL) (whose tables round twice).
// Achromatic pixels get H = 0 as in OpenCV. This is the arithmetic the (H, S) radius
// model uses per pixel; the SIMD kernels compute the same numbers by long division.
constexpr Hsv toHsv(Rgb c) {
    const int r = c.r, g = c.g, b = c.b;
    const int v = r > g ? (r > b ? r : b) : (g > b ? g : b);
    const int m = r < g ? (r < b ? r : b) : (g < b ? g : b);
    const int diff = v - m;
    Hsv out;
    out.v = uint8_t(v);
    out.s = v == 0 ? 0 : uint8_t((510 * diff + v) / (2 * v));
    if (diff == 0) return out;
    // Position around the hexagon in units of diff: [0, 6 diff), sectors of one diff.
    int num = v == r ? g - b : v == g ? b - r + 2 * diff : r - g + 4 * diff;
    if (num < 0) num += 6 * diff;
    const int h = (256 * num + 3 * diff) / (6 * diff);  // round(256 num / (6 diff))
    out.h = uint8_t(h & 255);
    return out;
}

// Signed difference a - b around the hue circle, in [-128, 127].
constexpr int hueDifference(int a, int b) { return int8_t(uint8_t(a - b)); }

}  // namespace st
