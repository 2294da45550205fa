#pragma once

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/rect.h"

namespace st::servo {

// Corner detection restricted to one blob (paper 2, section V.A: "only applied ... on
// the largest area of the segmented color on the end effector"): Harris and
// Shi-Tomasi responses computed inside a region of interest only, and Shi-Tomasi's
// "good features to track" selection restricted to a mask.
//
// Semantics match OpenCV's cv::cornerHarris / cv::cornerMinEigenVal /
// cv::goodFeaturesToTrack on the whole image (3x3 Sobel, unnormalised box window,
// BORDER_REFLECT_101 at the image edge, the same scaling), evaluated only where asked:
// pixels outside the ROI are read where the image has them, exactly as OpenCV does for
// the full frame. Gradients and window sums are exact integers (OpenCV accumulates in
// float); only the final response is floating point.
//
// Luminance is read from GREY, YUYV, UYVY and NV12 (Y plane) images in place.

enum class CornerMeasure : uint8_t {
    kHarris,    // det(M) - k trace(M)^2
    kMinEigen,  // smaller eigenvalue of M (Shi-Tomasi)
};

struct GoodFeaturesParams {
    int maxCorners = 50;        // <= 0: no limit
    double qualityLevel = 0.01; // fraction of the strongest response in the mask
    double minDistance = 5;     // pixels between accepted corners
    CornerMeasure measure = CornerMeasure::kMinEigen;
    double harrisK = 0.04;
};

struct Corner {
    float x = 0, y = 0;   // pixel coordinates in the image
    float response = 0;
};

class CornerDetector {
public:
    // Work buffers for ROIs up to maxRoiWidth x maxRoiHeight, allocated once here.
    // blockSize: odd window size, 3..7.
    CornerDetector(int maxRoiWidth, int maxRoiHeight, int blockSize = 3);

    int blockSize() const { return blockSize_; }

    // Response at every pixel of `roi` (clipped to the image) into `out`, row-major
    // with `outStride` floats per row. Returns 0, -EINVAL for an unsupported format or
    // a ROI larger than configured.
    [[nodiscard]] int response(const ImageView& image, const Rect& roi, CornerMeasure measure,
                               double harrisK, float* out, int outStride);

    // Shi-Tomasi / Harris corner selection inside `roi` where `mask` (full-image plane,
    // or empty for none) is non-zero. Corners are written strongest first into
    // `corners` (capacity `maxOut`); returns their count or a negative errno.
    [[nodiscard]] int goodFeatures(const ImageView& image, const PlaneView& mask, const Rect& roi,
                                   const GoodFeaturesParams& params, Corner* corners, int maxOut);

private:
    struct Candidate {
        float value;
        int index;  // raster index in the image, for OpenCV's tie order
    };
    int computeSums(const ImageView& image, const Rect& area);

    int maxW_, maxH_, blockSize_;
    // Per-pixel window sums of Ix^2, Ix*Iy, Iy^2 over the last computed area.
    std::vector<int32_t> sxx_, sxy_, syy_;
    // Gradient products for the area plus the window border, and one row of column sums.
    std::vector<int32_t> pxx_, pxy_, pyy_, colXX_, colXY_, colYY_;
    std::vector<int32_t> colIndex_;  // reflected image columns for the gradient area (x-1, x, x+1)
    std::vector<float> response_;
    std::vector<Candidate> candidates_;
    Rect area_{};
};

}  // namespace st::servo
