#include "vision/teach.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "vision/classifier.h"
#include "vision/hsv.h"
#include "vision/pixel_colour.h"

// Teaching runs once per click at set-up, so it uses floating point and vectors freely.
namespace st {
namespace {

struct Stats {
    double mean = 0, sd = 0;
};

Stats stats(std::span<const double> v) {
    Stats s;
    if (v.empty()) return s;
    for (double x : v) s.mean += x;
    s.mean /= double(v.size());
    for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(s.sd / double(v.size()));
    return s;
}

uint8_t clampByte(double v) { return uint8_t(std::clamp(std::lround(v), 0L, 255L)); }

struct SampleStats {
    Rgb mean;
    Stats channel[3];
    double hue = 0, hueSd = 0;  // circular, HSV_FULL units
    Stats sat, val;
};

SampleStats sampleStats(std::span<const Rgb> samples) {
    SampleStats s;
    std::vector<double> c[3], sat, val, hues;
    double sx = 0, sy = 0;
    for (Rgb p : samples) {
        c[0].push_back(p.r), c[1].push_back(p.g), c[2].push_back(p.b);
        const Hsv h = toHsv(p);
        sat.push_back(h.s), val.push_back(h.v);
        if (h.s > 0) {
            hues.push_back(h.h);
            const double a = h.h * 2 * std::numbers::pi / 256;
            sx += std::cos(a), sy += std::sin(a);
        }
    }
    for (int i = 0; i < 3; ++i) s.channel[i] = stats(c[i]);
    s.mean = Rgb{clampByte(s.channel[0].mean), clampByte(s.channel[1].mean),
                 clampByte(s.channel[2].mean)};
    s.sat = stats(sat), s.val = stats(val);
    if (!hues.empty()) {
        double a = std::atan2(sy, sx) * 256 / (2 * std::numbers::pi);
        if (a < 0) a += 256;
        s.hue = a;
        double var = 0;
        for (double h : hues) {
            const double d = std::remainder(h - a, 256.0);
            var += d * d;
        }
        s.hueSd = std::sqrt(var / double(hues.size()));
    }
    return s;
}

// Hue offsets of the samples from `centre` that pass the window's saturation and value
// tests (only those can be accepted or rejected by hue).
std::vector<int> hueOffsets(std::span<const Rgb> samples, double centre, const HueWindow& m) {
    std::vector<int> out;
    const int c = int(std::lround(centre)) & 255;
    for (Rgb p : samples) {
        const Hsv h = toHsv(p);
        if (h.s == 0 || 255 * (h.v - std::min({p.r, p.g, p.b})) < m.satMin * h.v) continue;
        if (h.v < m.valMin || h.v > m.valMax) continue;
        out.push_back(hueDifference(h.h, c));
    }
    return out;
}

double percentile(std::vector<int> v, double p) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[size_t(std::clamp(p * double(v.size() - 1), 0.0, double(v.size() - 1)))];
}

// Limits from the spread (mean +- spread * sd + margin), then each end of the arc pulled
// in to halfway between the target's own extreme (2nd / 98th percentile) and the
// nearest background hue inside the window on that side, so that neighbouring colours
// (red and orange, say) split between them instead of overlapping.
HueWindow hueWindow(const SampleStats& s, std::span<const Rgb> target, std::span<const Rgb> background,
                    const TeachOptions& o, bool limitValue) {
    const double half = std::min(127.0, o.spread * s.hueSd + o.hueMargin);
    HueWindow m;
    m.satMin = std::max<uint8_t>(1, clampByte(s.sat.mean - o.spread * s.sat.sd - o.satMargin));
    if (limitValue) {
        m.valMin = clampByte(s.val.mean - o.spread * s.val.sd - o.valMargin);
        m.valMax = clampByte(s.val.mean + o.spread * s.val.sd + o.valMargin);
    }
    double lo = -half, hi = half;
    const std::vector<int> own = hueOffsets(target, s.hue, m);
    const double ownLo = percentile(own, 0.02), ownHi = percentile(own, 0.98);
    for (int e : hueOffsets(background, s.hue, m)) {
        if (e > ownHi && e <= hi) hi = std::floor((ownHi + e) / 2.0);
        if (e < ownLo && e >= lo) lo = std::ceil((ownLo + e) / 2.0);
    }
    const int c = int(std::lround(s.hue));
    m.hueLo = uint8_t((c + int(lo)) & 255);
    m.hueHi = uint8_t((c + int(hi)) & 255);
    return m;
}

HueSatRadius hueSatRadius(const SampleStats& s, const TeachOptions& o) {
    HueSatRadius m;
    m.hue = uint8_t(std::lround(s.hue) & 255);
    m.sat = clampByte(s.sat.mean);
    m.radius = clampByte(o.spread * std::hypot(s.hueSd, s.sat.sd) + o.hueMargin + o.satMargin / 2);
    return m;
}

RgbBox rgbBox(const SampleStats& s, const TeachOptions& o) {
    RgbBox m;
    uint8_t lo[3], hi[3];
    for (int i = 0; i < 3; ++i) {
        const double w = o.spread * s.channel[i].sd + o.rgbMargin;
        lo[i] = clampByte(s.channel[i].mean - w);
        hi[i] = clampByte(s.channel[i].mean + w);
    }
    m.lo = Rgb{lo[0], lo[1], lo[2]};
    m.hi = Rgb{hi[0], hi[1], hi[2]};
    return m;
}

TeachResult evaluate(const ColourModel& model, const SampleStats& s, std::span<const Rgb> target,
                     std::span<const Rgb> background, const TeachOptions& o) {
    const ColourModel models[1] = {model};
    const Classifier c(models);
    TeachResult r{model, s.mean, 0, 0, true};
    for (Rgb p : target) r.targetSamples += c.classBits(p) & 1;
    for (Rgb p : background) r.backgroundAccepted += c.classBits(p) & 1;
    r.separates = r.backgroundAccepted <= o.maxBackgroundAccepted * double(background.size());
    return r;
}

}  // namespace

