#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "body/body_solver.h"
#include "body_pose_generator.h"

namespace st::body {
namespace {

using testing::randomPose;

BodySolver::Options noSmoothing() {
    BodySolver::Options o;
    o.smooth = false;
    return o;
}

double boneLength(const BodyPose& p, Joint j) {
    return (p[j] - p[parentOf(j)]).norm();
}

// Forward kinematics -> end effectors -> IK gives the same skeleton back, exactly, for
// poses the five effectors determine (left/right mirrored, so the body's lateral axis
// is observable).
TEST(BodySolver, RoundTripOfMirroredPosesIsExact) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    std::mt19937 rng(11);
    for (int trial = 0; trial < 500; ++trial) {
        const auto sample = randomPose(rng, m, /*mirror=*/true);
        BodyPose out;
        ASSERT_TRUE(solver.solve(sample.effectors, out));
        ASSERT_TRUE(out.connected()) << "flags " << out.flags << " trial " << trial;
        for (int j = 0; j < kJointCount; ++j)
            ASSERT_LT((out.joint[j] - sample.truth.joint[j]).norm(), 1e-6)
                << jointName(Joint(j)) << " trial " << trial;
        for (int limb = 0; limb < kLimbCount; ++limb)
            EXPECT_NEAR(out.flexionDeg[limb], sample.truth.flexionDeg[limb], 1e-4);
    }
}

// Arbitrary (asymmetric) poses: end effectors are reproduced exactly, every bone has its
// model length, and the inner joints stay close to the truth; the lateral axis then
// comes from the feet and hands and is not exact.
TEST(BodySolver, RoundTripOfAsymmetricPosesIsWithinTolerance) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    std::mt19937 rng(12);
    std::vector<double> innerErr;
    int connected = 0;
    const int kTrials = 1000;
    for (int trial = 0; trial < kTrials; ++trial) {
        const auto sample = randomPose(rng, m, /*mirror=*/false);
        BodyPose out;
        ASSERT_TRUE(solver.solve(sample.effectors, out));
        EXPECT_EQ(out.flags & kBoneLength, 0u);
        for (int j = 1; j < kJointCount; ++j)
            ASSERT_NEAR(boneLength(out, Joint(j)), boneLength(sample.truth, Joint(j)), 1e-9);
        if (!out.connected()) continue;
        ++connected;
        // 10 um: aarch64's fused multiply-adds leave up to 2.6 um on near-straight limbs
        // (measured under qemu-aarch64); x86 stays below 1 um.
        for (int e = 0; e < kEffectorCount; ++e)
            ASSERT_LT((out[jointOf(Effector(e))] - sample.effectors.position[e]).norm(), 1e-5);
        for (Joint j : {Joint::kNeck, Joint::kPelvis, Joint::kLeftShoulder, Joint::kRightShoulder,
                        Joint::kLeftElbow, Joint::kRightElbow, Joint::kLeftHip, Joint::kRightHip,
                        Joint::kLeftKnee, Joint::kRightKnee})
            innerErr.push_back((out[j] - sample.truth[j]).norm());
    }
    // The truth is always a valid skeleton, so almost every frame must come out connected.
    EXPECT_GE(connected, kTrials * 97 / 100);
    std::sort(innerErr.begin(), innerErr.end());
    const double median = innerErr[innerErr.size() / 2];
    const double p95 = innerErr[innerErr.size() * 95 / 100];
    RecordProperty("inner_joint_median_mm", int(median * 1000));
    RecordProperty("inner_joint_p95_mm", int(p95 * 1000));
    std::printf("inner joints: median %.1f mm, p95 %.1f mm, max %.1f mm; connected %d/%d\n",
                median * 1e3, p95 * 1e3, innerErr.back() * 1e3, connected, kTrials);
    EXPECT_LT(median, 0.03);
    EXPECT_LT(p95, 0.16);  // measured 142 mm: see docs/PROFILES.md (lateral axis is unobservable)
}

