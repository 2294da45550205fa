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
using testing::disc;
using testing::discConfig;
using testing::draw;
using testing::Layer;
using testing::prop;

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