std::vector<Rgb> samplesAround(const ImageView& image, int x, int y, int radius) {
    std::vector<Rgb> out;
    for (int yy = std::max(0, y - radius); yy <= std::min(image.height - 1, y + radius); ++yy)
        for (int xx = std::max(0, x - radius); xx <= std::min(image.width - 1, x + radius); ++xx)
            if (hasColour(image, xx, yy)) out.push_back(pixelColour(image, xx, yy));
    return out;
}

int clickRadius(const ImageView& image, int x, int y, const TeachOptions& o) {
    if (o.clickRadius > 0) return o.clickRadius;
    int r = 2;
    for (; r < o.maxClickRadius; ++r) {
        const std::vector<Rgb> inner = samplesAround(image, x, y, r);
        double m[3] = {0, 0, 0};
        for (Rgb p : inner) m[0] += p.r, m[1] += p.g, m[2] += p.b;
        for (double& v : m) v /= double(std::max<size_t>(1, inner.size()));
        int ring = 0, similar = 0;
        for (int yy = y - r - 1; yy <= y + r + 1; ++yy)
            for (int xx = x - r - 1; xx <= x + r + 1; ++xx) {
                if (std::max(std::abs(xx - x), std::abs(yy - y)) != r + 1) continue;
                if (xx < 0 || yy < 0 || xx >= image.width || yy >= image.height || !hasColour(image, xx, yy))
                    continue;
                const Rgb p = pixelColour(image, xx, yy);
                ++ring;
                similar += std::hypot(std::hypot(p.r - m[0], p.g - m[1]), p.b - m[2]) < 60;
            }
        if (ring == 0 || similar < 0.8 * ring) break;
    }
    return r;
}

TeachResult teachFromSamples(std::span<const Rgb> target, std::span<const Rgb> background,
                             const TeachOptions& o) {
    const SampleStats s = sampleStats(target);
    auto eval = [&](const ColourModel& m) { return evaluate(m, s, target, background, o); };
    switch (o.choice) {
        case ModelChoice::kHueWindow: return eval(hueWindow(s, target, background, o, false));
        case ModelChoice::kHueSatRadius: return eval(hueSatRadius(s, o));
        case ModelChoice::kRgbBox: return eval(rgbBox(s, o));
        case ModelChoice::kAuto: break;
    }
    // Preference: hue alone (robust to illumination), hue with value limits, RGB box.
    // A target without a usable hue goes straight to RGB.
    std::vector<TeachResult> tried;
    if (s.sat.mean >= o.minSatForHue) {
        tried.push_back(eval(hueWindow(s, target, background, o, false)));
        if (tried.back().separates) return tried.back();
        tried.push_back(eval(hueWindow(s, target, background, o, true)));
        if (tried.back().separates) return tried.back();
    }
    tried.push_back(eval(rgbBox(s, o)));
    if (tried.back().separates) return tried.back();
    // Nothing separates: the one accepting the least background, then the most target.
    return *std::min_element(tried.begin(), tried.end(), [](const auto& a, const auto& b) {
        return a.backgroundAccepted != b.backgroundAccepted
                   ? a.backgroundAccepted < b.backgroundAccepted
                   : a.targetSamples > b.targetSamples;
    });
}

TeachResult teachFromClick(const ImageView& image, int x, int y, std::span<const Rgb> background,
                           const TeachOptions& o) {
    const std::vector<Rgb> target = samplesAround(image, x, y, clickRadius(image, x, y, o));
    return teachFromSamples(target, background, o);
}

std::vector<ClickTeaching> teachFromClicksWithSamples(const ImageView& image,
                                                      std::span<const std::pair<int, int>> clicks,
                                                      std::span<const Rgb> scene, const TeachOptions& o,
                                                      std::span<const std::string> names) {
    std::vector<ClickTeaching> out(clicks.size());
    for (size_t i = 0; i < clicks.size(); ++i) {
        const auto [x, y] = clicks[i];
        // A click off the image has no samples: a model taught from none matches nothing.
        if (x < 0 || y < 0 || x >= image.width || y >= image.height)
            throw std::invalid_argument((i < names.size() ? names[i] : std::string("teach")) + ": click (" +
                                        std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                                        std::to_string(image.width) + "x" + std::to_string(image.height) +
                                        " image");
        out[i].samples = samplesAround(image, x, y, clickRadius(image, x, y, o));
    }
    for (size_t i = 0; i < clicks.size(); ++i) {
        ClickTeaching& c = out[i];
        c.background.assign(scene.begin(), scene.end());
        for (size_t j = 0; j < clicks.size(); ++j)
            if (j != i) c.background.insert(c.background.end(), out[j].samples.begin(), out[j].samples.end());
        c.taught = teachFromSamples(c.samples, c.background, o);
    }
    return out;
}

std::vector<TeachResult> teachFromClicks(const ImageView& image,
                                         std::span<const std::pair<int, int>> clicks,
                                         std::span<const Rgb> scene, const TeachOptions& o) {
    std::vector<TeachResult> out;
    for (const ClickTeaching& c : teachFromClicksWithSamples(image, clicks, scene, o))
        out.push_back(c.taught);
    return out;
}

}  // namespace st
