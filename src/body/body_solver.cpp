#include "body/body_solver.h"

#include <algorithm>
#include <cmath>

namespace st::body {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 perpendicularTo(const Vec3& v, const Vec3& unitAxis) { return v - v.dot(unitAxis) * unitAxis; }

// Any unit vector perpendicular to `axis`.
Vec3 anyPerpendicular(const Vec3& axis) {
    const Vec3 seed = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    return perpendicularTo(seed, axis).normalized();
}

struct LimbJoints {
    Joint root, middle, end;
    Effector effector;
};
constexpr std::array<LimbJoints, kLimbCount> kLimbs = {{
    {Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftHand, Effector::kLeftHand},
    {Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightHand, Effector::kRightHand},
    {Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftFoot, Effector::kLeftFoot},
    {Joint::kRightHip, Joint::kRightKnee, Joint::kRightFoot, Effector::kRightFoot},
}};

bool isArm(int limb) { return limb < 2; }

double flexionMinDistance(double a, double b, double maxFlexionDeg) {
    const double inner = (180.0 - maxFlexionDeg) * kPi / 180.0;
    return std::sqrt(std::max(0.0, a * a + b * b - 2 * a * b * std::cos(inner)));
}

}  // namespace

BodySolver::BodySolver(const SkeletonModel& model) : BodySolver(model, Options{}) {}

BodySolver::BodySolver(const SkeletonModel& model, const Options& options)
    : model_(model), opt_(options) {
    model_.validate();
    for (auto& f : filters_) f = OneEuroFilter(opt_.filter);
}

void BodySolver::reset() {
    for (auto& f : filters_) f.reset();
    seen_ = 0;
    lastLateral_.setZero();
}

// Places pelvis, neck and the torso frame. The head is rigidly attached to the neck
// along the spine, so the pelvis lies on a sphere around the head; it starts upright
// below the head (model.up) and is moved on that sphere until every limb's root can
// reach its end effector (within the flexion limits) - alternating projections, a
// handful of iterations. With five points the torso lean is otherwise unobservable;
// upright-unless-forced is the least surprising choice for animation.
// Returns the largest remaining violation as a fraction of the limb's reach.
double BodySolver::fitTorso(const EndEffectors& e, const Vec3& lateralHint, BodyPose& out) const {
    const SkeletonModel& m = model_;
    const Vec3 u = m.up;
    const Vec3 head = e[Effector::kHead];
    const double radius = m.headLength + m.spineLength;
    const double reach[kLimbCount] = {m.armReach(), m.armReach(), m.legReach(), m.legReach()};
    const double nearest[kLimbCount] = {
        flexionMinDistance(m.upperArmLength, m.forearmLength, m.elbowMaxFlexionDeg),
        flexionMinDistance(m.upperArmLength, m.forearmLength, m.elbowMaxFlexionDeg),
        flexionMinDistance(m.thighLength, m.shinLength, m.kneeMaxFlexionDeg),
        flexionMinDistance(m.thighLength, m.shinLength, m.kneeMaxFlexionDeg)};

    Vec3 pelvis = head - radius * u;
    Vec3 spine = u, lateral = lateralHint, neck;
    auto frame = [&] {
        spine = (head - pelvis) / radius;
        Vec3 l = perpendicularTo(lateralHint, spine);
        lateral = l.norm() > 1e-6 ? l.normalized() : anyPerpendicular(spine);
        neck = head - m.headLength * spine;
    };
    double worst = 0;
    for (int it = 0; it <= opt_.torsoIterations; ++it) {
        frame();
        Vec3 move = Vec3::Zero();
        worst = 0;
        for (int limb = 0; limb < kLimbCount; ++limb) {
            const double side = (limb % 2 == 0) ? 1.0 : -1.0;
            const Vec3 root = isArm(limb) ? neck + side * m.shoulderHalfWidth * lateral
                                          : pelvis + side * m.hipHalfWidth * lateral;
            const Vec3 toEnd = e[kLimbs[limb].effector] - root;
            const double d = toEnd.norm();
            double excess = 0;
            // Out of reach pulls the torso along; too close (flexion limit) only pushes
            // the pelvis for the legs - a hand on the chest must not tip the torso over.
            if (d > reach[limb]) excess = d - reach[limb];
            else if (!isArm(limb) && d < nearest[limb]) excess = d - nearest[limb];
            worst = std::max(worst, std::abs(excess) / reach[limb]);
            if (excess == 0 || d < 1e-9) continue;
            // Moving the pelvis by x moves the neck by x * headLength / radius.
            const double lever = isArm(limb) ? radius / m.headLength : 1.0;
            move += excess * lever * (toEnd / d);
        }
        if (move.squaredNorm() < 1e-14 || it == opt_.torsoIterations) break;
        pelvis += 0.8 * move;
        pelvis = head + radius * (pelvis - head).normalized();
    }
    frame();
    out.torso.col(0) = lateral;
    out.torso.col(1) = spine;
    out.torso.col(2) = lateral.cross(spine);
    out.joint[index(Joint::kPelvis)] = pelvis;
    out.joint[index(Joint::kNeck)] = neck;
    out.joint[index(Joint::kHead)] = head;
    out.joint[index(Joint::kLeftShoulder)] = neck + m.shoulderHalfWidth * lateral;
    out.joint[index(Joint::kRightShoulder)] = neck - m.shoulderHalfWidth * lateral;
    out.joint[index(Joint::kLeftHip)] = pelvis + m.hipHalfWidth * lateral;
    out.joint[index(Joint::kRightHip)] = pelvis - m.hipHalfWidth * lateral;
    return worst;
}