EndEffectors standing(const SkeletonModel& m, double kneeBend = 0.05) {
    Mat3 torso;
    torso.col(0) = Vec3(-1, 0, 0);  // facing the camera: the actor's left is the camera's -x
    torso.col(1) = m.up;
    torso.col(2) = torso.col(0).cross(torso.col(1));
    std::array<LimbPose, kLimbCount> limbs;
    const Vec3 down = -m.up, fwd = torso.col(2);
    limbs[0] = {(down + 0.2 * torso.col(0)).normalized(), (down + 0.3 * fwd).normalized()};
    limbs[1] = {(down - 0.2 * torso.col(0)).normalized(), (down + 0.3 * fwd).normalized()};
    limbs[2] = {(down + kneeBend * fwd + 0.1 * torso.col(0)).normalized(), (down - kneeBend * fwd).normalized()};
    limbs[3] = {(down + kneeBend * fwd - 0.1 * torso.col(0)).normalized(), (down - kneeBend * fwd).normalized()};
    const BodyPose p = forwardKinematics(m, Vec3(0, 0.1, 3), torso, limbs);
    EndEffectors e;
    for (int i = 0; i < kEffectorCount; ++i) e.position[i] = p[jointOf(Effector(i))];
    return e;
}

TEST(BodySolver, HandsTooFarApartAreUnreachableAndTheFrameIsNotConnected) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    EndEffectors e = standing(m);
    const double span = 2 * (m.shoulderHalfWidth + m.armReach());
    e[Effector::kLeftHand] = e[Effector::kHead] + Vec3(-0.65 * span, 0.25, 0);
    e[Effector::kRightHand] = e[Effector::kHead] + Vec3(0.65 * span, 0.25, 0);
    BodyPose out;
    ASSERT_TRUE(solver.solve(e, out));
    EXPECT_FALSE(out.connected());
    EXPECT_TRUE(out.flags & limbFlag(kLimbUnreachable, Limb::kLeftArm));
    EXPECT_TRUE(out.flags & limbFlag(kLimbUnreachable, Limb::kRightArm));
    EXPECT_FALSE(out.flags & limbFlag(kLimbUnreachable, Limb::kLeftLeg));
    EXPECT_GT(out.residual[0], 0.05);
    // Still a valid skeleton: the arms are straight and point at the measured hands.
    EXPECT_NEAR(out.flexionDeg[0], 0, 1e-6);
    const Vec3 toHand = (e[Effector::kLeftHand] - out[Joint::kLeftShoulder]).normalized();
    EXPECT_GT(toHand.dot((out[Joint::kLeftHand] - out[Joint::kLeftShoulder]).normalized()), 0.9999);
}

TEST(BodySolver, OneHandReachingFarLeansTheTorsoInsteadOfBreakingTheArm) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    EndEffectors e = standing(m, /*kneeBend=*/0.4);  // knees bent: the legs have slack
    // Left hand 5 cm beyond reach of the upright torso, sideways at shoulder height.
    const Vec3 shoulder = e[Effector::kHead] - m.headLength * m.up + m.shoulderHalfWidth * Vec3(-1, 0, 0);
    e[Effector::kLeftHand] = shoulder + (m.armReach() + 0.05) * Vec3(-1, 0, 0);
    BodyPose out;
    ASSERT_TRUE(solver.solve(e, out));
    EXPECT_TRUE(out.connected()) << out.flags;
    EXPECT_LT(out.residual[0], m.reachTolerance * m.armReach());
    EXPECT_LT(out.torso.col(1).dot(m.up), 0.999);  // leaned
}

TEST(BodySolver, ActorTallerThanTheModelFlagsTheLegs) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    EndEffectors e = standing(m);
    e[Effector::kLeftFoot] += 0.25 * (-m.up);
    e[Effector::kRightFoot] += 0.25 * (-m.up);
    BodyPose out;
    ASSERT_TRUE(solver.solve(e, out));
    EXPECT_FALSE(out.connected());
    EXPECT_TRUE(out.flags & (limbFlag(kLimbUnreachable, Limb::kLeftLeg) | kTorsoUnresolved));
    EXPECT_TRUE(out.flags & limbFlag(kLimbUnreachable, Limb::kRightLeg));
}

TEST(BodySolver, KneeFlexionLimitIsEnforced) {
    SkeletonModel m;
    m.kneeMaxFlexionDeg = 90;
    BodySolver solver(m, noSmoothing());
    EndEffectors e = standing(m);
    // Foot pulled up next to the hip: needs far more than 90 degrees of knee flexion.
    const Vec3 hip = e[Effector::kHead] - (m.headLength + m.spineLength) * m.up +
                     m.hipHalfWidth * Vec3(-1, 0, 0);
    e[Effector::kLeftFoot] = hip + Vec3(0, 0.12, 0.15);
    BodyPose out;
    ASSERT_TRUE(solver.solve(e, out));
    EXPECT_LE(out.flexionDeg[2], 90 + 1e-6);
    EXPECT_TRUE(out.flags & (limbFlag(kFlexionLimit, Limb::kLeftLeg) | kTorsoUnresolved));
    EXPECT_FALSE(out.connected());
}

