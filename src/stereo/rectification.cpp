#include "stereo/rectification.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace st {
namespace {

Mat3 left3x3(const std::array<double, 12>& P) {
    return {P[0], P[1], P[2], P[4], P[5], P[6], P[8], P[9], P[10]};
}

}  // namespace

Rectification computeRectification(const StereoRig& rig) {
    const Mat3& R = rig.leftToRight.R;
    const Vec3 T{rig.leftToRight.T[0], rig.leftToRight.T[1], rig.leftToRight.T[2]};
    // Split the relative rotation in half so that both cameras turn equally.
    const Vec3 om = vectorFromRotation(R);
    const Mat3 halfBack = rotationFromVector({-0.5 * om[0], -0.5 * om[1], -0.5 * om[2]});
    const Vec3 t = multiply(halfBack, T);
    const int idx = std::fabs(t[0]) > std::fabs(t[1]) ? 0 : 1;  // 0: horizontal rig
    const double c = t[idx], nt = norm(t);
    if (!(nt > 0)) throw std::invalid_argument("computeRectification: zero baseline");
    Vec3 uu{0, 0, 0};
    uu[idx] = c > 0 ? 1 : -1;
    // Then turn both about the axis that aligns the baseline with the image rows.
    Vec3 ww = cross(t, uu);
    const double nw = norm(ww);
    if (nw > 0) {
        const double s = std::acos(std::fabs(c) / nt) / nw;
        ww = {ww[0] * s, ww[1] * s, ww[2] * s};
    }
    const Mat3 wR = rotationFromVector(ww);
    Rectification out;
    out.R1 = multiply(wR, transpose(halfBack));
    out.R2 = multiply(wR, halfBack);
    const Vec3 t2 = multiply(out.R2, T);

    const CameraIntrinsics* cams[2] = {&rig.left, &rig.right};
    const double fcNew = idx == 0 ? (rig.left.fy + rig.right.fy) * 0.5 : (rig.left.fx + rig.right.fx) * 0.5;
    const int nx = rig.left.width, ny = rig.left.height;
    Point2 cc[2];
    for (int k = 0; k < 2; ++k) {
        // Centre the rectified image on where the undistorted corners land.
        const Mat3& Rk = k == 0 ? out.R1 : out.R2;
        double sx = 0, sy = 0;
        for (int i = 0; i < 4; ++i) {
            const Point2 corner{double((i % 2) * (nx - 1)), double((i / 2) * (ny - 1))};
            const Point2 n = undistortOpenCv(*cams[k], corner);
            const Vec3 p = multiply(Rk, Vec3{n.x, n.y, 1.0});
            sx += fcNew * p[0] / p[2];
            sy += fcNew * p[1] / p[2];
        }
        cc[k] = {(nx - 1) / 2.0 - sx / 4, (ny - 1) / 2.0 - sy / 4};
    }
    // CALIB_ZERO_DISPARITY: both principal points equal, so disparity 0 is at infinity.
    const Point2 mean{(cc[0].x + cc[1].x) * 0.5, (cc[0].y + cc[1].y) * 0.5};
    cc[0] = cc[1] = mean;
    out.P1 = {fcNew, 0, cc[0].x, 0, 0, fcNew, cc[0].y, 0, 0, 0, 1, 0};
    out.P2 = {fcNew, 0, cc[1].x, 0, 0, fcNew, cc[1].y, 0, 0, 0, 1, 0};
    out.P2[idx * 4 + 3] = t2[idx] * fcNew;
    if (idx == 0) {
        out.Q = disparityToDepthMatrix(out.P1, out.P2);
    } else {
        out.Q = {1, 0, 0, -cc[0].x, 0, 1, 0, -cc[0].y, 0, 0, 0, fcNew,
                 0, 0, -1.0 / t2[1], (cc[0].y - cc[1].y) / t2[1]};
    }
    return out;
}

std::array<double, 16> disparityToDepthMatrix(const std::array<double, 12>& P1,
                                              const std::array<double, 12>& P2) {
    const double f = P1[0], cx1 = P1[2], cy = P1[6], cx2 = P2[2];
    const double tx = P2[3] / P2[0];  // rectified baseline, in the unit of T
    return {1, 0, 0, -cx1, 0, 1, 0, -cy, 0, 0, 0, f, 0, 0, -1.0 / tx, (cx1 - cx2) / tx};
}

RectifiedGeometry rectifiedGeometry(const Rectification& rect) {
    const auto& P1 = rect.P1;
    const auto& P2 = rect.P2;
    if (std::fabs(P2[7]) > std::fabs(P2[3]))
        throw std::invalid_argument(
            "vertical stereo rig (P2's baseline term is in its second row): only side-by-side "
            "rigs are supported");
    auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(a); };
    if (!(P1[0] > 0) || !(P1[5] > 0) || !same(P1[0], P2[0]) || !same(P1[5], P2[5]))
        throw std::invalid_argument("P1 and P2 must share positive focal lengths");
    RectifiedGeometry g;
    g.fx = P1[0];
    g.fy = P1[5];
    g.cxLeft = P1[2];
    g.cxRight = P2[2];
    g.cy = P1[6];
    g.baseline = -P2[3] / P2[0];
    g.R1 = rect.R1;
    return g;
}

SparseRectifier::SparseRectifier(const StereoRig& rig, const Rectification& rect,
                                 UndistortMethod method)
    : rig_(rig), rect_(rect), geometry_(rectifiedGeometry(rect)), method_(method) {
    transform_[0] = {rect.R1, left3x3(rect.P1)};
    transform_[1] = {rect.R2, left3x3(rect.P2)};
}

bool SparseRectifier::rectify(int camera, Point2 raw, Point2& rectified,
                              std::array<double, 4>* jacobian) const {
    const CameraIntrinsics& cam = camera == 0 ? rig_.left : rig_.right;
    const PointTransform& t = transform_[camera == 0 ? 0 : 1];
    if (method_ == UndistortMethod::kOpenCv && !jacobian) {
        rectified = undistortOpenCv(cam, raw, &t);
        return std::isfinite(rectified.x) && std::isfinite(rectified.y);
    }
    const UndistortResult u = undistortExact(cam, raw);
    Point2 n = u.normalized;
    if (method_ == UndistortMethod::kOpenCv) n = undistortOpenCv(cam, raw);
    std::array<double, 4> jt;
    rectified = applyPointTransform(t, n, &jt);
    if (jacobian) {
        const auto& ju = u.jacobian;
        *jacobian = {jt[0] * ju[0] + jt[1] * ju[2], jt[0] * ju[1] + jt[1] * ju[3],
                     jt[2] * ju[0] + jt[3] * ju[2], jt[2] * ju[1] + jt[3] * ju[3]};
    }
    return u.converged && std::isfinite(rectified.x) && std::isfinite(rectified.y);
}

Point2 SparseRectifier::unrectify(int camera, Point2 rectified) const {
    const CameraIntrinsics& cam = camera == 0 ? rig_.left : rig_.right;
    const auto& P = camera == 0 ? rect_.P1 : rect_.P2;
    const Mat3& R = camera == 0 ? rect_.R1 : rect_.R2;
    // Rectified pixel → ray in the rectified frame → camera frame → distorted pixel.
    const Vec3 ray{(rectified.x - P[2]) / P[0], (rectified.y - P[6]) / P[5], 1.0};
    const Vec3 p = multiply(transpose(R), ray);
    double u = 0, v = 0;
    cam.project({p[0], p[1], p[2]}, u, v);
    return {u, v};
}

}  // namespace st
