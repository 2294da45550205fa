#pragma once

#include <array>
#include <cstdint>

#include "body/one_euro_filter.h"
#include "body/skeleton.h"
#include "body/two_bone_ik.h"

namespace st::body {

enum class Limb : uint8_t { kLeftArm, kRightArm, kLeftLeg, kRightLeg };
inline constexpr int kLimbCount = 4;

// Why a frame is not "connected" (paper 1, Fig. 2: after IK, "check whether all parts
// are connected"; if not, the targets are searched again). One bit per cause.
enum BodyFlag : uint32_t {
    kLimbUnreachable = 1u << 0,   // << limb: hand/foot beyond the limb's reach
    kFlexionLimit = 1u << 4,      // << limb: closer than the elbow/knee limit allows
    kEffectorMissing = 1u << 8,   // << effector: not seen this frame, previous one held
    kTorsoUnresolved = 1u << 13,  // torso could not be placed so that all limbs reach
    kBoneLength = 1u << 14,       // a reconstructed bone differs from the model (numerics)
};
inline constexpr uint32_t limbFlag(BodyFlag f, Limb l) { return uint32_t(f) << int(l); }
inline constexpr uint32_t effectorMissingFlag(Effector e) {
    return uint32_t(kEffectorMissing) << int(e);
}
// Flags that make the 3-D estimate wrong; a held (missing) effector alone does not.
inline constexpr uint32_t kNotConnectedMask =
    0xfu | (0xfu << 4) | kTorsoUnresolved | kBoneLength;

struct BodyPose {
    std::array<Vec3, kJointCount> joint{};  // metres, camera frame
    Mat3 torso = Mat3::Identity();  // columns: body left, up (pelvis->neck), forward
    std::array<Vec3, kLimbCount> hinge{};  // flexion axis of elbow/knee (unit)
    std::array<double, kLimbCount> flexionDeg{};
    std::array<double, kLimbCount> residual{};  // |reproduced - measured| end effector, m
    uint32_t flags = 0;
    int64_t timestampNs = 0;

    const Vec3& operator[](Joint j) const { return joint[index(j)]; }
    bool connected() const { return (flags & kNotConnectedMask) == 0; }
};

// End effectors -> full skeleton, frame by frame. Holds the filters and the previous
// frame (for missing effectors and degenerate directions); no allocation in solve().
class BodySolver {
public:
    struct Options {
        bool smooth = true;
        OneEuroFilter::Params filter{1.0, 20.0, 1.0};  // metres: see one_euro_filter_test
        int torsoIterations = 30;
        // When the observed heading gives a torso that cannot reach every effector,
        // try headings this many steps of this size to either side.
        int headingSearchSteps = 6;
        double headingSearchStepDeg = 10;
        // Weight of the hands against the feet when estimating the body's lateral axis
        // (hands cross more often than feet do).
        double handLateralWeight = 0.5;
    };

    explicit BodySolver(const SkeletonModel& model);
    BodySolver(const SkeletonModel& model, const Options& options);

    // False only when no pose can be made yet (an effector never seen so far).
    bool solve(const EndEffectors& measured, BodyPose& out);
    void reset();
    const SkeletonModel& model() const { return model_; }

private:
    void placeTorso(const EndEffectors& e, BodyPose& out);
    double fitTorso(const EndEffectors& e, const Vec3& lateralHint, BodyPose& out) const;

    SkeletonModel model_;
    Options opt_;
    std::array<OneEuroFilter, kEffectorCount * 3> filters_{};
    EndEffectors last_{};
    uint8_t seen_ = 0;
    Vec3 lastLateral_{0, 0, 0};
};

// The joint positions a model takes for a given torso frame and limb configuration:
// used by the BVH writer's rest pose and by tests to make ground-truth skeletons.
struct LimbPose {
    Vec3 upperDir;  // unit, root -> middle joint
    Vec3 lowerDir;  // unit, middle joint -> end
};
BodyPose forwardKinematics(const SkeletonModel& m, const Vec3& pelvis, const Mat3& torso,
                           const std::array<LimbPose, kLimbCount>& limbs);

}  // namespace st::body
