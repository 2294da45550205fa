#pragma once

// Sparse undistortion of single points (blob centroids) with OpenCV's camera model
// (CameraIntrinsics). Nothing here touches images: the tracker's few centroids per frame
// are corrected instead of remapping whole frames.

#include <array>

#include "core/camera_model.h"
#include "stereo/geometry.h"

namespace st {

// OpenCV 4.6's default cv::undistortPoints does exactly this many fixed-point iterations.
inline constexpr int kOpenCvUndistortIterations = 5;

// Optional rectification applied after undistortion, as cv::undistortPoints(.., R, P):
// the normalised point is rotated by R and projected by the left 3x3 of P.
struct PointTransform {
    Mat3 R = kIdentity3;
    Mat3 P = kIdentity3;  // left 3x3 block of the new projection matrix
};

// Identical to cv::undistortPoints(src, dst, K, D, R, P, TermCriteria(COUNT, iterations))
// for one point (same iteration, same fallback when the rational model's divisor turns
// negative). Without `transform` the result is the normalised point (x/z, y/z).
// The fixed-point iteration does not converge far from the centre of strongly distorted
// lenses; undistortExact() does.
Point2 undistortOpenCv(const CameraIntrinsics& cam, Point2 pixel,
                       const PointTransform* transform = nullptr,
                       int iterations = kOpenCvUndistortIterations);

struct UndistortResult {
    Point2 normalized;                 // undistorted (x/z, y/z)
    std::array<double, 4> jacobian{};  // d(normalized)/d(pixel), row-major 2x2
    double residualPx = 0;             // |distort(normalized) - pixel| in pixels
    bool converged = false;
};

// Solves distort(x, y) = pixel by Newton's method (started from OpenCV's estimate) to
// machine precision; `converged` is false when no solution within 1e-6 px is found (the
// lens model folds over there). The Jacobian serves uncertainty propagation.
UndistortResult undistortExact(const CameraIntrinsics& cam, Point2 pixel);

// Normalised point through an optional rectification: (P * R * [x y 1]^T) dehomogenised,
// with its 2x2 Jacobian with respect to (x, y) when `jacobian` is given.
Point2 applyPointTransform(const PointTransform& t, Point2 normalized,
                           std::array<double, 4>* jacobian = nullptr);

// The 2x2 Jacobian of distortNormalized at (x, y), row-major.
std::array<double, 4> distortionJacobian(const CameraIntrinsics& cam, double x, double y);

}  // namespace st
