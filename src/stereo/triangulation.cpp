#include "stereo/triangulation.h"

#include <Eigen/SVD>
#include <cmath>

namespace st {

Triangulated triangulateRectified(const RectifiedGeometry& g, Point2 left, Point2 right,
                                  const std::array<double, 4>& covLeft,
                                  const std::array<double, 4>& covRight) {
    Triangulated t;
    const double ul = left.x - g.cxLeft;
    const double d = ul - (right.x - g.cxRight);
    t.disparityPx = d;
    if (!(d > 0)) return t;
    const double s = g.baseline / d;
    const double aspect = g.fx / g.fy;
    const double vy = 0.5 * (left.y + right.y) - g.cy;
    t.position = {ul * s, vy * aspect * s, g.fx * s};
    t.valid = true;

    // Jacobian with respect to (xl, yl, xr, yr); d depends on xl and xr only.
    const double X = t.position[0], Y = t.position[1], Z = t.position[2];
    const double J[3][4] = {
        {s - X / d, 0, X / d, 0},
        {-Y / d, 0.5 * aspect * s, Y / d, 0.5 * aspect * s},
        {-Z / d, 0, Z / d, 0},
    };
    double C[4][4] = {};
    C[0][0] = covLeft[0];
    C[0][1] = covLeft[1];
    C[1][0] = covLeft[2];
    C[1][1] = covLeft[3];
    C[2][2] = covRight[0];
    C[2][3] = covRight[1];
    C[3][2] = covRight[2];
    C[3][3] = covRight[3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double acc = 0;
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) acc += J[i][a] * C[a][b] * J[j][b];
            t.covariance[i * 3 + j] = acc;
        }
    return t;
}

std::array<double, 4> triangulateLinear(const std::array<double, 12>& P1,
                                        const std::array<double, 12>& P2, Point2 x1, Point2 x2) {
    Eigen::Matrix4d A;
    const std::array<double, 12>* P[2] = {&P1, &P2};
    const Point2 x[2] = {x1, x2};
    for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 4; ++k) {
            const auto& p = *P[j];
            A(j * 2, k) = x[j].x * p[8 + k] - p[k];
            A(j * 2 + 1, k) = x[j].y * p[8 + k] - p[4 + k];
        }
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
    Eigen::Vector4d X = svd.matrixV().col(3);
    if (X(3) < 0) X = -X;
    return {X(0), X(1), X(2), X(3)};
}

MidpointResult triangulateMidpoint(const RigidTransform& leftToRight, Point2 nLeft, Point2 nRight) {
    MidpointResult r;
    const Mat3 Rt = transpose(leftToRight.R);
    const Vec3 T{leftToRight.T[0], leftToRight.T[1], leftToRight.T[2]};
    const Vec3 c2 = multiply(Rt, Vec3{-T[0], -T[1], -T[2]});  // right centre, left frame
    const Vec3 d1{nLeft.x, nLeft.y, 1.0};
    const Vec3 d2 = multiply(Rt, Vec3{nRight.x, nRight.y, 1.0});
    const Vec3 w0{-c2[0], -c2[1], -c2[2]};  // c1 - c2 with c1 = 0
    auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const double a = dot(d1, d1), b = dot(d1, d2), c = dot(d2, d2);
    const double d = dot(d1, w0), e = dot(d2, w0);
    const double denom = a * c - b * b;
    if (!(denom > 1e-15 * a * c)) return r;
    const double s = (b * e - c * d) / denom;
    const double t = (a * e - b * d) / denom;
    const Vec3 p1{s * d1[0], s * d1[1], s * d1[2]};
    const Vec3 p2{c2[0] + t * d2[0], c2[1] + t * d2[1], c2[2] + t * d2[2]};
    r.position = {(p1[0] + p2[0]) * 0.5, (p1[1] + p2[1]) * 0.5, (p1[2] + p2[2]) * 0.5};
    r.gap = norm(Vec3{p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]});
    r.valid = s > 0 && t > 0;
    return r;
}

}  // namespace st
