#include "vision/blob.h"

#include <algorithm>
#include <cmath>

namespace st {

void computeShape(Blob& b) {
    b.orientation = 0.5 * std::atan2(2 * b.mu11, b.mu20 - b.mu02);
    const double mean = (b.mu20 + b.mu02) / 2;
    const double dev = std::hypot((b.mu20 - b.mu02) / 2, b.mu11);
    // Eigenvalues of the covariance, each pixel a unit square (+1/12 per axis).
    const double l1 = mean + dev + 1.0 / 12, l2 = std::max(mean - dev, 0.0) + 1.0 / 12;
    b.majorAxis = 4 * std::sqrt(l1);
    b.minorAxis = 4 * std::sqrt(l2);
    b.elongation = b.majorAxis / b.minorAxis;
}

Blob mergeBlobs(const Blob& a, const Blob& b) {
    Blob m = a;
    const double wa = double(a.area), wb = double(b.area), w = wa + wb;
    m.area = a.area + b.area;
    m.bbox = unite(a.bbox, b.bbox);
    m.cx = (wa * a.cx + wb * b.cx) / w;
    m.cy = (wa * a.cy + wb * b.cy) / w;
    // Parallel axis theorem: each part's second moments about the common centroid.
    auto about = [&](const Blob& p, double& xx, double& xy, double& yy) {
        const double dx = p.cx - m.cx, dy = p.cy - m.cy;
        xx = p.mu20 + dx * dx, xy = p.mu11 + dx * dy, yy = p.mu02 + dy * dy;
    };
    double axx, axy, ayy, bxx, bxy, byy;
    about(a, axx, axy, ayy);
    about(b, bxx, bxy, byy);
    m.mu20 = (wa * axx + wb * bxx) / w;
    m.mu11 = (wa * axy + wb * bxy) / w;
    m.mu02 = (wa * ayy + wb * byy) / w;
    computeShape(m);
    return m;
}

}  // namespace st
