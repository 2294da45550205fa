#pragma once
// Motion prediction of one target in one camera (paper 1 §4.2, §4.4, eqs. 2 and 3).

#include <array>
#include <cstdint>

#include "track/tracker.h"

namespace st::track {

// The last positions of a target (newest first), fixed capacity: no allocation.
class MotionHistory {
public:
    static constexpr int kCapacity = 16;
    void clear() { count_ = 0; }
    void push(Point2 p) {
        head_ = (head_ + 1) % kCapacity;
        pos_[size_t(head_)] = p;
        if (count_ < kCapacity) ++count_;
    }
    int size() const { return count_; }
    // back = 0 is the newest position.
    Point2 at(int back) const { return pos_[size_t((head_ - back + kCapacity) % kCapacity)]; }
    // v(t - back) = C(t - back) - C(t - back - 1); zero where the history is too short.
    Point2 velocity(int back = 0) const;
    // The same history without its `n` newest positions.
    MotionHistory withoutNewest(int n) const {
        MotionHistory h;
        for (int b = count_ - 1; b >= n; --b) h.push(at(b));
        return h;
    }

private:
    std::array<Point2, kCapacity> pos_{};
    int head_ = 0, count_ = 0;
};

struct MotionParams {
    double acceleration = 0.5;  // a of eqs. 2 and 3
    int averageFrames = 4;      // k of eq. 3
    // The rules, each switchable so that tests can show what removing it breaks.
    bool reduceWhenDecelerating = true;
    bool removeInertiaOnReversal = true;
};

// Eq. 2 per axis: v(t+1) = v(t) + a (v(t) - v(t-1)), with a halved on an axis whose
// speed falls and the inertia term removed (v(t+1) = v(t)) on an axis whose direction
// reverses.
Point2 predictVelocity(const MotionHistory& h, const MotionParams& p);

// Eq. 3: the average velocity over the last k frames, A(t), and the velocity predicted
// from it, v(t+1) = A(t) + a (A(t) - v(t-1)).
Point2 averageVelocity(const MotionHistory& h, int k);
Point2 predictVelocityAveraged(const MotionHistory& h, const MotionParams& p);

// After two targets appear at one coordinate (eq. 3's test): did the target keep its
// speed into the meeting (it passes through: cross) or was it slowing down (it turns
// back: oppose)? The speed along the k-frame average direction over the newer half of
// the k frames is compared with the older half (the paper compares the average with
// the last frame's velocity; halves are less noisy); `tolerance` is the fraction of
// the older speed the newer may lose and still count as kept.
enum class Encounter : uint8_t { kCross, kOppose };
Encounter classifyEncounter(const MotionHistory& h, int k = 6, double tolerance = 0.12);

// A target's own measurements with their frame numbers, newest last: not the positions
// it was carried at while hidden, which only repeat the prediction.
class MeasuredTrack {
public:
    static constexpr int kCapacity = 12;
    struct Sample {
        int64_t frame = 0;
        Point2 p;
        double weight = 1;  // how much of the target its measurement saw
    };
    void clear() { count_ = 0; }
    void push(int64_t frame, Point2 p, double weight = 1) {
        if (count_ == kCapacity) {
            for (int i = 1; i < kCapacity; ++i) s_[size_t(i - 1)] = s_[size_t(i)];
            --count_;
        }
        s_[size_t(count_++)] = {frame, p, weight};
    }
    int size() const { return count_; }
    const Sample& at(int i) const { return s_[size_t(i)]; }  // 0 oldest
    const Sample& newest() const { return s_[size_t(count_ - 1)]; }

private:
    std::array<Sample, kCapacity> s_{};
    int count_ = 0;
};

// The path a hidden target is carried on through a merge (paper 1 §4.4: its motion
// before the overlap, not the blob's): per axis c0 + c1 tau + c2 tau^2, tau = frames
// after its last measurement, fitted by least squares to the measurements of the last
// `window` frames before it, each by its weight (a target mostly hidden already is
// measured off by a pixel or so, towards the part still seen). A quadratic (constant acceleration) follows a target
// braking into a meeting and turning back (oppose) as well as one slowing while passing
// through (cross); a line where there are too few measurements for the acceleration.
struct PathFit {
    int64_t frame = -1;  // last measurement; -1: no fit
    Point2 c0, c1, c2;
    bool stopped = false;  // come to a stop: at c0 from then on (TrackerConfig::stopStays)
    bool valid() const { return frame >= 0; }
    Point2 at(int64_t f) const {
        const double t = double(f - frame);
        return {c0.x + t * (c1.x + t * c2.x), c0.y + t * (c1.y + t * c2.y)};
    }
    Point2 velocityAt(int64_t f) const {
        const double t = double(f - frame);
        return {c1.x + 2 * t * c2.x, c1.y + 2 * t * c2.y};
    }
};
PathFit fitPath(const MeasuredTrack& track, int window = 8);

}  // namespace st::track
