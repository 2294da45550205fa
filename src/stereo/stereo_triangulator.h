#pragma once

// The stereo stage per frame pair: rectify the tracked centroids of both cameras, pair
// them by target identity, gate each pair on the epipolar constraint and a disparity
// range, triangulate, and express the result in metres with its covariance — in the
// left camera's optical frame (x right, y down, z forward) or a fixed robot base frame.

#include <cstdint>
#include <optional>
#include <span>

#include "core/camera_model.h"
#include "stereo/calibration_file.h"
#include "stereo/epipolar_health.h"
#include "stereo/rectification.h"

namespace st {

// One tracked target in one camera, as the tracker reports it.
struct TargetObservation {
    uint32_t id = 0;       // identity, the same for a target in both cameras
    Point2 pixel;          // raw centroid in the camera image (distorted), px
    double sigmaPx = 0.1;  // centroid standard deviation per axis, px
};

enum class MatchStatus : uint8_t {
    kOk = 0,
    kNoPartner,         // the identity is seen in one camera only
    kEpipolarGate,      // rectified rows differ by more than maxRowErrorPx
    kDisparityRange,    // depth outside [minDepthM, maxDepthM] (or behind the rig)
    kOutsideLensModel,  // a centroid where the distortion model cannot be inverted
    kDuplicateId,       // the identity appears twice in one camera: not used
};
const char* name(MatchStatus s);

enum class TriangulationMethod {
    kRectified,  // closed form on rectified points (paper 1 eq. 5), analytic covariance
    kLinear,     // OpenCV's DLT on undistorted points, numeric covariance
    kMidpoint,   // midpoint of the closest approach of the two rays, numeric covariance
};

struct StereoTarget {
    uint32_t id = 0;
    MatchStatus status = MatchStatus::kNoPartner;
    Vec3 position{};     // metres (valid for kOk only)
    Mat3 covariance{};   // m^2
    double disparityPx = 0;
    double rowErrorPx = 0;           // rectified y_left - y_right
    Point2 rectifiedLeft, rectifiedRight;
    double rayGapM = 0;              // kMidpoint: distance between the rays
};

struct StereoOptions {
    double maxRowErrorPx = 2.0;
    double minDepthM = 0.2;
    double maxDepthM = 20.0;
    TriangulationMethod method = TriangulationMethod::kRectified;
    UndistortMethod undistort = UndistortMethod::kExact;
    // p_base = R * p_camera + T, applied to positions and covariances when set.
    std::optional<RigidTransform> baseFromCamera;
    size_t healthWindow = 512;
    double driftThresholdPx = 0.5;
};

struct StereoCounters {
    uint64_t framePairs = 0;
    uint64_t triangulated = 0;
    uint64_t noPartner = 0;
    uint64_t epipolarRejected = 0;
    uint64_t disparityRejected = 0;
    uint64_t lensRejected = 0;
    uint64_t duplicateIds = 0;
    uint64_t truncated = 0;  // results that did not fit into the output span
};

class StereoTriangulator {
public:
    // Throws FileFormatError / std::invalid_argument for an unusable calibration or options.
    StereoTriangulator(const StereoCalibration& calibration, const StereoOptions& options = {});

    // Writes one StereoTarget per identity seen in either camera (left ones in order,
    // then those only the right camera sees) and returns how many it wrote, at most
    // out.size(). Allocates nothing.
    size_t process(std::span<const TargetObservation> left, std::span<const TargetObservation> right,
                   std::span<StereoTarget> out);

    const EpipolarHealth& health() const { return health_; }
    const StereoCounters& counters() const { return counters_; }
    const SparseRectifier& rectifier() const { return rectifier_; }
    const StereoOptions& options() const { return options_; }

    // Disparity (px) a point at depth z (m) has in the rectified pair.
    double disparityAtDepth(double z) const;

private:
    void triangulatePair(const TargetObservation& l, const TargetObservation& r, StereoTarget& t);
    void triangulateUnrectified(const TargetObservation& l, const TargetObservation& r,
                                StereoTarget& t) const;
    bool unrectifiedPoint(Point2 rawLeft, Point2 rawRight, Vec3& p, double* gap) const;

    StereoCalibration calibration_;
    StereoOptions options_;
    SparseRectifier rectifier_;
    EpipolarHealth health_;
    StereoCounters counters_;
};

}  // namespace st
