#include "servo/plane_pose.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace st::servo {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

Mat3 kMatrix(const CameraIntrinsics& k) {
    Mat3 m;
    m << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1;
    return m;
}

Mat3 skew(const Vec3& v) {
    Mat3 s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}

Mat3 nearestRotation(const Mat3& m) {
    const Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat3 r = svd.matrixU() * svd.matrixV().transpose();
    if (r.determinant() < 0) {
        Mat3 u = svd.matrixU();
        u.col(2) *= -1;
        r = u * svd.matrixV().transpose();
    }
    return r;
}

double reprojectionCost(const Point2* plane, const Point2* px, int n, const CameraIntrinsics& k,
                        const PlanePose& p) {
    double c = 0;
    for (int i = 0; i < n; ++i) {
        const Vec3 q = p.R * Vec3(plane[i].x, plane[i].y, 0) + p.t;
        if (q.z() <= 0) return INFINITY;
        const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
        c += (u - px[i].x) * (u - px[i].x) + (v - px[i].y) * (v - px[i].y);
    }
    return c;
}

}  // namespace

bool poseFromHomography(const Mat3& H, const CameraIntrinsics& K, PlanePose& pose) {
    if (!(K.fx > 0 && K.fy > 0)) return false;
    const Mat3 m = kMatrix(K).inverse() * H;
    const double n1 = m.col(0).norm(), n2 = m.col(1).norm();
    if (!(n1 > 0 && n2 > 0) || !m.allFinite()) return false;
    // Average of both column norms: less biased than either alone under noise.
    double lambda = 2.0 / (n1 + n2);
    if (m(2, 2) * lambda < 0) lambda = -lambda;  // plane origin in front of the camera
    Mat3 r;
    r.col(0) = lambda * m.col(0);
    r.col(1) = lambda * m.col(1);
    r.col(2) = r.col(0).cross(r.col(1));
    pose.R = nearestRotation(r);
    pose.t = lambda * m.col(2);
    return pose.R.allFinite() && pose.t.allFinite();
}

double refinePlanePose(const Point2* plane, const Point2* px, int n, const CameraIntrinsics& k,
                       PlanePose& pose, int iterations) {
    double current = reprojectionCost(plane, px, n, k, pose), lambda = 1e-4;
    for (int it = 0; it < iterations && std::isfinite(current); ++it) {
        Mat6 jtj = Mat6::Zero();
        Vec6 jtr = Vec6::Zero();
        for (int i = 0; i < n; ++i) {
            const Vec3 rp = pose.R * Vec3(plane[i].x, plane[i].y, 0);
            const Vec3 q = rp + pose.t;
            const double iz = 1 / q.z();
            const double u = k.fx * q.x() * iz + k.cx, v = k.fy * q.y() * iz + k.cy;
            Eigen::Matrix<double, 2, 3> dq;  // d(u, v) / d(q)
            dq << k.fx * iz, 0, -k.fx * q.x() * iz * iz, 0, k.fy * iz, -k.fy * q.y() * iz * iz;
            Eigen::Matrix<double, 3, 6> dp;  // q = exp(w) R p + t + dt: dq/dw = -[R p]x
            dp.leftCols<3>() = -skew(rp);
            dp.rightCols<3>() = Mat3::Identity();
            const Eigen::Matrix<double, 2, 6> j = dq * dp;
            jtj += j.transpose() * j;
            jtr += j.transpose() * Eigen::Vector2d(px[i].x - u, px[i].y - v);
        }
        bool improved = false;
        for (int tries = 0; tries < 8 && !improved; ++tries) {
            Mat6 a = jtj;
            a.diagonal() *= 1 + lambda;
            const Vec6 d = a.ldlt().solve(jtr);
            PlanePose cand = pose;
            const Vec3 w = d.head<3>();
            if (w.norm() > 0) cand.R = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * pose.R;
            cand.t += d.tail<3>();
            const double c = reprojectionCost(plane, px, n, k, cand);
            if (c < current) {
                const double gain = current - c;
                pose = cand;
                current = c;
                lambda = std::max(lambda * 0.1, 1e-12);
                improved = true;
                if (gain < 1e-14 * (1 + current)) it = iterations;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) break;
    }
    return std::sqrt(current / std::max(n, 1));
}

PlanePoseResult estimatePlanePose(HomographyEstimator& estimator, const Point2* plane,
                                  const Point2* pixels, int n, const CameraIntrinsics& K) {
    PlanePoseResult r;
    const HomographyResult h = estimator.fit(plane, pixels, n);
    if (!h.ok) return r;
    r.H = h.H;
    if (!poseFromHomography(h.H, K, r.pose)) return r;
    r.rmsPx = refinePlanePose(plane, pixels, n, K, r.pose);
    r.ok = std::isfinite(r.rmsPx);
    return r;
}

TablePlane::TablePlane(const PlanePose& cameraFromTable, const CameraIntrinsics& K)
    : pose_(cameraFromTable), K_(K) {}

bool TablePlane::pixelToTable(const Point2& px, double height, Point2& table) const {
    const Vec3 ray = pose_.R.transpose() *
                     Vec3((px.x - K_.cx) / K_.fx, (px.y - K_.cy) / K_.fy, 1.0);
    const Vec3 c = cameraCentre();
    if (std::abs(ray.z()) < 1e-12) return false;
    const double s = (height - c.z()) / ray.z();
    if (!(s > 0)) return false;
    table = {c.x() + s * ray.x(), c.y() + s * ray.y()};
    return true;
}

bool TablePlane::tableToPixel(const Vec3& p, Point2& px) const {
    const Vec3 q = pose_.R * p + pose_.t;
    if (q.z() <= 0) return false;
    px = {K_.fx * q.x() / q.z() + K_.cx, K_.fy * q.y() / q.z() + K_.cy};
    return true;
}

bool TablePlane::imageAxisToTableYaw(const Point2& px, double angle, double height,
                                     double& yaw) const {
    // Two pixels a short step apart along the axis, both back-projected.
    const double step = 5.0;
    Point2 a, b;
    if (!pixelToTable(px, height, a) ||
        !pixelToTable({px.x + step * std::cos(angle), px.y + step * std::sin(angle)}, height, b))
        return false;
    yaw = std::atan2(b.y - a.y, b.x - a.x);
    return true;
}

}  // namespace st::servo