TEST(BodySolver, MissingEffectorIsHeldAndReported) {
    const SkeletonModel m;
    BodySolver solver(m, noSmoothing());
    EndEffectors e = standing(m);
    BodyPose out;
    EndEffectors first = e;
    first.validMask = 0x1f & ~(1u << int(Effector::kLeftHand));
    EXPECT_FALSE(solver.solve(first, out));  // never seen: no pose
    ASSERT_TRUE(solver.solve(e, out));
    const Vec3 leftHand = out[Joint::kLeftHand];
    EndEffectors later = e;
    later[Effector::kLeftHand] = Vec3(100, 100, 100);  // garbage behind a cleared bit
    later.validMask = first.validMask;
    ASSERT_TRUE(solver.solve(later, out));
    EXPECT_TRUE(out.flags & effectorMissingFlag(Effector::kLeftHand));
    EXPECT_TRUE(out.connected());
    EXPECT_LT((out[Joint::kLeftHand] - leftHand).norm(), 1e-9);
}

// T-pose calibration, then the solver on that actor's motion: the calibrated model
// reproduces the actor's bone lengths.
TEST(BodySolver, CalibratedFromTPoseItReconstructsTheActor) {
    SkeletonModel actor;
    const double scale = 1.12;
    for (double* v : {&actor.headLength, &actor.spineLength, &actor.shoulderHalfWidth,
                      &actor.upperArmLength, &actor.forearmLength, &actor.hipHalfWidth,
                      &actor.thighLength, &actor.shinLength})
        *v *= scale;
    Mat3 torso;
    torso.col(0) = Vec3(-1, 0, 0);
    torso.col(1) = actor.up;
    torso.col(2) = torso.col(0).cross(torso.col(1));
    std::array<LimbPose, kLimbCount> tpose;
    tpose[0] = {torso.col(0), torso.col(0)};
    tpose[1] = {-torso.col(0), -torso.col(0)};
    tpose[2] = tpose[3] = {-actor.up, -actor.up};
    const BodyPose t = forwardKinematics(actor, Vec3(0.2, 0.0, 3), torso, tpose);
    EndEffectors e;
    for (int i = 0; i < kEffectorCount; ++i) e.position[i] = t[jointOf(Effector(i))];
    const SkeletonModel fitted = calibrateFromTPose(e);
    EXPECT_NEAR(fitted.headLength, actor.headLength, 1e-9);
    EXPECT_NEAR(fitted.spineLength, actor.spineLength, 1e-9);
    EXPECT_NEAR(fitted.upperArmLength, actor.upperArmLength, 1e-9);
    EXPECT_NEAR(fitted.forearmLength, actor.forearmLength, 1e-9);
    EXPECT_NEAR(fitted.thighLength, actor.thighLength, 1e-9);
    EXPECT_NEAR(fitted.shinLength, actor.shinLength, 1e-9);
    EXPECT_NEAR(fitted.hipHalfWidth, actor.hipHalfWidth, 1e-9);
    EXPECT_LT((fitted.up - actor.up).norm(), 1e-9);

    BodySolver solver(fitted, noSmoothing());
    std::mt19937 rng(5);
    for (int trial = 0; trial < 100; ++trial) {
        const auto sample = randomPose(rng, actor, true);
        BodyPose out;
        ASSERT_TRUE(solver.solve(sample.effectors, out));
        ASSERT_TRUE(out.connected());
        for (int j = 0; j < kJointCount; ++j)
            ASSERT_LT((out.joint[j] - sample.truth.joint[j]).norm(), 1e-6);
    }
}

TEST(BodySolver, NotATPoseIsRejectedWithAReason) {
    const SkeletonModel m;
    EndEffectors e = standing(m);  // arms hanging down
    try {
        calibrateFromTPose(e);
        FAIL() << "accepted arms hanging down as a T-pose";
    } catch (const std::invalid_argument& ex) {
        EXPECT_NE(std::string(ex.what()).find("arm span"), std::string::npos) << ex.what();
    }
    e.validMask = 0x0f;
    EXPECT_THROW(calibrateFromTPose(e), std::invalid_argument);
}

}  // namespace
}  // namespace st::body
