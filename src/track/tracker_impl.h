#pragma once
// The tracker's state and its private helpers, shared by tracker.cpp (per-frame flow,
// prediction, windows, association, re-acquisition, initialisation) and
// tracker_merge.cpp (targets inside merged blobs: paper 1 §4.3, §4.4). Not installed.

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "track/association.h"
#include "track/motion_model.h"
#include "track/overlap.h"
#include "track/tracker.h"

namespace st::track {
namespace detail {
struct TargetTrack {
    TargetSpec spec;
    bool initialised = false;
    TargetState state = TargetState::kLost;
    Point2 pos, predicted, velocity;
    Point2 reach;  // per axis: the largest motion of the last k frames
    MotionHistory history;
    double area = 0, radius = 0;
    double boxWidth = 0, boxHeight = 0;  // blob bounding box while isolated
    Rect window;
    OutlineTemplate outline;
    bool outlineWhole = false;  // the outline was taken from a blob inside the frame
    int unseen = 0;
    float confidence = 0;
    bool merged = false;
    bool sizeKnown = false;  // false after a click: the first blob sets the size
    // Stacked inside one blob with another target (paper 1 §4.4).
    bool collapsed = false;
    Point2 collapsedAt, expectedDirection;
    uint32_t stackedWith = 0;  // bit i: target i was stacked with it since it collapsed
    // The last blob it was measured in alone and whole (frame -1: none since reset):
    // what a blob of the same shape, larger or smaller, is compared with.
    BlobShape last;
    // Its own measurements, and the path they give while it is hidden inside a merge.
    MeasuredTrack measured;
    PathFit hiddenPath;
    int hiddenFrames = 0;
    bool heldBehind = false;  // the path ran out from behind the one in front: held there
};

// Bit of target i in a set of targets (those past 32 share the last one).
inline uint32_t targetBit(int i) { return 1u << unsigned(std::min(i, 31)); }

inline double radiusOf(double area) { return std::sqrt(std::max(area, 1.0) / M_PI); }

inline BlobShape shapeOf(const Blob& b, int64_t frame) {
    return {double(b.area), double(b.bbox.width), double(b.bbox.height), b.mu20, b.mu11, b.mu02, frame};
}

}  // namespace detail

using detail::radiusOf;
using detail::shapeOf;
using detail::TargetTrack;
using detail::targetBit;

struct Tracker::Impl {
    explicit Impl(TrackerConfig c)
        : config(std::move(c)),
          segmenter(config.segmenter),
          mask(config.width, config.height),
          previous(config.width, config.height) {}

    TrackerConfig config;
    Segmenter segmenter;
    FrameMask mask, previous;  // this and the last frame's windows (three-centroid)
    std::vector<Rect> maskWindows, previousWindows;
    std::vector<TargetTrack> targets;
    std::vector<Observation> observations;
    std::vector<Rect> windows;
    BlobList blobs{512};
    std::vector<EdgePoint> edges, scratch, pieceEdges;
    ShadingScratch shadingScratch;
    std::vector<std::vector<EdgePoint>> ownEdges;
    std::vector<AssociationTarget> assoc;
    AssociationResult assignment;
    Associator associator;
    std::vector<int> members;
    std::vector<uint8_t> claimed;
    TrackerStats stats;
    MotionParams motion;
    int64_t frameIndex = 0, lastFullScan = -1000000;
    bool reinitialise = true;
    const ImageView* frame = nullptr;  // the frame being tracked (during update())

    int64_t maxWindowArea() const {
        return int64_t(config.maxWindowFraction * double(config.width) * double(config.height));
    }
    Rect frameRect() const { return {0, 0, config.width, config.height}; }
    bool insideFrame(const Rect& r) const {
        return r.x > 0 && r.y > 0 && r.right() < config.width && r.bottom() < config.height;
    }

    // `p` kept within `margin` of the frame.
    Point2 nearFrame(Point2 p, double margin) const {
        return {std::clamp(p.x, -margin, config.width - 1 + margin), std::clamp(p.y, -margin, config.height - 1 + margin)};
    }

