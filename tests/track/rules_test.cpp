// One test per rule of paper 1 §4, each with the case that fails when the rule is
// switched off or bypassed (the "without" half of each test).
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "track/motion_model.h"
#include "track/overlap.h"

namespace st::track {
namespace {

using testing::Disc;

MotionHistory historyOf(std::initializer_list<double> xs) {
    MotionHistory h;
    for (double x : xs) h.push({x, 0});
    return h;
}

TEST(Prediction, InertiaIsRemovedWhenTheMotionReverses) {
    // Bouncing at 10 px/frame: 0, 10, 20, then back to 10; next it will be at 0.
    const MotionHistory h = historyOf({0, 10, 20, 10});
    MotionParams with;
    MotionParams without = with;
    without.removeInertiaOnReversal = false;
    const double next = 0;
    EXPECT_NEAR(10 + predictVelocity(h, with).x, next, 1e-9);
    // Without the rule the difference of velocities (-20) throws the window further
    // the new way than the target goes (Fig. 7).
    EXPECT_GE(std::abs(10 + predictVelocity(h, without).x - next), 5.0);
}

TEST(Prediction, AccelerationIsReducedWhileDecelerating) {
    // Braking, velocity halving each frame: 20, 10, next 5.
    const MotionHistory h = historyOf({0, 20, 30});
    MotionParams with;
    with.acceleration = 1.0;
    MotionParams without = with;
    without.reduceWhenDecelerating = false;
    EXPECT_NEAR(predictVelocity(h, with).x, 5.0, 1e-9);
    EXPECT_NEAR(predictVelocity(h, without).x, 0.0, 1e-9);  // stopped dead: 5 px off
}

TEST(Prediction, AcceleratingMotionIsExtrapolated) {
    const MotionHistory h = historyOf({0, 2, 6, 12});  // v = 2, 4, 6: next 8
    MotionParams p;
    p.acceleration = 1.0;
    EXPECT_NEAR(predictVelocity(h, p).x, 8.0, 1e-9);
    p.acceleration = 0;
    EXPECT_NEAR(predictVelocity(h, p).x, 6.0, 1e-9);
}

TEST(Prediction, KFrameAverageSmoothsNoisyPositions) {
    // 10 px/frame with +-1.5 px of alternating noise.
    const MotionHistory h = historyOf({0, 11.5, 18.5, 31.5, 38.5, 51.5});
    MotionParams p;
    p.averageFrames = 4;
    EXPECT_NEAR(averageVelocity(h, 4).x, (51.5 - 11.5) / 4, 1e-9);
    const double eq3 = std::abs(predictVelocityAveraged(h, p).x - 10);
    const double eq2 = std::abs(predictVelocity(h, p).x - 10);
    EXPECT_LT(eq3, eq2);
}

TEST(CrossOrOppose, KeptSpeedCrossesSlowingDownOpposes) {
    EXPECT_EQ(classifyEncounter(historyOf({0, 5, 10, 15, 20, 25, 30}), 6), Encounter::kCross);
    EXPECT_EQ(classifyEncounter(historyOf({0, 3, 7, 12, 18, 25, 33}), 6), Encounter::kCross);  // speeding up
    EXPECT_EQ(classifyEncounter(historyOf({0, 8, 14, 18, 21, 23, 24}), 6), Encounter::kOppose);
    // A last estimate overshooting (as inside a merge) does not turn oppose into cross.
    EXPECT_EQ(classifyEncounter(historyOf({0, 8, 14, 18, 21, 23, 26}), 6), Encounter::kOppose);
}

TEST(Prediction, HiddenPathFollowsATargetBrakingToATurn) {
    // Braking at a constant 0.5 px/frame^2 from 5 px/frame: it stops 10 frames on and
    // comes back. Measured up to frame 6 (with +-0.2 px of noise), the quadratic path
    // puts it at the turn within a pixel; eq. 3's k-frame average (what carries a
    // target unseen) runs on at its average speed, 8 px past the turn.
    MeasuredTrack track;
    auto x = [](double f) { return 5 * f - 0.25 * f * f; };
    for (int f = 0; f <= 6; ++f) track.push(f, {x(f) + (f % 2 ? 0.2 : -0.2), 0});
    const PathFit fit = fitPath(track, 6);
    ASSERT_TRUE(fit.valid());
    EXPECT_NEAR(fit.at(10).x, x(10), 1.2);  // 0.89 measured
    EXPECT_NEAR(fit.at(12).x, x(12), 2.0);  // 1.5, on its way back
    EXPECT_LT(fit.velocityAt(12).x, 0);
    MotionHistory h;
    for (int f = 0; f <= 6; ++f) h.push({x(f) + (f % 2 ? 0.2 : -0.2), 0});
    const double averaged = h.at(0).x + 4 * averageVelocity(h, 4).x;
    EXPECT_GT(averaged - x(10), 4.0);
    // Exact samples of a line or a parabola are reproduced; two samples give their line.
    MeasuredTrack exact;
    for (int f = 3; f <= 9; f += 2) exact.push(f, {1 + 2.0 * f + 0.1 * f * f, 4.0 - f});
    const PathFit e = fitPath(exact, 8);
    EXPECT_NEAR(e.at(12).x, 1 + 24 + 14.4, 1e-9);
    EXPECT_NEAR(e.at(12).y, -8, 1e-9);
    MeasuredTrack two;
    two.push(0, {0, 0});
    two.push(2, {4, 2});
    EXPECT_NEAR(fitPath(two).at(5).x, 10, 1e-9);
    EXPECT_NEAR(fitPath(two).at(5).y, 5, 1e-9);
}

// --- masks -----------------------------------------------------------------------

FrameMask maskOf(int w, int h, const std::vector<Disc>& discs) {
    FrameMask m(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (const Disc& d : discs)
                if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) <= d.r * d.r) m.set(0, x, y);
    return m;
}

Rect boxOf(const FrameMask& m) {
    int x0 = m.width(), y0 = m.height(), x1 = -1, y1 = -1;
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x)
            if (m.test(0, x, y)) {
                x0 = std::min(x0, x);
                y0 = std::min(y0, y);
                x1 = std::max(x1, x);
                y1 = std::max(y1, y);
            }
    return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

TEST(Split, QuarterPointsOfTwoTouchingTargetsAreTheirCentres) {
    // Two equal discs side by side in one blob: the blob's centroid is between them,
    // the 1/4 and 3/4 points of its extent are on them (paper 1 §4.4).
    const FrameMask m = maskOf(120, 80, {{40, 40, 15}, {70, 40, 15}});
    const auto q = quarterSplit(boxOf(m));
    EXPECT_NEAR(q[0].x, 40, 0.6);
    EXPECT_NEAR(q[1].x, 70, 0.6);
    EXPECT_NEAR(q[0].y, 40, 0.6);
    const RegionCentroid whole = centroidNear(m, 0, m.bounds(), {55, 40}, 100);
    EXPECT_GT(std::abs(whole.centre.x - 40), 10);  // one centroid for both: 15 px off
    // Stacked vertically: split along y.
    const auto v = quarterSplit(boxOf(maskOf(80, 120, {{40, 40, 15}, {40, 70, 15}})));
    EXPECT_NEAR(v[0].y, 40, 0.6);
    EXPECT_NEAR(v[1].y, 70, 0.6);
}

TEST(BoundaryElimination, SmallAreaNearACentroidExcludesTheNeighbour) {
    // A hand (r 8) touching a head (r 20): the small area around the hand's predicted
    // centre takes in head pixels unless the boundary between them is drawn first.
    const Disc head{60, 50, 20}, hand{88, 50, 8};
    const FrameMask m = maskOf(120, 100, {head, hand});
    const Point2 others[] = {{head.x, head.y}};
    const double radii[] = {head.r};
    const RegionCentroid with = centroidNear(m, 0, m.bounds(), {hand.x, hand.y}, 1.5 * hand.r, others, radii);
    const RegionCentroid without = centroidNear(m, 0, m.bounds(), {hand.x, hand.y}, 1.5 * hand.r);
    EXPECT_NEAR(with.centre.x, hand.x, 0.75);  // the tangent column is shared
    EXPECT_NEAR(with.centre.y, hand.y, 0.5);
    EXPECT_GT(hand.x - without.centre.x, 1.5);  // pulled towards the head
    // The boundary is the discs' common tangent at x = 80.
    EXPECT_EQ(boundaryOwner({80.5, 50}, {hand.x, hand.y}, hand.r, others, radii), -1);
    EXPECT_EQ(boundaryOwner({79.5, 53}, {hand.x, hand.y}, hand.r, others, radii), 0);
}

TEST(ThreeCentroid, AveragesCommonNewAndCurrentRegions) {
    const FrameMask before = maskOf(100, 60, {{40, 30, 10}});
    const FrameMask now = maskOf(100, 60, {{46, 30, 10}});
    // Independent sums over the three regions.
    double s[3] = {}, n[3] = {};
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 100; ++x) {
            if (!now.test(0, x, y)) continue;
            const int k = before.test(0, x, y) ? 0 : 1;
            s[k] += x, ++n[k], s[2] += x, ++n[2];
        }
    const double expected = (s[0] / n[0] + s[1] / n[1] + s[2] / n[2]) / 3;
    const Point2 c = threeCentroid(before, now, 0, now.bounds());
    EXPECT_NEAR(c.x, expected, 1e-9);
    EXPECT_NEAR(c.y, 30, 1e-9);
    // It leads the moving target (newly covered region ahead): not the blob centroid.
    EXPECT_GT(c.x - 46, 0.5);
}

