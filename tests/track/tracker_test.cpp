// The tracker end to end on hand-drawn frames: merges, splits, cross / oppose, fast
// motion with reversals, loss and re-acquisition, initialisation. Each rule's test has
// the configuration without it beside it and shows what goes wrong there.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "synthetic.h"
#include "track/tracker.h"

namespace st::track {
namespace {

using testing::Disc;
using testing::discConfig;
using testing::drawDiscs;

struct Outcome {
    std::vector<double> maxError;  // per target, over frames where it is observable
    int swaps = 0;                 // frames where a target is nearer the other's truth
    double overlapError = 0;       // of the target behind, while they overlap
};

TEST(MergeDetection, TargetPassingASameColouredDistractorStaysOnTarget) {
    // The target (r 12) passes in front of a same-coloured ball: one blob, up to twice
    // the area. Detected as a merge (area or extent jump), the target is found by its
    // outline; without merge detection the blob's centroid is taken, pulled towards
    // the distractor by up to half their distance.
    for (bool rule : {true, false}) {
        TrackerConfig c = discConfig(320, 240, 1);
        if (!rule) c.mergeAreaRatio = 1e9;
        Tracker tracker(c);
        tracker.initialiseAt(0, {40, 60});
        Image image(320, 240, PixelFormat::kRgb24);
        double worst = 0;
        int off = 0;
        for (int f = 0; f < 40; ++f) {
            const Disc target{40.0 + 3 * f, 60, 12}, distractor{100, 62, 12};
            drawDiscs(image, {distractor, target});  // target drawn last: in front
            const Observation o = tracker.update(image.view())[0];
            const double e = std::hypot(o.position.x - target.x, o.position.y - target.y);
            worst = std::max(worst, e);
            off += e > 1.5;
        }
        if (rule) {
            // Only where the two nearly coincide (centres < 4 px apart, the outlines
            // within the matching's truncation) does the estimate drift, and boundedly.
            EXPECT_LT(worst, 3.5);
            EXPECT_LE(off, 4);
        } else {
            EXPECT_GT(worst, 5.0);
            EXPECT_GE(off, 10);
        }
    }
}

TEST(MergeDetection, TargetNearingTheCameraIsMeasuredAloneWhileItGrows) {
    // A ball flying at the camera: its radius grows 7 % a frame (15 % in area), from 6
    // to 26 px, while it drifts sideways. Measured alone (its blob centroid) throughout;
    // without the scaled-shape rule the growth reads as a merge within a few frames and
    // the target is "found" by its outline inside itself, merged and off.
    for (bool rule : {true, false}) {
        TrackerConfig c = discConfig(320, 240, 1);
        c.scaledShapeRule = rule;
        Tracker tracker(c);
        auto disc = [](int f) { return Disc{100 + 2.0 * f, 120 - 0.5 * f, 6 * std::pow(1.07, f)}; };
        tracker.initialiseAt(0, {disc(0).x, disc(0).y});
        Image image(320, 240, PixelFormat::kRgb24);
        int merged = 0;
        double worst = 0;
        for (int f = 0; f < 22; ++f) {
            drawDiscs(image, {disc(f)});
            const Observation o = tracker.update(image.view())[0];
            merged += o.merged || o.state != TargetState::kTracked;
            worst = std::max(worst, std::hypot(o.position.x - disc(f).x, o.position.y - disc(f).y));
        }
        if (rule) {
            EXPECT_EQ(merged, 0);
            EXPECT_LT(worst, 0.5);
        } else {
            EXPECT_GE(merged, 10);
        }
    }
}

// Same-hue spheres, Lambert-shaded (light from the upper left), drawn back to front.
void drawShadedSpheres(Image& image, const std::vector<Disc>& discs) {
    const double lx = -0.4, ly = -0.5, lz = std::sqrt(1 - lx * lx - ly * ly);
    for (int y = 0; y < image.height(); ++y) {
        uint8_t* row = image.mutableRow(y);
        for (int x = 0; x < image.width(); ++x) {
            row[3 * x] = row[3 * x + 1] = row[3 * x + 2] = 110;
            for (const Disc& d : discs) {
                const double nx = (x - d.x) / d.r, ny = (y - d.y) / d.r, q = nx * nx + ny * ny;
                if (q > 1) continue;
                const double shade = 0.35 + 0.65 * std::max(0.0, nx * lx + ny * ly + std::sqrt(1 - q) * lz);
                row[3 * x] = uint8_t(std::lround(220 * shade));
                row[3 * x + 1] = uint8_t(std::lround(130 * shade));
                row[3 * x + 2] = uint8_t(std::lround(90 * shade));
            }
        }
    }
}

TEST(Shading, HandStoppingInsideTheFaceIsFoundByItsShadedRim) {
    // A hand (r 8) in front of a face (r 20) of the same hue: it comes in fast, stops
    // inside the face's silhouette and goes back. There the class mask is the face's
    // disc alone; only the shading step along the hand's rim shows it. Without looking
    // for it there the hand rides on its prediction, which does not stop.
    for (bool rule : {true, false}) {
        TrackerConfig c = discConfig(320, 240, 2);
        c.segmenter.classes[0].model = HueWindow{4, 24, 100};
        c.shadingEdges = rule;
        Tracker tracker(c);
        const Disc face{120, 100, 20};
        auto hand = [](int f) {
            const double u = 1 - f / 16.0;
            return Disc{115 + 60 * u * u, 104, 8};
        };
        tracker.initialiseAt(0, {face.x, face.y});
        tracker.initialiseAt(1, {hand(0).x, hand(0).y});
        Image image(320, 240, PixelFormat::kRgb24);
        double worst = 0;
        for (int f = 0; f < 32; ++f) {
            drawShadedSpheres(image, {face, hand(f)});
            const auto obs = tracker.update(image.view());
            worst = std::max(worst, std::hypot(obs[1].position.x - hand(f).x, obs[1].position.y - hand(f).y));
            EXPECT_LT(std::hypot(obs[0].position.x - face.x, obs[0].position.y - face.y), 1.0) << f;
        }
        if (rule) {
            EXPECT_LT(worst, 2.5);  // 1.9 measured, where it turns
        } else {
            EXPECT_GT(worst, 8.0);  // lost inside the face
        }
    }
}

TEST(Split, TwoTargetsTaughtInsideOneBlobAreSplitAtQuarterPoints) {
    // Two targets clicked on two touching discs that form one blob: without outlines yet
    // the paper's 1/4 - 3/4 split places them; the blob centroid would put both in the
    // middle.
    TrackerConfig c = discConfig(320, 240, 2);
    Tracker tracker(c);
    tracker.initialiseAt(0, {52, 50});
    tracker.initialiseAt(1, {76, 50});
    Image image(320, 240, PixelFormat::kRgb24);
    drawDiscs(image, {{50, 50, 15}, {78, 50, 15}});  // overlapping by 2 px: one blob
    const auto obs = tracker.update(image.view());
    EXPECT_NEAR(obs[0].position.x, 50, 1.0);
    EXPECT_NEAR(obs[1].position.x, 78, 1.0);
    EXPECT_TRUE(obs[0].merged && obs[1].merged);
}

// Two equal discs meeting head on and stacking (the front one hides the other
// completely), then either passing through (cross) or turning back (oppose).
std::vector<Disc> encounter(int f, bool cross, bool hardBraking = false) {
    const double m = 15;  // frame where they meet
    double a;
    if (cross) {
        a = 40 + 4.0 * f;
    } else {
        const double u = (f - m) / m;  // decelerate into the meeting, accelerate back
        // Braking harder as they close in (a hand clapping): no quadratic follows it.
        a = hardBraking ? 100 - 60 * std::abs(u * u * u) : 100 - 60 * u * u;
    }
    const double b = 200 - a;
    return {{b, 60, 12}, {a, 60, 12}};  // drawn: B behind, A in front
}

struct EncounterRules {
    bool crossOppose = true, hiddenPath = true, hiddenInside = true, stopStays = true;
};

Outcome runEncounter(bool cross, EncounterRules rules, bool hardBraking = false) {
    TrackerConfig c = discConfig(200, 120, 2);
    c.crossOppose = rules.crossOppose;
    c.hiddenPath = rules.hiddenPath;
    c.hiddenInside = rules.hiddenInside;
    c.stopStays = rules.stopStays;
    Tracker tracker(c);
    const auto first = encounter(0, cross, hardBraking);
    tracker.initialiseAt(0, {first[1].x, first[1].y});  // target 0 = A
    tracker.initialiseAt(1, {first[0].x, first[0].y});  // target 1 = B
    // Draw B first then A (A in front), report in target order.
    Image image(200, 120, PixelFormat::kRgb24);
    Outcome out;
    out.maxError.assign(2, 0);
    for (int f = 0; f < 31; ++f) {
        const auto d = encounter(f, cross, hardBraking);
        drawDiscs(image, d);
        const auto obs = tracker.update(image.view());
        const Disc truth[2] = {d[1], d[0]};
        for (int i = 0; i < 2; ++i) {
            const double sep = std::abs(truth[0].x - truth[1].x);
            if (sep < 2 * truth[0].r) {
                // Not separate: identities not observable; the one behind (B) must still
                // be where it is.
                if (i == 1)
                    out.overlapError = std::max(out.overlapError, std::hypot(obs[1].position.x - truth[1].x,
                                                                             obs[1].position.y - truth[1].y));
                continue;
            }
            const double e = std::hypot(obs[size_t(i)].position.x - truth[i].x, obs[size_t(i)].position.y - truth[i].y);
            const double other = std::hypot(obs[size_t(i)].position.x - truth[1 - i].x,
                                            obs[size_t(i)].position.y - truth[1 - i].y);
            if (other < e) ++out.swaps;
            out.maxError[size_t(i)] = std::max(out.maxError[size_t(i)], e);
        }
    }
    return out;
}

TEST(CrossOrOppose, IdentitiesSurviveStackingBothWays) {
    // With the hidden one carried on its own path, and by the cross / oppose rule alone.
    for (bool path : {true, false})
        for (bool cross : {true, false}) {
            EncounterRules rules;
            rules.hiddenPath = path;
            const Outcome o = runEncounter(cross, rules);
            EXPECT_EQ(o.swaps, 0) << (cross ? "cross" : "oppose") << " path " << path;
            EXPECT_LT(o.maxError[0], 2.0) << (cross ? "cross" : "oppose") << " path " << path;
            EXPECT_LT(o.maxError[1], 2.0) << (cross ? "cross" : "oppose") << " path " << path;
        }
}

TEST(CrossOrOppose, WithoutTheRuleOneOfTheEncountersSwaps) {
    // (Without the hidden path too: carried on its own path, the hidden one comes out
    // where it went in either encounter.)
    EncounterRules none;
    none.crossOppose = none.hiddenPath = false;
    const int swaps = runEncounter(true, none).swaps + runEncounter(false, none).swaps;
    EXPECT_GT(swaps, 0);
}

TEST(HiddenPath, TargetBrakingBehindAnEqualOneStaysWithItUntilItShows) {
    // Braking ever harder into the meeting (a clap): the quadratic path of the one
    // behind runs on past the turn. Behind an equal target alone it can only be where
    // that one is; without that it rides its path out of the blob, 4.4 px off (where it
    // came to a stop going in, the stop rule holds it back), 12 px without the stop rule.
    EncounterRules rules;
    const Outcome with = runEncounter(false, rules, true);
    rules.hiddenInside = false;
    const Outcome without = runEncounter(false, rules, true);
    rules.stopStays = false;
    const Outcome withoutEither = runEncounter(false, rules, true);
    EXPECT_EQ(with.swaps, 0);
    EXPECT_LT(with.overlapError, 1.5);  // 1.14 measured
    EXPECT_GT(without.overlapError, 3.0);
    EXPECT_GT(withoutEither.overlapError, 8.0);
}

// Three discs of one colour at different depths (radii 17, 16, 14.5; the smallest
// furthest, drawn first) whose paths meet at one point: first they pass through it at
// a steady 3 px/frame (cross), then each brakes into it and turns back (oppose), as in
// the renderer's three_merge (Fig. 8d). The one at the back vanishes behind the other
// two and comes out as a sliver beside them.
struct ThreeMerge {
    int frames = 0, framesAllWithin = 0, swaps = 0;
    double worst = 0;
};

ThreeMerge runThreeMerge(const TrackerConfig& base) {
    const double radius[3] = {17, 16, 14.5};
    const Point2 dir[3] = {{1, 0}, {-0.6, 0.8}, {0.6, 0.8}};
    const double speed[3] = {5, 4, 3.5};  // px/frame: the nearest is the fastest
    auto along = [&](int i, int f) {
        const double v = speed[i];
        if (f <= 30) return v * (f - 15);
        if (f <= 40) return 15 * v;
        const double u = (f - 60) / 20.0;
        return 2 + (15 * v - 2) * u * u;
    };
    auto discsAt = [&](int f) {
        std::vector<Disc> d(3);
        for (int i = 0; i < 3; ++i)
            d[size_t(i)] = {160 + dir[i].x * along(i, f), 120 + dir[i].y * along(i, f), radius[i]};
        return d;  // a, b, c
    };
    TrackerConfig c = base;
    Tracker tracker(c);
    for (int i = 0; i < 3; ++i) tracker.initialiseAt(i, {discsAt(0)[size_t(i)].x, discsAt(0)[size_t(i)].y});
    Image image(320, 240, PixelFormat::kRgb24);
    ThreeMerge out;
    bool wrong[3] = {};
    for (int f = 0; f <= 80; ++f) {
        const std::vector<Disc> d = discsAt(f);
        drawDiscs(image, {d[2], d[1], d[0]});  // back to front
        const auto obs = tracker.update(image.view());
        // Visible: inside the disc and not behind one drawn after it.
        int visible[3] = {};
        for (int i = 0; i < 3; ++i) {
            const Disc& di = d[size_t(i)];
            auto in = [&](int k, int x, int y) {
                return (x - d[size_t(k)].x) * (x - d[size_t(k)].x) + (y - d[size_t(k)].y) * (y - d[size_t(k)].y) <=
                       d[size_t(k)].r * d[size_t(k)].r;
            };
            for (int y = int(di.y - di.r) - 1; y <= int(di.y + di.r) + 1; ++y)
                for (int x = int(di.x - di.r) - 1; x <= int(di.x + di.r) + 1; ++x) {
                    bool front = false;
                    for (int k = 0; k < i; ++k) front |= in(k, x, y);
                    visible[i] += in(i, x, y) && !front;
                }
        }
        bool all = true, any = false;
        for (int i = 0; i < 3; ++i) {
            if (visible[i] == 0) continue;
            any = true;
            const Point2 p = obs[size_t(i)].position;
            const double e = std::hypot(p.x - d[size_t(i)].x, p.y - d[size_t(i)].y);
            out.worst = std::max(out.worst, e);
            all &= e <= 2.0;
            bool onOther = false;
            for (int k = 0; k < 3; ++k)
                onOther |= k != i && e > d[size_t(i)].r && std::hypot(p.x - d[size_t(k)].x, p.y - d[size_t(k)].y) < d[size_t(k)].r;
            out.swaps += onOther && !wrong[i];
            wrong[i] = onOther;
        }
        out.frames += any;
        out.framesAllWithin += any && all;
    }
    return out;
}

TEST(ThreeMerged, BackTargetIsCarriedOnItsOwnPathAndFoundBySlivers) {
    // Measured: 75 of 81 frames with all three within 2 px and no swap; the misses are
    // the back disc showing as a sliver of a few pixels. Without the path it is carried
    // on one of the others or on the blob's prediction (62 frames, a swap); without the
    // slivers (70) or without fitting the path again on them (72) the braking one
    // overshoots its turn.
    const TrackerConfig base = discConfig(320, 240, 3);
    const ThreeMerge with = runThreeMerge(base);
    EXPECT_EQ(with.swaps, 0);
    EXPECT_GE(with.framesAllWithin, 74) << "of " << with.frames;
    TrackerConfig noPath = base;
    noPath.hiddenPath = false;
    TrackerConfig noSliver = base;
    noSliver.minSliverEdges = 1 << 20;
    TrackerConfig noRefit = base;
    noRefit.sliverRefit = false;
    const ThreeMerge withoutPath = runThreeMerge(noPath), withoutSliver = runThreeMerge(noSliver),
                     withoutRefit = runThreeMerge(noRefit);
    EXPECT_TRUE(withoutPath.swaps > 0 || withoutPath.framesAllWithin <= with.framesAllWithin - 8)
        << withoutPath.framesAllWithin << " swaps " << withoutPath.swaps;
    EXPECT_LE(withoutSliver.framesAllWithin, with.framesAllWithin - 3);
    EXPECT_LE(withoutRefit.framesAllWithin, with.framesAllWithin - 2);
}

TEST(Hidden, TargetHiddenBesideAnotherKeepsItsPlace) {
    // A standing target (r 12) is hidden by a background-coloured prop (a leg over a
    // foot) while a same-coloured one comes to stand just below it (the other foot).
    // The hidden one has no edges in the other's blob and keeps its prediction; were
    // it moved onto the nearest blob's box however far, it would be dragged onto the other
    // target while hidden (40 px off; found again where it stands when it reappears).
    for (bool rule : {true, false}) {
        TrackerConfig c = discConfig(320, 240, 2);
        if (!rule) {
            c.besideBlobRadii = -1;
            c.keepWithinMotion = false;
        }
        Tracker tracker(c);
        const Disc still{100, 100, 12};
        auto other = [](int f) { return Disc{100, std::max(160.0 - 2 * f, 140.0), 12}; };
        tracker.initialiseAt(0, {still.x, still.y});
        tracker.initialiseAt(1, {other(0).x, other(0).y});
        Image image(320, 240, PixelFormat::kRgb24);
        double worstHidden = 0, worstAfter = 0;
        for (int f = 0; f < 40; ++f) {
            const bool hidden = f >= 12 && f < 30;
            std::vector<testing::Layer> layers{testing::disc(still), testing::disc(other(f))};
            if (hidden) layers.push_back(testing::prop({84, 84, 116, 116}));
            testing::draw(image, layers);
            const auto obs = tracker.update(image.view());
            const double e = std::hypot(obs[0].position.x - still.x, obs[0].position.y - still.y);
            if (hidden) worstHidden = std::max(worstHidden, e);
            if (f >= 32) worstAfter = std::max(worstAfter, e);  // seen again, re-measured
            EXPECT_LT(std::hypot(obs[1].position.x - other(f).x, obs[1].position.y - other(f).y), 1.0) << f;
        }
        if (rule) {
            EXPECT_LT(worstHidden, 2.0);
            EXPECT_LT(worstAfter, 1.0);
        } else {
            EXPECT_GT(worstHidden, 10.0);
        }
    }
}

TEST(FastMotion, ReversingAtSpeedIsFollowedWithSmallWindows) {
    // 36 px/frame (3.1 m/s at 2 m, f = 700 px, 30 fps) bouncing between two walls with
    // instantaneous reversals, on a VGA frame.
    TrackerConfig c = discConfig(640, 480, 1);
    Tracker tracker(c);
    auto x = [](int f) {
        const double p = std::fmod(36.0 * f + 7, 2 * 400.0);
        return 120 + (p < 400 ? p : 800 - p);
    };
    tracker.initialiseAt(0, {x(0), 240});
    Image image(640, 480, PixelFormat::kRgb24);
    double worst = 0;
    int64_t window = 0;
    for (int f = 0; f < 60; ++f) {
        drawDiscs(image, {{x(f), 240, 17}});
        const Observation o = tracker.update(image.view())[0];
        ASSERT_NE(o.state, TargetState::kLost) << "frame " << f;
        worst = std::max(worst, std::hypot(o.position.x - x(f), o.position.y - 240));
        window = std::max(window, o.window.area());
    }
    EXPECT_LT(worst, 1.0);
    EXPECT_LE(window, 640 * 480 / 16);
    EXPECT_EQ(tracker.stats().fullFrameScans, 0u);
}

TEST(Reacquisition, LostTargetIsFoundAgainWithinThreeFramesAtABoundedScanRate) {
    TrackerConfig c = discConfig(320, 240, 1);
    c.maxPredictedFrames = 5;
    c.reacquireEvery = 2;
    Tracker tracker(c);
    tracker.initialiseAt(0, {60, 60});
    Image image(320, 240, PixelFormat::kRgb24);
    int back = -1;
    for (int f = 0; f < 60; ++f) {
        const bool hidden = f >= 10 && f < 40;
        drawDiscs(image, hidden ? std::vector<Disc>{} : std::vector<Disc>{{f < 10 ? 60.0 : 250.0, 180, 12}});
        const Observation o = tracker.update(image.view())[0];
        if (f == 30) {
            EXPECT_EQ(o.state, TargetState::kLost);
        }
        if (f >= 40 && back < 0 && o.state == TargetState::kTracked &&
            std::hypot(o.position.x - 250, o.position.y - 180) < 1)
            back = f - 40;
    }
    EXPECT_GE(back, 0);
    EXPECT_LE(back, 2);  // found in the frame of reappearing or within the next two
    // Whole-frame scans only while lost (frames ~16..40), one every 2 frames.
    EXPECT_LE(tracker.stats().fullFrameScans, 14u);
    EXPECT_GE(tracker.stats().fullFrameScans, 8u);
}

TEST(FrameEdge, TargetEnteringPastTheEdgeIsMeasuredAloneOnceWhole) {
    // Clicked on the sliver of a disc (r 12) showing at the left edge, it moves in at
    // 3 px/frame: the blob grows by far more than the merge ratio a frame at first.
    // Once whole it is measured alone at its centroid, its size that of the whole disc
    // (not the first sliver's, which makes every later blob a "merge" found off-centre
    // by the sliver's outline).
    TrackerConfig c = discConfig(320, 240, 1);
    Tracker tracker(c);
    auto disc = [](int f) { return Disc{-8.0 + 3 * f, 120 + 0.5 * f, 12}; };
    tracker.initialiseAt(0, {1, disc(0).y});
    Image image(320, 240, PixelFormat::kRgb24);
    int whole = 0, measuredAlone = 0;
    double worst = 0;
    for (int f = 0; f < 30; ++f) {
        drawDiscs(image, {disc(f)});
        const Observation o = tracker.update(image.view())[0];
        ASSERT_NE(o.state, TargetState::kLost) << f;
        if (disc(f).x - disc(f).r < 1) continue;
        ++whole;
        measuredAlone += o.state == TargetState::kTracked && !o.merged;
        worst = std::max(worst, std::hypot(o.position.x - disc(f).x, o.position.y - disc(f).y));
    }
    EXPECT_EQ(measuredAlone, whole);
    EXPECT_LT(worst, 0.5);
}

TEST(FrameEdge, TargetLeavingPastTheEdgeIsFoundWhereItComesBack) {
    // A disc (r 12) swings out past the left edge at up to 30 px/frame, is out of view
    // for a few frames and comes back the way it went. Unseen, it is looked for at the
    // edge it left by, not where its fading motion carries the prediction (100 px out of
    // view, beyond any window), so it is found as it comes back, without being lost and
    // without whole-frame scans.
    TrackerConfig c = discConfig(320, 240, 1);
    Tracker tracker(c);
    auto x = [](int f) { return 60 - 95 * std::sin(M_PI * f / 24.0); };  // out of view f 7..17
    tracker.initialiseAt(0, {x(0), 120});
    Image image(320, 240, PixelFormat::kRgb24);
    int back = -1;
    for (int f = 0; f < 30; ++f) {
        drawDiscs(image, {{x(f), 120, 12}});
        const Observation o = tracker.update(image.view())[0];
        ASSERT_NE(o.state, TargetState::kLost) << f;
        if (f > 12 && back < 0 && x(f) >= 12 && o.state == TargetState::kTracked &&
            std::hypot(o.position.x - x(f), o.position.y - 120) < 1)
            back = f;
    }
    EXPECT_GE(back, 0);
    EXPECT_LE(back, 20);  // whole again from frame 20
    EXPECT_EQ(tracker.stats().fullFrameScans, 0u);
}

// An equal disc (r 15) passes in front of one standing still, 5 px/frame, the centres
// at closest 0 or 1 px apart; the worst error of each over the pass.
struct LookAlikePass {
    double still = 0, moving = 0;
};
LookAlikePass passOverStill(double dy, double phase) {
    Tracker tracker(discConfig(320, 240, 2));
    const Disc still{160.3, 120.2, 15};
    auto moving = [&](int f) { return Disc{230 + phase - 5.0 * f, 120 + dy + 0.3 * f, 15}; };
    tracker.initialiseAt(0, {still.x, still.y});
    tracker.initialiseAt(1, {moving(0).x, moving(0).y});
    Image image(320, 240, PixelFormat::kRgb24);
    LookAlikePass r;
    for (int f = 0; f < 30; ++f) {
        drawDiscs(image, {still, moving(f)});
        const auto obs = tracker.update(image.view());
        r.still = std::max(r.still, std::hypot(obs[0].position.x - still.x, obs[0].position.y - still.y));
        r.moving = std::max(r.moving, std::hypot(obs[1].position.x - moving(f).x, obs[1].position.y - moving(f).y));
    }
    return r;
}

TEST(LookAlikes, FoundOnEachOthersPredictionTheyAreGivenBack) {
    // Nearly on top of each other, either outline fits either place about as well: the
    // first found took the still one's place, the still one was found on the moving
    // one's, and each went on from there (75 px apart at the end) until the positions
    // found were given to the one each is nearer the prediction of.
    const LookAlikePass r = passOverStill(0, 0.5);
    EXPECT_LT(r.still, 3.0);  // 1.8 measured, where they all but coincide
    EXPECT_LT(r.moving, 5.0);  // 3.7
}

TEST(LookAlikes, StackedOnAStillTargetItsJitterIsNoDirection) {
    // Stacked, both are nudged the way each was going; the still one's centroid jitter
    // (hundredths of a pixel) read as a direction pushed it a third of its radius
    // towards the moving one, which it then followed (75 px off at the end).
    const LookAlikePass r = passOverStill(-1, 0.7);
    EXPECT_LT(r.still, 1.0);  // 0.2 measured
    EXPECT_LT(r.moving, 2.0);  // 0.9
}

TrackerConfig tposeConfig() {
    TrackerConfig c = discConfig(320, 240, 0);
    const BodyPart parts[] = {BodyPart::kHead, BodyPart::kLeftHand, BodyPart::kRightHand, BodyPart::kLeftFoot,
                              BodyPart::kRightFoot};
    for (BodyPart p : parts) {
        TargetSpec s;
        s.name = "part" + std::to_string(int(p));
        s.part = p;
        c.targets.push_back(s);
    }
    return c;
}

TEST(Initialisation, TPoseLabelsHeadHandsAndFeetByPosition) {
    Tracker tracker(tposeConfig());
    Image image(320, 240, PixelFormat::kRgb24);
    const std::vector<Disc> body{{160, 40, 14}, {60, 80, 8}, {260, 82, 8}, {135, 210, 9}, {185, 212, 9}};
    drawDiscs(image, body);
    const auto obs = tracker.update(image.view());  // every target has a part: T-pose
    ASSERT_EQ(obs.size(), 5u);
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(obs[i].state, TargetState::kTracked);
        EXPECT_NEAR(obs[i].position.x, body[i].x, 0.5) << i;
        EXPECT_NEAR(obs[i].position.y, body[i].y, 0.5) << i;
    }
    // Not a T-pose (head below the hands' line is fine, head outside them is not).
    Tracker other(tposeConfig());
    drawDiscs(image, {{30, 40, 14}, {60, 80, 8}, {260, 82, 8}, {135, 210, 9}, {185, 212, 9}});
    EXPECT_FALSE(other.initialiseFromTPose(image.view()));
}

TEST(Initialisation, ReinitialisationOnRequestRelabels) {
    Tracker tracker(tposeConfig());
    Image image(320, 240, PixelFormat::kRgb24);
    drawDiscs(image, {{160, 40, 14}, {60, 80, 8}, {260, 82, 8}, {135, 210, 9}, {185, 212, 9}});
    tracker.update(image.view());
    // Hands teleport to each other's places (a wrong state); re-initialising fixes it.
    drawDiscs(image, {{160, 40, 14}, {62, 80, 8}, {258, 82, 8}, {135, 210, 9}, {185, 212, 9}});
    tracker.requestReinitialisation();
    const auto obs = tracker.update(image.view());
    EXPECT_NEAR(obs[1].position.x, 62, 0.5);
    EXPECT_NEAR(obs[2].position.x, 258, 0.5);
}

TEST(Config, BadTargetClassIsRefusedByName) {
    TrackerConfig c = discConfig(100, 100, 1);
    c.targets[0].name = "left_hand";
    c.targets[0].colourClass = 3;
    try {
        Tracker t(c);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("left_hand"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("colourClass"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace st::track
