#pragma once
// The baseline the paper improves on: every frame segmented whole, each target takes
// the blob of its colour nearest to where it was last seen. No prediction, no search
// windows, no overlap handling (two targets may take one blob). Same interface and
// output as Tracker, so the two run side by side on the same frames.

#include <span>
#include <vector>

#include "track/tracker.h"

namespace st::track {

class NaiveTracker {
public:
    explicit NaiveTracker(const TrackerConfig& config);
    // Initial positions (T-pose or taught), as for Tracker::initialiseAt.
    void initialiseAt(int id, Point2 position);
    std::span<const Observation> update(const ImageView& frame);

private:
    TrackerConfig config_;
    Segmenter segmenter_;
    BlobList blobs_{512};
    std::vector<Observation> observations_;
    std::vector<uint8_t> initialised_;
};

}  // namespace st::track
