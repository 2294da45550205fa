#pragma once

#include "servo/corners.h"
#include "servo/plane_pose.h"

namespace st::servo {

// The gripper's pose from its coloured blob (paper 2, V-VI: corners "only on the
// largest area" -> homography between the camera and the end effector -> "a rotation
// of the gripper with respect to the camera"). The gripper carries a flat rectangular
// marker of the tracked colour, of known size; its four corners are found by
// Shi-Tomasi on the blob's binary mask, refined to sub-pixel, matched to the
// rectangle and turned into a pose. A rectangle is symmetric under a half turn, so
// the marker's x axis is chosen pointing right in the image (yaw modulo pi).
struct MarkerModel {
    double width = 0.06;   // metres, the long side
    double height = 0.04;
};

// Of `n` corner candidates, the four spanning the largest convex quadrilateral,
// ordered clockwise in the image (y down) starting at the corner that begins a long
// side pointing right. False when fewer than 4 or all (nearly) collinear.
bool quadFromCorners(const Corner* corners, int n, Point2 quad[4]);

// Sub-pixel corner position (as cv::cornerSubPix): the point where the image
// gradients in a (2*halfWindow+1)^2 window are all orthogonal to the lines from it.
Point2 refineCornerSubPix(const ImageView& image, Point2 corner, int halfWindow = 3,
                          int iterations = 20);

class GripperMarker {
public:
    GripperMarker(const MarkerModel& model, const CameraIntrinsics& K, int maxBlobWidth,
                  int maxBlobHeight);

    // `blobMask`: byte plane, non-zero on the gripper blob; `bbox` its bounding box.
    // Pixels must be undistorted (or the lens distortion negligible).
    bool estimate(const PlaneView& blobMask, const Rect& bbox, PlanePoseResult& pose,
                  Point2 quad[4]);

private:
    MarkerModel model_;
    CameraIntrinsics K_;
    CornerDetector detector_;
    HomographyEstimator homography_{4};
    Corner candidates_[16];
};

}  // namespace st::servo
