// Scenarios with a person: T-pose start, hands and feet crossing, illumination, occluders.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "render/scenario.h"
#include "render/scenario_parts.h"

namespace st::render {
namespace parts {

BodyMotion tPose(const Body& body) {
    return {stationary(body.head()), stationary(body.hand(-1)), stationary(body.hand(+1)),
            stationary(body.foot(-1)), stationary(body.foot(+1))};
}

void addBody(Scene& scene, const Body& b, const BodyMotion& m, bool arms) {
    scene.objects.push_back(sphere("head", b.headRadius, kSkin, Role::kTarget, "skin", m.head));
    scene.objects.push_back(sphere("left_hand", b.handRadius, kSkin, Role::kTarget, "skin", m.leftHand));
    scene.objects.push_back(sphere("right_hand", b.handRadius, kSkin, Role::kTarget, "skin", m.rightHand));
    scene.objects.push_back(box("left_foot", b.footHalfSize, kShoe, Role::kTarget, "shoe", m.leftFoot));
    scene.objects.push_back(box("right_foot", b.footHalfSize, kShoe, Role::kTarget, "shoe", m.rightFoot));
    scene.objects.push_back(box("torso", {0.17, 0.30, 0.09}, kShirt, Role::kProp, "shirt",
                                stationary({0, -0.12, b.depth + 0.03})));
    for (int side : {-1, +1}) {
        const Motion& foot = side < 0 ? m.leftFoot : m.rightFoot;
        scene.objects.push_back(box(side < 0 ? "left_leg" : "right_leg", {0.06, 0.06, 0.5}, kTrousers,
                                    Role::kProp, "trousers",
                                    limb(stationary(b.hip(side)), foot, b.footHalfSize.y() + 0.005)));
        scene.objects.back().attachedTo = side < 0 ? "left_foot" : "right_foot";
        if (arms) {
            const Motion& hand = side < 0 ? m.leftHand : m.rightHand;
            scene.objects.push_back(box(side < 0 ? "left_arm" : "right_arm", {0.035, 0.035, 0.5}, kShirt,
                                        Role::kProp, "shirt",
                                        limb(stationary(b.shoulder(side)), hand, b.handRadius + 0.005)));
            scene.objects.back().attachedTo = side < 0 ? "left_hand" : "right_hand";
        }
    }
}

}  // namespace parts

using namespace parts;
using V = Eigen::Vector3d;

Scenario scenarioTposeHandsCrossFace(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "T-pose for 1 s; the left hand sweeps across the face (hand+head merged, Fig. 8c); "
        "the right hand passes over the left hand (hands merged, 8b) and across the face; "
        "both hands return crossing each other in front of the face (all three merged, 8d).";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 3;
    s.frameCount = 190;
    Body b;
    const double front = b.depth - 0.32;  // hands pass 0.32 m in front of the face
    BodyMotion m = tPose(b);
    m.head = swing(b.head(), {0.012, 0.006, 0}, 0.3);
    m.leftHand = stopAndGo({{1.0, b.hand(-1)}, {2.4, V(0.42, -0.58, front)}, {4.4, V(0.42, -0.58, front)},
                            {5.8, b.hand(-1)}});
    m.rightHand = sequence(
        smoothPath({{2.6, b.hand(+1)}, {3.2, V(0.40, -0.56, front - 0.05)}, {3.7, V(0.0, -0.56, front - 0.05)},
                    {4.2, V(-0.42, -0.50, front)}}),
        4.3, stopAndGo({{4.4, V(-0.42, -0.50, front)}, {5.8, b.hand(+1)}}));
    addBody(s.scene, b, m, false);
    return s;
}

Scenario scenarioHandOverFace(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "One hand passes across the face and back horizontally, then down across it "
        "vertically (hand+head merged, Fig. 8c), the other hand stays in the T-pose.";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 2;
    s.frameCount = 165;
    Body b;
    const double front = b.depth - 0.30;
    BodyMotion m = tPose(b);
    m.leftHand = stopAndGo({{0.5, b.hand(-1)}, {1.8, V(0.45, -0.62, front)}, {3.0, V(-0.45, -0.60, front)},
                            {3.6, V(0.0, -1.00, front)}, {4.6, V(0.0, -0.25, front)}, {5.4, b.hand(-1)}});
    addBody(s.scene, b, m, false);
    return s;
}

Scenario scenarioHandsClapCross(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Hands meet in front of the chest: touching, half overlapping, one fully in front of "
        "the other, each time returning to its own side (oppose); then they pass through "
        "each other to the opposite sides and back (cross).";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 2;
    s.frameCount = 250;
    Body b;
    const double z = b.depth - 0.25;
    const double r = b.handRadius, y = -0.22;
    auto left = [&](double x, double dz = 0) { return V(x, y, z + dz); };
    auto right = [&](double x, double dz = 0) { return V(x, y + 0.01, z + dz); };
    BodyMotion m = tPose(b);
    // Meeting points: centre gap 2r (touching), r (half overlap), 0 (one in front).
    m.leftHand = stopAndGo({{0.5, b.hand(-1)}, {1.3, left(-r)}, {1.9, left(-0.45)}, {2.6, left(-r / 2)},
                            {3.2, left(-0.45)}, {3.9, left(0, 0.06)}, {4.5, left(-0.45)},
                            {5.6, left(+0.45)}, {6.6, left(-0.45)}, {7.6, b.hand(-1)}});
    m.rightHand = stopAndGo({{0.5, b.hand(+1)}, {1.3, right(r)}, {1.9, right(0.45)}, {2.6, right(r / 2)},
                             {3.2, right(0.45)}, {3.9, right(0, -0.06)}, {4.5, right(0.45)},
                             {5.6, right(-0.45)}, {6.6, right(0.45)}, {7.6, b.hand(+1)}});
    addBody(s.scene, b, m, true);
    return s;
}

Scenario scenarioFeetStepping(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Stepping in place (each foot lifted 0.12 m in turn), then the left foot crosses in "
        "front of the right and back, and the right behind the left and back (feet merged).";
    s.traits.crossing = true;
    s.traits.maxMergedTargets = 2;
    s.frameCount = 200;
    Body b;
    b.depth = 3.0;
    BodyMotion m = tPose(b);
    const V l = b.foot(-1), r = b.foot(+1), up(0, -0.12, 0);
    m.leftFoot = stopAndGo({{0.5, l}, {0.9, l + up}, {1.3, l}, {2.1, l}, {2.5, l + up}, {2.9, l},
                            {3.6, V(0.32, 0.80, b.depth - 0.30)}, {4.2, V(0.32, 0.80, b.depth - 0.30)},
                            {4.9, l}});
    m.rightFoot = stopAndGo({{1.3, r}, {1.7, r + up}, {2.1, r}, {2.9, r}, {3.3, r + up}, {3.6, r},
                             {4.9, r}, {5.6, V(-0.34, 0.80, b.depth + 0.22)},
                             {6.0, V(-0.34, 0.80, b.depth + 0.22)}, {6.6, r}});
    addBody(s.scene, b, m, true);
    return s;
}

Scenario scenarioIlluminationHalf(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "Hands rise to touch both sides of the head and come down, twice, then clap in front "
        "of the chest, while the light falls linearly to half its intensity.";
    s.traits.crossing = true;
    s.traits.illumination = true;
    s.traits.maxMergedTargets = 3;
    s.frameCount = 180;
    Body b;
    const double end = (s.frameCount - 1) / s.fps;
    s.scene.lighting.intensity = [end](double t) {
        return 1.0 - 0.5 * std::clamp((t - 0.5) / (end - 1.0), 0.0, 1.0);
    };
    BodyMotion m = tPose(b);
    const double z = b.depth - 0.12;
    auto side = [&](int sgn, double dx, double dy) { return V(sgn * dx, dy, z); };
    for (int sgn : {-1, +1}) {
        Motion hand = stopAndGo({{0.6, b.hand(sgn)}, {1.4, side(sgn, 0.13, -0.64)}, {2.1, b.hand(sgn)},
                                 {2.8, side(sgn, 0.10, -0.58)}, {3.5, b.hand(sgn)},
                                 {4.3, side(sgn, 0.035, -0.25)}, {5.0, b.hand(sgn)}});
        (sgn < 0 ? m.leftHand : m.rightHand) = std::move(hand);
    }
    addBody(s.scene, b, m, false);
    return s;
}

Scenario scenarioOccluderPass(const ScenarioOptions&) {
    Scenario s;
    s.description =
        "A grey board passes in front of the person, hiding the left hand, the head and the "
        "right hand in turn (full occlusion) while the hands keep swinging slowly.";
    s.traits.fullOcclusion = true;
    s.frameCount = 150;
    Body b;
    BodyMotion m = tPose(b);
    m.leftHand = swing(b.hand(-1), {0.0, 0.12, 0}, 0.5);
    m.rightHand = swing(b.hand(+1), {0.0, 0.12, 0}, 0.5, M_PI);
    addBody(s.scene, b, m, true);
    s.scene.objects.push_back(box("board", {0.16, 0.45, 0.01}, kBoard, Role::kProp, "board",
                                  stopAndGo({{0.5, V(-1.3, -0.45, 1.6)}, {4.5, V(1.3, -0.45, 1.6)}})));
    return s;
}

}  // namespace st::render
