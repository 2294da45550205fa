#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace st::body {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The joints of the mocap skeleton. The five end effectors are what the tracker sees
// (paper 1: head, two hands, two feet); the others are found by inverse kinematics.
enum class Joint : uint8_t {
    kPelvis,
    kNeck,
    kHead,
    kLeftShoulder,
    kLeftElbow,
    kLeftHand,
    kRightShoulder,
    kRightElbow,
    kRightHand,
    kLeftHip,
    kLeftKnee,
    kLeftFoot,
    kRightHip,
    kRightKnee,
    kRightFoot,
};
inline constexpr int kJointCount = 15;
inline constexpr int index(Joint j) { return static_cast<int>(j); }
// Parent in the hierarchy (the pelvis is the root and returns itself).
Joint parentOf(Joint j);
std::string_view jointName(Joint j);  // BVH-style name, e.g. "LeftForeArm"

// The five tracked end effectors, positions in metres in the left camera's optical
// frame (x right, y down, z forward), as the stereo stage delivers them.
enum class Effector : uint8_t { kHead, kLeftHand, kRightHand, kLeftFoot, kRightFoot };
inline constexpr int kEffectorCount = 5;
Joint jointOf(Effector e);

struct EndEffectors {
    std::array<Vec3, kEffectorCount> position{};
    uint8_t validMask = 0x1f;  // bit e set: effector e was seen this frame
    int64_t timestampNs = 0;

    const Vec3& operator[](Effector e) const { return position[static_cast<int>(e)]; }
    Vec3& operator[](Effector e) { return position[static_cast<int>(e)]; }
    bool valid(Effector e) const { return validMask & (1u << static_cast<int>(e)); }
};

// Bone lengths (metres) and joint limits of the body model. The defaults are a
// 1.75 m adult from the Drillis-Contini segment ratios; calibrateFromTPose() fits them
// to the actor, and a config file can override each one (parseSkeletonModel).
struct SkeletonModel {
    double headLength = 0.21;          // neck base (between the shoulders) -> head centre
    double spineLength = 0.50;         // pelvis centre -> neck base
    double shoulderHalfWidth = 0.18;   // neck base -> shoulder joint
    double upperArmLength = 0.325;     // shoulder -> elbow
    double forearmLength = 0.35;       // elbow -> hand marker (forearm + half the hand)
    double hipHalfWidth = 0.085;       // pelvis centre -> hip joint
    double thighLength = 0.43;         // hip -> knee
    double shinLength = 0.43;          // knee -> foot marker (ankle)
    double elbowMaxFlexionDeg = 150;   // 0 = straight arm
    double kneeMaxFlexionDeg = 150;
    // Fraction of a limb's length by which a measured end effector may lie beyond reach
    // (or inside the flexion limit) before the frame is flagged "not connected".
    double reachTolerance = 0.04;
    Vec3 up{0, -1, 0};  // body up in the camera frame (y points down); unit length

    // Throws std::invalid_argument naming the field when a length is not positive and
    // finite, a limit is outside (0, 180) degrees or `up` is not a direction.
    void validate(std::string_view source = "skeleton model") const;
    double armReach() const { return upperArmLength + forearmLength; }
    double legReach() const { return thighLength + shinLength; }
};

// Fit the bone lengths to an actor standing in the T-pose (arms stretched sideways,
// legs straight, paper 1 section 4.3: "the model is T-posed"): height and arm span are
// measured, the segments are split by the ratios of `prior`, and `up` is taken from the
// feet to the head. Throws std::invalid_argument if the frame is not a plausible T-pose
// (an effector missing, hands not level, head not above the feet...).
SkeletonModel calibrateFromTPose(const EndEffectors& tpose, const SkeletonModel& prior = {});

// Reads the [skeleton] table of a TOML document (keys as in the struct, snake_case:
// head_length, spine_length, shoulder_half_width, upper_arm_length, forearm_length,
// hip_half_width, thigh_length, shin_length, elbow_max_flexion_deg,
// knee_max_flexion_deg, reach_tolerance, up = [x, y, z]); missing keys keep the
// defaults. Throws std::invalid_argument "<source>:<line>: <key>: <what was expected>".
SkeletonModel parseSkeletonModel(std::string_view tomlText, std::string_view sourceName);
SkeletonModel loadSkeletonModel(const std::string& path);

}  // namespace st::body
