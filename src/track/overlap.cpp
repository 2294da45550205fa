#include "track/overlap.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace st::track {

FrameMask::FrameMask(int width, int height)
    : width_(width), height_(height), bits_(size_t(width) * size_t(height), 0) {}

void FrameMask::clear(const Rect& r) {
    const Rect c = intersect(r, bounds());
    for (int y = c.y; y < c.bottom(); ++y)
        std::memset(bits_.data() + size_t(y) * size_t(width_) + size_t(c.x), 0, size_t(c.width));
}

void FrameMask::add(const ClassMask& mask, const Rect& window) {
    const Rect c = intersect(window, bounds());
    const int w = std::min(c.width, mask.width()), h = std::min(c.height, mask.height());
    for (int k = 0; k < mask.classes(); ++k)
        for (int y = 0; y < h; ++y) {
            const uint64_t* src = mask.row(k, y);
            uint8_t* dst = bits_.data() + size_t(c.y + y) * size_t(width_) + size_t(c.x);
            for (int wx = 0; wx < (w + 63) / 64; ++wx) {
                uint64_t word = src[wx];
                while (word) {
                    const int bit = __builtin_ctzll(word);
                    word &= word - 1;
                    const int x = wx * 64 + bit;
                    if (x < w) dst[x] |= uint8_t(1u << k);
                }
            }
        }
}

bool sameShapeScaled(const BlobShape& last, const Blob& blob, int frames, double maxStep) {
    if (!last.valid() || frames < 1 || blob.area <= 0) return false;
    const double step = double(blob.area) / last.area;
    const double bound = std::pow(maxStep, frames);
    if (step > bound || step < 1 / bound) return false;
    // Box: both sides scale by sqrt(step), within a pixel and a half of rounding.
    const double s = std::sqrt(step);
    if (std::abs(blob.bbox.width - last.width * s) > 1.5 + 0.03 * blob.bbox.width) return false;
    if (std::abs(blob.bbox.height - last.height * s) > 1.5 + 0.03 * blob.bbox.height) return false;
    // Scale-free moments (mu / area; for a disc mu20 = mu02 = area / 4 pi).
    const double a = double(blob.area), trace = (last.mu20 + last.mu02) / last.area;
    const double d = std::abs(blob.mu20 / a - last.mu20 / last.area) + std::abs(blob.mu02 / a - last.mu02 / last.area) +
                     2 * std::abs(blob.mu11 / a - last.mu11 / last.area);
    return d <= 0.06 * trace;
}

void collectEdges(const FrameMask& mask, int cls, const Rect& region, std::vector<EdgePoint>& out) {
    // The frame's own border is where the view ends, not where the target does.
    const Rect c = intersect(region, inflate(mask.bounds(), -1));
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x) {
            if (!mask.test(cls, x, y)) continue;
            if (!mask.test(cls, x - 1, y) || !mask.test(cls, x + 1, y) || !mask.test(cls, x, y - 1) ||
                !mask.test(cls, x, y + 1))
                out.push_back({int16_t(x), int16_t(y)});
        }
}

int boundaryOwner(Point2 pixel, Point2 self, double selfRadius, std::span<const Point2> centres,
                  std::span<const double> radii) {
    // Power distance d^2 - r^2: for touching discs the split is their common tangent,
    // for overlapping ones the line through the two intersection points.
    auto rel = [&](Point2 c, double r) {
        const double dx = pixel.x - c.x, dy = pixel.y - c.y;
        return dx * dx + dy * dy - r * r;
    };
    double best = rel(self, selfRadius);
    int owner = -1;
    for (size_t i = 0; i < centres.size(); ++i) {
        const double d = rel(centres[i], radii[i]);
        if (d < best) {
            best = d;
            owner = int(i);
        }
    }
    return owner;
}

RegionCentroid centroidNear(const FrameMask& mask, int cls, const Rect& region, Point2 centre,
                            double radius, std::span<const Point2> otherCentres,
                            std::span<const double> otherRadii) {
    const Rect box = intersect(region, Rect{int(std::floor(centre.x - radius)), int(std::floor(centre.y - radius)),
                                            int(2 * radius) + 2, int(2 * radius) + 2});
    const Rect c = intersect(box, mask.bounds());
    double sx = 0, sy = 0;
    int64_t n = 0;
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x) {
            if (!mask.test(cls, x, y)) continue;
            const double dx = x - centre.x, dy = y - centre.y;
            if (dx * dx + dy * dy > radius * radius) continue;
            if (!otherCentres.empty() &&
                boundaryOwner({double(x), double(y)}, centre, radius, otherCentres, otherRadii) != -1)
                continue;
            sx += x;
            sy += y;
            ++n;
        }
    if (n == 0) return {centre, 0};
    return {{sx / double(n), sy / double(n)}, n};
}

