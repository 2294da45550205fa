#pragma once
// Hand-drawn test frames for the tracker's unit tests: same-coloured discs and props
// on a grey background, drawn back to front (a later one hides an earlier one), no
// renderer.

#include <cmath>
#include <vector>

#include "core/image.h"
#include "track/tracker.h"

namespace st::track::testing {

struct Disc {
    double x = 0, y = 0, r = 10;
};

inline constexpr Rgb kDiscColour{210, 120, 80};

inline constexpr Rgb kBackgroundColour{110, 110, 110};

// A rectangle the colour of the background: to the class mask that is what a prop of
// another colour (a leg over a foot, a board) is, so it hides what it covers.
struct Prop {
    int x0, y0, x1, y1;  // inclusive
};

struct Layer {
    bool isDisc = true;
    Disc disc;
    Prop prop{};
};

inline Layer disc(Disc d) { return {true, d, {}}; }
inline Layer prop(Prop p) { return {false, {}, p}; }

inline void draw(Image& image, const std::vector<Layer>& layers) {
    for (int y = 0; y < image.height(); ++y) {
        uint8_t* row = image.mutableRow(y);
        for (int x = 0; x < image.width(); ++x) {
            Rgb c = kBackgroundColour;
            for (const Layer& l : layers) {
                if (l.isDisc) {
                    const Disc& d = l.disc;
                    if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) <= d.r * d.r) c = kDiscColour;
                } else if (x >= l.prop.x0 && x <= l.prop.x1 && y >= l.prop.y0 && y <= l.prop.y1) {
                    c = kBackgroundColour;
                }
            }
            row[3 * x] = c.r;
            row[3 * x + 1] = c.g;
            row[3 * x + 2] = c.b;
        }
    }
}

inline void drawDiscs(Image& image, const std::vector<Disc>& discs) {
    std::vector<Layer> layers;
    for (const Disc& d : discs) layers.push_back(disc(d));
    draw(image, layers);
}

// One colour class matching the discs; `targets` targets of it.
inline TrackerConfig discConfig(int width, int height, int targets) {
    TrackerConfig c;
    c.width = width;
    c.height = height;
    c.segmenter.maxWidth = width;
    c.segmenter.maxHeight = height;
    ColourClass cls;
    cls.model = RgbDistance{kDiscColour, 30};
    cls.filter.minArea = 4;
    c.segmenter.classes.push_back(cls);
    c.segmenter.refineCentroids = false;  // binary discs: the mask centroid is exact
    for (int i = 0; i < targets; ++i) {
        TargetSpec s;
        s.name = "disc" + std::to_string(i);
        c.targets.push_back(s);
    }
    return c;
}

}  // namespace st::track::testing
