#include "track/tracker.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "track/association.h"
#include "track/motion_model.h"
#include "track/overlap.h"

namespace st::track {
namespace {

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
uint32_t targetBit(int i) { return 1u << unsigned(std::min(i, 31)); }

double radiusOf(double area) { return std::sqrt(std::max(area, 1.0) / M_PI); }

BlobShape shapeOf(const Blob& b, int64_t frame) {
    return {double(b.area), double(b.bbox.width), double(b.bbox.height), b.mu20, b.mu11, b.mu02, frame};
}

}  // namespace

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
    std::vector<EdgePoint> edges, scratch;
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
    // Where a target measured going into a merge and not found in it now is.
    Point2 hiddenPosition(TargetTrack& t, Point2 fallback, const Rect& blobBox, size_t a, size_t n,
                          std::span<const OutlineMatch> match,
                          std::span<const uint8_t> done);
    void resetTarget(TargetTrack& t, Point2 p, double area);
};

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
    t.history.push(t.pos);
    t.state = TargetState::kPredicted;
    t.confidence = float(0.3 * std::pow(0.9, t.unseen));
}

void Tracker::Impl::measureGroup(int j) {
    const Blob& b = blobs[size_t(j)];
    if (members.size() == 1) {
        TargetTrack& t = targets[size_t(members[0])];
        const double ratio = double(b.area) / std::max(t.area, 1.0);
        // Merge detection: the blob is larger than the target was (area), or wider or
        // taller (a same-coloured neighbour overlapping it mostly adds little area).
        const bool boxed = t.boxWidth <= 0 || config.mergeAreaRatio > 1e6 ||
                           (b.bbox.width <= t.boxWidth + 2.5 && b.bbox.height <= t.boxHeight + 2.5);
        // Cut by the frame's edge: the blob's centroid is off, the visible outline is not.
        const bool inside = insideFrame(b.bbox);
        const bool expectedSize = ratio <= config.mergeAreaRatio && ratio >= config.partialAreaRatio && boxed && inside;
        // Larger or smaller than expected, but the same shape as the last time it was
        // alone, scaled: nearing or leaving the camera faster than the smoothed size
        // follows, neither merged nor partly hidden.
        const bool scaled = config.scaledShapeRule && inside && !expectedSize &&
                            sameShapeScaled(t.last, b, int(std::min<int64_t>(frameIndex - t.last.frame, 3)));
        // Seen only cut by the frame's edge so far (then its outline is no better than the
        // blob's centroid): its size is not known, the blob grows as it comes into view (as
        // fast as it moves), and when first whole, that is its size.
        const bool entering = !inside && !t.outlineWhole && ratio > 1.0 && ratio <= config.mergeAreaRatio;
        const bool sized = expectedSize || scaled || entering;
        if (!t.sizeKnown) t.area = double(b.area);
        // Smaller but showing its whole outline (moving away from the camera): alone.
        bool whole = false;
        if (!sized && ratio < 1 && boxed && inside && t.outline.valid()) {
            edges.clear();
            collectEdges(mask, b.cls, inflate(b.bbox, 1), edges);
            // Moving away shrinks the blob about its centre: the centroid stays where it
            // was predicted. A prop or the frame's edge cutting it off moves the centroid.
            const bool shrunkInPlace = std::hypot(b.cx - t.predicted.x, b.cy - t.predicted.y) < 0.6;
            whole = shrunkInPlace || matchOutline(t.outline, edges, t.predicted, 6).support >= 0.85;
        }
        if (sized || whole || !t.outline.valid() || !t.sizeKnown) {
            t.sizeKnown = true;
            Point2 p{b.cx, b.cy};
            if (config.threeCentroid) p = threeCentroid(previous, mask, b.cls, b.bbox);
            accept(t, p, 1.0f, false);
            t.area += 0.3 * (double(b.area) - t.area);
            if (scaled) {
                // The size has changed: the lagging average would call the next frame a merge.
                t.area = double(b.area);
                t.boxWidth = 0;
            }
            t.radius = radiusOf(t.area);
            t.last = inside ? shapeOf(b, frameIndex) : BlobShape{};
            if (t.boxWidth <= 0) {
                t.boxWidth = b.bbox.width;
                t.boxHeight = b.bbox.height;
            }
            t.boxWidth += 0.5 * (b.bbox.width - t.boxWidth);
            t.boxHeight += 0.5 * (b.bbox.height - t.boxHeight);
            t.outline.build(mask, b.cls, b.bbox, {b.cx, b.cy}, scratch);
            t.outlineWhole = inside;
            if (t.collapsed) ++stats.splits;
            t.collapsed = false;
            return;
        }
    }
    // Merged (several targets, or one with a distractor / partly hidden): find each by
    // its outline; boundary elimination gives every edge pixel to one target first.
    stats.merges += members.size();
    edges.clear();
    collectEdges(mask, b.cls, inflate(b.bbox, 1), edges);
    ownEdges.resize(std::max(ownEdges.size(), members.size()));
    std::array<OutlineMatch, Associator::kMaxClusterTargets> match{};
    const size_t n = std::min(members.size(), match.size());
    auto rangeOf = [](const TargetTrack& t) {
        // Wider the longer it has been hidden: the prediction drifts.
        return std::clamp(int(4 + 0.5 * std::hypot(t.velocity.x, t.velocity.y) + 2 * t.unseen + t.hiddenFrames), 4, 16);
    };
    for (size_t a = 0; a < n; ++a) {
        const TargetTrack& t = targets[size_t(members[a])];
        match[a] = matchOutline(t.outline, edges, t.predicted, rangeOf(t));
    }
    // Boundary elimination by explaining away (Fig. 12, 13): the target whose outline
    // the edges support best takes the edge pixels it explains; the others are found
    // again among the edges left, so no edge pixel counts for two targets and a
    // target hidden behind the others, having no edges of its own, is not "found" on
    // theirs. The front target (whole outline visible) goes first.
    std::array<double, Associator::kMaxClusterTargets> own{};
    std::array<uint8_t, Associator::kMaxClusterTargets> done{};
    const std::array<OutlineMatch, Associator::kMaxClusterTargets> first = match;
    for (size_t a = 0; a < n; ++a) own[a] = match[a].support;
    if (n > 1) {
        ownEdges[0].assign(edges.begin(), edges.end());
        std::vector<EdgePoint>& remaining = ownEdges[0];
        // Rounds of: match the targets not found yet on `remaining`, the best supported
        // (at least `minSupport`) is found and takes the edge pixels its outline explains.
        std::array<uint8_t, Associator::kMaxClusterTargets> eligible;
        eligible.fill(1);
        auto explainAway = [&](double minSupport, bool rematchFirst) {
            for (size_t round = 0; round < n; ++round) {
                int pick = -1;
                for (size_t a = 0; a < n; ++a) {
                    if (done[a] || !eligible[a] || !targets[size_t(members[a])].outline.valid()) continue;
                    if (round > 0 || rematchFirst)
                        match[a] = matchOutline(targets[size_t(members[a])].outline, remaining,
                                                targets[size_t(members[a])].predicted, rangeOf(targets[size_t(members[a])]));
                    own[a] = match[a].support;
                    if (pick < 0 || own[a] > own[size_t(pick)]) pick = int(a);
                }
                if (pick < 0 || own[size_t(pick)] < minSupport) break;
                done[size_t(pick)] = 1;
                const OutlineTemplate& o = targets[size_t(members[size_t(pick)])].outline;
                const int dx = int(std::lround(match[size_t(pick)].centre.x - o.centre().x));
                const int dy = int(std::lround(match[size_t(pick)].centre.y - o.centre().y));
                std::erase_if(remaining, [&](const EdgePoint& e) { return o.distance(e.x, e.y, dx, dy) <= 1.5f; });
            }
        };
        explainAway(config.minOwnSupport, false);
        // Only a target smaller than one found (a hand on the face) is looked for on
        // shading: targets of one size stacked are the cross / oppose rule's, and a box's
        // faces shade differently inside its own outline.
        bool hidden = false;
        for (size_t a = 0; a < n; ++a) {
            const TargetTrack& h = targets[size_t(members[a])];
            eligible[a] = 0;
            if (done[a] || !h.outline.valid()) continue;
            for (size_t f = 0; f < n; ++f) {
                const double rf = targets[size_t(members[f])].radius;
                if (done[f] && h.radius < 0.8 * rf)
                    eligible[a] = 1;
            }
            hidden |= eligible[a] != 0;
        }
        if (hidden && config.shadingEdges && frame) {
            // Inside the others' silhouette (a hand over the face) a target has no edge in
            // the class mask; its rim still shows as a step in shading. Those steps that
            // the found targets' outlines explain (their own rims, shaded towards the
            // edge) are theirs; the rest join the mask edges left, and the targets not
            // found yet are matched again on both.
            scratch.clear();
            collectShadingEdges(*frame, mask, b.cls, b.bbox, config.shadingContrast, scratch);
            std::erase_if(scratch, [&](const EdgePoint& e) {
                for (size_t a = 0; a < n; ++a) {
                    if (!done[a]) continue;
                    const OutlineTemplate& o = targets[size_t(members[a])].outline;
                    const int dx = int(std::lround(match[a].centre.x - o.centre().x));
                    const int dy = int(std::lround(match[a].centre.y - o.centre().y));
                    if (o.distance(e.x, e.y, dx, dy) <= 3.5f) return true;
                }
                return false;
            });
            remaining.insert(remaining.end(), scratch.begin(), scratch.end());
            explainAway(config.minShadingSupport, true);
        }
        for (size_t a = 0; a < n; ++a)
            if (!done[a]) own[a] = 0;
    }
    const bool anyOutline = std::any_of(members.begin(), members.end(),
                                        [&](int m) { return targets[size_t(m)].outline.valid(); });
    if (!anyOutline && n == 2) {
        // No outline yet (initialised merged): the paper's 1/4 - 3/4 split, ordered as
        // the predictions are along the blob's longer side.
        const auto q = quarterSplit(b.bbox);
        TargetTrack& t0 = targets[size_t(members[0])];
        TargetTrack& t1 = targets[size_t(members[1])];
        const bool wide = b.bbox.width >= b.bbox.height;
        const bool firstIsLow = wide ? t0.predicted.x <= t1.predicted.x : t0.predicted.y <= t1.predicted.y;
        accept(t0, q[firstIsLow ? 0 : 1], 0.5f, true);
        accept(t1, q[firstIsLow ? 1 : 0], 0.5f, true);
        return;
    }
    // Stacked: a target not found on edges of its own whose outline first matched
    // where a found one's did - "appears at the same coordinate" (§4.4). Both are then
    // collapsed: their identities come back by the cross / oppose rule.
    std::array<int, Associator::kMaxClusterTargets> stackedOn;
    stackedOn.fill(-1);
    for (size_t a = 0; a < n; ++a) {
        const TargetTrack& t = targets[size_t(members[a])];
        if (done[a] || !t.outline.valid()) continue;
        for (size_t p = 0; p < n; ++p)
            if (done[p] && std::hypot(first[a].centre.x - first[p].centre.x, first[a].centre.y - first[p].centre.y) <
                               0.5 * std::min(t.radius, targets[size_t(members[p])].radius))
                stackedOn[a] = int(p);
    }
    if (config.crossOppose) {
        for (size_t a = 0; a < n; ++a) {
            if (stackedOn[a] < 0) continue;
            TargetTrack& hidden = targets[size_t(members[a])];
            TargetTrack& front = targets[size_t(members[size_t(stackedOn[a])])];
            collapse(hidden);
            collapse(front);
            hidden.stackedWith |= targetBit(members[size_t(stackedOn[a])]);
            front.stackedWith |= targetBit(members[a]);
        }
        // Collapsed targets found apart again: which found position is whose follows
        // from the side each is expected on (cross: beyond, oppose: back).
        for (size_t a = 0; a < n; ++a)
            for (size_t c = a + 1; c < n; ++c) {
                TargetTrack& s = targets[size_t(members[a])];
                TargetTrack& u = targets[size_t(members[c])];
                if (!done[a] || !done[c] || !s.collapsed || !u.collapsed) continue;
                // Only two that were stacked together: of three meeting, the two found
                // may never have been at one coordinate, and their sides say nothing.
                if (config.hiddenPath && !(s.stackedWith & targetBit(members[c]))) continue;
                const double ux = match[c].centre.x - match[a].centre.x, uy = match[c].centre.y - match[a].centre.y;
                const double sa = s.expectedDirection.x * ux + s.expectedDirection.y * uy;
                const double sc = u.expectedDirection.x * ux + u.expectedDirection.y * uy;
                if (sa > sc) std::swap(match[a], match[c]);
            }
    }
    for (size_t a = 0; a < n; ++a) {
        TargetTrack& t = targets[size_t(members[a])];
        if (t.outline.valid() && done[a] && n > 1) {
            accept(t, match[a].centre, float(0.4 + 0.5 * match[a].support), true);
        } else if (t.outline.valid() && n == 1 && own[a] >= config.minOwnSupport) {
            accept(t, match[a].centre, float(0.4 + 0.5 * match[a].support), true);
        } else if (!t.outline.valid()) {
            const RegionCentroid c = centroidNear(mask, b.cls, b.bbox, t.predicted, 0.5 * t.radius + 1);
            accept(t, c.area ? c.centre : t.predicted, 0.4f, true);
        } else {
            // Hidden behind / inside the others: on the path of its own motion going in
            // (paper 1 §4.4: its motion, not the blob's), else with the one it is
            // stacked on, else carried by the prediction; kept inside the blob.
            Point2 p = stackedOn[a] >= 0 && config.crossOppose ? match[size_t(stackedOn[a])].centre : t.predicted;
            if (config.hiddenPath) p = hiddenPosition(t, p, b.bbox, a, n, match, done);
            ++t.hiddenFrames;
            // Predicted well outside the blob: hidden by something else next to it, not
            // inside it: the prediction stands.
            if (stackedOn[a] >= 0 || config.besideBlobRadii < 0 ||
                distanceToBox(p, b.bbox) <= config.besideBlobRadii * t.radius) {
                p.x = std::clamp(p.x, double(b.bbox.x), double(b.bbox.right() - 1));
                p.y = std::clamp(p.y, double(b.bbox.y), double(b.bbox.bottom() - 1));
            }
            t.pos = p;
            t.history.push(t.pos);
            t.state = TargetState::kPredicted;
            t.confidence = 0.3f;
            t.merged = true;
            // Hidden too long inside others: lost (whole-frame search), unless stacked on
            // a found target, whose position it shares.
            if (stackedOn[a] < 0 && ++t.unseen > config.maxPredictedFrames) {
                t.state = TargetState::kLost;
                t.confidence = 0;
                t.collapsed = false;
            }
        }
    }
    // Collapsed targets that are a radius apart again are followed by position.
    for (size_t a = 0; a < n; ++a) {
        TargetTrack& t = targets[size_t(members[a])];
        if (!t.collapsed || !done[a]) continue;
        double nearest = 1e300;
        for (size_t c = 0; c < n; ++c)
            if (c != a) nearest = std::min(nearest, std::hypot(t.pos.x - targets[size_t(members[c])].pos.x,
                                                               t.pos.y - targets[size_t(members[c])].pos.y));
        if (nearest > t.radius) {
            t.collapsed = false;
            ++stats.splits;
        }
    }
}

