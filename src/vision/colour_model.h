#pragma once

#include <cstdint>
#include <string>
#include <variant>

namespace st {

// One pixel's colour as the classifier sees it (after decoding YUV / Bayer, see
// pixel_colour.h).
struct Rgb {
    uint8_t r = 0, g = 0, b = 0;
    constexpr bool operator==(const Rgb&) const = default;
};

// Hue, saturation and value on OpenCV's COLOR_RGB2HSV_FULL scale: H in [0, 256) for a
// full turn (0 = red, 85.3 = green, 170.7 = blue), S = 255 (V - min) / V, V = max.

// Hue window with a saturation floor; intensity is ignored unless the value limits are
// narrowed (paper 1 §3.1, §4.1). The window holds the integer hue bins hueLo..hueHi
// inclusive, i.e. the arc from hueLo - 1/2 to hueHi + 1/2, and wraps through red when
// hueLo > hueHi (e.g. 245..10). hueLo == hueHi + 1 (mod 256) is the whole circle.
// Achromatic pixels (S = 0) have no hue and never match, so satMin is at least 1.
struct HueWindow {
    uint8_t hueLo = 0, hueHi = 0;
    uint8_t satMin = 1;  // S >= satMin
    uint8_t valMin = 0, valMax = 255;
    constexpr bool operator==(const HueWindow&) const = default;
};

// Euclidean radius around a colour centroid in the (H, S) plane, hue difference taken
// around the circle (paper 2, eqs. 4, 5, 9): (dH)^2 + (dS)^2 <= radius^2.
struct HueSatRadius {
    uint8_t hue = 0, sat = 0;
    uint8_t radius = 0;
    uint8_t valMin = 0, valMax = 255;
    constexpr bool operator==(const HueSatRadius&) const = default;
};

// Axis-aligned box in RGB, limits inclusive (paper 1 §3.2: targets that are not
// hue-distinct). On GREY images this is an intensity window.
struct RgbBox {
    Rgb lo, hi{255, 255, 255};
    constexpr bool operator==(const RgbBox&) const = default;
};

// Euclidean distance to a reference colour in RGB: |c - centre|^2 <= radius^2.
struct RgbDistance {
    Rgb centre;
    uint16_t radius = 0;  // up to 442 (the cube's diagonal)
    constexpr bool operator==(const RgbDistance&) const = default;
};

using ColourModel = std::variant<HueWindow, HueSatRadius, RgbBox, RgbDistance>;

// Human-readable one-line description, e.g. "hue 245..10 sat>=80 val 0..255".
std::string describe(const ColourModel& model);

}  // namespace st
