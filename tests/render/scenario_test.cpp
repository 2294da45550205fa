// The scenario library delivers what it promises: crossings that really merge same-colour
// targets in the image (up to three at once), fast motion, occlusion, illumination change.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <set>
#include <sstream>

#include "render/stereo_renderer.h"
#include "render/truth_io.h"

namespace st::render {
namespace {

const ScenarioOptions kSmall{192, 144, 0};

// Largest group of same-class targets whose visible regions touch (connected through
// the touch relation) in the left image of one frame.
int largestMergedGroup(const Scenario& s, const FrameTruth& t) {
    const int n = int(t.objects.size());
    int best = 0;
    std::vector<bool> seen(n, false);
    for (int i = 0; i < n; ++i) {
        if (seen[i] || s.scene.objects[i].role != Role::kTarget) continue;
        int size = 0;
        std::vector<int> stack{i};
        seen[i] = true;
        while (!stack.empty()) {
            const int a = stack.back();
            stack.pop_back();
            ++size;
            for (int b = 0; b < n; ++b)
                if (!seen[b] && (t.objects[a].camera[0].touches >> b & 1) &&
                    s.scene.objects[b].role == Role::kTarget &&
                    s.scene.objects[b].colourClass == s.scene.objects[a].colourClass) {
                    seen[b] = true;
                    stack.push_back(b);
                }
        }
        best = std::max(best, size);
    }
    return best;
}

TEST(Scenarios, AllBuildAndUnknownNamesAreRefusedWithTheList) {
    EXPECT_GE(scenarioNames().size(), 10u);
    for (std::string_view name : scenarioNames()) {
        const Scenario s = makeScenario(name, kSmall);
        EXPECT_EQ(s.name, name);
        EXPECT_FALSE(s.description.empty());
        EXPECT_GT(s.frameCount, 60);
        EXPECT_EQ(s.rig.left.width, 192);
    }
    try {
        makeScenario("no_such_scenario");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_scenario"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("three_merge"), std::string::npos);
    }
}

TEST(Scenarios, CrossingScenariosMergeSameColourTargetsAsAdvertised) {
    int crossing = 0;
    for (std::string_view name : scenarioNames()) {
        const Scenario s = makeScenario(name, kSmall);
        if (!s.traits.crossing) continue;
        ++crossing;
        const StereoRenderer r(s);
        int most = 0, distractorMerges = 0;
        for (int f = 0; f < s.frameCount; f += 2) {
            const FrameTruth t = r.truth(f);
            most = std::max(most, largestMergedGroup(s, t));
            for (size_t i = 0; i < t.objects.size(); ++i)
                if (s.scene.objects[i].role == Role::kTarget)
                    for (size_t j = 0; j < t.objects.size(); ++j)
                        if (s.scene.objects[j].role == Role::kDistractor && (t.objects[i].camera[0].touches >> j & 1))
                            ++distractorMerges;
        }
        if (s.traits.maxMergedTargets >= 2) {
            EXPECT_EQ(most, s.traits.maxMergedTargets) << name;
        }
        if (name == "gripper_distractors") {
            EXPECT_GT(distractorMerges, 10) << name;
        }
    }
    EXPECT_GE(crossing, 6);
}

TEST(Scenarios, FastSwingsReachThreeMetresPerSecondAtTwoMetres) {
    const Scenario s = makeScenario("fast_swings", kSmall);
    EXPECT_TRUE(s.traits.fastMotion);
    const StereoRenderer r(s);
    double fastest = 0;
    int reversals = 0;
    Eigen::Vector3d previous = r.truth(0).objects[1].centre, previousVelocity = Eigen::Vector3d::Zero();
    for (int f = 1; f < s.frameCount; ++f) {
        const Eigen::Vector3d c = place(s.scene.objects[1], s.frameTime(f)).centre;
        const Eigen::Vector3d v = (c - previous) * s.fps;
        fastest = std::max(fastest, v.norm());
        if (v.dot(previousVelocity) < 0) ++reversals;
        EXPECT_NEAR(c.z(), 2.0, 1e-9);
        previous = c;
        previousVelocity = v;
    }
    EXPECT_GE(fastest, 3.0);
    EXPECT_GE(reversals, 8);
}

TEST(Scenarios, TruthCsvHasOneRowPerObjectAndFrame) {
    const Scenario s = makeScenario("hand_over_face", kSmall);
    const StereoRenderer r(s);
    std::ostringstream csv;
    writeTruthCsvHeader(csv);
    for (int f = 0; f < 3; ++f) writeTruthCsvRows(csv, s, r.truth(f));
    std::istringstream in(csv.str());
    std::string line;
    int rows = 0;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("frame,time,object,", 0), 0u);
    const auto columns = std::count(line.begin(), line.end(), ',');
    EXPECT_EQ(columns, 8 + 2 * 9 - 1);  // frame .. z, then 9 per camera
    while (std::getline(in, line)) {
        ++rows;
        EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    }
    EXPECT_EQ(rows, 3 * int(s.scene.objects.size()));
}

}  // namespace
}  // namespace st::render
