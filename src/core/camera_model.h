#pragma once

#include <array>

namespace st {

// Pinhole camera with OpenCV's distortion model (the same parameters and order as
// cv::calibrateCamera: k1 k2 p1 p2 k3 k4 k5 k6; missing ones are zero), so that the
// renderer, the calibration files and the stereo stage agree exactly with OpenCV.
struct CameraIntrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    std::array<double, 8> dist{};  // k1 k2 p1 p2 k3 k4 k5 k6
    int width = 0, height = 0;     // image size the parameters belong to

    // Normalised, undistorted image coordinates (X/Z, Y/Z) → distorted normalised.
    void distortNormalized(double x, double y, double& xd, double& yd) const {
        const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
        const double k4 = dist[5], k5 = dist[6], k6 = dist[7];
        const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
        const double radial = (1 + k1 * r2 + k2 * r4 + k3 * r6) / (1 + k4 * r2 + k5 * r4 + k6 * r6);
        xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
        yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    }

    // A point in this camera's optical frame (x right, y down, z forward, metres) → pixel.
    // Returns false for points not in front of the camera.
    bool project(const std::array<double, 3>& p, double& u, double& v) const {
        if (p[2] <= 0) return false;
        double xd, yd;
        distortNormalized(p[0] / p[2], p[1] / p[2], xd, yd);
        u = fx * xd + cx;
        v = fy * yd + cy;
        return true;
    }
};

// Rotation (row-major 3x3) and translation taking left-camera coordinates to the right
// camera's: X_right = R * X_left + T (OpenCV's stereoCalibrate convention), T in metres.
struct RigidTransform {
    std::array<double, 9> R{1, 0, 0, 0, 1, 0, 0, 0, 1};
    std::array<double, 3> T{};

    std::array<double, 3> apply(const std::array<double, 3>& p) const {
        return {R[0] * p[0] + R[1] * p[1] + R[2] * p[2] + T[0],
                R[3] * p[0] + R[4] * p[1] + R[5] * p[2] + T[1],
                R[6] * p[0] + R[7] * p[1] + R[8] * p[2] + T[2]};
    }
};

struct StereoRig {
    CameraIntrinsics left;
    CameraIntrinsics right;
    RigidTransform leftToRight;
};

}  // namespace st
