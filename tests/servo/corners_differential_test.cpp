// Harris / Shi-Tomasi on blob ROIs against OpenCV on the whole image, on real images.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "opencv_samples.h"
#include "servo/corners.h"

namespace st::servo {
namespace {

using testing::greyView;
using testing::planeView;

// OpenCV accumulates the window sums in float; ours are exact. The difference is
// bounded by float rounding of those sums: relative 1e-5 (Harris) / 1e-4 (eigenvalue) of the response's magnitude
// scale, trace(M)^2 for Harris and trace(M) for the eigenvalue (which cancels to near
// zero on edges, so its relative error is the larger).
class CornerResponse : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(CornerResponse, MatchesOpenCvOnRoisIncludingImageEdges) {
    const auto [measureIndex, block] = GetParam();
    const CornerMeasure measure = measureIndex == 0 ? CornerMeasure::kHarris : CornerMeasure::kMinEigen;
    const double tolerance = measure == CornerMeasure::kHarris ? 1e-5 : 1e-4;
    for (const char* name : {"left01.jpg", "pca_test1.jpg", "fruits.jpg"}) {
        ST_LOAD_SAMPLE_OR_SKIP(grey, name);
        SCOPED_TRACE(name);
        cv::Mat ref, eig;
        if (measure == CornerMeasure::kHarris)
            cv::cornerHarris(grey, ref, block, 3, 0.04);
        else
            cv::cornerMinEigenVal(grey, ref, block, 3);
        cv::cornerEigenValsAndVecs(grey, eig, block, 3);
        CornerDetector det(grey.cols, grey.rows, block);
        std::vector<float> out(size_t(grey.cols) * grey.rows);
        const Rect full = {0, 0, grey.cols, grey.rows};
        // Corners and edges of the image, an interior blob-sized ROI, and once the whole
        // frame (the others are blob-sized: that is the use, and it keeps ASan runs short).
        const bool wholeFrame = std::string(name) == "left01.jpg";
        for (const Rect& roi : {Rect{0, 0, 80, 60}, Rect{grey.cols - 97, grey.rows - 41, 97, 41},
                                Rect{200, 150, 123, 77}, wholeFrame ? full : Rect{0, grey.rows - 50, 64, 50}}) {
            SCOPED_TRACE(::testing::Message() << roi.x << "," << roi.y << " " << roi.width << "x" << roi.height);
            ASSERT_EQ(det.response(greyView(grey), roi, measure, 0.04, out.data(), roi.width), 0);
            double worst = 0;
            int bad = 0;
            for (int y = 0; y < roi.height; ++y)
                for (int x = 0; x < roi.width; ++x) {
                    const cv::Vec6f e = eig.at<cv::Vec6f>(roi.y + y, roi.x + x);
                    const double tr = std::abs(e[0]) + std::abs(e[1]);
                    const double mag = (measure == CornerMeasure::kHarris ? tr * tr : tr) + 1e-12;
                    const double diff = std::abs(out[size_t(y) * roi.width + x] -
                                                 ref.at<float>(roi.y + y, roi.x + x));
                    worst = std::max(worst, diff / mag);
                    bad += diff > tolerance * mag;
                }
            EXPECT_EQ(bad, 0) << "worst relative difference " << worst;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(HarrisAndShiTomasi, CornerResponse,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::Values(3, 5, 7)));

// goodFeaturesToTrack with a blob mask: the same corners, in the same order.
TEST(GoodFeatures, MatchOpenCvInsideABlobMask) {
    int total = 0;
    for (const char* name : {"left01.jpg", "pca_test1.jpg", "fruits.jpg"}) {
        ST_LOAD_SAMPLE_OR_SKIP(grey, name);
        SCOPED_TRACE(name);
        // A blob-shaped mask: an ellipse well inside the image and one touching the edge.
        for (int variant = 0; variant < 2; ++variant) {
            cv::Mat mask = cv::Mat::zeros(grey.size(), CV_8U);
            const cv::Point c = variant == 0 ? cv::Point(grey.cols / 2, grey.rows / 2) : cv::Point(30, 40);
            cv::ellipse(mask, c, cv::Size(150, 90), 30, 0, 360, cv::Scalar(255), cv::FILLED);
            const cv::Rect bb = cv::boundingRect(mask);
            for (const bool harris : {false, true}) {
                std::vector<cv::Point2f> ref;
                cv::goodFeaturesToTrack(grey, ref, 40, 0.01, 8, mask, 3, harris, 0.04);
                GoodFeaturesParams p;
                p.maxCorners = 40;
                p.qualityLevel = 0.01;
                p.minDistance = 8;
                p.measure = harris ? CornerMeasure::kHarris : CornerMeasure::kMinEigen;
                CornerDetector det(bb.width, bb.height, 3);
                Corner corners[64];
                const int n = det.goodFeatures(greyView(grey), planeView(mask),
                                               Rect{bb.x, bb.y, bb.width, bb.height}, p, corners, 64);
                ASSERT_EQ(n, int(ref.size())) << (harris ? "harris" : "shi-tomasi") << " variant " << variant;
                total += n;
                for (int i = 0; i < n; ++i) {
                    EXPECT_EQ(corners[i].x, ref[i].x) << i;
                    EXPECT_EQ(corners[i].y, ref[i].y) << i;
                }
            }
        }
    }
    EXPECT_GE(total, 150);  // the comparison covered real corners
}

TEST(CornerDetector, RejectsUnsupportedInput) {
    CornerDetector det(32, 32);
    uint8_t px[64 * 64 * 3] = {};
    ImageView rgb{px, 64, 64, 64 * 3, PixelFormat::kRgb24, nullptr, 0};
    float out[32 * 32];
    EXPECT_EQ(det.response(rgb, Rect{0, 0, 32, 32}, CornerMeasure::kHarris, 0.04, out, 32), -EINVAL);
    ImageView grey{px, 64, 64, 64, PixelFormat::kGrey, nullptr, 0};
    EXPECT_EQ(det.response(grey, Rect{0, 0, 33, 32}, CornerMeasure::kHarris, 0.04, out, 32), -EINVAL);
    EXPECT_EQ(det.response(grey, Rect{0, 0, 32, 32}, CornerMeasure::kHarris, 0.04, out, 32), 0);
}

}  // namespace
}  // namespace st::servo
