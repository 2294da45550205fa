#pragma once
// Ground-truth skeletons for the round-trip tests: forward kinematics of random,
// plausible poses whose elbows and knees bend the way the solver's priors say
// (elbows back/down, knees forward) - the swivel of a limb about its root-to-end
// axis is not observable from five points, so a test can only hold the solver to
// the prior it states.
#include <random>

#include "body/body_solver.h"

namespace st::body::testing {

inline Vec3 randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> n;
    return Vec3(n(rng), n(rng), n(rng)).normalized();
}

struct PoseSample {
    BodyPose truth;
    EndEffectors effectors;
};

// `mirror`: right limbs mirror the left ones about the body's sagittal plane.
inline PoseSample randomPose(std::mt19937& rng, const SkeletonModel& m, bool mirror) {
    std::uniform_real_distribution<double> uni(0, 1);
    const double yaw = (uni(rng) * 2 - 1) * M_PI;
    const Vec3 up = m.up;
    const Vec3 lateral = Eigen::AngleAxisd(yaw, up) * Vec3(1, 0, 0);
    Mat3 torso;
    torso.col(0) = lateral;
    torso.col(1) = up;
    torso.col(2) = lateral.cross(up);
    const Vec3 forward = torso.col(2);
    const Vec3 pelvis(uni(rng) - 0.5, 0.2 * uni(rng), 2.5 + uni(rng));
    BodyPose rest = forwardKinematics(m, pelvis, torso, {});
    std::array<LimbPose, kLimbCount> limbs;
    for (int limb = 0; limb < kLimbCount; ++limb) {
        const bool arm = limb < 2;
        const double side = limb % 2 == 0 ? 1 : -1;
        const Joint root = std::array{Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftHip,
                                      Joint::kRightHip}[limb];
        Vec3 dir;
        if (mirror && limb % 2 == 1) {
            // Mirror the left limb's end: reflect its lateral component.
            const Vec3 leftEnd = rest.joint[index(limb == 1 ? Joint::kLeftHand : Joint::kLeftFoot)];
            const Vec3 leftRoot = rest.joint[index(limb == 1 ? Joint::kLeftShoulder : Joint::kLeftHip)];
            Vec3 rel = leftEnd - leftRoot;
            rel -= 2 * rel.dot(lateral) * lateral;
            const Vec3 target = rest.joint[index(root)] + rel;
            TwoBoneProblem p{rest.joint[index(root)], target,
                             arm ? m.upperArmLength : m.thighLength, arm ? m.forearmLength : m.shinLength,
                             arm ? Vec3(-forward - 0.5 * up) : Vec3(forward + 0.3 * up),
                             arm ? Vec3(side * lateral) : forward,
                             arm ? m.elbowMaxFlexionDeg : m.kneeMaxFlexionDeg, 0};
            const TwoBoneSolution s = solveTwoBone(p);
            limbs[limb] = {(s.middle - p.root).normalized(), (s.end - s.middle).normalized()};
            rest = forwardKinematics(m, pelvis, torso, limbs);
            continue;
        }
        if (arm) {
            // Anywhere outwards of the body: lateral component on the limb's side.
            do dir = randomUnit(rng);
            while (dir.dot(side * lateral) < 0.2);
        } else {
            // Within 50 degrees of straight down, leaning outwards.
            do dir = randomUnit(rng);
            while (dir.dot(-up) < std::cos(50 * M_PI / 180) || dir.dot(side * lateral) < 0.05);
        }
        const double a = arm ? m.upperArmLength : m.thighLength;
        const double b = arm ? m.forearmLength : m.shinLength;
        const double maxFlex = arm ? m.elbowMaxFlexionDeg : m.kneeMaxFlexionDeg;
        const double flex = (5 + uni(rng) * (maxFlex - 15)) * M_PI / 180;
        const double d = std::sqrt(a * a + b * b + 2 * a * b * std::cos(flex));
        TwoBoneProblem p{rest.joint[index(root)], rest.joint[index(root)] + d * dir, a, b,
                         arm ? Vec3(-forward - 0.5 * up) : Vec3(forward + 0.3 * up),
                         arm ? Vec3(side * lateral) : forward, maxFlex, 0};
        const TwoBoneSolution s = solveTwoBone(p);
        limbs[limb] = {(s.middle - p.root).normalized(), (s.end - s.middle).normalized()};
        rest = forwardKinematics(m, pelvis, torso, limbs);
    }
    PoseSample out;
    out.truth = rest;
    for (int e = 0; e < kEffectorCount; ++e)
        out.effectors.position[e] = rest.joint[index(jointOf(Effector(e)))];
    return out;
}

}  // namespace st::body::testing
