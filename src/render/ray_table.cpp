#include "render/ray_table.h"

#include <algorithm>
#include <cmath>

namespace st::render {

namespace {

// Distortion and its Jacobian (analytic; see CameraIntrinsics::distortNormalized).
void distortWithJacobian(const CameraIntrinsics& c, double x, double y, double& xd, double& yd,
                         double J[4]) {
    const double k1 = c.dist[0], k2 = c.dist[1], p1 = c.dist[2], p2 = c.dist[3], k3 = c.dist[4];
    const double k4 = c.dist[5], k5 = c.dist[6], k6 = c.dist[7];
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double num = 1 + k1 * r2 + k2 * r4 + k3 * r6, den = 1 + k4 * r2 + k5 * r4 + k6 * r6;
    const double dnum = k1 + 2 * k2 * r2 + 3 * k3 * r4, dden = k4 + 2 * k5 * r2 + 3 * k6 * r4;
    const double R = num / den, dR = (dnum * den - num * dden) / (den * den);  // dR / d(r^2)
    xd = x * R + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    yd = y * R + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    J[0] = R + 2 * x * x * dR + 2 * p1 * y + 6 * p2 * x;
    J[1] = 2 * x * y * dR + 2 * p1 * x + 2 * p2 * y;
    J[2] = 2 * x * y * dR + 2 * p1 * x + 2 * p2 * y;
    J[3] = R + 2 * y * y * dR + 6 * p1 * y + 2 * p2 * x;
}

bool solve(const CameraIntrinsics& camera, double xd, double yd, double& x, double& y) {
    // Newton's method: the model is a smooth rational polynomial, so from a nearby start
    // (the neighbouring table entry, or the distorted point itself) it converges
    // quadratically for any lens a calibration would accept.
    for (int iteration = 0; iteration < 50; ++iteration) {
        double fx0, fy0, J[4];
        distortWithJacobian(camera, x, y, fx0, fy0, J);
        const double rx = fx0 - xd, ry = fy0 - yd;
        const double det = J[0] * J[3] - J[1] * J[2];
        // A positive Jacobian keeps us on the physical branch, inside the fold where the
        // model stops being invertible.
        if (!(det > 1e-9)) return false;
        if (rx * rx + ry * ry < 1e-26) return true;
        x -= (J[3] * rx - J[1] * ry) / det;
        y -= (-J[2] * rx + J[0] * ry) / det;
        if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 10 || std::abs(y) > 10)
            return false;
    }
    return false;
}

}  // namespace

bool undistortNormalized(const CameraIntrinsics& camera, double xd, double yd, double& x,
                         double& y) {
    x = xd;
    y = yd;
    return solve(camera, xd, yd, x, y);
}

RayTable::RayTable(const CameraIntrinsics& camera) : camera_(camera) {
    gridWidth_ = camera.width + 1;
    gridHeight_ = camera.height + 1;
    xy_.assign(size_t(gridWidth_) * gridHeight_ * 2, 0.f);
    valid_.assign(size_t(gridWidth_) * gridHeight_, 0);
    for (int gy = 0; gy < gridHeight_; ++gy) {
        bool warm = false;
        double x = 0, y = 0;
        for (int gx = 0; gx < gridWidth_; ++gx) {
            const double u = gx - 0.5, v = gy - 0.5;
            const double xd = (u - camera.cx) / camera.fx, yd = (v - camera.cy) / camera.fy;
            const size_t i = size_t(gy) * gridWidth_ + gx;
            if (!warm) x = xd, y = yd;
            bool ok = solve(camera, xd, yd, x, y);
            if (!ok && warm) ok = undistortNormalized(camera, xd, yd, x, y);  // retry cold
            warm = ok;
            if (!ok) {
                ++invalidCorners_;
                continue;
            }
            xy_[2 * i] = float(x);
            xy_[2 * i + 1] = float(y);
            valid_[i] = 1;
            // Verify what is stored (float) against the forward model the rest of the
            // project and OpenCV use.
            double pu, pv;
            camera.project({double(xy_[2 * i]), double(xy_[2 * i + 1]), 1.0}, pu, pv);
            maxErrorPx_ = std::max(maxErrorPx_, std::hypot(pu - u, pv - v));
            maxRadius_ = std::max(maxRadius_, std::hypot(x, y));
        }
    }
}

bool RayTable::ray(double u, double v, double& x, double& y) const {
    const double gxf = u + 0.5, gyf = v + 0.5;
    if (!(gxf >= 0 && gyf >= 0 && gxf <= gridWidth_ - 1 && gyf <= gridHeight_ - 1)) return false;
    const int gx = std::min(int(gxf), gridWidth_ - 2), gy = std::min(int(gyf), gridHeight_ - 2);
    const double fx = gxf - gx, fy = gyf - gy;
    const size_t i00 = size_t(gy) * gridWidth_ + gx, i10 = i00 + 1, i01 = i00 + gridWidth_,
                 i11 = i01 + 1;
    if (!(valid_[i00] & valid_[i10] & valid_[i01] & valid_[i11])) return false;
    const double w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy,
                 w11 = fx * fy;
    x = w00 * xy_[2 * i00] + w10 * xy_[2 * i10] + w01 * xy_[2 * i01] + w11 * xy_[2 * i11];
    y = w00 * xy_[2 * i00 + 1] + w10 * xy_[2 * i10 + 1] + w01 * xy_[2 * i01 + 1] +
        w11 * xy_[2 * i11 + 1];
    return true;
}

}  // namespace st::render
