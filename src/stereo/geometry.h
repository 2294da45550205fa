#pragma once

// Small fixed-size linear algebra on row-major std::array, the representation the core
// types (RigidTransform) and the calibration files use. Header-only and allocation-free
// so that it can sit on the per-frame path.

#include <array>
#include <cmath>

namespace st {

using Mat3 = std::array<double, 9>;
using Vec3 = std::array<double, 3>;

struct Point2 {
    double x = 0;
    double y = 0;
};

constexpr Mat3 kIdentity3{1, 0, 0, 0, 1, 0, 0, 0, 1};

inline Mat3 multiply(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            c[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
    return c;
}

inline Mat3 transpose(const Mat3& a) {
    return {a[0], a[3], a[6], a[1], a[4], a[7], a[2], a[5], a[8]};
}

inline Vec3 multiply(const Mat3& a, const Vec3& v) {
    return {a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
            a[6] * v[0] + a[7] * v[1] + a[8] * v[2]};
}

inline double determinant(const Mat3& a) {
    return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
           a[2] * (a[3] * a[7] - a[4] * a[6]);
}

inline double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// A * S * A^T for a symmetric 3x3 S (covariance rotation).
inline Mat3 congruence(const Mat3& a, const Mat3& s) { return multiply(multiply(a, s), transpose(a)); }

// Largest |(R^T R - I)_ij|: 0 for a rotation, grows with scale, shear or noise.
inline double orthonormalityError(const Mat3& r) {
    const Mat3 rtr = multiply(transpose(r), r);
    double worst = 0;
    for (int i = 0; i < 9; ++i) worst = std::fmax(worst, std::fabs(rtr[i] - kIdentity3[i]));
    return worst;
}

// Rotation vector (axis * angle, radians) → matrix (Rodrigues' formula).
inline Mat3 rotationFromVector(const Vec3& w) {
    const double theta = norm(w);
    if (theta < 1e-300) return kIdentity3;
    const double kx = w[0] / theta, ky = w[1] / theta, kz = w[2] / theta;
    const double c = std::cos(theta), s = std::sin(theta), v = 1 - c;
    return {c + kx * kx * v,      kx * ky * v - kz * s, kx * kz * v + ky * s,
            ky * kx * v + kz * s, c + ky * ky * v,      ky * kz * v - kx * s,
            kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v};
}

// Matrix → rotation vector; `r` must be (close to) a rotation.
inline Vec3 vectorFromRotation(const Mat3& r) {
    const double cosTheta = std::fmax(-1.0, std::fmin(1.0, (r[0] + r[4] + r[8] - 1) * 0.5));
    const Vec3 skew{r[7] - r[5], r[2] - r[6], r[3] - r[1]};  // 2 sin(theta) * axis
    const double s = norm(skew) * 0.5;
    const double theta = std::atan2(s, cosTheta);  // acos alone loses digits near 0 and pi
    if (s > 1e-5) {
        const double k = theta / (2 * s);
        return {skew[0] * k, skew[1] * k, skew[2] * k};
    }
    if (cosTheta > 0) return {skew[0] * 0.5, skew[1] * 0.5, skew[2] * 0.5};  // tiny angle
    // Near pi: the axis comes from the symmetric part, R_ii = cos + (1 - cos) k_i^2.
    const double v = 1 - cosTheta;
    Vec3 k{std::sqrt(std::fmax(0.0, (r[0] - cosTheta) / v)),
           std::sqrt(std::fmax(0.0, (r[4] - cosTheta) / v)),
           std::sqrt(std::fmax(0.0, (r[8] - cosTheta) / v))};
    if (k[0] >= k[1] && k[0] >= k[2]) {
        k[1] = std::copysign(k[1], r[1] + r[3]);
        k[2] = std::copysign(k[2], r[2] + r[6]);
    } else if (k[1] >= k[2]) {
        k[0] = std::copysign(k[0], r[1] + r[3]);
        k[2] = std::copysign(k[2], r[5] + r[7]);
    } else {
        k[0] = std::copysign(k[0], r[2] + r[6]);
        k[1] = std::copysign(k[1], r[5] + r[7]);
    }
    // The symmetric part fixes the axis up to sign; the (small) skew part fixes the sign,
    // which matters unless theta is exactly pi.
    const double sign = k[0] * skew[0] + k[1] * skew[1] + k[2] * skew[2] < 0 ? -1.0 : 1.0;
    const double n = norm(k) * sign;
    return {k[0] / n * theta, k[1] / n * theta, k[2] / n * theta};
}

// Angle (radians) of the rotation taking a to b.
inline double rotationAngleBetween(const Mat3& a, const Mat3& b) {
    return norm(vectorFromRotation(multiply(b, transpose(a))));
}

}  // namespace st
