// Targets inside merged blobs (paper 1 §4.3, §4.4): merge detection's exceptions, each
// target found by its outline with boundary elimination, stacked targets and the
// cross / oppose rule, hidden ones carried on their own path.
#include <algorithm>
#include <cmath>

#include "track/tracker_impl.h"

namespace st::track {

namespace {
constexpr double kOutlinePull = 0.05;  // matchOutline's default: a weak pull towards the prediction
constexpr double kSupportTie = 0.02;  // supports this close are alike (edge counts differ by a pixel or so)
constexpr double kStillSpeed = 0.5;  // pixels per frame: a standing target's centroid jitter
constexpr int kSliverReach = 6;      // pixels from where a sliver or a piece is looked for
}  // namespace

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
        // fast as it moves: by its motion across the edge times its extent along it, which
        // for a sliver is many times its area; any growth while its motion is not known
        // yet), and when first whole, that is its size.
        const bool cutX = b.bbox.x <= 0 || b.bbox.right() >= config.width;
        const bool cutY = b.bbox.y <= 0 || b.bbox.bottom() >= config.height;
        const double comingIn = t.history.size() < 3 ? 1e300
                                : (cutX ? (t.reach.x + 2) * b.bbox.height : 0) + (cutY ? (t.reach.y + 2) * b.bbox.width : 0);
        const bool entering = !t.outlineWhole && t.sizeKnown && ratio >= config.partialAreaRatio &&
                              double(b.area) <= std::max(config.mergeAreaRatio * t.area, t.area + comingIn);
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
            if (scaled || !t.outlineWhole) {
                // The size has changed (or is not known: seen only cut by the edge so far):
                // the lagging average would call the next frame a merge.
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
    // Hidden after it stopped, a target is where it stood to within its jitter: coming out,
    // the few pixels of its outline that show weigh less against that than against a
    // prediction from its motion (the standing foot as the other steps back past it).
    auto pullOf = [&](const TargetTrack& t, double pull) {
        return t.hiddenPath.valid() && t.hiddenPath.stopped ? std::max(pull, config.stoppedPull) : pull;
    };
    for (size_t a = 0; a < n; ++a) {
        const TargetTrack& t = targets[size_t(members[a])];
        match[a] = matchOutline(t.outline, edges, t.predicted, rangeOf(t), pullOf(t, kOutlinePull));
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
        auto withinReach = [&](size_t a) {
            const TargetTrack& t = targets[size_t(members[a])];
            return couldReach(t, match[a].centre, 0.5 * t.radius);
        };
        auto explainAway = [&](double minSupport, bool rematchFirst, double pull) {
            for (size_t round = 0; round < n; ++round) {
                int pick = -1;
                for (size_t a = 0; a < n; ++a) {
                    if (done[a] || !eligible[a] || !targets[size_t(members[a])].outline.valid()) continue;
                    if (round > 0 || rematchFirst)
                        match[a] = matchOutline(targets[size_t(members[a])].outline, remaining,
                                                targets[size_t(members[a])].predicted, rangeOf(targets[size_t(members[a])]),
                                                pullOf(targets[size_t(members[a])], pull));
                    own[a] = match[a].support;
                    // Of two supported alike (one outline explaining the same edges), one
                    // found where it could have got to first.
                    bool better = pick < 0 || own[a] > own[size_t(pick)];
                    if (config.reachableOnTie && pick >= 0 && std::abs(own[a] - own[size_t(pick)]) <= kSupportTie) {
                        const bool reachable = withinReach(a);
                        if (reachable != withinReach(size_t(pick))) better = reachable;
                    }
                    if (better) pick = int(a);
                }
                if (pick < 0 || own[size_t(pick)] < minSupport) break;
                done[size_t(pick)] = 1;
                const OutlineTemplate& o = targets[size_t(members[size_t(pick)])].outline;
                const OutlineTemplate::Shift at = o.shiftTo(match[size_t(pick)].centre);
                std::erase_if(remaining, [&](const EdgePoint& e) { return o.distance(e.x, e.y, at) <= 1.5f; });
            }
        };
        explainAway(config.minOwnSupport, false, kOutlinePull);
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
            collectShadingEdges(*frame, mask, b.cls, b.bbox, config.shadingContrast, scratch, shadingScratch);
            std::erase_if(scratch, [&](const EdgePoint& e) {
                for (size_t a = 0; a < n; ++a) {
                    if (!done[a]) continue;
                    const OutlineTemplate& o = targets[size_t(members[a])].outline;
                    if (o.distance(e.x, e.y, o.shiftTo(match[a].centre)) <= 3.5f) return true;
                }
                return false;
            });
            remaining.insert(remaining.end(), scratch.begin(), scratch.end());
            // Shading steps are weaker evidence than the mask's edges (the others' own
            // shading inside their outline stays among them): the hidden target's motion
            // going in, measured a frame or two before, weighs more there.
            explainAway(config.minShadingSupport, true, config.shadingPull);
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
        for (size_t p = 0; p < n; ++p) {
            const double near = 0.5 * std::min(t.radius, targets[size_t(members[p])].radius);
            if (!done[p] || std::hypot(first[a].centre.x - first[p].centre.x, first[a].centre.y - first[p].centre.y) >= near)
                continue;
            // ... and only if it could have got there. A standing target whose outline,
            // searched a few pixels about it, reached a passer's edges is not on it.
            if (config.stackWithinReach && !couldReach(t, match[p].centre, near)) continue;
            stackedOn[a] = int(p);
        }
    }
    // Two of one size found in one blob nearly on top of each other: their outlines fit
    // either position about equally (each explains one side of the union), so the first
    // found may take the other's place and leave its own to it. When each was found
    // nearer the other's prediction than its own, the positions are exchanged back (not
    // for collapsed ones: after a stack the cross / oppose rule says whose side is whose).
    auto distance = [](Point2 p, Point2 q) { return std::hypot(p.x - q.x, p.y - q.y); };
    for (size_t a = 0; a < n; ++a)
        for (size_t c = a + 1; c < n; ++c) {
            const TargetTrack& s = targets[size_t(members[a])];
            const TargetTrack& u = targets[size_t(members[c])];
            if (!done[a] || !done[c] || s.collapsed || u.collapsed) continue;
            if (std::abs(s.radius - u.radius) > 0.15 * std::max(s.radius, u.radius)) continue;
            if (distance(match[a].centre, u.predicted) < distance(match[a].centre, s.predicted) &&
                distance(match[c].centre, s.predicted) < distance(match[c].centre, u.predicted))
                std::swap(match[a], match[c]);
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
            bool othersHidden = true;
            for (size_t o = 0; o < n; ++o) othersHidden &= o == a || !done[o];
            if (match[a].support >= config.outlineUpdateSupport && t.outlineWhole && othersHidden) {
                // Nearly all of its outline shows: the edges it explains are its outline
                // now (a box's width changes by a pixel a frame as it recedes and turns).
                const OutlineTemplate& o = t.outline;
                const OutlineTemplate::Shift at = o.shiftTo(match[a].centre);
                scratch.clear();
                for (const EdgePoint& e : edges)
                    if (o.distance(e.x, e.y, at) <= 1.5f) scratch.push_back(e);
                if (!scratch.empty() && double(scratch.size()) <= 1.1 * o.edgeCount())
                    t.outline.buildFromEdges(scratch, match[a].centre);
            }
            accept(t, match[a].centre, float(0.4 + 0.5 * match[a].support), true);
        } else if (t.outline.valid() && n == 1 && own[a] >= config.minOwnSupport) {
            accept(t, match[a].centre, float(0.4 + 0.5 * match[a].support), true);
        } else if (!t.outline.valid()) {
            const RegionCentroid c = centroidNear(mask, b.cls, b.bbox, t.predicted, 0.5 * t.radius + 1);
            accept(t, c.area ? c.centre : t.predicted, 0.4f, true);
        } else if (Point2 piece; config.pieceBeside && findPiece(t, b, piece)) {
            accept(t, piece, 0.5f, true);
        } else {
            // Hidden behind / inside the others: on the path of its own motion going in
            // (paper 1 §4.4: its motion, not the blob's), else with the one it is
            // stacked on, else carried by the prediction; kept inside the blob.
            Point2 p = stackedOn[a] >= 0 && config.crossOppose ? match[size_t(stackedOn[a])].centre : t.predicted;
            bool bySliver = false;
            if (config.hiddenPath) {
                const HiddenPlace h = hiddenPosition(t, p, a, n, match, done);
                p = h.position;
                bySliver = h.bySliver && config.sliverFirst;
            }
            ++t.hiddenFrames;
            // Predicted well outside the blob: hidden by something else next to it, not
            // inside it: the prediction stands. Placed by a sliver of its own: it stands.
            if (!bySliver && (stackedOn[a] >= 0 || config.besideBlobRadii < 0 ||
                              distanceToBox(p, b.bbox) <= config.besideBlobRadii * t.radius)) {
                Point2 q{std::clamp(p.x, double(b.bbox.x), double(b.bbox.right() - 1)),
                         std::clamp(p.y, double(b.bbox.y), double(b.bbox.bottom() - 1))};
                // By no more than it moves in a frame (and a pixel): the box is where a
                // drifting path is brought back to, not where a standing target is dragged.
                const double shift = std::hypot(q.x - p.x, q.y - p.y);
                const double most = std::hypot(t.velocity.x, t.velocity.y) + 1;
                if (config.keepWithinMotion && shift > most)
                    q = {p.x + (q.x - p.x) * most / shift, p.y + (q.y - p.y) * most / shift};
                p = q;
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

Tracker::Impl::HiddenPlace Tracker::Impl::hiddenPosition(TargetTrack& t, Point2 fallback, size_t a, size_t n,
                                                          std::span<const OutlineMatch> match,
                                                          std::span<const uint8_t> done) {
    // Only for one measured going in: one predicted into the blob from out of view says
    // nothing of where it is in it.
    if (!t.hiddenPath.valid() && t.measured.size() > 0 && frameIndex - t.measured.newest().frame <= 2)
        t.hiddenPath = pathOf(t);
    if (!t.hiddenPath.valid()) return {fallback, false};
    t.heldBehind = false;
    Point2 p = t.hiddenPath.at(frameIndex), found;
    // A sliver of its own where its path is: part of it shows, so it is not wholly
    // behind the others and the hold below does not apply.
    if (config.sliverFirst && findSliver(t, p, n, found)) return {found, true};
    // Behind one target alone: its centre is within the difference of their radii of
    // the front one's, or it would show. The path of one braking behind it and turning
    // back (oppose) runs out of there; of equal size (radii are known to a pixel or so)
    // no side can be told: where the front one is. Only for one stacked on it (it
    // appeared at its coordinate); one showing a sliver of its own was placed above.
    const size_t other = a == 0 ? 1 : 0;
    if (config.hiddenInside && n == 2 && done[other] && t.collapsed) {
        const double reach = std::max(0.0, targets[size_t(members[other])].radius - t.radius);
        const Point2 c = match[other].centre;
        const double d = std::hypot(p.x - c.x, p.y - c.y);
        t.heldBehind = reach < 1.0 || d > reach;
        if (reach < 1.0) p = c;
        else if (d > reach) p = {c.x + (p.x - c.x) * reach / d, c.y + (p.y - c.y) * reach / d};
    }
    // Near where it is held (where its path is, it was looked for above).
    if ((t.heldBehind || !config.sliverFirst) && findSliver(t, p, n, found)) return {found, true};
    return {p, false};
}

PathFit Tracker::Impl::pathOf(const TargetTrack& t) const {
    PathFit fit = fitPath(t.measured, config.pathFrames);
    // Come to a stop (its last four measurements, a frame apart, within its centroid's
    // jitter of each other): it stays there until seen to move. The quadratic through a
    // stop turns back at the rate it braked, ten pixels and more after a few frames. (Three
    // are not enough: a foot lifted and put down is that still for two frames at the top.)
    const int n = t.measured.size();
    if (!config.stopStays || !fit.valid() || n < 4) return fit;
    for (int i = n - 2; i >= n - 4; --i) {
        const MeasuredTrack::Sample &a = t.measured.at(i), &b = t.measured.at(i + 1);
        if (b.frame - a.frame != 1 || std::hypot(b.p.x - a.p.x, b.p.y - a.p.y) >= kStillSpeed) return fit;
    }
    fit.c1 = fit.c2 = {};
    fit.stopped = true;
    return fit;
}

bool Tracker::Impl::couldReach(const TargetTrack& t, Point2 p, double near) const {
    return std::hypot(p.x - t.predicted.x, p.y - t.predicted.y) <= near + std::hypot(t.reach.x, t.reach.y) + 2;
}

bool Tracker::Impl::sliverMatch(const TargetTrack& t, std::span<const EdgePoint> edges, Point2 from, double pull,
                                OutlineMatch& m) const {
    m = matchOutline(t.outline, edges, from, kSliverReach, pull);
    return m.support * t.outline.edgeCount() >= config.minSliverEdges &&
           std::hypot(m.centre.x - from.x, m.centre.y - from.y) < kSliverReach;
}

bool Tracker::Impl::findPiece(const TargetTrack& t, const Blob& merge, Point2& at) {
    // The associator puts a target whose centre is hidden with the blob its prediction
    // lies in: a piece of it beside that blob (cut off by a leg) costs it more, being far
    // smaller than it and centred off it. Matched like a sliver, with as many edges.
    if (!t.outlineWhole) return false;
    int best = -1;
    OutlineMatch bestMatch;
    for (size_t j = 0; j < blobs.size(); ++j) {
        const Blob& p = blobs[j];
        if (claimed[j] || p.cls != merge.cls || &p == &merge || double(p.area) >= t.area) continue;
        if (distanceToBox(t.predicted, p.bbox) > t.radius) continue;
        pieceEdges.clear();
        collectEdges(mask, p.cls, inflate(p.bbox, 1), pieceEdges);
        OutlineMatch m;
        if (!sliverMatch(t, pieceEdges, t.predicted, kOutlinePull, m)) continue;
        if (best < 0 || m.support > bestMatch.support) {
            best = int(j);
            bestMatch = m;
        }
    }
    if (best < 0) return false;
    claimed[size_t(best)] = 1;
    at = bestMatch.centre;
    return true;
}

bool Tracker::Impl::findSliver(TargetTrack& t, Point2 from, size_t n, Point2& at) {
    // Emerging (or about to vanish): a sliver of its outline that no found target
    // explains (the edges left after explaining away) places it across the sliver, the
    // path along it; the path is fitted again with it (weighted less than a whole
    // view), so that a target braking behind the others (oppose) is seen to stop.
    // (Not on an outline cut by the frame's edge: a part of a part says little.)
    OutlineMatch m;
    if (n < 2 || !t.outlineWhole || ownEdges[0].empty() || !sliverMatch(t, ownEdges[0], from, 0.3, m)) return false;
    if (config.sliverRefit) {
        t.measured.push(frameIndex, m.centre, 0.7);
        t.hiddenPath = pathOf(t);
    }
    at = m.centre;
    return true;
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
    // Standing still (its centroid's jitter, well under a pixel a frame, is no motion):
    // expected on neither side, not nudged a third of its radius the jitter's way.
    t.expectedDirection = speed > kStillSpeed ? Point2{sign * avg.x / speed, sign * avg.y / speed} : Point2{};
}

}  // namespace st::track