Point2 Tracker::Impl::hiddenPosition(TargetTrack& t, Point2 fallback, const Rect& blobBox, size_t a, size_t n,
                                     std::span<const OutlineMatch> match, std::span<const uint8_t> done) {
    // Only for one measured going in: one predicted into the blob from out of view says
    // nothing of where it is in it.
    if (!t.hiddenPath.valid() && t.measured.size() > 0 && frameIndex - t.measured.newest().frame <= 2)
        t.hiddenPath = fitPath(t.measured, config.pathFrames);
    if (!t.hiddenPath.valid()) return fallback;
    t.heldBehind = false;
    Point2 p = t.hiddenPath.at(frameIndex);
    // Behind one target alone: its centre is within the difference of their radii of
    // the front one's, or it would show. The path of one braking behind it and turning
    // back (oppose) runs out of there; of equal size (radii are known to a pixel or so)
    // no side can be told: where the front one is. Only for one stacked on it (it
    // appeared at its coordinate), and not for one whose path runs beside the blob: one
    // hidden by something else there (a leg over a foot) is not behind the other.
    const size_t other = a == 0 ? 1 : 0;
    const bool inside = config.besideBlobRadii < 0 || distanceToBox(p, blobBox) <= config.besideBlobRadii * t.radius;
    if (config.hiddenInside && n == 2 && done[other] && inside && t.collapsed) {
        const double reach = std::max(0.0, targets[size_t(members[other])].radius - t.radius);
        const Point2 c = match[other].centre;
        const double d = std::hypot(p.x - c.x, p.y - c.y);
        t.heldBehind = reach < 1.0 || d > reach;
        if (reach < 1.0) p = c;
        else if (d > reach) p = {c.x + (p.x - c.x) * reach / d, c.y + (p.y - c.y) * reach / d};
    }
    // Emerging (or about to vanish): a sliver of its outline that no found target
    // explains (the edges left after explaining away) places it across the sliver, the
    // path along it; the path is fitted again with it (weighted less than a whole
    // view), so that a target braking behind the others (oppose) is seen to stop.
    // (Not on an outline cut by the frame's edge: a part of a part says little.)
    if (n > 1 && t.outlineWhole && !ownEdges[0].empty()) {
        const OutlineMatch m = matchOutline(t.outline, ownEdges[0], p, 6, 0.3);
        if (m.support * t.outline.edgeCount() >= config.minSliverEdges &&
            std::hypot(m.centre.x - p.x, m.centre.y - p.y) < 6) {
            if (config.sliverRefit) {
                t.measured.push(frameIndex, m.centre, 0.7);
                t.hiddenPath = fitPath(t.measured, config.pathFrames);
            }
            return m.centre;
        }
    }
    return p;
}

// Remembers how the target came into a meeting (eq. 3): the k-frame average velocity
// and whether it kept its speed (cross: it will come out beyond) or was slowing down
// (oppose: it will turn back). Called before this frame's position is added.
void Tracker::Impl::collapse(TargetTrack& t) {
    if (t.collapsed) return;
    // The newest estimate, taken as the targets were closing in on one coordinate, is
    // the least reliable: the test and the direction use the frames before it.
    const MotionHistory before = t.history.withoutNewest(1);
    const Point2 avg = averageVelocity(before, config.encounterFrames);
    const double speed = std::hypot(avg.x, avg.y);
    const double sign = classifyEncounter(before, config.encounterFrames) == Encounter::kCross ? 1.0 : -1.0;
    t.collapsed = true;
    t.stackedWith = 0;
    t.collapsedAt = t.pos;
    t.expectedDirection = speed > 1e-6 ? Point2{sign * avg.x / speed, sign * avg.y / speed} : Point2{};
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
