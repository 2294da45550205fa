#pragma once
// Which blob each target is in this frame: a joint choice per cluster of targets whose
// candidate blobs overlap, so that a merge (several targets in one blob) and a split
// (a merged group resolving into blobs again) are decided for the group at once.

#include <cstdint>
#include <span>
#include <vector>

#include "track/tracker.h"
#include "vision/blob.h"

namespace st::track {

struct AssociationTarget {
    int cls = 0;
    Point2 predicted;
    double radius = 4;      // expected, pixels
    double area = 50;       // expected blob area
    double gate = 20;       // candidate blobs must come this close (bbox distance)
    // Predicted farther than this outside a blob's box, the target cannot be inside that
    // blob behind others of its colour (negative: no limit).
    double hiddenReach = -1;
    // Collapsed targets (stacked inside one blob, paper 1 §4.4): positions say nothing,
    // the expected direction away from `collapsedAt` does (cross or oppose).
    bool collapsed = false;
    Point2 collapsedAt;
    Point2 expectedDirection;  // unit vector, or zero
};

struct AssociationResult {
    std::vector<int> blobOf;  // per target: blob index or -1
};

class Associator {
public:
    static constexpr int kMaxCandidates = 4;
    static constexpr int kMaxClusterTargets = 6;

    // Assigns each target a blob of its class (or none); `out.blobOf` is resized once.
    void assign(std::span<const AssociationTarget> targets, std::span<const Blob> blobs,
                AssociationResult& out);

private:
    double clusterCost(std::span<const AssociationTarget> targets, std::span<const Blob> blobs,
                       std::span<const int> members, std::span<const int> choice) const;
    std::vector<std::array<int, kMaxCandidates>> candidates_;
    std::vector<int> candidateCount_, cluster_, members_, choice_, best_, bestChoice_;
};

double distanceToBox(Point2 p, const Rect& box);

}  // namespace st::track
