#pragma once

// Stereo calibration by Zhang's method through OpenCV (paper 1, section 2): pattern
// views from both cameras → intrinsics, distortion, R, T → Bouguet rectification, with
// per-view errors, automatic rejection of outlier views and the quality figures OpenCV's
// stereo_calib sample prints. Used by `stereotrack calibrate` and st-calibrate.

#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "calib/calibration_pattern.h"
#include "calib/image_pairs.h"
#include "stereo/calibration_file.h"

namespace st {

enum class CameraModel {
    // OpenCV's stereo_calib sample: both cameras share one focal length, square pixels,
    // no tangential distortion, radial k1 k2 and the rational k6. Robust with few views.
    kOpenCvSample,
    // Each camera with its own fx, fy, cx, cy and k1 k2 p1 p2 (k3 with fitK3), calibrated
    // alone first, then everything refined jointly. The default: real rigs' lenses differ.
    kIndependent,
};

struct CalibrationProgress {
    std::string_view stage;  // "detect", "calibrate", "capture"
    size_t done = 0;
    size_t total = 0;
};

struct CalibrationSettings {
    PatternSpec pattern;
    CameraModel model = CameraModel::kIndependent;
    bool fitK3 = false;  // kIndependent: also fit k3 (wide lenses, views reaching the corners)
    // A view is rejected when its RMS (worse camera) exceeds both outlierFactor times the
    // median view RMS and outlierFloorPx; one view per round, never below minViews.
    bool rejectOutliers = true;
    double outlierFactor = 2.5;
    double outlierFloorPx = 0.5;
    int minViews = 6;
    double alpha = -1;  // cv::stereoRectify's alpha (-1: no scaling, as the sparse stage assumes)
    std::function<void(const CalibrationProgress&)> progress;
};

struct ViewReport {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    std::string label;
    bool foundLeft = false;
    bool foundRight = false;
    double rmsLeftPx = kNaN;   // in the final calibration, or when the view was rejected
    double rmsRightPx = kNaN;
    bool used = false;
    std::string note;  // why it is not used
};

struct CalibrationReport {
    StereoCalibration calibration;  // validated; rms and epipolarError filled in
    double stereoRmsPx = 0;         // what cv::stereoCalibrate returns
    double epipolarErrorPx = 0;     // mean, measured exactly as OpenCV's stereo_calib does
    double rectifiedRowRmsPx = 0;   // corners through the sparse rectifier: RMS of y_l - y_r
    double rectifiedRowMeanAbsPx = 0;
    std::vector<ViewReport> views;
    int usedViews = 0;
    int rejectedViews = 0;
    cv::Size imageSize;

    std::string summary() const;  // a human-readable table and the figures above
};

class StereoCalibrator {
public:
    explicit StereoCalibrator(CalibrationSettings settings);

    // Looks for the pattern in both 8-bit grey images (of one size); the view is kept
    // when both show it. Returns whether it was kept. Throws std::invalid_argument for
    // images of another size than the first view's.
    bool addView(const cv::Mat& left, const cv::Mat& right, std::string label);
    // Records a view that could not be used at all (e.g. an unreadable file).
    void addFailedView(std::string label, std::string reason);
    // Adds already detected points (e.g. from live capture, which detects as it goes).
    void addDetectedView(std::vector<cv::Point2f> left, std::vector<cv::Point2f> right,
                         cv::Size imageSize, std::string label);

    int usableViews() const { return int(points_[0].size()); }
    const CalibrationSettings& settings() const { return settings_; }

    // Throws std::runtime_error when fewer than minViews views are usable or the result
    // fails validation.
    CalibrationReport calibrate() const;

private:
    CalibrationSettings settings_;
    cv::Size imageSize_;
    std::vector<std::vector<cv::Point2f>> points_[2];
    std::vector<int> viewIndex_;  // into views_, per usable view
    std::vector<ViewReport> views_;
};

// Reads every pair (missing or unreadable images are reported, not fatal) and calibrates.
CalibrationReport calibrateImagePairs(const std::vector<ImagePair>& pairs, const CalibrationSettings& settings);

}  // namespace st
