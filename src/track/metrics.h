#pragma once
// Tracking quality against ground truth: per-target 2-D error, coverage, identity swaps,
// frames lost, re-acquisition delay. Independent of where the truth comes from (the
// renderer in tests, a hand-labelled sequence for a user checking a box).

#include <span>
#include <string>
#include <vector>

#include "track/tracker.h"

namespace st::track {

struct TruthPoint {
    Point2 position;       // true projection of the target's centre
    double radius = 0;     // apparent radius (pixels), e.g. sqrt(silhouette / pi)
    bool evaluated = false;  // in the image and not fully occluded
    int group = 0;         // targets of one group can be confused (same colour class)
};

struct TargetMetrics {
    int evaluatedFrames = 0;
    int withinTolerance = 0;
    int framesLost = 0;        // evaluated but reported lost
    int swaps = 0;             // times its estimate moved onto another target
    int reacquisitions = 0;    // reappearances after full occlusion
    int worstReacquisition = 0;  // frames from reappearing to within tolerance
    double meanError = 0, maxError = 0;
};

struct TrackingMetrics {
    std::vector<TargetMetrics> targets;
    int frames = 0;
    int evaluatedFrames = 0;   // frames with at least one evaluated target
    int framesAllWithin = 0;   // ... where every evaluated target is within tolerance
    int swaps = 0;
    int framesLost = 0;
    int worstReacquisition = 0;
    double coverage() const { return evaluatedFrames ? double(framesAllWithin) / evaluatedFrames : 0; }
};

class MetricsAccumulator {
public:
    explicit MetricsAccumulator(int targets, double tolerance = 2.0);
    // One frame: the truth and the tracker's observations (indexed by id; a missing id
    // counts as not reported).
    void add(std::span<const TruthPoint> truth, std::span<const Observation> observations);
    TrackingMetrics result() const;

private:
    double tolerance_;
    TrackingMetrics m_;
    std::vector<double> errorSum_;
    std::vector<uint8_t> wrong_;      // estimate currently on another target
    std::vector<int> hiddenFor_;      // frames not evaluated in a row
    std::vector<int> reappearing_;    // frames since reappearing, -1 when not pending
};

}  // namespace st::track