TEST(OutlineMatch, FindsAPartlyHiddenTargetByItsVisibleOutline) {
    // Template from the isolated disc; then a bigger disc in front hides 40% of it.
    std::vector<EdgePoint> scratch, edges;
    const FrameMask alone = maskOf(160, 100, {{60, 50, 14}});
    OutlineTemplate t;
    t.build(alone, 0, boxOf(alone), {60, 50}, scratch);
    const FrameMask merged = maskOf(160, 100, {{63, 52, 14}, {88, 50, 20}});
    collectEdges(merged, 0, merged.bounds(), edges);
    const OutlineMatch m = matchOutline(t, edges, {60, 50}, 8);
    EXPECT_NEAR(m.centre.x, 63, 0.5);
    EXPECT_NEAR(m.centre.y, 52, 0.5);
    EXPECT_GT(m.support, 0.5);
    // The merged blob's centroid, what a tracker without overlap handling reports.
    const RegionCentroid blob = centroidNear(merged, 0, merged.bounds(), {75, 50}, 200);
    EXPECT_GT(std::abs(blob.centre.x - 63), 8);
}

// The blob of the mask's class-0 pixels (area, box, central moments / area).
Blob blobOf(const FrameMask& m) {
    Blob b;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (int y = 0; y < m.height(); ++y)
        for (int x = 0; x < m.width(); ++x)
            if (m.test(0, x, y)) {
                ++b.area;
                sx += x, sy += y, sxx += double(x) * x, sxy += double(x) * y, syy += double(y) * y;
            }
    const double n = double(b.area);
    b.cx = sx / n;
    b.cy = sy / n;
    b.mu20 = sxx / n - b.cx * b.cx;
    b.mu11 = sxy / n - b.cx * b.cy;
    b.mu02 = syy / n - b.cy * b.cy;
    b.bbox = boxOf(m);
    return b;
}

