#pragma once

// Triangulation of one left/right correspondence: the rectified closed form (paper 1,
// eq. 5, generalised to distinct principal points and fx != fy) with its first-order
// covariance, and two methods for unrectified rigs (OpenCV's linear DLT and the ray
// midpoint).

#include <array>

#include "core/camera_model.h"
#include "stereo/geometry.h"
#include "stereo/rectification.h"

namespace st {

struct Triangulated {
    Vec3 position{};     // metres, in the rectified left camera frame
    Mat3 covariance{};   // m^2, first-order propagation of the pixel covariances
    double disparityPx = 0;
    bool valid = false;  // false when the disparity is not positive (at or past infinity)
};

// d = (xl - cxL) - (xr - cxR);  Z = fx*B/d,  X = (xl - cxL)*B/d,  Y = (y - cy)*(fx/fy)*B/d
// with y the mean of the two rows (both measure it). covLeft/covRight are the rectified
// points' 2x2 covariances (px^2, row-major). sigma_Z = Z^2 * sigma_d / (fx * B).
Triangulated triangulateRectified(const RectifiedGeometry& g, Point2 left, Point2 right,
                                  const std::array<double, 4>& covLeft,
                                  const std::array<double, 4>& covRight);

// cv::triangulatePoints for one pair: the null vector of the 4x4 DLT system built from
// the 3x4 projections P1, P2 and the points they map to. Returns homogeneous
// (X, Y, Z, W) with unit norm and W >= 0.
std::array<double, 4> triangulateLinear(const std::array<double, 12>& P1,
                                        const std::array<double, 12>& P2, Point2 x1, Point2 x2);

struct MidpointResult {
    Vec3 position{};   // left camera frame, in the unit of leftToRight.T
    double gap = 0;    // closest distance between the two rays (same unit)
    bool valid = false;  // false for parallel rays or a point behind either camera
};

// The point halfway between the closest points of the two viewing rays; nLeft/nRight are
// undistorted normalised coordinates (x/z, y/z) in each camera.
MidpointResult triangulateMidpoint(const RigidTransform& leftToRight, Point2 nLeft, Point2 nRight);

}  // namespace st
