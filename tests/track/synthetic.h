#pragma once
// Hand-drawn test frames for the tracker's unit tests: same-coloured discs on a grey
// background, drawn back to front (a later disc hides an earlier one), no renderer.

#include <cmath>
#include <vector>

#include "core/image.h"
#include "track/tracker.h"

namespace st::track::testing {

struct Disc {
    double x = 0, y = 0, r = 10;
};

inline constexpr Rgb kDiscColour{210, 120, 80};

inline void drawDiscs(Image& image, const std::vector<Disc>& discs) {
    for (int y = 0; y < image.height(); ++y) {
        uint8_t* row = image.mutableRow(y);
        for (int x = 0; x < image.width(); ++x) {
            row[3 * x] = row[3 * x + 1] = row[3 * x + 2] = 110;
            for (const Disc& d : discs)
                if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) <= d.r * d.r) {
                    row[3 * x] = kDiscColour.r;
                    row[3 * x + 1] = kDiscColour.g;
                    row[3 * x + 2] = kDiscColour.b;
                }
        }
    }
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
