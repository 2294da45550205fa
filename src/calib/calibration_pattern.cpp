#include "calib/calibration_pattern.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace st {

std::optional<PatternKind> parsePatternKind(std::string_view text) {
    if (text == "chessboard") return PatternKind::kChessboard;
    if (text == "circles") return PatternKind::kCircles;
    if (text == "acircles") return PatternKind::kAsymmetricCircles;
    return std::nullopt;
}

std::string_view name(PatternKind kind) {
    switch (kind) {
        case PatternKind::kChessboard: return "chessboard";
        case PatternKind::kCircles: return "circles";
        case PatternKind::kAsymmetricCircles: return "acircles";
    }
    return "?";
}

std::vector<cv::Point3f> patternObjectPoints(const PatternSpec& spec) {
    std::vector<cv::Point3f> points;
    const float s = float(spec.spacingM);
    for (int j = 0; j < spec.rows; ++j)
        for (int i = 0; i < spec.columns; ++i) {
            if (spec.kind == PatternKind::kAsymmetricCircles)
                points.emplace_back(float((2 * i + j % 2) * s), float(j * s), 0.f);
            else
                points.emplace_back(float(i * s), float(j * s), 0.f);
        }
    return points;
}

bool detectPattern(const cv::Mat& grey, const PatternSpec& spec, std::vector<cv::Point2f>& points) {
    const cv::Size size(spec.columns, spec.rows);
    points.clear();
    if (spec.kind != PatternKind::kChessboard) {
        const int flags = spec.kind == PatternKind::kCircles ? cv::CALIB_CB_SYMMETRIC_GRID
                                                             : cv::CALIB_CB_ASYMMETRIC_GRID;
        return cv::findCirclesGrid(grey, size, points, flags);
    }
    constexpr int kMaxScale = 2;  // small boards are found at twice the resolution
    bool found = false;
    for (int scale = 1; scale <= kMaxScale && !found; ++scale) {
        cv::Mat scaled = grey;
        if (scale > 1) cv::resize(grey, scaled, cv::Size(), scale, scale, cv::INTER_LINEAR_EXACT);
        found = cv::findChessboardCorners(scaled, size, points,
                                          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
        if (found && scale > 1)
            for (cv::Point2f& p : points) p *= 1.0f / float(scale);
    }
    if (!found) return false;
    cv::cornerSubPix(grey, points, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
    return true;
}

}  // namespace st