    void predict(TargetTrack& t) {
        // Eq. 3 (k-frame average) while the last positions were not measured alone:
        // estimates inside a merge are too noisy for eq. 2's difference of differences.
        const bool averaged = t.collapsed || t.state == TargetState::kPredicted || t.merged;
        t.velocity = averaged ? predictVelocityAveraged(t.history, motion) : predictVelocity(t.history, motion);
        if (t.unseen > 0) {
            // Unseen: keep the last known motion, fading, so the window does not run off.
            const double fade = std::pow(0.85, t.unseen);
            t.velocity = {t.velocity.x * fade, t.velocity.y * fade};
        }
        t.predicted = {t.pos.x + t.velocity.x, t.pos.y + t.velocity.y};
        if (t.hiddenPath.valid()) {
            // Hidden inside a merge: one step of the path of its own motion before it, from
            // where it was kept (the path may have run out of where it could be hidden).
            const Point2 next = t.hiddenPath.at(frameIndex), now = t.hiddenPath.at(frameIndex - 1);
            t.velocity = {next.x - now.x, next.y - now.y};
            t.predicted = t.heldBehind ? Point2{t.pos.x + t.velocity.x, t.pos.y + t.velocity.y} : next;
        } else if (t.collapsed) {
            // Nudged towards the side the cross/oppose rule expects, so that the two
            // ends of a separating blob are told apart.
            t.predicted.x += t.expectedDirection.x * 0.3 * t.radius;
            t.predicted.y += t.expectedDirection.y * 0.3 * t.radius;
        }
        if (t.unseen > 0) {
            // Gone past the frame's edge, it can only come back through that edge: it is
            // looked for there, not where its fading motion would carry it out of view.
            t.predicted = nearFrame(t.predicted, t.radius);
        }
        // Search window: from the current position, the motion either way (a reversal
        // lands up to one frame's motion behind) plus the blob and a margin (§4.2, §6.1).
        // The reach per axis is the largest motion of the last k frames, not only the
        // prediction: a target braking hard at a wall may come straight back as fast.
        t.reach = {std::abs(t.velocity.x), std::abs(t.velocity.y)};
        for (int k = 0; k < config.averageFrames; ++k) {
            const Point2 v = t.history.velocity(k);
            t.reach.x = std::max(t.reach.x, std::abs(v.x));
            t.reach.y = std::max(t.reach.y, std::abs(v.y));
        }
        const double grow = t.unseen * (2.0 + 0.25 * t.radius);
        double hx = t.reach.x + 1.5 * t.radius + config.windowMargin + grow;
        double hy = t.reach.y + 1.5 * t.radius + config.windowMargin + grow;
        const double limit = double(maxWindowArea());
        if (t.history.size() < 3 || !t.sizeKnown) {
            // Motion not known yet (just initialised): the largest window allowed.
            hx = 0.5 * std::sqrt(limit * config.width / config.height);
            hy = 0.5 * std::sqrt(limit * config.height / config.width);
        }
        if (4 * hx * hy > limit) {
            const double s = std::sqrt(limit / (4 * hx * hy));
            hx *= s;
            hy *= s;
        }
        const double cx = 0.5 * (t.pos.x + t.predicted.x), cy = 0.5 * (t.pos.y + t.predicted.y);
        t.window = intersect(withinLimit(Rect{int(std::floor(cx - hx)), int(std::floor(cy - hy)),
                                              int(2 * hx) + 1, int(2 * hy) + 1}),
                             frameRect());
    }

    // Unites overlapping windows so that every pixel is segmented once.
    void mergeWindows() {
        bool changed = true;
        while (changed) {
            changed = false;
            for (size_t i = 0; i < windows.size() && !changed; ++i)
                for (size_t k = i + 1; k < windows.size(); ++k)
                    if (!intersect(inflate(windows[i], 1), windows[k]).empty()) {
                        windows[i] = unite(windows[i], windows[k]);
                        windows.erase(windows.begin() + ptrdiff_t(k));
                        changed = true;
                        break;
                    }
        }
    }

    // `again`: the same frame once more (grown windows), the previous frame stays.
    void segment(const ImageView& frame, bool again = false) {
        if (!again) {
            std::swap(mask, previous);
            std::swap(maskWindows, previousWindows);
        }
        for (const Rect& w : maskWindows) mask.clear(w);
        maskWindows.clear();
        blobs.clear();
        for (size_t w = 0; w < windows.size(); ++w) {
            if (segmenter.process(frame, windows[w], blobs, int(w)) != 0) continue;
            mask.add(segmenter.mask(), segmenter.lastWindow());
            maskWindows.push_back(segmenter.lastWindow());
            stats.windowPixels += uint64_t(segmenter.lastWindow().area());
        }
    }

