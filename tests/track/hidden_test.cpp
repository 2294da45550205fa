// Targets hidden by something not of their colour (a leg over a foot, a board) and
// behind others of it: where the tracker keeps them. Each rule is run with and without
// it on hand-drawn frames; without it the case goes wrong by the stated amount.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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


// A target (a foot) that comes to a stop at (100, 120), is then wholly hidden by a board
// while another of its colour passes in front of the board just below it, at 4 px a
// frame. The passer's blob is where the hidden one is looked for. `piece`: the board
// leaves a strip of the hidden one's left side in view, apart from the passer.
struct BoardPass {
    double worst = 0;       // the hidden target's largest error while hidden
    double passerWorst = 0;  // the passer's largest error
    int stacked = 0;        // frames it was reported at the passer's position
};
template <class Rule>
BoardPass passBelowABoard(Rule rule, bool piece, double passY, double speedBefore = 0) {
    TrackerConfig c = discConfig(240, 200, 2);
    rule(c);
    Tracker tracker(c);
    // Moving right at `speedBefore` until it stops at 100 in frame 11, four frames before
    // the board comes up (frame 15).
    auto hiddenX = [&](int f) { return 100.0 - speedBefore * std::max(0, 11 - f); };
    auto passerX = [](int f) { return 180.0 - 4.0 * f; };
    tracker.initialiseAt(0, {hiddenX(0), 120});
    tracker.initialiseAt(1, {passerX(0), passY});
    Image image(240, 200, PixelFormat::kRgb24);
    BoardPass out;
    for (int f = 0; f < 36; ++f) {
        const Disc hidden{hiddenX(f), 120, 12}, passer{passerX(f), passY, 12};
        // Up while the passer is within 22 px of the hidden one's centre.
        const bool board = std::abs(passer.x - hidden.x) <= 22;
        std::vector<Layer> layers{disc(hidden)};
        if (board) layers.push_back(prop({piece ? 94 : 86, 104, 114, 136}));
        layers.push_back(disc(passer));
        draw(image, layers);
        const auto obs = tracker.update(image.view());
        out.passerWorst = std::max(out.passerWorst, std::hypot(obs[1].position.x - passer.x, obs[1].position.y - passer.y));
        if (!board) continue;
        out.worst = std::max(out.worst, std::hypot(obs[0].position.x - hidden.x, obs[0].position.y - hidden.y));
        out.stacked += std::hypot(obs[0].position.x - obs[1].position.x, obs[0].position.y - obs[1].position.y) < 2;
    }
    return out;
}

TrackerConfig& all(TrackerConfig& c) { return c; }

void print(const char* what, const BoardPass& p) {
    std::printf("%s: hidden one %.2f px off at worst, %d frames on the passer; passer %.2f px off at worst\n", what,
                p.worst, p.stacked, p.passerWorst);
}

TEST(BoardPass, StandingTargetIsNotStackedOnAPasserBelowIt) {
    // The passer's centre comes 11 px below the hidden one's. Without the rule the hidden
    // one's outline, searched a few pixels about where it stands, reaches the passer's
    // edges: it is stacked on the passer and carried off with it.
    const BoardPass with = passBelowABoard(all, false, 131);
    print("with", with);
    const BoardPass without = passBelowABoard([](TrackerConfig& c) { c.stackWithinReach = false; }, false, 131);
    print("without", without);
    EXPECT_EQ(with.stacked, 0);
    EXPECT_LT(with.worst, 1.5);     // 1.0 measured
    EXPECT_GT(without.stacked, 4);  // 9 measured
    EXPECT_GT(without.worst, 8.0);  // 22.0 measured
}

TEST(BoardPass, StandingTargetIsNotDraggedIntoThePassersBox) {
    // Hidden with the passer's blob, 9 px left of its box: moved onto the box it comes
    // onto the passer's edges, is stacked there and carried off.
    const BoardPass without = passBelowABoard([](TrackerConfig& c) { c.keepWithinMotion = false; }, false, 131);
    print("without", without);
    EXPECT_GT(without.worst, 8.0);  // 22.8 measured (1.0 with the rule, above)
}

TEST(BoardPass, OfTwoOutlinesExplainingOneBlobTheOneThatCouldHaveGotThereTakesIt) {
    // Both outlines (one size) explain the passer's blob alike; the hidden one, listed
    // first and standing 11 px off, takes it without the rule: the passer is then
    // "hidden" and stacked on it.
    const BoardPass without = passBelowABoard([](TrackerConfig& c) { c.reachableOnTie = false; }, false, 131);
    print("without", without);
    EXPECT_GT(without.stacked, 4);  // 8 measured
    EXPECT_GT(without.worst, 8.0);  // 22.0 measured
}

