#include "track/motion_model.h"

#include <algorithm>
#include <cmath>

namespace st::track {

Point2 MotionHistory::velocity(int back) const {
    if (count_ < back + 2) return {};
    const Point2 a = at(back), b = at(back + 1);
    return {a.x - b.x, a.y - b.y};
}

namespace {

double predictAxis(double vNow, double vBefore, const MotionParams& p) {
    if (p.removeInertiaOnReversal && vNow * vBefore < 0) return vNow;
    double a = p.acceleration;
    if (p.reduceWhenDecelerating && std::abs(vNow) < std::abs(vBefore)) a *= 0.5;
    return vNow + a * (vNow - vBefore);
}

}  // namespace

Point2 predictVelocity(const MotionHistory& h, const MotionParams& p) {
    if (h.size() < 2) return {};
    const Point2 v = h.velocity(0);
    if (h.size() < 3) return v;
    const Point2 w = h.velocity(1);
    return {predictAxis(v.x, w.x, p), predictAxis(v.y, w.y, p)};
}

Point2 averageVelocity(const MotionHistory& h, int k) {
    const int n = std::min(k, h.size() - 1);
    if (n <= 0) return {};
    // The mean of n consecutive differences telescopes to (C(t) - C(t-n)) / n.
    const Point2 a = h.at(0), b = h.at(n);
    return {(a.x - b.x) / n, (a.y - b.y) / n};
}

Point2 predictVelocityAveraged(const MotionHistory& h, const MotionParams& p) {
    const Point2 avg = averageVelocity(h, p.averageFrames);
    if (h.size() < 3) return avg;
    const Point2 before = h.velocity(1);
    return {avg.x + p.acceleration * (avg.x - before.x), avg.y + p.acceleration * (avg.y - before.y)};
}

Encounter classifyEncounter(const MotionHistory& h, int k, double tolerance) {
    k = std::min(k, h.size() - 1);
    if (k < 2) return Encounter::kOppose;
    const Point2 avg = averageVelocity(h, k);
    const double speed = std::hypot(avg.x, avg.y);
    if (speed < 1e-9) return Encounter::kOppose;  // standing still: it stays on its side
    // The speed along the average's direction in the newer half of the k frames against
    // the older half: one frame's velocity alone is too noisy when the estimates come
    // from inside a merging blob.
    const int half = k / 2;
    auto along = [&](int from, int to) {  // (C(t - from) - C(t - to)) / (to - from), projected
        const Point2 a = h.at(from), b = h.at(to);
        return ((a.x - b.x) * avg.x + (a.y - b.y) * avg.y) / speed / double(to - from);
    };
    const double recent = along(0, half), older = along(half, k);
    return recent >= (1 - tolerance) * older ? Encounter::kCross : Encounter::kOppose;
}

}  // namespace st::track
