#include "track/tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "track/tracker_impl.h"

namespace st::track {

void Tracker::Impl::resetTarget(TargetTrack& t, Point2 p, double area) {
    t.initialised = true;
    t.state = TargetState::kTracked;
    t.pos = t.predicted = p;
    t.velocity = {};
    t.history.clear();
    t.history.push(p);
    t.area = area;
    t.boxWidth = t.boxHeight = 0;
    t.sizeKnown = area > 0;
    t.radius = radiusOf(area);
    t.unseen = 0;
    t.confidence = 1;
    t.collapsed = false;
    t.outline.clear();
    t.outlineWhole = false;
    t.last = {};
    t.measured.clear();
    t.measured.push(frameIndex, p);
    t.hiddenPath = {};
    t.hiddenFrames = 0;
}

void Tracker::Impl::accept(TargetTrack& t, Point2 p, float confidence, bool merged) {
    t.pos = p;
    t.history.push(p);
    t.state = TargetState::kTracked;
    t.unseen = 0;
    t.confidence = confidence;
    t.merged = merged;
    t.measured.push(frameIndex, p);
    t.hiddenPath = {};
    t.hiddenFrames = 0;
}

void Tracker::Impl::unseen(TargetTrack& t) {
    ++t.unseen;
    t.merged = false;
    if (t.unseen > config.maxPredictedFrames) {
        t.state = TargetState::kLost;
        t.confidence = 0;
        t.collapsed = false;
        return;
    }
    t.pos = t.predicted;
    // Only for one measured just before: one predicted for a while says nothing of where
    // its path goes. predict() follows the path from the next frame on.
    if (config.unseenPath && config.hiddenPath && !t.hiddenPath.valid() && t.measured.size() > 0 &&
        frameIndex - t.measured.newest().frame <= 2) {
        t.hiddenPath = pathOf(t);
        if (t.hiddenPath.valid()) t.pos = nearFrame(t.hiddenPath.at(frameIndex), t.radius);
    }
    t.history.push(t.pos);
    t.state = TargetState::kPredicted;
    t.confidence = float(0.3 * std::pow(0.9, t.unseen));
}

void Tracker::Impl::measure() {
    assoc.clear();
    for (const TargetTrack& t : targets) {
        AssociationTarget a;
        a.cls = t.spec.colourClass;
        a.predicted = t.predicted;
        a.radius = std::max(t.radius, 2.0);
        a.area = t.sizeKnown ? std::max(t.area, 4.0) : 0.0;  // 0: size not known, not scored
        // A reversal lands up to twice the frame's motion from the prediction.
        a.gate = (t.initialised && t.state != TargetState::kLost)
                     ? std::hypot(t.velocity.x, t.velocity.y) + std::hypot(t.reach.x, t.reach.y) + 1.5 * a.radius +
                           config.windowMargin +
                           t.unseen * (2.0 + 0.25 * t.radius)
                     : -1;  // not tracked: reacquire() decides
        if (a.gate > 0 && (t.history.size() < 3 || !t.sizeKnown))
            a.gate = std::max(a.gate, 0.5 * std::min(t.window.width, t.window.height));  // motion unknown
        a.hiddenReach = config.besideBlobRadii < 0 ? -1.0 : config.besideBlobRadii * a.radius;
        a.collapsed = t.collapsed;
        a.collapsedAt = t.collapsedAt;
        a.expectedDirection = t.expectedDirection;
        assoc.push_back(a);
    }
    associator.assign(assoc, blobs.blobs(), assignment);
    claimed.assign(blobs.size(), 0);
    for (size_t i = 0; i < targets.size(); ++i)
        if (assignment.blobOf[i] >= 0) claimed[size_t(assignment.blobOf[i])] = 1;
    for (size_t j = 0; j < blobs.size(); ++j) {
        if (!claimed[j]) continue;
        members.clear();
        for (size_t i = 0; i < targets.size(); ++i)
            if (assignment.blobOf[i] == int(j)) members.push_back(int(i));
        measureGroup(int(j));
    }
    for (size_t i = 0; i < targets.size(); ++i) {
        TargetTrack& t = targets[i];
        if (t.initialised && t.state != TargetState::kLost && assignment.blobOf[i] < 0) unseen(t);
    }
}

void Tracker::Impl::reacquire(bool fullFrame) {
    if (!fullFrame) return;
    // Lost or never-initialised targets take the unclaimed blob of their class nearest
    // their last position (largest first when there is none), of a plausible size.
    for (TargetTrack& t : targets) {
        if (t.initialised && t.state != TargetState::kLost) continue;
        int best = -1;
        double bestScore = 1e300;
        for (size_t j = 0; j < blobs.size(); ++j) {
            const Blob& b = blobs[j];
            if (claimed[j] || b.cls != t.spec.colourClass) continue;
            if (t.initialised && t.sizeKnown) {
                const double ratio = double(b.area) / std::max(t.area, 1.0);
                if (ratio < 0.4 || ratio > 2.5) continue;
            }
            const double score = t.initialised ? std::hypot(b.cx - t.pos.x, b.cy - t.pos.y) : -double(b.area);
            if (score < bestScore) {
                bestScore = score;
                best = int(j);
            }
        }
        if (best < 0) continue;
        claimed[size_t(best)] = 1;
        const Blob& b = blobs[size_t(best)];
        if (!insideFrame(b.bbox) && t.initialised && t.outlineWhole && t.outline.valid()) {
            // Coming back into view past the frame's edge: the outline and size it had
            // when last seen whole find it better than the cut blob (whose centroid is
            // off by up to half a radius) until it is whole again.
            OutlineTemplate whole = std::move(t.outline);
            const double area = t.area;
            resetTarget(t, {b.cx, b.cy}, area);
            t.outline = std::move(whole);
            t.outlineWhole = true;
            continue;
        }
        resetTarget(t, {b.cx, b.cy}, double(b.area));
        t.outline.build(mask, b.cls, b.bbox, {b.cx, b.cy}, scratch);
        t.outlineWhole = insideFrame(b.bbox);
    }
}

void Tracker::Impl::update(const ImageView& image) {
    frame = &image;
    ++stats.frames;
    if (reinitialise) {
        reinitialise = false;
        for (TargetTrack& t : targets) {
            t.initialised = false;
            t.state = TargetState::kLost;
        }
        bool allParts = !targets.empty();
        for (TargetTrack& t : targets) allParts &= t.spec.part != BodyPart::kNone;
        if (allParts) tpose(image);
        for (TargetTrack& t : targets)
            if (!t.initialised && t.spec.taught) {
                resetTarget(t, *t.spec.taught, 0);
                t.state = TargetState::kPredicted;  // measured below, where it was clicked
                t.radius = 8;
                t.area = M_PI * 64;
                t.sizeKnown = false;
            }
    }
    for (TargetTrack& t : targets)
        if (t.initialised && t.state != TargetState::kLost) predict(t);
    bool needScan = false;
    for (const TargetTrack& t : targets) needScan |= !t.initialised || t.state == TargetState::kLost;
    const bool fullFrame = needScan && frameIndex - lastFullScan >= config.reacquireEvery;
    if (fullFrame) {
        lastFullScan = frameIndex;
        ++stats.fullFrameScans;
    }
    buildWindows(fullFrame);
    segment(image);
    if (!fullFrame && growWindowsForCutBlobs()) {
        buildWindows(false);
        segment(image, true);
    }
    measure();
    reacquire(fullFrame);
    observations.clear();
    for (size_t i = 0; i < targets.size(); ++i) {
        const TargetTrack& t = targets[i];
        Observation o;
        o.id = int(i);
        o.position = t.pos;
        o.state = t.initialised ? t.state : TargetState::kLost;
        o.confidence = t.initialised ? t.confidence : 0;
        o.merged = t.merged;
        o.area = int64_t(std::lround(t.area));
        o.window = fullFrame ? Rect{} : t.window;
        observations.push_back(o);
    }
    ++frameIndex;
    frame = nullptr;
}

bool Tracker::Impl::tpose(const ImageView& frame) {
    windows.assign(1, frameRect());
    segment(frame);
    // Per colour class: the targets with body parts and as many of the largest blobs.
    std::vector<int> chosen;
    std::vector<std::pair<int, int>> labels;  // (target, blob)
    for (int cls = 0; cls < int(config.segmenter.classes.size()); ++cls) {
        std::vector<int> parts;
        for (size_t i = 0; i < targets.size(); ++i)
            if (targets[i].spec.colourClass == cls) parts.push_back(int(i));
        if (parts.empty()) continue;
        chosen.clear();
        for (size_t j = 0; j < blobs.size(); ++j)
            if (blobs[j].cls == cls) chosen.push_back(int(j));
        if (chosen.size() < parts.size()) return false;
        std::sort(chosen.begin(), chosen.end(), [&](int a, int b) { return blobs[size_t(a)].area > blobs[size_t(b)].area; });
        chosen.resize(parts.size());
        // Top to bottom: head first, feet last, hands between; left/right by x.
        std::sort(chosen.begin(), chosen.end(), [&](int a, int b) { return blobs[size_t(a)].cy < blobs[size_t(b)].cy; });
        auto take = [&](BodyPart part) {
            for (int i : parts)
                if (targets[size_t(i)].spec.part == part) return i;
            return -1;
        };
        size_t lo = 0, hi = chosen.size();
        if (int h = take(BodyPart::kHead); h >= 0) labels.push_back({h, chosen[lo++]});
        const int lf = take(BodyPart::kLeftFoot), rf = take(BodyPart::kRightFoot);
        if (lf >= 0 && rf >= 0 && hi - lo >= 2) {
            const int a = chosen[hi - 2], b = chosen[hi - 1];
            const bool aLeft = blobs[size_t(a)].cx < blobs[size_t(b)].cx;
            labels.push_back({lf, aLeft ? a : b});
            labels.push_back({rf, aLeft ? b : a});
            hi -= 2;
        }
        const int lh = take(BodyPart::kLeftHand), rh = take(BodyPart::kRightHand);
        if (lh >= 0 && rh >= 0 && hi - lo >= 2) {
            const int a = chosen[lo], b = chosen[lo + 1];
            const bool aLeft = blobs[size_t(a)].cx < blobs[size_t(b)].cx;
            labels.push_back({lh, aLeft ? a : b});
            labels.push_back({rh, aLeft ? b : a});
            // A T-pose has the head between the hands, above them.
            if (int h = take(BodyPart::kHead); h >= 0) {
                const Blob& head = blobs[size_t(chosen[0])];
                const double l = blobs[size_t(aLeft ? a : b)].cx, r = blobs[size_t(aLeft ? b : a)].cx;
                if (!(head.cx > l && head.cx < r)) return false;
            }
        }
    }
    if (labels.size() != targets.size()) return false;
    for (auto [i, j] : labels) {
        const Blob& b = blobs[size_t(j)];
        resetTarget(targets[size_t(i)], {b.cx, b.cy}, double(b.area));
        targets[size_t(i)].outline.build(mask, b.cls, b.bbox, {b.cx, b.cy}, scratch);
        targets[size_t(i)].outlineWhole = insideFrame(b.bbox);
    }
    return true;
}

Tracker::Tracker(TrackerConfig config) {
    if (config.width <= 0 || config.height <= 0)
        throw std::invalid_argument("tracker: width and height must be positive");
    if (config.segmenter.maxWidth < config.width || config.segmenter.maxHeight < config.height)
        throw std::invalid_argument("tracker: segmenter.maxWidth/maxHeight must cover the frame");
    if (config.averageFrames < 1 || config.averageFrames >= MotionHistory::kCapacity)
        throw std::invalid_argument("tracker: averageFrames must be 1..15");
    if (config.encounterFrames < 2 || config.encounterFrames >= MotionHistory::kCapacity)
        throw std::invalid_argument("tracker: encounterFrames must be 2..15");
    if (config.maxWindowFraction <= 0 || config.maxWindowFraction > 1)
        throw std::invalid_argument("tracker: maxWindowFraction must be in (0, 1]");
    if (config.reacquireEvery < 1) throw std::invalid_argument("tracker: reacquireEvery must be >= 1");
    if (config.pathFrames < 2 || config.pathFrames >= MeasuredTrack::kCapacity)
        throw std::invalid_argument("tracker: pathFrames must be 2..11");
    for (size_t i = 0; i < config.targets.size(); ++i) {
        const int c = config.targets[i].colourClass;
        if (c < 0 || c >= int(config.segmenter.classes.size()))
            throw std::invalid_argument("tracker: targets[" + std::to_string(i) + "] (" +
                                        config.targets[i].name + "): colourClass " + std::to_string(c) +
                                        " is not one of the " +
                                        std::to_string(config.segmenter.classes.size()) + " classes");
    }
    impl_ = std::make_unique<Impl>(std::move(config));
    impl_->motion.acceleration = impl_->config.acceleration;
    impl_->motion.averageFrames = impl_->config.averageFrames;
    for (const TargetSpec& s : impl_->config.targets) {
        TargetTrack t;
        t.spec = s;
        impl_->targets.push_back(std::move(t));
    }
    impl_->observations.reserve(impl_->targets.size());
    impl_->windows.reserve(impl_->targets.size() + 1);
}

Tracker::~Tracker() = default;

std::span<const Observation> Tracker::update(const ImageView& frame) {
    impl_->update(frame);
    return impl_->observations;
}

bool Tracker::initialiseFromTPose(const ImageView& frame) {
    impl_->reinitialise = false;
    return impl_->tpose(frame);
}

void Tracker::initialiseAt(int id, Point2 position) {
    if (id < 0 || id >= int(impl_->targets.size())) throw std::out_of_range("tracker: no target " + std::to_string(id));
    impl_->reinitialise = false;
    TargetTrack& t = impl_->targets[size_t(id)];
    impl_->resetTarget(t, position, M_PI * 64);
    t.sizeKnown = false;
    t.state = TargetState::kPredicted;  // measured at the next update
}

void Tracker::requestReinitialisation() { impl_->reinitialise = true; }
const TrackerConfig& Tracker::config() const { return impl_->config; }
const TrackerStats& Tracker::stats() const { return impl_->stats; }
std::span<const Rect> Tracker::windows() const { return impl_->windows; }

}  // namespace st::track
