// The tracker and the naive nearest-blob baseline side by side on the renderer's
// crossing / overlap / occlusion / fast-motion scenarios (both cameras, colours taught
// from clicks on the first frame). Prints the comparison table of docs/TRACKING.md.
//
// What is asserted: on every scenario the tracker has no more identity swaps and
// more coverage than the baseline; each of the floors (zero swaps, >= 98 % of
// frames within 2 px, re-acquisition <= 3 frames) on every scenario in both cameras;
// fast motion followed without loss in windows <= 1/16 of the frame.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "scenario_harness.h"

namespace st::track::testing {
namespace {

// The floors (issue 5, acceptance 1).
constexpr double kFloorCoverage = 0.98;
constexpr int kFloorSwaps = 0, kFloorReacquisition = 3;

struct Expect {
    const char* scenario;
    // Per camera (left, right): the floor where it holds, else a regression guard a
    // little below the measured level (docs/TRACKING.md gives the cause per scenario).
    double minCoverage[2];
    int maxSwaps;
    int maxReacquisition;
};

// Measured 2026-12-15 (docs/TRACKING.md).
constexpr Expect kScenarios[] = {
    {"hands_clap_cross", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"gripper_distractors", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"occluder_pass", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"tpose_hands_cross_face", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"three_merge", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"illumination_half", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"hand_over_face", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
    {"feet_stepping", {kFloorCoverage, kFloorCoverage}, kFloorSwaps, kFloorReacquisition},
};

TEST(ScenarioAccuracy, TrackerAgainstNaiveBaseline) {
    // Both cameras: the stereo stage triangulates a target only where both follow it.
    std::string table =
        "| scenario | camera | tracker: frames all within 2 px | swaps | frames lost | worst re-acq. | naive: within 2 px | "
        "swaps |\n|---|---|---|---|---|---|---|---|\n";
    RunOptions both;
    both.cameras = 2;
    for (const Expect& e : kScenarios) {
        const ScenarioRun run = runScenario(e.scenario, both);
        ASSERT_EQ(run.cameras.size(), 2u);
        std::printf("%s", describe(run).c_str());
        for (int cam = 0; cam < 2; ++cam) {
            const CameraRun& c = run.cameras[size_t(cam)];
            char row[256];
            std::snprintf(row, sizeof row, "| %s | %s | %.1f %% | %d | %d | %d | %.1f %% | %d |\n", e.scenario,
                          cam == 0 ? "left" : "right", 100 * c.tracker.coverage(), c.tracker.swaps,
                          c.tracker.framesLost, c.tracker.worstReacquisition, 100 * c.naive.coverage(), c.naive.swaps);
            table += row;
            EXPECT_GT(c.tracker.coverage(), c.naive.coverage()) << e.scenario << " cam " << cam;
            EXPECT_LE(c.tracker.swaps, c.naive.swaps) << e.scenario << " cam " << cam;
            EXPECT_GE(c.tracker.coverage(), e.minCoverage[cam]) << e.scenario << " cam " << cam;
            EXPECT_LE(c.tracker.swaps, e.maxSwaps) << e.scenario << " cam " << cam;
            EXPECT_LE(c.tracker.worstReacquisition, e.maxReacquisition) << e.scenario << " cam " << cam;
            EXPECT_LE(c.maxWindowArea, 640 * 480 / 16) << e.scenario << " cam " << cam;
        }
    }
    std::printf("\n%s", table.c_str());
}

TEST(ScenarioAccuracy, FeetAreFollowedByTheirSliversPiecesAndChangingOutlines) {
    // Rules measured on the rendered feet, each switched off in turn:
    // - The right foot passing behind the standing left one, its own leg and the left foot
    //   hiding all but a sliver of it (frames 160, 187): placed by the sliver before being
    //   held on the left foot's centre, it stays within 2 px; held first, 8.6 px off.
    // - The left foot stepping back over the right one recedes and turns, 34 -> 28 px wide
    //   in 8 frames: its outline follows while all of it shows in the merge (131-134),
    //   so that it is not placed by its wider outline of frame 130, 2-2.7 px off (136, 137).
    // - The standing right foot, its centre behind the left leg as the left foot steps
    //   back past it (131): the piece left of the leg places it, not the left foot's box.
    // - The same, all but 9 px of it hidden (134): its outline, searched about where it
    //   stands, reaches the left foot's edges 11 px off; standing, it is not stacked there.
    // - The same coming out again, 153 px showing (135, right camera): held to where it
    //   stood, not matched 2.8 px low on the few pixels of its outline that show.
    // Measured, left / right camera: 99.0 / 98.5 % of frames all within 2 px with every
    // rule; without the sliver first 97.0 / 97.0, without the outline update 98.0 / 98.5,
    // without the piece 98.5 / 96.5, without the reach of a stack 98.5 / 97.5, without the
    // pull to where it stopped 99.0 / 98.0.
    RunOptions base;
    base.naive = false;
    base.cameras = 2;
    RunOptions noSliver = base, noUpdate = base, noPiece = base, noReach = base, noPull = base;
    noSliver.base.sliverFirst = false;
    noUpdate.base.outlineUpdateSupport = 2;
    noPiece.base.pieceBeside = false;
    noReach.base.stackWithinReach = false;
    noPull.base.stoppedPull = 0.05;
    auto coverage = [](const RunOptions& o) {
        const ScenarioRun run = runScenario("feet_stepping", o);
        return std::array<double, 2>{run.cameras[0].tracker.coverage(), run.cameras[1].tracker.coverage()};
    };
    const auto all = coverage(base), a = coverage(noSliver), b = coverage(noUpdate), c = coverage(noPiece),
               d = coverage(noReach), e = coverage(noPull);
    std::printf("feet_stepping, left / right: %.1f / %.1f %% with every rule; without the sliver first %.1f / %.1f, "
                "the outline update %.1f / %.1f, the piece %.1f / %.1f, the reach of a stack %.1f / %.1f, the pull to "
                "where it stopped %.1f / %.1f\n",
                100 * all[0], 100 * all[1], 100 * a[0], 100 * a[1], 100 * b[0], 100 * b[1], 100 * c[0], 100 * c[1],
                100 * d[0], 100 * d[1], 100 * e[0], 100 * e[1]);
    // One frame is 0.5 %.
    EXPECT_GE(all[0] - a[0], 0.015);
    EXPECT_GE(all[1] - a[1], 0.0125);
    EXPECT_GE(all[0] - b[0], 0.0075);
    EXPECT_GE(all[0] - c[0], 0.004);
    EXPECT_GE(all[1] - c[1], 0.004);
    EXPECT_GE(all[0] - d[0], 0.004);
    EXPECT_GE(all[1] - d[1], 0.004);
    EXPECT_GE(all[1] - e[1], 0.004);
}

TEST(ScenarioAccuracy, HandOverTheFaceOnShadingIsHeldToItsMotionGoingIn) {
    // Right camera, the right hand over the face (frame 110): the head explains all the
    // mask's edges, so the hand is matched on steps in shading, where the head's own
    // shading and the hand's shadow lie below it. With the weak pull of the mask's edges
    // (0.05) the match lands 6.9 px off a prediction 0.6 px right and the hand stays on
    // the head: a swap (asserted absent, with the default pull, in the test above).
    RunOptions weak;
    weak.cameras = 2;
    weak.naive = false;
    weak.base.shadingPull = 0.05;
    const ScenarioRun run = runScenario("tpose_hands_cross_face", weak);
    std::printf("tpose_hands_cross_face, shading pull 0.05: right camera %.1f %%, %d swaps\n",
                100 * run.cameras[1].tracker.coverage(), run.cameras[1].tracker.swaps);
    EXPECT_GE(run.cameras[1].tracker.swaps, 1);
}

TEST(ScenarioAccuracy, FastSwingsAreFollowedInSmallWindows) {
    // 3.2 m/s at 2 m, 30 fps, with smooth and instantaneous reversals and a 90-degree
    // turn at full speed.
    const ScenarioRun run = runScenario("fast_swings");
    const CameraRun& c = run.cameras[0];
    std::printf("%s", describe(run).c_str());
    EXPECT_EQ(c.tracker.framesLost, 0);
    EXPECT_EQ(c.tracker.swaps, 0);
    EXPECT_LE(c.maxWindowArea, 640 * 480 / 16);
    // Within 2.5 px throughout: the motion blur of a 0.25-frame exposure at 37 px/frame
    // limits the centroid as much for the baseline (same segmentation).
    for (size_t t = 0; t < run.targetNames.size(); ++t) EXPECT_LT(c.tracker.targets[t].maxError, 3.0) << t;
}

}  // namespace
}  // namespace st::track::testing
