#pragma once
// Building blocks shared by the scenario files (not a public header).

#include <Eigen/Core>
#include <array>
#include <string>

#include "render/motion.h"
#include "render/scene.h"

namespace st::render::parts {

// Colours chosen like a real session's: skin and shoes are the target classes; shirt,
// trousers, wall and props have hues and saturations far from both.
inline constexpr std::array<float, 3> kSkin{0.80f, 0.55f, 0.42f};
inline constexpr std::array<float, 3> kShoe{0.10f, 0.50f, 0.22f};
inline constexpr std::array<float, 3> kShirt{0.16f, 0.19f, 0.30f};
inline constexpr std::array<float, 3> kTrousers{0.15f, 0.15f, 0.17f};
inline constexpr std::array<float, 3> kBoard{0.55f, 0.55f, 0.56f};
inline constexpr std::array<float, 3> kRed{0.80f, 0.12f, 0.10f};
inline constexpr std::array<float, 3> kYellow{0.85f, 0.72f, 0.10f};
inline constexpr std::array<float, 3> kGreen{0.15f, 0.65f, 0.20f};
inline constexpr std::array<float, 3> kBlue{0.12f, 0.25f, 0.80f};

inline SceneObject sphere(std::string name, double radius, std::array<float, 3> albedo, Role role,
                          std::string colourClass, Motion motion) {
    SceneObject o;
    o.name = std::move(name);
    o.shape.kind = ShapeKind::kSphere;
    o.shape.radius = radius;
    o.albedo = albedo;
    o.role = role;
    o.colourClass = std::move(colourClass);
    o.motion = std::move(motion);
    return o;
}

inline SceneObject box(std::string name, const Eigen::Vector3d& halfSize,
                       std::array<float, 3> albedo, Role role, std::string colourClass,
                       Motion motion) {
    SceneObject o;
    o.name = std::move(name);
    o.shape.kind = ShapeKind::kBox;
    o.shape.halfSize = halfSize;
    o.albedo = albedo;
    o.role = role;
    o.colourClass = std::move(colourClass);
    o.motion = std::move(motion);
    return o;
}

// A standing person facing the camera at `depth`, in a T-pose unless the motions say
// otherwise. Targets are named by their side in the left image ("left_hand" is the hand
// on the image's left), which is how a T-pose initialisation labels them.
struct Body {
    double depth = 2.6;
    double headRadius = 0.10;
    double handRadius = 0.05;
    Eigen::Vector3d footHalfSize{0.055, 0.035, 0.11};

    Eigen::Vector3d head() const { return {0, -0.62, depth}; }
    Eigen::Vector3d hand(int side) const { return {0.78 * side, -0.40, depth}; }  // side -1/+1
    Eigen::Vector3d shoulder(int side) const { return {0.20 * side, -0.42, depth}; }
    Eigen::Vector3d hip(int side) const { return {0.10 * side, 0.18, depth}; }
    Eigen::Vector3d foot(int side) const { return {0.16 * side, 0.80, depth - 0.05}; }
};

struct BodyMotion {
    Motion head, leftHand, rightHand, leftFoot, rightFoot;
};

// Adds head, hands, feet (targets, in that order) and torso, legs and optionally arms
// (props). Arms are left out where hands pass in front of the face: a sleeve crossing the
// face is a different (non-target-colour) occlusion problem than the paper's.
void addBody(Scene& scene, const Body& body, const BodyMotion& motion, bool arms);

BodyMotion tPose(const Body& body);

}  // namespace st::render::parts
