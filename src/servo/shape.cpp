#include "servo/shape.h"

#include <algorithm>
#include <cmath>

namespace st::servo {

namespace {

double cross(const Point2& o, const Point2& a, const Point2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain over points already sorted by (y, x). Writes the hull
// (counter-clockwise in x-right/y-down axes seen as a math plane) and returns its size.
int convexHull(const Point2* p, int n, Point2* hull) {
    if (n < 3) {
        std::copy(p, p + n, hull);
        return n;
    }
    int k = 0;
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
        hull[k++] = p[i];
    }
    for (int i = n - 2, lower = k + 1; i >= 0; --i) {
        while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
        hull[k++] = p[i];
    }
    return k - 1;
}

double polygonArea(const Point2* p, int n) {
    double a = 0;
    for (int i = 0; i < n; ++i) {
        const Point2 &u = p[i], &v = p[(i + 1) % n];
        a += u.x * v.y - v.x * u.y;
    }
    return std::abs(a) / 2;
}

double wrapHalfPi(double a) {  // into (-pi/2, pi/2]
    while (a <= -M_PI / 2) a += M_PI;
    while (a > M_PI / 2) a -= M_PI;
    return a;
}

}  // namespace

std::string_view shapeName(ShapeClass c) {
    switch (c) {
        case ShapeClass::kCircle: return "circle";
        case ShapeClass::kEllipse: return "ellipse";
        case ShapeClass::kSquare: return "square";
        case ShapeClass::kRectangle: return "rectangle";
        case ShapeClass::kTriangle: return "triangle";
        case ShapeClass::kUnknown: break;
    }
    return "unknown";
}

ShapeAnalyzer::ShapeAnalyzer(int maxHeight)
    : extremes_(2 * size_t(std::max(maxHeight, 1))), hull_(2 * size_t(std::max(maxHeight, 1)) + 1) {}

bool ShapeAnalyzer::describe(const PlaneView& mask, const Rect& bboxIn, uint8_t match,
                             ShapeDescriptor& d) {
    const Rect bbox = intersect(bboxIn, mask.bounds());
    return describeImpl(bbox, [&](int x, int y) { return (mask.row(y)[x] & match) != 0; }, d);
}

bool ShapeAnalyzer::describe(const ClassMask& mask, int cls, const Blob& blob, int windowX, int windowY,
                             ShapeDescriptor& d) {
    if (cls < 0 || cls >= mask.classes()) return false;
    const Rect window{windowX, windowY, mask.width(), mask.height()};
    const Rect bbox = intersect(blob.bbox, window);
    return describeImpl(bbox, [&](int x, int y) { return mask.test(cls, x - windowX, y - windowY); }, d);
}

template <typename IsSet>
bool ShapeAnalyzer::describeImpl(const Rect& bbox, IsSet isSet, ShapeDescriptor& d) {
    d = ShapeDescriptor{};
    if (bbox.empty() || 2 * size_t(bbox.height) > extremes_.size()) return false;
    // Moments relative to the bbox origin keep the sums small and exact in int64.
    int64_t m00 = 0, m10 = 0, m01 = 0, m20 = 0, m11 = 0, m02 = 0;
    int ne = 0;
    for (int y = 0; y < bbox.height; ++y) {
        int first = -1, last = -1;
        int64_t n = 0, sx = 0, sxx = 0;
        for (int x = 0; x < bbox.width; ++x) {
            if (!isSet(bbox.x + x, bbox.y + y)) continue;
            if (first < 0) first = x;
            last = x;
            ++n;
            sx += x;
            sxx += int64_t(x) * x;
        }
        if (n == 0) continue;
        m00 += n;
        m10 += sx;
        m01 += n * y;
        m20 += sxx;
        m11 += sx * y;
        m02 += n * int64_t(y) * y;
        extremes_[ne++] = {double(bbox.x + first), double(bbox.y + y)};
        if (last != first) extremes_[ne++] = {double(bbox.x + last), double(bbox.y + y)};
    }
    if (m00 == 0) return false;
    const double n = double(m00);
    const double cx = m10 / n, cy = m01 / n;
    const double mu20 = m20 / n - cx * cx, mu02 = m02 / n - cy * cy, mu11 = m11 / n - cx * cy;
    d.area = n;
    d.centroid = {bbox.x + cx, bbox.y + cy};
    const double common = std::sqrt(std::max(0.0, 0.25 * (mu20 - mu02) * (mu20 - mu02) + mu11 * mu11));
    const double l1 = 0.5 * (mu20 + mu02) + common, l2 = std::max(0.0, 0.5 * (mu20 + mu02) - common);
    d.majorSigma = std::sqrt(l1);
    d.minorSigma = std::sqrt(l2);
    d.elongation = l2 > 0 ? std::sqrt(l1 / l2) : INFINITY;
    d.orientationRad = wrapHalfPi(0.5 * std::atan2(2 * mu11, mu20 - mu02));

    const int nh = convexHull(extremes_.data(), ne, hull_.data());
    d.hullArea = nh >= 3 ? polygonArea(hull_.data(), nh) : 0;
    // Footprint hull: the centres' hull grown by half a pixel all round (area + half
    // the perimeter + 1, the Steiner formula for a unit square's Minkowski sum, approx).
    double perimeter = 0;
    for (int i = 0; i < nh; ++i)
        perimeter += std::hypot(hull_[(i + 1) % nh].x - hull_[i].x, hull_[(i + 1) % nh].y - hull_[i].y);
    d.solidity = n / (d.hullArea + 0.5 * perimeter + 1.0);

    // Rotating calipers: the minimum-area enclosing rectangle has a side on a hull edge.
    double bestArea = INFINITY;
    if (nh <= 2) {
        const double dx = nh == 2 ? hull_[1].x - hull_[0].x : 0, dy = nh == 2 ? hull_[1].y - hull_[0].y : 0;
        d.rectWidth = std::hypot(dx, dy);
        d.rectHeight = 0;
        d.rectAngleRad = std::atan2(dy, dx);
        d.rectCentre = nh == 2 ? Point2{(hull_[0].x + hull_[1].x) / 2, (hull_[0].y + hull_[1].y) / 2} : hull_[0];
        bestArea = 0;
    }
    for (int i = 0; i < nh && nh > 2; ++i) {
        const Point2 &a = hull_[i], &b = hull_[(i + 1) % nh];
        double ex = b.x - a.x, ey = b.y - a.y;
        const double len = std::hypot(ex, ey);
        if (len == 0) continue;
        ex /= len;
        ey /= len;
        double lo = INFINITY, hi = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
        for (int j = 0; j < nh; ++j) {
            const double px = hull_[j].x - a.x, py = hull_[j].y - a.y;
            const double u = px * ex + py * ey, v = -px * ey + py * ex;
            lo = std::min(lo, u);
            hi = std::max(hi, u);
            lo2 = std::min(lo2, v);
            hi2 = std::max(hi2, v);
        }
        const double area = (hi - lo) * (hi2 - lo2);
        if (area < bestArea) {
            bestArea = area;
            const double cu = (lo + hi) / 2, cv = (lo2 + hi2) / 2;
            d.rectCentre = {a.x + cu * ex - cv * ey, a.y + cu * ey + cv * ex};
            double w = hi - lo, h = hi2 - lo2, ang = std::atan2(ey, ex);
            if (h > w) {
                std::swap(w, h);
                ang += M_PI / 2;
            }
            d.rectWidth = w;
            d.rectHeight = h;
            d.rectAngleRad = wrapHalfPi(ang);
        }
    }
    d.rectFill = n / ((d.rectWidth + 1) * (d.rectHeight + 1));
    // Close across the narrow side: perpendicular to the long axis - the box's for
    // box-like parts, the PCA axis for round ones (whose box direction is arbitrary).
    const double longAxis = d.rectFill > 0.86 ? d.rectAngleRad : d.orientationRad;
    d.graspAngleRad = wrapHalfPi(longAxis + M_PI / 2);
    return true;
}

ShapeClass classifyShape(const ShapeDescriptor& d, const ShapeThresholds& t) {
    if (d.area < t.minArea || d.solidity < t.minSolidity) return ShapeClass::kUnknown;
    const double aspect = d.rectHeight > 0 ? (d.rectWidth + 1) / (d.rectHeight + 1) : INFINITY;
    if (d.rectFill >= t.boxFillMin)
        return aspect <= t.squareAspectMax ? ShapeClass::kSquare : ShapeClass::kRectangle;
    if (d.rectFill >= t.roundFillMin)
        return d.elongation <= t.circleElongationMax ? ShapeClass::kCircle : ShapeClass::kEllipse;
    if (d.rectFill >= t.triangleFillMin && d.rectFill <= t.triangleFillMax) return ShapeClass::kTriangle;
    return ShapeClass::kUnknown;
}

}  // namespace st::servo
