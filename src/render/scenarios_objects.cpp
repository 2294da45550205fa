// Scenarios with balls and boxes: fast swings, a gripper among distractors, three
// targets merging at once, and a depth sweep for the stereo stage.
#include <Eigen/Geometry>
#include <cmath>

#include "render/scenario.h"
#include "render/scenario_parts.h"

namespace st::render {

using namespace parts;
using V = Eigen::Vector3d;

Scenario scenarioFastSwings(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Two hands at 2 m: one swings sinusoidally (peak 3.2 m/s, smooth reversals), the other "
        "bounces at a constant 3.2 m/s with instantaneous reversals; later the first swings "
        "vertically at 3.0 m/s. Short exposure (0.25 frame).";
    s.traits.fastMotion = true;
    s.frameCount = 150;
    s.exposure = 0.25;
    const double z = 2.0;
    // Peak speed of a sinusoid: 2 pi f A.
    const double f = 3.2 / (2 * M_PI * 0.40);
    const Motion horizontal = swing(V(-0.45, -0.18, z), V(0.40, 0, 0), f);
    // Switch while passing the centre (8 half periods), turning 90 degrees at full speed.
    const double turn = 8 / (2 * f);
    const Motion vertical = swing(V(-0.45, -0.18, z), V(0, 0.30, 0), 3.0 / (2 * M_PI * 0.30), 0, turn);
    s.scene.objects.push_back(sphere("left_hand", 0.05, kSkin, Role::kTarget, "skin",
                                     sequence(horizontal, turn, vertical)));
    s.scene.objects.push_back(sphere("right_hand", 0.05, kSkin, Role::kTarget, "skin",
                                     bounce(V(0.10, 0.25, z), V(0.80, 0.25, z), 3.2)));
    s.scene.objects.push_back(sphere("head", 0.10, kSkin, Role::kTarget, "skin",
                                     stationary(V(0.35, -0.50, z + 0.3))));
    s.scene.objects.push_back(box("torso", {0.17, 0.30, 0.09}, kShirt, Role::kProp, "shirt",
                                  stationary({0.35, -0.05, z + 0.35})));
    return s;
}

Scenario scenarioGripperDistractors(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "A red gripper marker moves over a table, dipping to and passing over, in front of and "
        "behind three red distractor balls of the same hue (target and distractor merged).";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 1;
    s.frameCount = 210;
    const double tableTop = 0.30;
    const V d0(-0.28, tableTop - 0.03, 1.45), d1(0.02, tableTop - 0.03, 1.60), d2(0.30, tableTop - 0.03, 1.30);
    const Motion path = smoothPath({{0.0, V(-0.55, 0.05, 1.45)}, {1.0, V(-0.40, 0.12, 1.40)},
                                    {1.8, V(-0.28, tableTop - 0.05, 1.38)},  // just in front of d0
                                    {2.6, V(-0.12, 0.10, 1.45)},
                                    {3.4, V(0.02, tableTop - 0.04, 1.70)},   // just behind d1
                                    {4.2, V(0.16, 0.12, 1.45)},
                                    {5.0, V(0.30, tableTop - 0.06, 1.30)},   // right above d2
                                    {5.8, V(0.45, 0.10, 1.35)}, {6.9, V(0.55, 0.05, 1.40)}});
    s.scene.objects.push_back(box("gripper", {0.028, 0.018, 0.028}, kRed, Role::kTarget, "red", path));
    s.scene.objects.push_back(sphere("distractor_1", 0.03, kRed, Role::kDistractor, "red", stationary(d0)));
    s.scene.objects.push_back(sphere("distractor_2", 0.03, kRed, Role::kDistractor, "red", stationary(d1)));
    s.scene.objects.push_back(sphere("distractor_3", 0.03, kRed, Role::kDistractor, "red", stationary(d2)));
    // The gripper's grey body above the marker, and the table.
    s.scene.objects.push_back(box("gripper_body", {0.02, 0.5, 0.02}, kBoard, Role::kProp, "grey",
                                  [path](double t) {
                                      Pose p = path(t);
                                      p.position.y() -= 0.018 + 0.5;
                                      return p;
                                  }));
    s.scene.objects.back().attachedTo = "gripper";
    s.scene.objects.push_back(box("table", {1.2, 0.02, 0.6}, {0.35f, 0.30f, 0.26f}, Role::kProp, "table",
                                  stationary(V(0, tableTop + 0.02, 1.6))));
    return s;
}

Scenario scenarioThreeMerge(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Three same-colour balls at 2.0, 2.2 and 2.4 m whose images meet at one point at "
        "t = 1.5 s and pass through each other (cross), then meet again and return (oppose): "
        "three targets in one blob (Fig. 8d).";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 3;
    s.frameCount = 180;
    // Image-space meeting point straight ahead, slightly above the axis; each ball moves
    // along a line through the meeting ray at its own depth.
    const V dirA(1, 0, 0), dirB(-0.6, 0.8, 0), dirC(0.6, 0.8, 0);
    auto path = [&](double z, const V& dir) {
        const V m(0.0, -0.05 * z / 2.0, z);
        // Through the meeting point at t = 1.5 (crossing), back to it at 3.6 and back out.
        return smoothPath({{0.3, m - dir * 0.45}, {1.5, m}, {2.7, m + dir * 0.45}, {3.6, m + dir * 0.02},
                           {4.5, m + dir * 0.45}, {5.9, m + dir * 0.45}});
    };
    s.scene.objects.push_back(sphere("ball_a", 0.05, kYellow, Role::kTarget, "yellow", path(2.0, dirA)));
    s.scene.objects.push_back(sphere("ball_b", 0.05, kYellow, Role::kTarget, "yellow", path(2.2, dirB)));
    s.scene.objects.push_back(sphere("ball_c", 0.05, kYellow, Role::kTarget, "yellow", path(2.4, dirC)));
    return s;
}

Scenario scenarioDepthSweep(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Three balls of different colours (red, green, blue; 3 cm radius) moving from 0.5 m to "
        "4 m and back along rays across the field of view: 3-D accuracy against depth.";
    s.frameCount = 240;
    const double period = s.frameCount / s.fps;
    auto sweep = [period](const V& dirNear, double phase) {
        return [=](double t) {
            const double w = 0.5 - 0.5 * std::cos(2 * M_PI * (t / period + phase));
            const double z = 0.5 + 3.5 * w;
            return Pose{V(dirNear.x() * z, dirNear.y() * z, z), Eigen::Matrix3d::Identity(), V::Ones()};
        };
    };
    s.scene.objects.push_back(sphere("red_ball", 0.03, kRed, Role::kTarget, "red", sweep(V(-0.25, -0.12, 1), 0.0)));
    s.scene.objects.push_back(sphere("green_ball", 0.03, kGreen, Role::kTarget, "green", sweep(V(0.05, 0.15, 1), 0.33)));
    s.scene.objects.push_back(sphere("blue_ball", 0.03, kBlue, Role::kTarget, "blue", sweep(V(0.28, -0.02, 1), 0.66)));
    s.scene.background.depth = 8.0;
    return s;
}

}  // namespace st::render
