#pragma once

// Stereo rectification of sparse points: the rotations and projections that make
// epipolar lines horizontal (OpenCV's stereoRectify convention), and the mapping of raw
// centroids into the rectified images.

#include <array>

#include "core/camera_model.h"
#include "stereo/geometry.h"
#include "stereo/undistort.h"

namespace st {

// What cv::stereoRectify returns: X_rect_left = R1 * X_left, X_rect_right = R2 * X_right,
// P1/P2 project rectified points to rectified pixels, Q maps (x, y, disparity, 1) to 3-D.
struct Rectification {
    Mat3 R1 = kIdentity3;
    Mat3 R2 = kIdentity3;
    std::array<double, 12> P1{};  // 3x4 row-major
    std::array<double, 12> P2{};
    std::array<double, 16> Q{};   // 4x4 row-major
};

// Bouguet's rectification exactly as cv::stereoRectify(..., flags = CALIB_ZERO_DISPARITY,
// alpha = -1) computes it, so that a calibration file holding only K, D, R, T can be used
// on a board without OpenCV. (alpha >= 0 crops or pads the rectified image; for sparse
// points that choice does not matter and is not reproduced.)
Rectification computeRectification(const StereoRig& rig);

// Q as stereoRectify derives it from P1 and P2 (horizontal rigs).
std::array<double, 16> disparityToDepthMatrix(const std::array<double, 12>& P1,
                                              const std::array<double, 12>& P2);

// The numbers the rectified triangulation needs. Horizontal rigs only: P2's baseline
// term is in its first row.
struct RectifiedGeometry {
    double fx = 0, fy = 0;     // rectified focal lengths (px)
    double cxLeft = 0, cxRight = 0, cy = 0;
    double baseline = 0;       // metres, > 0 when the right camera is to the right
    Mat3 R1 = kIdentity3;      // left camera → rectified left frame
};

// Throws std::invalid_argument for a vertical rig or a malformed P2.
RectifiedGeometry rectifiedGeometry(const Rectification& rect);

enum class UndistortMethod {
    kOpenCv,  // cv::undistortPoints' 5 fixed iterations (bit-compatible with OpenCV 4.6)
    kExact,   // iterated to convergence (use this: accurate at the image corners too)
};

// Raw (distorted) camera pixels → rectified pixels for one rig.
class SparseRectifier {
public:
    SparseRectifier(const StereoRig& rig, const Rectification& rect,
                    UndistortMethod method = UndistortMethod::kExact);

    // camera 0 = left, 1 = right. Returns false where the lens model cannot be inverted
    // (far outside the calibrated field). `jacobian` (optional) receives
    // d(rectified)/d(raw pixel), row-major 2x2, for uncertainty propagation.
    bool rectify(int camera, Point2 raw, Point2& rectified,
                 std::array<double, 4>* jacobian = nullptr) const;

    // Rectified pixel → raw pixel (re-distorts): the inverse of rectify().
    Point2 unrectify(int camera, Point2 rectified) const;

    const RectifiedGeometry& geometry() const { return geometry_; }
    const StereoRig& rig() const { return rig_; }
    const Rectification& rectification() const { return rect_; }

private:
    StereoRig rig_;
    Rectification rect_;
    RectifiedGeometry geometry_;
    PointTransform transform_[2];
    UndistortMethod method_;
};

}  // namespace st
