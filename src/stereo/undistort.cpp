#include "stereo/undistort.h"

#include <cmath>

namespace st {

Point2 undistortOpenCv(const CameraIntrinsics& cam, Point2 pixel, const PointTransform* transform,
                       int iterations) {
    const double ifx = 1.0 / cam.fx, ify = 1.0 / cam.fy;
    const auto& k = cam.dist;
    // Same operation order as OpenCV so that results agree to rounding, not just closely.
    double x = (pixel.x - cam.cx) * ifx;
    double y = (pixel.y - cam.cy) * ify;
    const double x0 = x, y0 = y;
    for (int j = 0; j < iterations; ++j) {
        const double r2 = x * x + y * y;
        const double icdist =
            (1 + ((k[7] * r2 + k[6]) * r2 + k[5]) * r2) / (1 + ((k[4] * r2 + k[1]) * r2 + k[0]) * r2);
        if (icdist < 0) {  // OpenCV gives up and keeps the distorted point
            x = (pixel.x - cam.cx) * ifx;
            y = (pixel.y - cam.cy) * ify;
            break;
        }
        const double deltaX = 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
        const double deltaY = k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
        x = (x0 - deltaX) * icdist;
        y = (y0 - deltaY) * icdist;
    }
    if (!transform) return {x, y};
    return applyPointTransform(*transform, {x, y});
}

Point2 applyPointTransform(const PointTransform& t, Point2 n, std::array<double, 4>* jacobian) {
    const Mat3 m = multiply(t.P, t.R);
    const double xx = m[0] * n.x + m[1] * n.y + m[2];
    const double yy = m[3] * n.x + m[4] * n.y + m[5];
    const double ww = 1.0 / (m[6] * n.x + m[7] * n.y + m[8]);
    const Point2 out{xx * ww, yy * ww};
    if (jacobian) {
        // d(xx/w)/dx = (m0 - out.x * m6) / w, and likewise for the others.
        *jacobian = {(m[0] - out.x * m[6]) * ww, (m[1] - out.x * m[7]) * ww,
                     (m[3] - out.y * m[6]) * ww, (m[4] - out.y * m[7]) * ww};
    }
    return out;
}

std::array<double, 4> distortionJacobian(const CameraIntrinsics& cam, double x, double y) {
    const auto& k = cam.dist;
    const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4], k4 = k[5], k5 = k[6],
                 k6 = k[7];
    const double r2 = x * x + y * y;
    const double num = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double den = 1 + r2 * (k4 + r2 * (k5 + r2 * k6));
    const double dnum = k1 + r2 * (2 * k2 + 3 * k3 * r2);
    const double dden = k4 + r2 * (2 * k5 + 3 * k6 * r2);
    const double radial = num / den;
    const double dradial = (dnum * den - num * dden) / (den * den);  // d radial / d r2
    return {radial + 2 * x * x * dradial + 2 * p1 * y + 6 * p2 * x,
            2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y,
            2 * x * y * dradial + 2 * p1 * x + 2 * p2 * y,
            radial + 2 * y * y * dradial + 6 * p1 * y + 2 * p2 * x};
}

UndistortResult undistortExact(const CameraIntrinsics& cam, Point2 pixel) {
    UndistortResult r;
    const double xd = (pixel.x - cam.cx) / cam.fx, yd = (pixel.y - cam.cy) / cam.fy;
    Point2 p = undistortOpenCv(cam, pixel);
    auto residual = [&](Point2 q, double& ex, double& ey) {
        double dx, dy;
        cam.distortNormalized(q.x, q.y, dx, dy);
        ex = dx - xd;
        ey = dy - yd;
        return std::hypot(ex * cam.fx, ey * cam.fy);
    };
    double ex, ey;
    double err = residual(p, ex, ey);
    if (!std::isfinite(err)) {  // OpenCV's estimate ran away: start from the distorted point
        p = {xd, yd};
        err = residual(p, ex, ey);
    }
    for (int it = 0; it < 30 && err > 1e-12; ++it) {
        const auto J = distortionJacobian(cam, p.x, p.y);
        const double det = J[0] * J[3] - J[1] * J[2];
        if (!(std::fabs(det) > 1e-12)) break;
        const double sx = (J[3] * ex - J[1] * ey) / det;
        const double sy = (-J[2] * ex + J[0] * ey) / det;
        // Halve the step until the residual drops (Newton can overshoot where the lens
        // model bends sharply).
        double scale = 1;
        Point2 q;
        double qex = 0, qey = 0, qerr = err;
        for (int h = 0; h < 20; ++h, scale *= 0.5) {
            q = {p.x - scale * sx, p.y - scale * sy};
            qerr = residual(q, qex, qey);
            if (qerr < err) break;
        }
        if (!(qerr < err)) break;
        p = q;
        ex = qex;
        ey = qey;
        err = qerr;
    }
    r.normalized = p;
    r.residualPx = err;
    const auto J = distortionJacobian(cam, p.x, p.y);
    const double det = J[0] * J[3] - J[1] * J[2];
    // 1e-6 px is far below centroid noise (~0.05 px) and well above rounding.
    r.converged = std::isfinite(err) && err <= 1e-6 && std::fabs(det) > 1e-12;
    if (r.converged) {
        // d(normalized)/d(pixel) = J^-1 * diag(1/fx, 1/fy).
        r.jacobian = {J[3] / det / cam.fx, -J[1] / det / cam.fy, -J[2] / det / cam.fx,
                      J[0] / det / cam.fy};
    }
    return r;
}

}  // namespace st
