#include "servo/gripper_marker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace st::servo {

namespace {

double cross(const Point2& o, const Point2& a, const Point2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double quadArea(const Point2* q) {
    double a = 0;
    for (int i = 0; i < 4; ++i) a += q[i].x * q[(i + 1) % 4].y - q[(i + 1) % 4].x * q[i].y;
    return std::abs(a) / 2;
}

// Orders four points of a convex quadrilateral by angle around their mean.
void orderByAngle(Point2* q) {
    double cx = 0, cy = 0;
    for (int i = 0; i < 4; ++i) cx += q[i].x / 4, cy += q[i].y / 4;
    std::sort(q, q + 4, [&](const Point2& a, const Point2& b) {
        return std::atan2(a.y - cy, a.x - cx) < std::atan2(b.y - cy, b.x - cx);
    });  // increasing angle with y down = clockwise on screen
}

bool convex(const Point2* q) {
    int sign = 0;
    for (int i = 0; i < 4; ++i) {
        const double c = cross(q[i], q[(i + 1) % 4], q[(i + 2) % 4]);
        if (std::abs(c) < 1e-9) return false;
        const int s = c > 0 ? 1 : -1;
        if (sign && s != sign) return false;
        sign = s;
    }
    return true;
}

}  // namespace

bool quadFromCorners(const Corner* c, int n, Point2 quad[4]) {
    double best = 0;
    Point2 q[4];
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            for (int d = b + 1; d < n; ++d)
                for (int e = d + 1; e < n; ++e) {
                    q[0] = {c[a].x, c[a].y};
                    q[1] = {c[b].x, c[b].y};
                    q[2] = {c[d].x, c[d].y};
                    q[3] = {c[e].x, c[e].y};
                    orderByAngle(q);
                    if (!convex(q)) continue;
                    const double area = quadArea(q);
                    if (area > best) {
                        best = area;
                        std::copy(q, q + 4, quad);
                    }
                }
    if (best <= 1.0) return false;
    // Start at a long side (0->1 and 2->3 opposite), and of the two, the one pointing right.
    auto len2 = [&](int i) {
        const Point2 &u = quad[i], &v = quad[(i + 1) % 4];
        return (u.x - v.x) * (u.x - v.x) + (u.y - v.y) * (u.y - v.y);
    };
    int start = len2(0) + len2(2) >= len2(1) + len2(3) ? 0 : 1;
    if (quad[(start + 1) % 4].x - quad[start].x < 0) start += 2;
    Point2 r[4];
    for (int i = 0; i < 4; ++i) r[i] = quad[(start + i) % 4];
    std::copy(r, r + 4, quad);
    return true;
}

Point2 refineCornerSubPix(const ImageView& img, Point2 c, int hw, int iterations) {
    auto at = [&](int x, int y) {
        x = std::clamp(x, 0, img.width - 1);
        y = std::clamp(y, 0, img.height - 1);
        return double(img.row(y)[x]);
    };
    for (int it = 0; it < iterations; ++it) {
        Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
        Eigen::Vector2d b = Eigen::Vector2d::Zero();
        const int cx = int(std::lround(c.x)), cy = int(std::lround(c.y));
        for (int dy = -hw; dy <= hw; ++dy)
            for (int dx = -hw; dx <= hw; ++dx) {
                const int x = cx + dx, y = cy + dy;
                const double gx = at(x + 1, y) - at(x - 1, y), gy = at(x, y + 1) - at(x, y - 1);
                // Gaussian weight, as OpenCV's (sigma = window half size).
                const double w = std::exp(-(dx * dx + dy * dy) / double(2 * hw * hw));
                const double gxx = w * gx * gx, gxy = w * gx * gy, gyy = w * gy * gy;
                a(0, 0) += gxx;
                a(0, 1) += gxy;
                a(1, 1) += gyy;
                b(0) += gxx * x + gxy * y;
                b(1) += gxy * x + gyy * y;
            }
        a(1, 0) = a(0, 1);
        if (std::abs(a.determinant()) < 1e-9) break;
        const Eigen::Vector2d p = a.ldlt().solve(b);
        const double moved = std::hypot(p(0) - c.x, p(1) - c.y);
        if (std::hypot(p(0) - cx, p(1) - cy) > hw) break;  // left the window: keep the last
        c = {p(0), p(1)};
        if (moved < 1e-3) break;
    }
    return c;
}

GripperMarker::GripperMarker(const MarkerModel& model, const CameraIntrinsics& K, int maxBlobWidth,
                             int maxBlobHeight)
    : model_(model), K_(K), detector_(maxBlobWidth + 8, maxBlobHeight + 8) {}

bool GripperMarker::estimate(const PlaneView& mask, const Rect& bbox, PlanePoseResult& pose, Point2 quad[4]) {
    const ImageView maskImage{mask.data, mask.width, mask.height, mask.stride, PixelFormat::kGrey, nullptr, 0};
    GoodFeaturesParams p;
    p.maxCorners = 12;
    p.qualityLevel = 0.05;
    p.minDistance = std::max(3.0, 0.1 * std::min(bbox.width, bbox.height));
    // The corners of a binary blob sit on its boundary: look a few pixels around it.
    const Rect roi = intersect(inflate(bbox, 4), Rect{0, 0, mask.width, mask.height});
    const int n = detector_.goodFeatures(maskImage, PlaneView{}, roi, p, candidates_, 12);
    if (n < 4 || !quadFromCorners(candidates_, n, quad)) return false;
    for (int i = 0; i < 4; ++i) quad[i] = refineCornerSubPix(maskImage, quad[i]);
    const double w = model_.width / 2, h = model_.height / 2;
    // Clockwise in the image from the long side pointing right: marker x right, y down.
    const Point2 model[4] = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
    pose = estimatePlanePose(homography_, model, quad, 4, K_);
    return pose.ok;
}

}  // namespace st::servo