// The body's lateral axis comes from the feet and hands (left minus right). When the
// torso that axis gives cannot reach every end effector, the axis is turned about
// `up` in growing steps to the nearest heading that can: a valid skeleton is preferred
// to a flagged one as long as one exists close to the observed heading.
void BodySolver::placeTorso(const EndEffectors& e, BodyPose& out) {
    const Vec3 u = model_.up;
    Vec3 hint = (e[Effector::kLeftFoot] - e[Effector::kRightFoot]) +
                opt_.handLateralWeight * (e[Effector::kLeftHand] - e[Effector::kRightHand]);
    hint = perpendicularTo(hint, u);
    if (hint.norm() < 1e-3) hint = lastLateral_.norm() > 0 ? lastLateral_ : anyPerpendicular(u);
    hint.normalize();
    // Search for an exact fit; within the tolerance is still "connected".
    const double tol = model_.reachTolerance, exact = 1e-7;
    double best = fitTorso(e, hint, out);
    if (best > exact) {
        BodyPose trial = out;
        Vec3 bestHint = hint;
        for (int step = 1; step <= opt_.headingSearchSteps && best > exact; ++step) {
            for (double sign : {1.0, -1.0}) {
                const double angle = sign * step * opt_.headingSearchStepDeg * kPi / 180;
                const Vec3 h = Eigen::AngleAxisd(angle, u) * hint;
                const double v = fitTorso(e, h, trial);
                if (v < best - 1e-12) {
                    best = v;
                    bestHint = h;
                    if (best <= exact) break;
                }
            }
        }
        fitTorso(e, bestHint, out);
    }
    if (best > tol) out.flags |= kTorsoUnresolved;
    lastLateral_ = out.torso.col(0);
}

