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
Encounter classifyEncounter(const MotionHistory& h, int k = 6, double tolerance = 0.25);

}  // namespace st::track
