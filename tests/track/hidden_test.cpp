// Targets hidden by something not of their colour (a leg over a foot, a board) and
// behind others of it: where the tracker keeps them. Each rule is run with and without
// it on hand-drawn frames; without it the case goes wrong by the stated amount.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic.h"
#include "track/tracker.h"

namespace st::track {
namespace {

using testing::Disc;
using testing::discConfig;
using testing::kDiscColour;

// Background grey, then each layer in order: discs of the target colour or grey props
// (rectangles the colour of the background, as a leg of another colour would be to
// the class mask).
struct Prop {
    int x0, y0, x1, y1;  // inclusive
};
struct Layer {
    bool isDisc = true;
    Disc disc;
    Prop prop{};
};

void draw(Image& image, const std::vector<Layer>& layers) {
    for (int y = 0; y < image.height(); ++y) {
        uint8_t* row = image.mutableRow(y);
        for (int x = 0; x < image.width(); ++x) {
            Rgb c{110, 110, 110};
            for (const Layer& l : layers) {
                if (l.isDisc) {
                    const Disc& d = l.disc;
                    if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) <= d.r * d.r) c = kDiscColour;
                } else if (x >= l.prop.x0 && x <= l.prop.x1 && y >= l.prop.y0 && y <= l.prop.y1) {
                    c = {110, 110, 110};
                }
            }
            row[3 * x] = c.r;
            row[3 * x + 1] = c.g;
            row[3 * x + 2] = c.b;
        }
    }
}

Layer disc(Disc d) { return {true, d, {}}; }
Layer prop(Prop p) { return {false, {}, p}; }

TEST(UnseenPath, TargetHiddenByAPropIsCarriedOnItsOwnPath) {
    // A target rising, braking and coming back down (a foot lifted and put down) is behind
    // a prop for the five frames of its turn. On the quadratic of its own measurements it
    // is carried through the turn; on the fading k-frame prediction it runs on upwards.
    auto y = [](int f) { return 150.0 - 5.0 * f + 0.25 * f * f; };  // turns at f = 10
    double worst[2] = {0, 0};
    for (bool rule : {true, false}) {
        TrackerConfig c = discConfig(240, 200, 1);
        c.unseenPath = rule;
        Tracker tracker(c);
        tracker.initialiseAt(0, {100, y(0)});
        Image image(240, 200, PixelFormat::kRgb24);
        for (int f = 0; f < 20; ++f) {
            const Disc d{100, y(f), 12};
            const bool hidden = f >= 8 && f < 13;
            std::vector<Layer> layers{disc(d)};
            if (hidden) layers.push_back(prop({70, 80, 130, 140}));
            draw(image, layers);
            const auto obs = tracker.update(image.view());
            if (hidden) {
                EXPECT_EQ(obs[0].state, TargetState::kPredicted) << f;
                worst[rule ? 0 : 1] = std::max(worst[rule ? 0 : 1], std::hypot(obs[0].position.x - d.x,
                                                                                obs[0].position.y - d.y));
            }
        }
    }
    EXPECT_LT(worst[0], 1.0);  // 0.10 measured
    EXPECT_GT(worst[1], 3.0);  // 5.4 measured
}

}  // namespace
}  // namespace st::track
