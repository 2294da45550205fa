#pragma once

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "render/scene.h"

namespace st::render {

// A position keyframe: where the object is at `time` (seconds).
struct Keyframe {
    double time;
    Eigen::Vector3d position;
};

// Moves between keyframes with a smoothstep in each segment: the object starts and
// stops at every keyframe (speed zero there), so every keyframe whose neighbours lie on
// the same side is a reversal. Held at the first/last position outside the range.
Motion stopAndGo(std::vector<Keyframe> keys);

// Passes through keyframes without stopping (cubic Hermite with Catmull-Rom tangents).
Motion smoothPath(std::vector<Keyframe> keys);

// Fixed position (and orientation).
Motion stationary(const Eigen::Vector3d& position,
                  const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());

// Sinusoidal swing: centre + amplitude * sin(2 pi f (t - t0) + phase) per axis.
Motion swing(const Eigen::Vector3d& centre, const Eigen::Vector3d& amplitude,
             double frequencyHz, double phase = 0, double startTime = 0);

// Back and forth along a segment at constant speed with instantaneous reversals at the
// ends (a triangle wave): the hardest case for inertia-based prediction.
Motion bounce(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double speed,
              double startTime = 0);

// A box whose long axis (its local z, half size 0.5 m nominal) runs from `start(t)` to
// `end(t)`, stopping `endInset` metres short of the end (a hand or foot sits there).
Motion limb(Motion start, Motion end, double endInset = 0);

// Piecewise: `first` before `switchTime`, `second` after (second sees absolute time).
Motion sequence(Motion first, double switchTime, Motion second);

}  // namespace st::render