TEST(BoardPass, TargetThatStoppedStaysWhereItStopped) {
    // Moving at 2 px a frame, it stops four frames before the board hides it: the
    // quadratic through the stop turns back and runs 35 px off in the twelve frames
    // hidden.
    const BoardPass with = passBelowABoard(all, false, 131, 2.0);
    print("with", with);
    const BoardPass without = passBelowABoard([](TrackerConfig& c) { c.stopStays = false; }, false, 131, 2.0);
    print("without", without);
    EXPECT_LT(with.worst, 1.5);     // 1.1 measured
    EXPECT_GT(without.worst, 8.0);  // 34.9 measured
}

TEST(BoardPass, HiddenTargetIsPlacedByItsPieceApartFromTheMerge) {
    // The board leaves the hidden one's left strip in view, a blob of its own too small to
    // be taken for it; it is looked for in the passer's blob, 16 px below. On the path
    // through its stop (the stop rule off, so that the path is wrong) it runs 20 px off;
    // its outline on the strip places it.
    auto noStop = [](TrackerConfig& c) { c.stopStays = false; };
    const BoardPass with = passBelowABoard(noStop, true, 136, 2.0);
    print("with", with);
    const BoardPass without = passBelowABoard([&](TrackerConfig& c) { noStop(c); c.pieceBeside = false; }, true, 136, 2.0);
    print("without", without);
    EXPECT_LT(with.worst, 3.0);     // 2.2 measured
    EXPECT_GT(without.worst, 5.0);  // 20.4 measured
    EXPECT_LT(with.passerWorst, 1.0);
}


struct Recede {
    double worstFront = 0;  // the front one, every frame
    double worstApart = 0;  // the small one once its blob is apart again (frame 34 on)
};
Recede recedeOverASmallerOne(double outlineUpdateSupport) {
    TrackerConfig c = discConfig(320, 240, 2);
    c.outlineUpdateSupport = outlineUpdateSupport;
    Tracker tracker(c);
    // The front disc moves right at 2 px a frame and shrinks from r 18 to 16.4 in frames
    // 12-28 (receding, as a hand moving away at 0.33 m/s from 2 m at 30 fps); a small one (r 7)
    // overtakes it from behind at 4 px a frame, wholly hidden in frames 15-25.
    auto front = [](int f) { return Disc{80 + 2.0 * f, 120, 18 - 0.1 * std::clamp(f - 12, 0, 16)}; };
    auto small = [](int f) { return Disc{40 + 4.0 * f, 121, 7}; };
    tracker.initialiseAt(0, {front(0).x, front(0).y});
    tracker.initialiseAt(1, {small(0).x, small(0).y});
    Image image(320, 240, PixelFormat::kRgb24);
    Recede out;
    for (int f = 0; f < 60; ++f) {
        testing::drawDiscs(image, {small(f), front(f)});
        const auto obs = tracker.update(image.view());
        out.worstFront = std::max(out.worstFront, std::hypot(obs[0].position.x - front(f).x, obs[0].position.y - front(f).y));
        if (f >= 34)
            out.worstApart = std::max(out.worstApart, std::hypot(obs[1].position.x - small(f).x, obs[1].position.y - small(f).y));
    }
    return out;
}

TEST(OutlineUpdate, FrontTargetRecedingOverASmallerOneLetsItGo) {
    // With the small one hidden behind it, the front one matched all but a little of its
    // outline takes the edges that outline explains as its outline. Without, its outline
    // of frame 12 leaves the shrunk rim's edges unexplained; the small one, coming out, is
    // found on them and stays on the front one as "tracked", its own blob never looked at
    // (78 px off at the end). With it, the small one is lost while hidden 12 frames and
    // re-acquired once apart.
    const Recede with = recedeOverASmallerOne(0.95), without = recedeOverASmallerOne(2.0);
    std::printf("front worst %.2f / %.2f px, small one apart worst %.2f / %.2f px (with / without)\n", with.worstFront,
                without.worstFront, with.worstApart, without.worstApart);
    EXPECT_LT(with.worstFront, 1.5);  // 1.1 measured
    EXPECT_LT(with.worstApart, 1.0);
    EXPECT_GT(without.worstApart, 20.0);
}

}  // namespace
}  // namespace st::track