    // A blob cut by a window edge (not the frame's) has a wrong centroid: grow the
    // windows of the targets near it (within the area limit) and segment again.
    bool growWindowsForCutBlobs() {
        bool grown = false;
        for (const Blob& b : blobs) {
            const Rect& w = windows[size_t(b.window)];
            const Rect f = frameRect();
            const bool cut = (b.bbox.x == w.x && w.x > f.x) || (b.bbox.y == w.y && w.y > f.y) ||
                             (b.bbox.right() == w.right() && w.right() < f.right()) ||
                             (b.bbox.bottom() == w.bottom() && w.bottom() < f.bottom());
            if (!cut) continue;
            for (TargetTrack& t : targets) {
                if (t.window.empty() || intersect(t.window, b.bbox).empty()) continue;
                // The cut blob may extend up to a target diameter beyond the edge.
                Rect g = intersect(unite(t.window, inflate(b.bbox, int(2 * t.radius) + 3)), f);
                if (g.area() > maxWindowArea()) g = intersect(withinLimit(limitedAround(b.bbox)), f);
                if (!(g == t.window)) {
                    t.window = g;
                    grown = true;
                }
            }
        }
        return grown;
    }

    // `r` trimmed (about its centre) to the area limit, rounding included.
    Rect withinLimit(Rect r) const {
        while (r.area() > maxWindowArea()) {
            if (r.width * config.height >= r.height * config.width) {
                r.width -= 2;
                r.x += 1;
            } else {
                r.height -= 2;
                r.y += 1;
            }
        }
        return r;
    }

    // The largest window allowed, of the frame's aspect, centred on `r`.
    Rect limitedAround(const Rect& r) const {
        const double limit = double(maxWindowArea());
        const int w = int(std::sqrt(limit * config.width / config.height));
        const int h = int(limit / std::max(w, 1));
        return {r.x + r.width / 2 - w / 2, r.y + r.height / 2 - h / 2, w, h};
    }

    void buildWindows(bool fullFrame) {
        windows.clear();
        if (fullFrame) {
            windows.push_back(frameRect());
            return;
        }
        for (const TargetTrack& t : targets)
            if (t.initialised && t.state != TargetState::kLost && !t.window.empty()) windows.push_back(t.window);
        mergeWindows();
    }

    void update(const ImageView& frame);
    void measure();
    void measureGroup(int blobIndex);
    void reacquire(bool fullFrame);
    bool tpose(const ImageView& frame);
    void accept(TargetTrack& t, Point2 p, float confidence, bool merged);
    void unseen(TargetTrack& t);
    void collapse(TargetTrack& t);
    // Where a target measured going into a merge and not found in it now is, and
    // whether a sliver of its own outline placed it there.
    struct HiddenPlace {
        Point2 position;
        bool bySliver = false;
    };
    HiddenPlace hiddenPosition(TargetTrack& t, Point2 fallback, size_t a, size_t n,
                               std::span<const OutlineMatch> match, std::span<const uint8_t> done);
    // A sliver of a hidden target's outline (edges no found target explains) near `from`.
    bool findSliver(TargetTrack& t, Point2 from, size_t n, Point2& at);
    // A piece of a target hidden in `merge` showing apart from it (cut off by something
    // not of its colour): an unclaimed blob its outline matches near its prediction.
    bool findPiece(const TargetTrack& t, const Blob& merge, Point2& at);
    // Its outline matched on `edges` within a few pixels of `from`, by at least
    // minSliverEdges of its edge pixels: a part of it showing (slivers, pieces).
    bool sliverMatch(const TargetTrack& t, std::span<const EdgePoint> edges, Point2 from, double pull,
                     OutlineMatch& m) const;
    // `p` is where it could have got to: within `near`, its largest recent motion and 2 px
    // of its prediction (stacking, ties in explaining away).
    bool couldReach(const TargetTrack& t, Point2 p, double near) const;
    // The path a hidden target is carried on (fitPath of its measurements).
    PathFit pathOf(const TargetTrack& t) const;
    void resetTarget(TargetTrack& t, Point2 p, double area);
};

}  // namespace st::track
