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

namespace {

// Luminance at (x, y), in units of one grey level per channel summed over three (so a
// step of s grey levels per channel reads 3 s in every format), -1 where there is none.
int lumaAt(const ImageView& f, int x, int y) {
    const uint8_t* row = f.row(y);
    switch (f.format) {
        case PixelFormat::kGrey:
        case PixelFormat::kNv12:
            return 3 * row[x];
        case PixelFormat::kRgb24:
        case PixelFormat::kBgr24:
            return row[3 * x] + row[3 * x + 1] + row[3 * x + 2];
        case PixelFormat::kYuyv:
            return 3 * row[2 * x];
        case PixelFormat::kUyvy:
            return 3 * row[2 * x + 1];
        default:
            return -1;
    }
}

}  // namespace

void collectShadingEdges(const ImageView& frame, const FrameMask& mask, int cls, const Rect& region,
                         double minContrast, std::vector<EdgePoint>& out, ShadingScratch& scratch) {
    if (isBayer(frame.format) || frame.empty()) return;
    // Margins: one pixel for the blur, one for the Sobel stencil, one for the thinning.
    const Rect c = intersect(region, inflate(intersect(frame.bounds(), mask.bounds()), -4));
    if (c.empty()) return;
    const Rect g = inflate(c, 3);
    const int gw = g.width, gh = g.height;
    std::vector<int16_t>& luma = scratch.luma;
    std::vector<int32_t>& blurred = scratch.blurred;
    std::vector<int32_t>& mag = scratch.mag;
    std::vector<int8_t>& dir = scratch.dir;
    luma.assign(size_t(gw) * size_t(gh), 0);
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) luma[size_t(y) * size_t(gw) + size_t(x)] = int16_t(lumaAt(frame, g.x + x, g.y + y));
    // 3x3 box blur (sum of nine): the sensor noise would otherwise make ridges of its own.
    blurred.assign(size_t(gw) * size_t(gh), 0);
    for (int y = 1; y < gh - 1; ++y)
        for (int x = 1; x < gw - 1; ++x) {
            int32_t sum = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) sum += luma[size_t(y + dy) * size_t(gw) + size_t(x + dx)];
            blurred[size_t(y) * size_t(gw) + size_t(x)] = sum;
        }
    auto B = [&](int x, int y) { return blurred[size_t(y - g.y) * size_t(gw) + size_t(x - g.x)]; };
    // The threshold follows the light: a shading step is a fraction of the brightness.
    int64_t sum = 0, count = 0;
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x)
            if (mask.test(cls, x, y)) {
                sum += luma[size_t(y - g.y) * size_t(gw) + size_t(x - g.x)];
                ++count;
            }
    if (count == 0) return;
    // Sobel (weights 8 per unit gradient) of the blur (sum of 9) of the three channels'
    // sum: a relative gradient q of a mean luminance (3 channels) m reads 72 q m.
    const int64_t threshold = int64_t(72 * minContrast * double(sum) / double(count));
    mag.assign(size_t(gw) * size_t(gh), 0);
    dir.assign(size_t(gw) * size_t(gh), 0);
    // Only where the blur and the stencil stay inside the class: the blob's own border is
    // the mask's edge already.
    auto inClassAround = [&](int x, int y) {
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx)
                if (!mask.test(cls, x + dx, y + dy)) return false;
        return true;
    };
    for (int y = c.y - 1; y < c.bottom() + 1; ++y)
        for (int x = c.x - 1; x < c.right() + 1; ++x) {
            if (!inClassAround(x, y)) continue;
            const int64_t gx = (B(x + 1, y - 1) + 2 * B(x + 1, y) + B(x + 1, y + 1)) - (B(x - 1, y - 1) + 2 * B(x - 1, y) + B(x - 1, y + 1));
            const int64_t gy = (B(x - 1, y + 1) + 2 * B(x, y + 1) + B(x + 1, y + 1)) - (B(x - 1, y - 1) + 2 * B(x, y - 1) + B(x + 1, y - 1));
            const size_t i = size_t(y - g.y) * size_t(gw) + size_t(x - g.x);
            mag[i] = int32_t(std::abs(gx) + std::abs(gy));
            // Direction across the step, quantised: 0 horizontal, 1 vertical, 2 and 3 diagonals.
            const int64_t ax = std::abs(gx), ay = std::abs(gy);
            dir[i] = int8_t(2 * ax < ay ? 1 : 2 * ay < ax ? 0 : (gx > 0) == (gy > 0) ? 2 : 3);
        }
    static constexpr int kAcross[4][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
    for (int y = c.y; y < c.bottom(); ++y)
        for (int x = c.x; x < c.right(); ++x) {
            const size_t i = size_t(y - g.y) * size_t(gw) + size_t(x - g.x);
            const int32_t m = mag[i];
            if (m < threshold) continue;
            const int ax = kAcross[dir[i]][0], ay = kAcross[dir[i]][1];
            const int32_t before = mag[size_t(y - ay - g.y) * size_t(gw) + size_t(x - ax - g.x)];
            const int32_t after = mag[size_t(y + ay - g.y) * size_t(gw) + size_t(x + ax - g.x)];
            if (m >= before && m > after) out.push_back({int16_t(x), int16_t(y)});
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
    buildFromEdges(scratch, blobBox, centre);
}

void OutlineTemplate::buildFromEdges(std::span<const EdgePoint> edges, Point2 centre) {
    int x0 = edges.front().x, y0 = edges.front().y, x1 = x0, y1 = y0;
    for (const EdgePoint& e : edges) {
        x0 = std::min<int>(x0, e.x), y0 = std::min<int>(y0, e.y);
        x1 = std::max<int>(x1, e.x), y1 = std::max<int>(y1, e.y);
    }
    buildFromEdges(edges, Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1}, centre);
}

void OutlineTemplate::buildFromEdges(std::span<const EdgePoint> scratch, const Rect& blobBox, Point2 centre) {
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
    const auto [cx, cy] = tmpl.shiftTo(predicted);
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
