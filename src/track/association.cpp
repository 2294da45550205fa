#include "track/association.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace st::track {

double distanceToBox(Point2 p, const Rect& b) {
    // Box edges at pixel edges: pixel centres x .. x + width - 1 are inside.
    const double dx = std::max({b.x - 0.5 - p.x, 0.0, p.x - (b.right() - 0.5)});
    const double dy = std::max({b.y - 0.5 - p.y, 0.0, p.y - (b.bottom() - 0.5)});
    return std::hypot(dx, dy);
}

namespace {
int findRoot(std::vector<int>& parent, int i) {
    while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
    return i;
}
}  // namespace

double Associator::clusterCost(std::span<const AssociationTarget> targets, std::span<const Blob> blobs,
                               std::span<const int> members, std::span<const int> choice) const {
    double cost = 0, meanR2 = 0;
    for (int m : members) meanR2 += targets[size_t(m)].radius * targets[size_t(m)].radius;
    meanR2 /= double(members.size());
    for (size_t a = 0; a < members.size(); ++a) {
        const AssociationTarget& t = targets[size_t(members[a])];
        const double r2 = t.radius * t.radius;
        const int j = choice[a];
        if (j < 0) {
            // Not seen: as costly as being two radii or the whole gate off.
            cost += std::max(4 * r2, t.gate * t.gate);
            continue;
        }
        const Blob& b = blobs[size_t(j)];
        int sharing = 0;
        double expectedArea = 0;
        for (size_t o = 0; o < members.size(); ++o)
            if (choice[o] == j) {
                ++sharing;
                expectedArea += targets[size_t(members[o])].area;
            }
        if (t.collapsed && sharing == 1) {
            // Cross / oppose: which side of the meeting point the blob lies on (a blob
            // shared with others holds the meeting point: its side says nothing).
            const double ox = b.cx - t.collapsedAt.x, oy = b.cy - t.collapsedAt.y;
            const double d = std::hypot(ox, oy);
            if (d > 0.5 * t.radius)
                cost += 3 * r2 * (1 - (ox * t.expectedDirection.x + oy * t.expectedDirection.y) / d);
            const double e = distanceToBox(t.predicted, b.bbox);
            cost += 0.1 * e * e;
        } else if (sharing == 1) {
            const double dx = b.cx - t.predicted.x, dy = b.cy - t.predicted.y;
            cost += dx * dx + dy * dy;
        } else {
            const double e = distanceToBox(t.predicted, b.bbox);
            cost += e * e + 0.25 * r2;
            // Too far outside to be hidden in it: hidden by something else, not there.
            // (Not one stacked with others: it is in their blob, wherever its path runs.)
            if (!t.collapsed && t.hiddenReach >= 0 && e > t.hiddenReach) cost += 4 * r2;
        }
        // Blob size against what the targets in it should add up to (counted once per
        // blob, by its first member).
        bool first = true;
        for (size_t o = 0; o < a; ++o) first &= choice[o] != j;
        if (first && expectedArea > 0) {
            const double l = std::log(std::max(1.0, double(b.area)) / expectedArea);
            cost += (l < 0 ? 2.0 : 0.5) * meanR2 * l * l;
        }
    }
    return cost;
}

void Associator::assign(std::span<const AssociationTarget> targets, std::span<const Blob> blobs,
                        AssociationResult& out) {
    const size_t n = targets.size();
    out.blobOf.assign(n, -1);
    candidates_.resize(n);
    candidateCount_.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
        const AssociationTarget& t = targets[i];
        // The nearest kMaxCandidates blobs of the target's class within its gate.
        std::array<double, kMaxCandidates> dist{};
        int& count = candidateCount_[i];
        for (size_t j = 0; j < blobs.size(); ++j) {
            if (blobs[j].cls != t.cls) continue;
            const double d = distanceToBox(t.predicted, blobs[j].bbox);
            if (d > t.gate) continue;
            int k = count < kMaxCandidates ? count++ : kMaxCandidates;
            if (k == kMaxCandidates) {
                if (d >= dist[kMaxCandidates - 1]) continue;
                k = kMaxCandidates - 1;
            }
            while (k > 0 && dist[size_t(k - 1)] > d) {
                dist[size_t(k)] = dist[size_t(k - 1)];
                candidates_[i][size_t(k)] = candidates_[i][size_t(k - 1)];
                --k;
            }
            dist[size_t(k)] = d;
            candidates_[i][size_t(k)] = int(j);
        }
    }
    // Clusters: targets that share a candidate blob.
    cluster_.resize(n);
    for (size_t i = 0; i < n; ++i) cluster_[i] = int(i);
    for (size_t i = 0; i < n; ++i)
        for (size_t k = i + 1; k < n; ++k)
            for (int a = 0; a < candidateCount_[i]; ++a)
                for (int b = 0; b < candidateCount_[k]; ++b)
                    if (candidates_[i][size_t(a)] == candidates_[k][size_t(b)])
                        cluster_[size_t(findRoot(cluster_, int(k)))] = findRoot(cluster_, int(i));
    for (size_t root = 0; root < n; ++root) {
        if (findRoot(cluster_, int(root)) != int(root)) continue;
        members_.clear();
        for (size_t i = 0; i < n; ++i)
            if (findRoot(cluster_, int(i)) == int(root) && members_.size() < kMaxClusterTargets)
                members_.push_back(int(i));
        // Exhaustive over each member's candidates and "none": at most 5^6 choices.
        choice_.assign(members_.size(), 0);
        std::vector<int>& idx = best_;
        idx.assign(members_.size(), 0);
        std::vector<int>& bestChoice = bestChoice_;
        bestChoice.assign(members_.size(), -1);
        double bestCost = std::numeric_limits<double>::max();
        while (true) {
            for (size_t a = 0; a < members_.size(); ++a) {
                const int m = members_[a];
                choice_[a] = idx[a] < candidateCount_[size_t(m)] ? candidates_[size_t(m)][size_t(idx[a])] : -1;
            }
            const double c = clusterCost(targets, blobs, members_, choice_);
            if (c < bestCost) {
                bestCost = c;
                bestChoice = choice_;
            }
            size_t a = 0;
            while (a < members_.size() && ++idx[a] > candidateCount_[size_t(members_[a])]) idx[a++] = 0;
            if (a == members_.size()) break;
        }
        for (size_t a = 0; a < members_.size(); ++a) out.blobOf[size_t(members_[a])] = bestChoice[a];
    }
}

}  // namespace st::track
