#pragma once

// Calibration targets and their detection (OpenCV): chessboards, symmetric and
// asymmetric circle grids.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace st {

enum class PatternKind { kChessboard, kCircles, kAsymmetricCircles };

// "chessboard", "circles", "acircles".
std::optional<PatternKind> parsePatternKind(std::string_view text);
std::string_view name(PatternKind kind);

struct PatternSpec {
    PatternKind kind = PatternKind::kChessboard;
    int columns = 9;       // inner corners (chessboard) or circles per row
    int rows = 6;          // inner corner rows or circle rows
    double spacingM = 1.0; // square size, or circle spacing (asymmetric: between neighbours
                           // of one row's half-offset columns, as OpenCV's sample), metres
};

// The board's points in its own plane (z = 0), in detection order, in metres.
std::vector<cv::Point3f> patternObjectPoints(const PatternSpec& spec);

// Finds the pattern in an 8-bit grey image. Chessboards as OpenCV's stereo_calib sample
// does it: adaptive threshold + normalisation, retried at 2x scale, then cornerSubPix
// (11x11 window, 30 iterations, 0.01 px). Circle grids: findCirclesGrid's blob centres.
bool detectPattern(const cv::Mat& grey, const PatternSpec& spec, std::vector<cv::Point2f>& points);

}  // namespace st
