#include "body/two_bone_ik.h"

#include <algorithm>
#include <cmath>

namespace st::body {

namespace {
constexpr double kPi = 3.14159265358979323846;

// Component of `v` perpendicular to the unit vector `dir`, normalised; false when v is
// (nearly) parallel to dir.
bool perpendicular(const Vec3& v, const Vec3& dir, Vec3& out) {
    const Vec3 p = v - v.dot(dir) * dir;
    const double n = p.norm();
    if (n < 1e-6 * std::max(1.0, v.norm())) return false;
    out = p / n;
    return true;
}
}  // namespace

TwoBoneSolution solveTwoBone(const TwoBoneProblem& p) {
    TwoBoneSolution s;
    const double a = p.upper, b = p.lower;
    const Vec3 toTarget = p.target - p.root;
    double d = toTarget.norm();
    Vec3 dir;
    if (d < 1e-9) {
        // No direction to the target: fold towards the pole, report it.
        s.degenerate = true;
        dir = p.fallbackPole.normalized();
        d = 0;
    } else {
        dir = toTarget / d;
    }
    // Reach: straight limb. Flexion limit: the middle joint's inner angle is at least
    // 180 - maxFlexion, so the root-end distance is at least dMin (law of cosines).
    const double dMax = a + b;
    const double innerMin = (180.0 - p.maxFlexionDeg) * kPi / 180.0;
    const double dMin = std::sqrt(std::max(0.0, a * a + b * b - 2 * a * b * std::cos(innerMin)));
    const double slack = p.tolerance * dMax;
    const double dc = std::clamp(d, dMin, dMax);
    s.unreachable = d > dMax + slack;
    s.flexionLimit = !s.degenerate && d < dMin - slack;

    if (!perpendicular(p.pole, dir, s.bendDir) && !perpendicular(p.fallbackPole, dir, s.bendDir)) {
        // Both poles along the limb: any perpendicular will do.
        const Vec3 any = std::abs(dir.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
        perpendicular(any, dir, s.bendDir);
    }
    // Angle at the root between root->target and root->middle.
    const double cosRoot = std::clamp((a * a + dc * dc - b * b) / (2 * a * dc), -1.0, 1.0);
    const double sinRoot = std::sqrt(std::max(0.0, 1 - cosRoot * cosRoot));
    s.middle = p.root + a * (cosRoot * dir + sinRoot * s.bendDir);
    s.end = p.root + dc * dir;
    s.hingeAxis = dir.cross(s.bendDir);
    const double cosInner = std::clamp((a * a + b * b - dc * dc) / (2 * a * b), -1.0, 1.0);
    s.flexionDeg = 180.0 - std::acos(cosInner) * 180.0 / kPi;
    s.residual = (s.end - p.target).norm();
    return s;
}

}  // namespace st::body
