#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace st::servo {

using Mat3 = Eigen::Matrix3d;

struct Point2 {
    double x = 0, y = 0;
};

// The homography between two planes (paper 2, eq. 7: image plane <-> world/table
// plane): dst ~ H * src in homogeneous coordinates, H normalised to H(2,2) = 1.
//
// Estimation: Hartley-normalised DLT (both point sets moved to their centroid and
// scaled to mean distance sqrt(2)), then Levenberg-Marquardt on the transfer error
// |dst - H(src)|^2 - the error a robot cares about, where the DLT minimises an
// algebraic one. This is also what cv::findHomography does for method 0 (its tests
// are the oracle); RANSAC adds robustness to bad correspondences.
struct HomographyResult {
    Mat3 H = Mat3::Identity();
    int inliers = 0;
    double rmsError = 0;  // transfer error over the inliers, in dst units
    bool ok = false;
};

struct RansacParams {
    double threshold = 3.0;  // transfer error (dst units) below which a point is an inlier
    int maxIterations = 2000;
    double confidence = 0.995;
    uint32_t seed = 0x2545F491u;  // deterministic: the same input gives the same result
};

// Work buffers for up to maxPoints correspondences, allocated once here.
class HomographyEstimator {
public:
    explicit HomographyEstimator(int maxPoints);

    // All points: normalised DLT + refinement. n >= 4, not all collinear.
    HomographyResult fit(const Point2* src, const Point2* dst, int n);
    // RANSAC over minimal 4-point samples, then refit on the inliers. `inlierMask`
    // (n bytes, may be null) receives 1 for inliers.
    HomographyResult fitRansac(const Point2* src, const Point2* dst, int n, const RansacParams& p,
                               uint8_t* inlierMask);

private:
    std::vector<Point2> src_, dst_;
    std::vector<uint8_t> mask_, bestMask_;
};

// dst = H(src), false when the point maps to infinity.
bool applyHomography(const Mat3& H, const Point2& src, Point2& dst);

}  // namespace st::servo
