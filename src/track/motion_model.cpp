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

PathFit fitPath(const MeasuredTrack& track, int window) {
    PathFit fit;
    if (track.size() == 0) return fit;
    const int64_t last = track.newest().frame;
    // Sums of tau^k (k = 0..4) and of tau^k x, tau^k y over the window's samples.
    double m[5] = {}, bx[3] = {}, by[3] = {};
    int n = 0;
    for (int i = 0; i < track.size(); ++i) {
        const MeasuredTrack::Sample& s = track.at(i);
        if (last - s.frame > window) continue;
        const double t = double(s.frame - last);
        double tk = s.weight;
        for (int k = 0; k < 5; ++k, tk *= t) {
            m[k] += tk;
            if (k < 3) {
                bx[k] += tk * s.p.x;
                by[k] += tk * s.p.y;
            }
        }
        ++n;
    }
    fit.frame = last;
    fit.c0 = track.newest().p;
    if (n < 3) {
        if (n == 2) {
            // Two samples: the line through them.
            const MeasuredTrack::Sample& a = track.at(track.size() - 2);
            const double dt = double(last - a.frame);
            fit.c1 = {(fit.c0.x - a.p.x) / dt, (fit.c0.y - a.p.y) / dt};
        }
        return fit;
    }
    // Normal equations [m0 m1 m2; m1 m2 m3; m2 m3 m4] c = b (Cramer's rule, 3 x 3);
    // with 3 samples the quadratic interpolates, which noise makes too lively: from 4.
    auto det3 = [](double a, double b, double c, double d, double e, double f, double g, double h, double i) {
        return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
    };
    const double d = det3(m[0], m[1], m[2], m[1], m[2], m[3], m[2], m[3], m[4]);
    if (n >= 4 && std::abs(d) > 1e-9) {
        auto solve = [&](const double* b, Point2& c0, Point2& c1, Point2& c2, bool isX) {
            const double v0 = det3(b[0], m[1], m[2], b[1], m[2], m[3], b[2], m[3], m[4]) / d;
            const double v1 = det3(m[0], b[0], m[2], m[1], b[1], m[3], m[2], b[2], m[4]) / d;
            const double v2 = det3(m[0], m[1], b[0], m[1], m[2], b[1], m[2], m[3], b[2]) / d;
            (isX ? c0.x : c0.y) = v0;
            (isX ? c1.x : c1.y) = v1;
            (isX ? c2.x : c2.y) = v2;
        };
        solve(bx, fit.c0, fit.c1, fit.c2, true);
        solve(by, fit.c0, fit.c1, fit.c2, false);
        return fit;
    }
    // A line: [m0 m1; m1 m2] c = b.
    const double dl = m[0] * m[2] - m[1] * m[1];
    if (std::abs(dl) < 1e-9) return fit;
    fit.c0 = {(bx[0] * m[2] - bx[1] * m[1]) / dl, (by[0] * m[2] - by[1] * m[1]) / dl};
    fit.c1 = {(m[0] * bx[1] - m[1] * bx[0]) / dl, (m[0] * by[1] - m[1] * by[0]) / dl};
    return fit;
}

}  // namespace st::track
