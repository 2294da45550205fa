#pragma once

#include <cstdint>
#include <vector>

#include "core/camera_model.h"

namespace st::render {

// Inverse of a camera's projection, tabulated once: for every pixel corner the
// undistorted normalised ray (x, y, 1) whose distorted projection lands exactly there.
// OpenCV has no closed-form inverse of its distortion model either (undistortPoints
// iterates); here every entry is solved by Newton iteration to 1e-12 and then checked
// by the forward model, so the renderer's images agree with cv::projectPoints.
//
// Pixel convention is OpenCV's: pixel (i, j) is centred on (u, v) = (i, j), so the
// corner grid runs from -0.5 to width - 0.5. Rays at any sub-pixel position come from
// bilinear interpolation of the corner grid (error < 1e-4 px for real lenses).
class RayTable {
public:
    RayTable() = default;
    explicit RayTable(const CameraIntrinsics& camera);

    // Normalised undistorted coordinates of the ray through pixel position (u, v).
    // Returns false outside the image or where the lens model could not be inverted
    // (beyond the fold of a strongly distorting model): nothing is rendered there.
    bool ray(double u, double v, double& x, double& y) const;

    // Largest forward-projection error of any table entry, in pixels (the check the
    // constructor runs), and how many corners had no valid inverse.
    double maxReprojectionErrorPx() const { return maxErrorPx_; }
    int invalidCorners() const { return invalidCorners_; }
    // Largest normalised radius sqrt(x^2+y^2) of any valid ray: points projecting beyond
    // it cannot appear in the image (used to clip bounding boxes conservatively).
    double maxNormalisedRadius() const { return maxRadius_; }

    const CameraIntrinsics& camera() const { return camera_; }

private:
    CameraIntrinsics camera_;
    int gridWidth_ = 0, gridHeight_ = 0;
    std::vector<float> xy_;        // interleaved x, y per corner
    std::vector<uint8_t> valid_;   // per corner
    double maxErrorPx_ = 0;
    int invalidCorners_ = 0;
    double maxRadius_ = 0;
};

// Solve distortNormalized(x, y) == (xd, yd) for (x, y). Returns false if Newton's method
// does not converge or lands where the model folds over (Jacobian not positive).
bool undistortNormalized(const CameraIntrinsics& camera, double xd, double yd, double& x,
                         double& y);

}  // namespace st::render