std::array<Point2, 2> quarterSplit(const Rect& b) {
    const double x0 = b.x - 0.5, y0 = b.y - 0.5;  // pixel edges of the box
    if (b.width >= b.height) {
        const double y = y0 + 0.5 * b.height;
        return {Point2{x0 + 0.25 * b.width, y}, Point2{x0 + 0.75 * b.width, y}};
    }
    const double x = x0 + 0.5 * b.width;
    return {Point2{x, y0 + 0.25 * b.height}, Point2{x, y0 + 0.75 * b.height}};
}

Point2 threeCentroid(const FrameMask& previous, const FrameMask& current, int cls, const Rect& region) {
    double s[3][2] = {};
    int64_t n[3] = {};
    const Rect c = intersect(region, current.bounds());
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x) {
            if (!current.test(cls, x, y)) continue;
            const int k = previous.test(cls, x, y) ? 0 : 1;  // common / newly covered
            for (int j : {k, 2}) {
                s[j][0] += x;
                s[j][1] += y;
                ++n[j];
            }
        }
    if (n[2] == 0) return {};
    if (n[0] == 0 || n[1] == 0) return {s[2][0] / double(n[2]), s[2][1] / double(n[2])};
    Point2 mean;
    for (int j = 0; j < 3; ++j) {
        mean.x += s[j][0] / double(n[j]) / 3;
        mean.y += s[j][1] / double(n[j]) / 3;
    }
    return mean;
}

void OutlineTemplate::build(const FrameMask& mask, int cls, const Rect& blobBox, Point2 centre,
                            std::vector<EdgePoint>& scratch) {
    scratch.clear();
    collectEdges(mask, cls, inflate(blobBox, 1), scratch);
    const int t = int(std::ceil(kTruncation));
    box_ = inflate(blobBox, t + 1);
    centre_ = centre;
    edgeCount_ = int(scratch.size());
    dist_.assign(size_t(box_.width) * size_t(box_.height), kTruncation * kTruncation);
    // Squared distances stamped around each edge pixel: truncation keeps this local.
    for (const EdgePoint& e : scratch) {
        const int gx = e.x - box_.x, gy = e.y - box_.y;
        for (int dy = -t; dy <= t; ++dy) {
            const int y = gy + dy;
            if (y < 0 || y >= box_.height) continue;
            float* row = dist_.data() + size_t(y) * size_t(box_.width);
            for (int dx = -t; dx <= t; ++dx) {
                const int x = gx + dx;
                if (x < 0 || x >= box_.width) continue;
                row[x] = std::min(row[x], float(dx * dx + dy * dy));
            }
        }
    }
    for (float& d : dist_) d = std::min(std::sqrt(d), kTruncation);
}

OutlineMatch matchOutline(const OutlineTemplate& tmpl, std::span<const EdgePoint> edges, Point2 predicted,
                          int range, double pull) {
    OutlineMatch best;
    if (!tmpl.valid() || edges.empty()) {
        best.centre = predicted;
        return best;
    }
    const int cx = int(std::lround(predicted.x - tmpl.centre().x));
    const int cy = int(std::lround(predicted.y - tmpl.centre().y));
    const int side = 2 * range + 1;
    // Costs on the search grid, kept for the sub-pixel step (range is small: <= 16).
    constexpr int kMaxSide = 33;
    float cost[kMaxSide * kMaxSide];
    const int r = std::min(range, (kMaxSide - 1) / 2);
    double bestCost = std::numeric_limits<double>::max();
    int bx = 0, by = 0;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            double c = 0;
            for (const EdgePoint& e : edges) c += tmpl.distance(e.x, e.y, cx + dx, cy + dy);
            const double ox = cx + dx + tmpl.centre().x - predicted.x, oy = cy + dy + tmpl.centre().y - predicted.y;
            c += pull * (ox * ox + oy * oy);
            cost[(dy + r) * side + (dx + r)] = float(c);
            if (c < bestCost) {
                bestCost = c;
                bx = dx;
                by = dy;
            }
        }
    auto at = [&](int dx, int dy) { return double(cost[(dy + r) * side + (dx + r)]); };
    auto vertex = [](double m, double c0, double p) {
        const double d = m - 2 * c0 + p;
        return d > 1e-9 ? std::clamp(0.5 * (m - p) / d, -0.5, 0.5) : 0.0;
    };
    const double fx = (bx > -r && bx < r) ? vertex(at(bx - 1, by), at(bx, by), at(bx + 1, by)) : 0;
    const double fy = (by > -r && by < r) ? vertex(at(bx, by - 1), at(bx, by), at(bx, by + 1)) : 0;
    best.centre = {tmpl.centre().x + cx + bx + fx, tmpl.centre().y + cy + by + fy};
    best.cost = bestCost;
    int matched = 0;
    for (const EdgePoint& e : edges) matched += tmpl.distance(e.x, e.y, cx + bx, cy + by) <= 1.0f;
    best.support = tmpl.edgeCount() ? std::min(1.0, double(matched) / tmpl.edgeCount()) : 0;
    return best;
}

}  // namespace st::track
