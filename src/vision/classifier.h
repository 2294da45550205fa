#pragma once

#include <cstdint>
#include <span>

#include "core/image.h"
#include "vision/class_mask.h"
#include "vision/colour_model.h"

namespace st {

// A colour model compiled to integer tests (all values fit 16-bit lanes):
//  - hue window: two half-planes through the grey axis, f = a (R - B) + b (G - B) >= 0,
//    one per end of the arc (their AND, or OR for arcs wider than half a turn). This is
//    division-free and exact up to coefficient rounding (|error| < 1/3 hue LSB);
//    saturation S >= s0 is 255 (V - min) >= s0 V, also division-free and exact;
//  - (H, S) radius: H and S by integer long division, then dH^2 + dS^2 <= r^2;
//  - RGB box / distance: per channel compares / saturating sum of squares.
struct CompiledClass {
    enum class Kind : uint8_t { kHueWindow, kHueSatRadius, kRgbBox, kRgbDistance };
    Kind kind = Kind::kRgbBox;
    bool anyOf = false;        // hue window: OR of the half-planes instead of AND
    int16_t a1 = 0, b1 = 0;    // hue window: half-plane at the arc's start
    int16_t a2 = 0, b2 = 0;    // hue window: half-plane at the arc's end
    uint16_t satMin = 0;       // hue window
    uint8_t valMin = 0, valMax = 255;  // hue window, radius
    uint8_t hue = 0, sat = 0;  // radius centre
    uint16_t radius2 = 0;      // radius, RGB distance (saturating; 65535 = no limit)
    uint8_t lo[3] = {0, 0, 0}, hi[3] = {255, 255, 255};  // RGB box (R, G, B)
    uint8_t centre[3] = {0, 0, 0};                       // RGB distance
    // On GREY every model reduces to an intensity interval [greyLo, greyHi] (empty when
    // greyLo > greyHi), precomputed from the generic test.
    uint8_t greyLo = 1, greyHi = 0;
};

CompiledClass compileModel(const ColourModel& model);

// Up to kMaxClasses colour models classified in one pass; class k is bit k / plane k.
// Compiled once at set-up; classify() allocates nothing and writes every bit of the
// mask's new extent.
class Classifier {
public:
    Classifier() = default;
    // Throws std::invalid_argument naming the problem (too many classes).
    explicit Classifier(std::span<const ColourModel> models);

    int classes() const { return count_; }
    const CompiledClass& compiled(int k) const { return classes_[k]; }

    // Classifies the whole image into `mask` (resized to the image; it must have been
    // created with at least as many classes and a large enough maximum size). For one
    // search window pass image.roi(clipWindow(image, window)).
    // Returns 0, or -EINVAL when the mask is too small / has too few classes.
    [[nodiscard]] int classify(const ImageView& image, ClassMask& mask) const;

    // Classifies only the pixels inside `windows` into an image-sized mask; pixels
    // outside every window are zero. Windows may overlap.
    [[nodiscard]] int classify(const ImageView& image, std::span<const Rect> windows,
                               ClassMask& mask) const;

    // Class bits of one colour, the reference every kernel agrees with.
    uint8_t classBits(Rgb c) const;

private:
    CompiledClass classes_[kMaxClasses];
    int count_ = 0;
};

// The window clipped to the image and aligned outwards to the format's macropixels (and
// clipped again), so that image.roi() of it is valid; empty if they do not overlap.
Rect clipWindow(const ImageView& image, const Rect& window);

}  // namespace st
