#pragma once

// Floating-point definitions of the colour models, straight from the formulas (paper 1
// eqs. 1-3 on the HSV_FULL scale, paper 2 eq. 4), that the integer kernels must agree
// with except within 1 LSB of a threshold.

#include <algorithm>
#include <cmath>

#include "vision/colour_model.h"

namespace st::test {

struct HsvF {
    double h = 0, s = 0, v = 0;  // h in [0, 256), s, v in [0, 255]
};

inline HsvF hsvFloat(Rgb c) {
    const double r = c.r, g = c.g, b = c.b;
    const double v = std::max({r, g, b}), m = std::min({r, g, b}), diff = v - m;
    HsvF o;
    o.v = v;
    o.s = v > 0 ? 255.0 * diff / v : 0;
    if (diff == 0) return o;
    double h;
    if (v == r)
        h = (g - b) / diff;
    else if (v == g)
        h = 2 + (b - r) / diff;
    else
        h = 4 + (r - g) / diff;
    h *= 256.0 / 6.0;
    if (h < 0) h += 256;
    if (h >= 256) h -= 256;
    o.h = h;
    return o;
}

// Circular distance on the hue circle (a, b in [-256, 512)).
inline double hueDistance(double a, double b) {
    double d = std::fabs(a - b);
    while (d > 256) d -= 256;
    return d > 128 ? 256 - d : d;
}

struct Decision {
    bool member = false;
    bool nearThreshold = false;  // within 1 LSB of a threshold: either answer is accepted
};

inline Decision decide(const HueWindow& m, Rgb c) {
    const HsvF x = hsvFloat(c);
    const double t1 = m.hueLo - 0.5, t2 = m.hueHi + 0.5;
    const int width = ((m.hueHi - m.hueLo) & 255) + 1;
    const bool chromatic = x.v > std::min({c.r, c.g, c.b});
    double along = x.h - t1;  // position along the arc from its start, in [0, 256)
    while (along < 0) along += 256;
    while (along >= 256) along -= 256;
    Decision d;
    const bool hue = width == 256 || along <= width;
    d.member = chromatic && hue && x.s >= std::max<int>(1, m.satMin) && x.v >= m.valMin &&
               x.v <= m.valMax;
    d.nearThreshold = chromatic && ((width < 256 && (hueDistance(x.h, t1) < 1 ||
                                                     hueDistance(x.h, t2) < 1)) ||
                                    std::fabs(x.s - std::max<int>(1, m.satMin)) < 1);
    return d;
}

inline Decision decide(const HueSatRadius& m, Rgb c) {
    const HsvF x = hsvFloat(c);
    const double dh = std::remainder(x.h - m.hue, 256.0), ds = x.s - m.sat;
    const double dist = std::hypot(dh, ds);
    Decision d;
    d.member = dist <= m.radius && x.v >= m.valMin && x.v <= m.valMax;
    d.nearThreshold = std::fabs(dist - m.radius) < 1;
    return d;
}

inline Decision decide(const RgbBox& m, Rgb c) {
    Decision d;
    d.member = c.r >= m.lo.r && c.r <= m.hi.r && c.g >= m.lo.g && c.g <= m.hi.g &&
               c.b >= m.lo.b && c.b <= m.hi.b;
    return d;
}

inline Decision decide(const RgbDistance& m, Rgb c) {
    const double dist = std::sqrt(double((c.r - m.centre.r) * (c.r - m.centre.r) +
                                         (c.g - m.centre.g) * (c.g - m.centre.g) +
                                         (c.b - m.centre.b) * (c.b - m.centre.b)));
    Decision d;
    d.member = dist <= m.radius;
    return d;
}

inline Decision decide(const ColourModel& m, Rgb c) {
    return std::visit([&](const auto& x) { return decide(x, c); }, m);
}

}  // namespace st::test