BlobShape shapeOf(const Blob& b) {
    return {double(b.area), double(b.bbox.width), double(b.bbox.height), b.mu20, b.mu11, b.mu02, 0};
}

TEST(MergeDetection, AScaledCopyOfTheLastBlobIsTheTargetGrowingNotAMerge) {
    // A disc nearing the camera grows 20 % in area a frame; the area rule (> 1.3x the
    // smoothed size) and the extent rule (+2.5 px) both call that a merge, the shape
    // does not. A same-coloured neighbour joining, or a prop hiding part of it, changes
    // the shape and stays a merge / partial.
    for (double r : {6.0, 12.0, 30.0}) {
        const Blob last = blobOf(maskOf(160, 160, {{80.3, 79.6, r}}));
        const double g = std::sqrt(1.2);
        EXPECT_TRUE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {{80.1, 80.2, r * g}})), 1)) << r;
        EXPECT_TRUE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {{80.1, 80.2, r / g}})), 1)) << r;
        // Two frames of growth are allowed when it was not seen alone in between.
        EXPECT_TRUE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {{80, 80, r * g * g}})), 2)) << r;
        EXPECT_FALSE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {{80, 80, r * 1.5}})), 1)) << r;
    }
    const Disc target{80, 80, 20};
    const Blob last = blobOf(maskOf(160, 160, {target}));
    // A neighbour of 5 % of the area touching it; the disc grown a little at once.
    const Disc grown{80, 80, 20 * std::sqrt(1.1)};
    EXPECT_FALSE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {grown, {80 + 22 + 4, 80, 4.5}})), 1));
    EXPECT_FALSE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {grown, {80 + 18, 80 + 18, 6}})), 1));
    // Another target of the same size overlapping half of it.
    EXPECT_FALSE(sameShapeScaled(shapeOf(last), blobOf(maskOf(160, 160, {target, {100, 80, 20}})), 1));
    // A prop hiding its right third.
    FrameMask hidden = maskOf(160, 160, {target});
    for (int y = 0; y < 160; ++y)
        for (int x = 87; x < 160; ++x) hidden.set(1, x, y);
    FrameMask cut(160, 160);
    for (int y = 0; y < 160; ++y)
        for (int x = 0; x < 87; ++x)
            if (hidden.test(0, x, y)) cut.set(0, x, y);
    EXPECT_FALSE(sameShapeScaled(shapeOf(last), blobOf(cut), 1));
}

}  // namespace
}  // namespace st::track