bool BodySolver::solve(const EndEffectors& measured, BodyPose& out) {
    out = BodyPose{};
    out.timestampNs = measured.timestampNs;
    EndEffectors e = measured;
    for (int i = 0; i < kEffectorCount; ++i) {
        const auto eff = static_cast<Effector>(i);
        if (measured.valid(eff) && measured.position[i].allFinite()) {
            seen_ |= uint8_t(1u << i);
            if (opt_.smooth)
                for (int c = 0; c < 3; ++c)
                    e.position[i][c] = filters_[i * 3 + c].filter(measured.position[i][c],
                                                                  measured.timestampNs);
        } else {
            out.flags |= effectorMissingFlag(eff);
            e.position[i] = last_.position[i];
        }
    }
    if ((seen_ & 0x1f) != 0x1f) return false;
    last_ = e;

    placeTorso(e, out);
    const SkeletonModel& m = model_;
    const Vec3 spine = out.torso.col(1), forward = out.torso.col(2), lateral = out.torso.col(0);
    for (int limb = 0; limb < kLimbCount; ++limb) {
        const LimbJoints& lj = kLimbs[limb];
        const double side = (limb % 2 == 0) ? 1.0 : -1.0;
        TwoBoneProblem p;
        p.root = out.joint[index(lj.root)];
        p.target = e[lj.effector];
        p.tolerance = m.reachTolerance;
        if (isArm(limb)) {
            // Elbows point backwards and down; arms folded straight back bend outwards.
            p.upper = m.upperArmLength;
            p.lower = m.forearmLength;
            p.pole = -forward - 0.5 * spine;
            p.fallbackPole = side * lateral;
            p.maxFlexionDeg = m.elbowMaxFlexionDeg;
        } else {
            // Knees point forwards (and up, for a leg raised forwards).
            p.upper = m.thighLength;
            p.lower = m.shinLength;
            p.pole = forward + 0.3 * spine;
            p.fallbackPole = forward;
            p.maxFlexionDeg = m.kneeMaxFlexionDeg;
        }
        const TwoBoneSolution s = solveTwoBone(p);
        out.joint[index(lj.middle)] = s.middle;
        out.joint[index(lj.end)] = s.end;
        out.hinge[limb] = s.hingeAxis;
        out.flexionDeg[limb] = s.flexionDeg;
        out.residual[limb] = s.residual;
        if (s.unreachable) out.flags |= limbFlag(kLimbUnreachable, Limb(limb));
        if (s.flexionLimit) out.flags |= limbFlag(kFlexionLimit, Limb(limb));
    }

    // Every bone must have its model length; anything else is a numerical failure.
    const double expected[kJointCount] = {
        0, m.spineLength, m.headLength, m.shoulderHalfWidth, m.upperArmLength, m.forearmLength,
        m.shoulderHalfWidth, m.upperArmLength, m.forearmLength, m.hipHalfWidth, m.thighLength,
        m.shinLength, m.hipHalfWidth, m.thighLength, m.shinLength};
    for (int j = 1; j < kJointCount; ++j) {
        const double len = (out.joint[j] - out.joint[index(parentOf(Joint(j)))]).norm();
        if (!(std::abs(len - expected[j]) <= 1e-6 * (1 + expected[j]))) out.flags |= kBoneLength;
    }
    return true;
}

BodyPose forwardKinematics(const SkeletonModel& m, const Vec3& pelvis, const Mat3& torso,
                           const std::array<LimbPose, kLimbCount>& limbs) {
    BodyPose p;
    p.torso = torso;
    const Vec3 lateral = torso.col(0), spine = torso.col(1);
    const Vec3 neck = pelvis + m.spineLength * spine;
    p.joint[index(Joint::kPelvis)] = pelvis;
    p.joint[index(Joint::kNeck)] = neck;
    p.joint[index(Joint::kHead)] = neck + m.headLength * spine;
    p.joint[index(Joint::kLeftShoulder)] = neck + m.shoulderHalfWidth * lateral;
    p.joint[index(Joint::kRightShoulder)] = neck - m.shoulderHalfWidth * lateral;
    p.joint[index(Joint::kLeftHip)] = pelvis + m.hipHalfWidth * lateral;
    p.joint[index(Joint::kRightHip)] = pelvis - m.hipHalfWidth * lateral;
    for (int limb = 0; limb < kLimbCount; ++limb) {
        const LimbJoints& lj = kLimbs[limb];
        const double a = isArm(limb) ? m.upperArmLength : m.thighLength;
        const double b = isArm(limb) ? m.forearmLength : m.shinLength;
        const Vec3 mid = p.joint[index(lj.root)] + a * limbs[limb].upperDir.normalized();
        p.joint[index(lj.middle)] = mid;
        p.joint[index(lj.end)] = mid + b * limbs[limb].lowerDir.normalized();
        const Vec3 h = limbs[limb].lowerDir.cross(limbs[limb].upperDir);
        const double c = std::clamp(limbs[limb].upperDir.normalized().dot(limbs[limb].lowerDir.normalized()), -1.0, 1.0);
        p.flexionDeg[limb] = std::acos(c) * 180.0 / kPi;
        p.hinge[limb] = h.norm() > 1e-9 ? Vec3(h.normalized())
                                        : Vec3(isArm(limb) ? spine : Vec3(-lateral));
    }
    return p;
}

}  // namespace st::body
