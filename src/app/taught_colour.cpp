#include "app/taught_colour.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace st {
namespace {

// Degrees and 0..1 in the file, OpenCV's HSV_FULL scale (hue 0..255) in the classifier.
// The file's numbers are each bin's middle, so truncation maps them back to the bin.
double hueDegrees(int bin) { return (bin + 0.5) * 360.0 / 256.0; }
double unitOf(int level) { return level >= 255 ? 1.0 : (level + 0.5) / 255.0; }

int rgbDistance2(const Rgb& a, const Rgb& b) {
    const int dr = a.r - b.r, dg = a.g - b.g, db = a.b - b.b;
    return dr * dr + dg * dg + db * db;
}

}  // namespace

ColourModel colourModelOf(const ColourTeach& c) {
    if (c.kind == ColourTeach::Kind::kHsi) {
        HueWindow w;
        w.hueLo = uint8_t(int(c.hue[0] * 256.0 / 360.0) & 255);
        w.hueHi = uint8_t(int(c.hue[1] * 256.0 / 360.0) & 255);
        w.satMin = uint8_t(std::max(1.0, c.saturation[0] * 255.0));
        w.valMin = uint8_t(c.intensity[0] * 255.0);
        w.valMax = uint8_t(c.intensity[1] * 255.0);
        return w;
    }
    RgbDistance d;
    d.centre = Rgb{uint8_t(c.rgb[0]), uint8_t(c.rgb[1]), uint8_t(c.rgb[2])};
    d.radius = uint16_t(c.tolerance);
    return d;
}

ColourTeach colourTeachOf(const TeachResult& taught, std::span<const Rgb> target,
                          std::span<const Rgb> background) {
    ColourTeach c;
    if (const auto* w = std::get_if<HueWindow>(&taught.model)) {
        c.kind = ColourTeach::Kind::kHsi;
        c.hue = {hueDegrees(w->hueLo), hueDegrees(w->hueHi)};
        c.saturation = {unitOf(w->satMin), 1.0};
        c.intensity = {w->valMin == 0 ? 0.0 : unitOf(w->valMin), unitOf(w->valMax)};
        return c;
    }
    // The configuration has no box or (H, S) radius: an RGB sphere around the mean,
    // large enough for 95 % of the target's samples (the rest are its edge pixels,
    // mixed with the background) plus a margin, and smaller than the nearest
    // background sample when that still keeps half of the target.
    c.kind = ColourTeach::Kind::kRgb;
    c.rgb = {taught.mean.r, taught.mean.g, taught.mean.b};
    std::vector<double> d;
    for (const Rgb& s : target) d.push_back(std::sqrt(double(rgbDistance2(s, taught.mean))));
    std::sort(d.begin(), d.end());
    double radius = d.empty() ? 24.0 : d[std::min(d.size() - 1, size_t(double(d.size()) * 0.95))] * 1.25 + 8.0;
    double nearestBackground = 1e9;
    for (const Rgb& s : background)
        nearestBackground = std::min(nearestBackground, std::sqrt(double(rgbDistance2(s, taught.mean))));
    const double median = d.empty() ? 0.0 : d[d.size() / 2];
    if (nearestBackground - 1.0 < radius && nearestBackground - 1.0 > median)
        radius = nearestBackground - 1.0;
    c.tolerance = std::clamp(int(std::lround(radius)), 1, 255);
    return c;
}

std::string tomlOf(const ColourTeach& c) {
    char line[160];
    switch (c.kind) {
        case ColourTeach::Kind::kHsi:
            std::snprintf(line, sizeof line,
                          "hsi = { hue = [%.4f, %.4f], saturation = [%.4f, %.4f], intensity = [%.4f, %.4f] }\n",
                          c.hue[0], c.hue[1], c.saturation[0], c.saturation[1], c.intensity[0], c.intensity[1]);
            return line;
        case ColourTeach::Kind::kClick:
            std::snprintf(line, sizeof line, "click = [%d, %d]\ntolerance = %d\n", c.click[0], c.click[1],
                          c.tolerance);
            return line;
        case ColourTeach::Kind::kRgb: break;
    }
    std::snprintf(line, sizeof line, "rgb = [%d, %d, %d]\ntolerance = %d\n", c.rgb[0], c.rgb[1], c.rgb[2],
                  c.tolerance);
    return line;
}

}  // namespace st
