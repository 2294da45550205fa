#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/camera_model.h"
#include "servo/homography.h"

namespace st::servo {

using Vec3 = Eigen::Vector3d;

// Rigid pose of a plane's frame in the camera: X_camera = R * X_plane + t (metres).
// The plane is Z = 0 of its frame (the table, or the flat marker on the gripper).
struct PlanePose {
    Mat3 R = Mat3::Identity();
    Vec3 t = Vec3::Zero();
};

// Zhang's decomposition of a plane-to-image homography (pixels = H * [X Y 1]^T with
// X, Y in metres on the plane): [r1 r2 t] = K^-1 H / |K^-1 h1|, r3 = r1 x r2, the
// rotation orthonormalised by SVD, the sign chosen so that the plane is in front of
// the camera. Pixels must be undistorted (the stereo stage undistorts centroids and
// corners; CameraIntrinsics' distortion is ignored here). False for a degenerate H.
bool poseFromHomography(const Mat3& H, const CameraIntrinsics& K, PlanePose& pose);

// Gauss-Newton / Levenberg-Marquardt on the reprojection error over the 6 pose
// parameters (rotation increments on the left, translation): the geometric error the
// homography decomposition does not minimise. Returns the RMS error in pixels.
double refinePlanePose(const Point2* plane, const Point2* pixels, int n, const CameraIntrinsics& K,
                       PlanePose& pose, int iterations = 20);

struct PlanePoseResult {
    PlanePose pose;
    Mat3 H = Mat3::Identity();  // plane (metres) -> pixels
    double rmsPx = 0;
    bool ok = false;
};

// Correspondences plane point (metres) <-> undistorted pixel, n >= 4: homography,
// decomposition, refinement. (cv::solvePnP on the same points is the test oracle.)
PlanePoseResult estimatePlanePose(HomographyEstimator& estimator, const Point2* plane,
                                  const Point2* pixels, int n, const CameraIntrinsics& K);

// The table as seen by the calibrated camera: back-projects pixels onto the table or
// onto a plane parallel to it at a given height (a gripper marker's height).
class TablePlane {
public:
    TablePlane() = default;
    TablePlane(const PlanePose& cameraFromTable, const CameraIntrinsics& K);

    // Table coordinates (X, Y) of the pixel's ray hitting Z = height; false if the ray
    // is parallel to the plane or the point would be behind the camera.
    bool pixelToTable(const Point2& pixel, double height, Point2& table) const;
    bool tableToPixel(const Vec3& table, Point2& pixel) const;
    // Direction in the image at `pixel` (e.g. a blob's major axis) as a yaw angle on
    // the table plane at `height`, radians from the table's X axis.
    bool imageAxisToTableYaw(const Point2& pixel, double imageAngleRad, double height,
                             double& yaw) const;
    const PlanePose& pose() const { return pose_; }
    Vec3 cameraCentre() const { return -pose_.R.transpose() * pose_.t; }

private:
    PlanePose pose_;
    CameraIntrinsics K_{};
};

}  // namespace st::servo
