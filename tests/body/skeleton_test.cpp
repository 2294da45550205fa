#include <gtest/gtest.h>

#include "body/skeleton.h"

namespace st::body {
namespace {

std::string errorOf(std::string_view text) {
    try {
        parseSkeletonModel(text, "actor.toml");
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(SkeletonModel, ParsesTheSkeletonTable) {
    const SkeletonModel m = parseSkeletonModel(
        "[other]\nx = 1\n[skeleton]\nthigh_length = 0.5\nshin_length = 1\n"
        "up = [0, -2, 0]\nknee_max_flexion_deg = 120\n",
        "actor.toml");
    EXPECT_DOUBLE_EQ(m.thighLength, 0.5);
    EXPECT_DOUBLE_EQ(m.shinLength, 1.0);  // integers accepted
    EXPECT_DOUBLE_EQ(m.kneeMaxFlexionDeg, 120);
    EXPECT_DOUBLE_EQ(m.up.y(), -1);       // normalised
    EXPECT_DOUBLE_EQ(m.headLength, SkeletonModel{}.headLength);  // default kept
}

TEST(SkeletonModel, ErrorsNameFileLineKeyAndExpectation) {
    EXPECT_EQ(errorOf("[skeleton]\n\nthigh_length = -0.4\n"),
              "actor.toml:3: thigh_length: expected a length in metres in (0, 5), got -0.400000");
    EXPECT_EQ(errorOf("[skeleton]\nthigh = 0.4\n"), "actor.toml:2: thigh: unknown key in [skeleton]");
    EXPECT_EQ(errorOf("[skeleton]\nup = [0, 1]\n"), "actor.toml:2: up: expected an array of 3 numbers");
    EXPECT_EQ(errorOf("[skeleton]\nforearm_length = \"long\"\n"),
              "actor.toml:2: forearm_length: expected a number");
    EXPECT_EQ(errorOf("[skeleton]\nelbow_max_flexion_deg = 190\n"),
              "actor.toml:2: elbow_max_flexion_deg: expected degrees in (0, 180), got 190.000000");
    const std::string syntax = errorOf("[skeleton\n");
    EXPECT_EQ(syntax.rfind("actor.toml:1: ", 0), 0u) << syntax;
}

TEST(SkeletonModel, MissingFileIsNamed) {
    try {
        loadSkeletonModel("/nonexistent/actor.toml");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/actor.toml"), std::string::npos);
    }
}

TEST(SkeletonModel, HierarchyIsATreeRootedAtThePelvis) {
    for (int j = 1; j < kJointCount; ++j) {
        int depth = 0;
        Joint k = Joint(j);
        while (k != Joint::kPelvis && depth < kJointCount) {
            EXPECT_LT(index(parentOf(k)), index(k));  // parents first: depth-first order
            k = parentOf(k);
            ++depth;
        }
        EXPECT_LT(depth, kJointCount);
    }
    EXPECT_EQ(jointName(Joint::kLeftElbow), "LeftForeArm");
}

}  // namespace
}  // namespace st::body
