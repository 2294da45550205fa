#include "calib/stereo_calibrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <stdexcept>

#include "stereo/rectification.h"

namespace st {
namespace {

struct Solution {
    cv::Mat K[2], D[2], R, T, E, F, perView;
    double rms = 0;
};

// One calibration over the chosen views, with the flags of the chosen model.
Solution solve(const CalibrationSettings& s, cv::Size size, const std::vector<std::vector<cv::Point2f>> (&points)[2],
               const std::vector<int>& chosen) {
    const std::vector<cv::Point3f> board = patternObjectPoints(s.pattern);
    std::vector<std::vector<cv::Point3f>> object(chosen.size(), board);
    std::vector<std::vector<cv::Point2f>> image[2];
    for (int k = 0; k < 2; ++k)
        for (int i : chosen) image[k].push_back(points[k][size_t(i)]);
    Solution out;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-5);
    int flags = 0;
    if (s.model == CameraModel::kOpenCvSample) {
        // Exactly the sample's initialisation and flags, so that results are comparable.
        for (int k = 0; k < 2; ++k) out.K[k] = cv::initCameraMatrix2D(object, image[k], size, 0);
        flags = cv::CALIB_FIX_ASPECT_RATIO + cv::CALIB_ZERO_TANGENT_DIST + cv::CALIB_USE_INTRINSIC_GUESS +
                cv::CALIB_SAME_FOCAL_LENGTH + cv::CALIB_RATIONAL_MODEL + cv::CALIB_FIX_K3 + cv::CALIB_FIX_K4 +
                cv::CALIB_FIX_K5;
    } else {
        // k3 stays 0 unless asked for: fitted from views that miss the image corners it
        // bends the model into a fold there (the validation refuses such a result).
        const int fixK3 = s.fitK3 ? 0 : cv::CALIB_FIX_K3;
        for (int k = 0; k < 2; ++k) {
            std::vector<cv::Mat> rvecs, tvecs;
            cv::calibrateCamera(object, image[k], size, out.K[k], out.D[k], rvecs, tvecs, fixK3, criteria);
        }
        flags = cv::CALIB_USE_INTRINSIC_GUESS | fixK3;
    }
    out.rms = cv::stereoCalibrate(object, image[0], image[1], out.K[0], out.D[0], out.K[1], out.D[1], size, out.R,
                                  out.T, out.E, out.F, out.perView, flags, criteria);
    return out;
}

CameraIntrinsics toIntrinsics(const cv::Mat& K, const cv::Mat& D, cv::Size size) {
    CameraIntrinsics c;
    c.fx = K.at<double>(0, 0);
    c.fy = K.at<double>(1, 1);
    c.cx = K.at<double>(0, 2);
    c.cy = K.at<double>(1, 2);
    c.width = size.width;
    c.height = size.height;
    const cv::Mat d = D.reshape(1, 1);
    for (int i = 0; i < int(d.total()); ++i) {
        const double v = d.at<double>(0, i);
        if (i < 8)
            c.dist[size_t(i)] = v;
        else if (v != 0)
            throw std::runtime_error("calibration produced thin-prism/tilt coefficients, which the stereo stage "
                                     "does not model");
    }
    return c;
}

// The quality check of OpenCV's stereo_calib sample: distances of each undistorted point
// to the epipolar line of its partner (through F), both ways, averaged over points.
double sampleEpipolarError(const Solution& sol, const std::vector<std::vector<cv::Point2f>> (&points)[2],
                           const std::vector<int>& chosen) {
    double err = 0;
    size_t n = 0;
    for (int i : chosen) {
        std::vector<cv::Point2f> undist[2];
        std::vector<cv::Vec3f> lines[2];
        for (int k = 0; k < 2; ++k) {
            cv::undistortPoints(points[k][size_t(i)], undist[k], sol.K[k], sol.D[k], cv::Mat(), sol.K[k]);
            cv::computeCorrespondEpilines(undist[k], k + 1, sol.F, lines[k]);
        }
        for (size_t j = 0; j < undist[0].size(); ++j) {
            err += std::fabs(undist[0][j].x * lines[1][j][0] + undist[0][j].y * lines[1][j][1] + lines[1][j][2]) +
                   std::fabs(undist[1][j].x * lines[0][j][0] + undist[1][j].y * lines[0][j][1] + lines[0][j][2]);
        }
        n += undist[0].size();
    }
    return err / double(n);
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

StereoCalibrator::StereoCalibrator(CalibrationSettings settings) : settings_(std::move(settings)) {
    const PatternSpec& p = settings_.pattern;
    if (p.columns < 2 || p.rows < 2 || !(p.spacingM > 0))
        throw std::invalid_argument("calibration pattern needs at least 2x2 points and a positive spacing");
    if (settings_.minViews < 2) throw std::invalid_argument("minViews must be at least 2");
}

void StereoCalibrator::addFailedView(std::string label, std::string reason) {
    ViewReport v;
    v.label = std::move(label);
    v.note = std::move(reason);
    views_.push_back(std::move(v));
}

void StereoCalibrator::addDetectedView(std::vector<cv::Point2f> left, std::vector<cv::Point2f> right,
                                       cv::Size imageSize, std::string label) {
    if (imageSize_ == cv::Size()) imageSize_ = imageSize;
    if (imageSize != imageSize_)
        throw std::invalid_argument(label + ": image size differs from the first view's");
    ViewReport v;
    v.label = std::move(label);
    v.foundLeft = v.foundRight = true;
    viewIndex_.push_back(int(views_.size()));
    views_.push_back(std::move(v));
    points_[0].push_back(std::move(left));
    points_[1].push_back(std::move(right));
}

bool StereoCalibrator::addView(const cv::Mat& left, const cv::Mat& right, std::string label) {
    if (left.size() != right.size())
        throw std::invalid_argument(label + ": left and right images differ in size");
    if (imageSize_ != cv::Size() && left.size() != imageSize_)
        throw std::invalid_argument(label + ": image size differs from the first view's");
    std::vector<cv::Point2f> pts[2];
    const bool found[2] = {detectPattern(left, settings_.pattern, pts[0]),
                           found[0] && detectPattern(right, settings_.pattern, pts[1])};
    if (found[0] && found[1]) {
        addDetectedView(std::move(pts[0]), std::move(pts[1]), left.size(), std::move(label));
        return true;
    }
    ViewReport v;
    v.label = std::move(label);
    v.foundLeft = found[0];
    v.foundRight = found[1];
    v.note = !found[0] ? "pattern not found in the left image" : "pattern not found in the right image";
    views_.push_back(std::move(v));
    return false;
}

CalibrationReport StereoCalibrator::calibrate() const {
    if (usableViews() < settings_.minViews)
        throw std::runtime_error("only " + std::to_string(usableViews()) + " views show the pattern in both cameras; " +
                                 std::to_string(settings_.minViews) + " are needed");
    CalibrationReport report;
    report.views = views_;
    report.imageSize = imageSize_;
    std::vector<int> chosen(static_cast<size_t>(usableViews()));
    for (int i = 0; i < usableViews(); ++i) chosen[size_t(i)] = i;
    const size_t maxRounds = size_t(usableViews() - settings_.minViews + 1);
    Solution sol;
    for (size_t round = 1;; ++round) {
        if (settings_.progress) settings_.progress({"calibrate", round, maxRounds});
        sol = solve(settings_, imageSize_, points_, chosen);
        for (size_t c = 0; c < chosen.size(); ++c) {
            ViewReport& v = report.views[size_t(viewIndex_[size_t(chosen[c])])];
            v.rmsLeftPx = sol.perView.at<double>(int(c), 0);
            v.rmsRightPx = sol.perView.at<double>(int(c), 1);
        }
        if (!settings_.rejectOutliers || int(chosen.size()) <= settings_.minViews) break;
        std::vector<double> worst(chosen.size());
        for (size_t c = 0; c < chosen.size(); ++c)
            worst[c] = std::max(sol.perView.at<double>(int(c), 0), sol.perView.at<double>(int(c), 1));
        std::vector<double> sorted = worst;
        std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(sorted.size() / 2), sorted.end());
        const double median = sorted[sorted.size() / 2];
        const size_t w = size_t(std::max_element(worst.begin(), worst.end()) - worst.begin());
        const double limit = std::max(settings_.outlierFactor * median, settings_.outlierFloorPx);
        if (worst[w] <= limit) break;
        ViewReport& v = report.views[size_t(viewIndex_[size_t(chosen[w])])];
        v.note = "rejected in round " + std::to_string(round) + ": RMS " + fmt("%.2f", worst[w]) + " px > " +
                 fmt("%.2f", limit) + " px (" + fmt("%.1f", settings_.outlierFactor) + " x median " +
                 fmt("%.2f", median) + " px)";
        chosen.erase(chosen.begin() + ptrdiff_t(w));
        ++report.rejectedViews;
    }
    for (int i : chosen) report.views[size_t(viewIndex_[size_t(i)])].used = true;
    report.usedViews = int(chosen.size());
    report.stereoRmsPx = sol.rms;
    report.epipolarErrorPx = sampleEpipolarError(sol, points_, chosen);

    StereoCalibration& c = report.calibration;
    c.rig.left = toIntrinsics(sol.K[0], sol.D[0], imageSize_);
    c.rig.right = toIntrinsics(sol.K[1], sol.D[1], imageSize_);
    for (int i = 0; i < 9; ++i) c.rig.leftToRight.R[size_t(i)] = sol.R.at<double>(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) c.rig.leftToRight.T[size_t(i)] = sol.T.at<double>(i);
    cv::Mat R1, R2, P1, P2, Q;
    cv::stereoRectify(sol.K[0], sol.D[0], sol.K[1], sol.D[1], imageSize_, sol.R, sol.T, R1, R2, P1, P2, Q,
                      cv::CALIB_ZERO_DISPARITY, settings_.alpha);
    Rectification rect;
    for (int i = 0; i < 9; ++i) {
        rect.R1[size_t(i)] = R1.at<double>(i / 3, i % 3);
        rect.R2[size_t(i)] = R2.at<double>(i / 3, i % 3);
    }
    for (int i = 0; i < 12; ++i) {
        rect.P1[size_t(i)] = P1.at<double>(i / 4, i % 4);
        rect.P2[size_t(i)] = P2.at<double>(i / 4, i % 4);
    }
    for (int i = 0; i < 16; ++i) rect.Q[size_t(i)] = Q.at<double>(i / 4, i % 4);
    c.rectification = rect;
    c.rms = report.stereoRmsPx;
    c.epipolarError = report.epipolarErrorPx;
    c.source = "calibration of " + std::to_string(report.usedViews) + " views";
    try {
        validateStereoCalibration(c, "calibration result");
    } catch (const FileFormatError& e) {
        throw std::runtime_error(std::string("the calibration is not usable: ") + e.what() +
                                 " (more varied views, or check the pattern size)");
    }

    // The same corners through the board's own sparse rectifier: rows must agree.
    const SparseRectifier rectifier(c.rig, rect);
    double sq = 0, abs = 0;
    size_t n = 0;
    for (int i : chosen)
        for (size_t j = 0; j < points_[0][size_t(i)].size(); ++j) {
            Point2 l, r;
            const cv::Point2f pl = points_[0][size_t(i)][j], pr = points_[1][size_t(i)][j];
            if (!rectifier.rectify(0, {pl.x, pl.y}, l) || !rectifier.rectify(1, {pr.x, pr.y}, r)) continue;
            sq += (l.y - r.y) * (l.y - r.y);
            abs += std::fabs(l.y - r.y);
            ++n;
        }
    report.rectifiedRowRmsPx = std::sqrt(sq / double(std::max<size_t>(n, 1)));
    report.rectifiedRowMeanAbsPx = abs / double(std::max<size_t>(n, 1));
    return report;
}

std::string CalibrationReport::summary() const {
    std::string s = "view                           left px  right px  status\n";
    for (const ViewReport& v : views) {
        char line[512];
        std::snprintf(line, sizeof line, "%-30s %7.3f  %8.3f  %s\n", v.label.c_str(), v.rmsLeftPx, v.rmsRightPx,
                      v.used ? "used" : v.note.c_str());
        s += line;
    }
    char tail[512];
    std::snprintf(tail, sizeof tail,
                  "%d views used, %d rejected as outliers, %zu without the pattern\n"
                  "stereo RMS reprojection error: %.4f px\n"
                  "mean epipolar error (as OpenCV's stereo_calib): %.4f px\n"
                  "rectified row difference: RMS %.4f px, mean |dy| %.4f px\n"
                  "baseline %.4f m, image %dx%d\n",
                  usedViews, rejectedViews, views.size() - size_t(usedViews) - size_t(rejectedViews), stereoRmsPx,
                  epipolarErrorPx, rectifiedRowRmsPx, rectifiedRowMeanAbsPx,
                  std::sqrt(calibration.rig.leftToRight.T[0] * calibration.rig.leftToRight.T[0] +
                            calibration.rig.leftToRight.T[1] * calibration.rig.leftToRight.T[1] +
                            calibration.rig.leftToRight.T[2] * calibration.rig.leftToRight.T[2]),
                  imageSize.width, imageSize.height);
    return s + tail;
}

CalibrationReport calibrateImagePairs(const std::vector<ImagePair>& pairs, const CalibrationSettings& settings) {
    StereoCalibrator calibrator(settings);
    for (size_t i = 0; i < pairs.size(); ++i) {
        const std::string label = std::filesystem::path(pairs[i].left).filename().string() + "+" +
                                  std::filesystem::path(pairs[i].right).filename().string();
        try {
            calibrator.addView(loadGreyImage(pairs[i].left), loadGreyImage(pairs[i].right), label);
        } catch (const std::exception& e) {
            calibrator.addFailedView(label, e.what());
        }
        if (settings.progress) settings.progress({"detect", i + 1, pairs.size()});
    }
    return calibrator.calibrate();
}

}  // namespace st
