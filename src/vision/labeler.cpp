#include "vision/labeler.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>

namespace st {

struct Labeler::Run {
    int32_t start, end;  // [start, end)
    int32_t label;       // -1: no label (capacity exhausted)
};

// A provisional label: its parent in the union-find forest and the moment sums of the
// runs assigned to it directly (children are folded into their root at the end).
struct Labeler::Label {
    int32_t parent;
    int32_t x0, y0, x1, y1;  // bbox, inclusive
    int64_t area, sx, sy, sxx, sxy, syy;
};

namespace {

// Sum of k^2 for k = 0..n (0 for n = -1).
constexpr int64_t sumSquares(int64_t n) { return n * (n + 1) * (2 * n + 1) / 6; }

}  // namespace

Labeler::Labeler(int maxWidth, int maxHeight, int maxLabels)
    : maxWidth_(maxWidth), maxHeight_(maxHeight) {
    assert(maxWidth > 0 && maxHeight > 0);
    maxLabels_ = maxLabels > 0 ? maxLabels : int((int64_t(maxWidth) * maxHeight + 1) / 2);
    const int maxRuns = (maxWidth + 1) / 2 + 1;
    prevRuns_ = std::make_unique<Run[]>(size_t(maxRuns));
    curRuns_ = std::make_unique<Run[]>(size_t(maxRuns));
    labels_ = std::make_unique<Label[]>(size_t(maxLabels_));
}

Labeler::~Labeler() = default;

int Labeler::find(int label) {
    Label* l = labels_.get();
    while (l[label].parent != label) {
        l[label].parent = l[l[label].parent].parent;  // path halving
        label = l[label].parent;
    }
    return label;
}

int Labeler::label(const ClassMask& mask, int cls, Connectivity connectivity,
                   const BlobFilter& filter, BlobList& out, int dx, int dy, int window) {
    assert(mask.width() <= maxWidth_ && mask.height() <= maxHeight_);
    assert(cls >= 0 && cls < mask.classes());
    // Runs [s1, e1) and [s2, e2) of adjacent rows touch when s1 < e2 + slack and
    // s2 < e1 + slack: slack 0 shares an edge (4-connectivity), 1 also a corner.
    const int slack = connectivity == Connectivity::k8 ? 1 : 0;
    const int words = mask.words();
    Label* labels = labels_.get();
    int nLabels = 0, nPrev = 0;
    Run* prev = prevRuns_.get();
    Run* cur = curRuns_.get();

    for (int y = 0; y < mask.height(); ++y) {
        const uint64_t* bits = mask.row(cls, y);
        int nCur = 0, j = 0;
        auto addRun = [&](int s, int e) {
            while (j < nPrev && prev[j].end + slack <= s) ++j;
            int root = -1;
            for (int k = j; k < nPrev && prev[k].start < e + slack; ++k) {
                if (prev[k].label < 0) continue;
                const int r = find(prev[k].label);
                if (root < 0) {
                    root = r;
                } else if (r != root) {  // union: the older label stays the root
                    const int lo = std::min(r, root), hi = std::max(r, root);
                    labels[hi].parent = lo;
                    root = lo;
                }
            }
            if (root < 0) {
                if (nLabels == maxLabels_) {
                    ++overflowedRuns_;
                    cur[nCur++] = Run{s, e, -1};
                    return;
                }
                root = nLabels++;
                labels[root] = Label{root, s, y, e - 1, y, 0, 0, 0, 0, 0, 0};
            }
            Label& l = labels[root];
            const int64_t n = e - s, sx = n * (s + e - 1) / 2;
            l.area += n;
            l.sx += sx;
            l.sy += n * y;
            l.sxx += sumSquares(e - 1) - sumSquares(s - 1);
            l.sxy += sx * y;
            l.syy += n * y * y;
            l.x0 = std::min(l.x0, s);
            l.x1 = std::max(l.x1, e - 1);
            l.y1 = y;
            cur[nCur++] = Run{s, e, root};
        };
        // Runs straight from the packed bits: a set bit of w ^ (w << 1 | carry) is a
        // transition; whole words inside or outside a run are skipped.
        bool inRun = false;
        int start = 0;
        for (int i = 0; i < words; ++i) {
            const uint64_t w = bits[i];
            if (w == (inRun ? ~uint64_t(0) : 0)) continue;
            uint64_t t = w ^ ((w << 1) | uint64_t(inRun));
            while (t) {
                const int x = 64 * i + std::countr_zero(t);
                t &= t - 1;
                if (!inRun) {
                    start = x;
                } else {
                    addRun(start, x);
                }
                inRun = !inRun;
            }
        }
        if (inRun) addRun(start, mask.width());
        std::swap(prev, cur);
        nPrev = nCur;
    }

    // Fold every label into its root; roots are in raster order of their first pixel.
    for (int i = 0; i < nLabels; ++i) {
        const int r = find(i);
        if (r == i) continue;
        Label& d = labels[r];
        const Label& s = labels[i];
        d.area += s.area, d.sx += s.sx, d.sy += s.sy;
        d.sxx += s.sxx, d.sxy += s.sxy, d.syy += s.syy;
        d.x0 = std::min(d.x0, s.x0), d.x1 = std::max(d.x1, s.x1);
        d.y0 = std::min(d.y0, s.y0), d.y1 = std::max(d.y1, s.y1);
    }
    int emitted = 0;
    if (filter.largestOnly) {
        int best = -1;
        for (int i = 0; i < nLabels; ++i)
            if (labels[i].parent == i && labels[i].area >= filter.minArea &&
                (best < 0 || labels[i].area > labels[best].area))
                best = i;
        if (best >= 0) {
            out.push(makeBlob(labels[best], cls, dx, dy, window));
            emitted = 1;
        }
        return emitted;
    }
    for (int i = 0; i < nLabels; ++i) {
        if (labels[i].parent != i || labels[i].area < filter.minArea) continue;
        out.push(makeBlob(labels[i], cls, dx, dy, window));
        ++emitted;
    }
    return emitted;
}

Blob Labeler::makeBlob(const Label& l, int cls, int dx, int dy, int window) {
    Blob b;
    b.cls = cls;
    b.window = window;
    b.area = l.area;
    b.bbox = Rect{l.x0 + dx, l.y0 + dy, l.x1 - l.x0 + 1, l.y1 - l.y0 + 1};
    const double a = double(l.area);
    const double mx = double(l.sx) / a, my = double(l.sy) / a;
    b.cx = mx + dx;
    b.cy = my + dy;
    b.mu20 = double(l.sxx) / a - mx * mx;
    b.mu02 = double(l.syy) / a - my * my;
    b.mu11 = double(l.sxy) / a - mx * my;
    computeShape(b);
    return b;
}

}  // namespace st
