#include "track/naive_tracker.h"

#include <cmath>

namespace st::track {

NaiveTracker::NaiveTracker(const TrackerConfig& config)
    : config_(config), segmenter_(config.segmenter), initialised_(config.targets.size(), 0) {
    observations_.resize(config.targets.size());
    for (size_t i = 0; i < observations_.size(); ++i) observations_[i].id = int(i);
}

void NaiveTracker::initialiseAt(int id, Point2 position) {
    observations_[size_t(id)].position = position;
    observations_[size_t(id)].state = TargetState::kTracked;
    initialised_[size_t(id)] = 1;
}

std::span<const Observation> NaiveTracker::update(const ImageView& frame) {
    blobs_.clear();
    if (segmenter_.process(frame, Rect{}, blobs_) != 0) return observations_;
    for (size_t i = 0; i < observations_.size(); ++i) {
        Observation& o = observations_[i];
        const int cls = config_.targets[i].colourClass;
        const Blob* best = nullptr;
        double bestScore = 1e300;
        for (const Blob& b : blobs_) {
            if (b.cls != cls) continue;
            // Not initialised: the largest blob; else the nearest.
            const double score = initialised_[i] ? std::hypot(b.cx - o.position.x, b.cy - o.position.y)
                                                 : -double(b.area);
            if (score < bestScore) {
                bestScore = score;
                best = &b;
            }
        }
        if (!best) {
            o.state = initialised_[i] ? TargetState::kPredicted : TargetState::kLost;
            o.confidence = 0;
            continue;
        }
        initialised_[i] = 1;
        o.position = {best->cx, best->cy};
        o.state = TargetState::kTracked;
        o.confidence = 1;
        o.area = best->area;
    }
    return observations_;
}

}  // namespace st::track
