// PCA shape descriptors on real blobs (opencv-doc pca_test1.jpg, smarties.png) against
// OpenCV: cv::PCACompute on the blob's pixels, cv::minAreaRect, connected-component
// centroids. The blobs are cut out with OpenCV here; the product's blobs come from
// the vision stage.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "opencv_samples.h"
#include "servo/shape.h"

namespace st::servo {
namespace {

struct RealBlob {
    cv::Mat mask;  // 255 inside the blob, full image size
    cv::Rect bbox;
    cv::Point2d centroid;
};

std::vector<RealBlob> components(const cv::Mat& bw, int minArea, int maxArea) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(bw, labels, stats, centroids, 8, CV_32S);
    std::vector<RealBlob> out;
    for (int i = 1; i < n; ++i) {
        const int area = stats.at<int>(i, cv::CC_STAT_AREA);
        if (area < minArea || area > maxArea) continue;
        RealBlob b;
        b.mask = (labels == i);
        b.bbox = cv::Rect(stats.at<int>(i, 0), stats.at<int>(i, 1), stats.at<int>(i, 2), stats.at<int>(i, 3));
        b.centroid = {centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
        out.push_back(b);
    }
    return out;
}

ShapeDescriptor describeAndCompare(RealBlob& b) {
    ShapeAnalyzer analyzer(b.mask.rows);
    ShapeDescriptor d;
    EXPECT_TRUE(analyzer.describe(testing::planeView(b.mask), Rect{b.bbox.x, b.bbox.y, b.bbox.width, b.bbox.height},
                                  0xff, d));
    EXPECT_NEAR(d.centroid.x, b.centroid.x, 1e-9);
    EXPECT_NEAR(d.centroid.y, b.centroid.y, 1e-9);
    std::vector<cv::Point> pts;
    cv::findNonZero(b.mask, pts);
    EXPECT_EQ(d.area, double(pts.size()));
    cv::Mat data(int(pts.size()), 2, CV_64F);
    for (size_t i = 0; i < pts.size(); ++i) {
        data.at<double>(int(i), 0) = pts[i].x;
        data.at<double>(int(i), 1) = pts[i].y;
    }
    cv::Mat mean, vecs, vals;
    cv::PCACompute(data, mean, vecs, vals);
    const double refAngle = std::atan2(vecs.at<double>(0, 1), vecs.at<double>(0, 0));
    EXPECT_LT(std::abs(std::remainder(d.orientationRad - refAngle, M_PI)), 1e-6);
    EXPECT_NEAR(d.majorSigma * d.majorSigma, vals.at<double>(0), 1e-6 * vals.at<double>(0));
    EXPECT_NEAR(d.minorSigma * d.minorSigma, vals.at<double>(1), 1e-6 * vals.at<double>(0));
    const cv::RotatedRect rr = cv::minAreaRect(pts);
    const double w = std::max(rr.size.width, rr.size.height), h = std::min(rr.size.width, rr.size.height);
    EXPECT_NEAR(d.rectWidth, w, 1e-3 * w);  // OpenCV returns float
    EXPECT_NEAR(d.rectHeight, h, 1e-3 * w);
    EXPECT_NEAR(d.rectCentre.x, rr.center.x, 1e-2);
    EXPECT_NEAR(d.rectCentre.y, rr.center.y, 1e-2);
    if (w - h > 2) {  // the long side's direction is defined
        const double a = (rr.size.width >= rr.size.height ? rr.angle : rr.angle + 90) * M_PI / 180;
        EXPECT_LT(std::abs(std::remainder(d.rectAngleRad - a, M_PI)), 1e-4);
    }
    return d;
}

TEST(ShapeDifferential, PcaTestObjectsMatchOpenCv) {
    ST_LOAD_SAMPLE_OR_SKIP(grey, "pca_test1.jpg");
    cv::Mat bw;
    cv::threshold(grey, bw, 50, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
    auto blobs = components(bw, 1000, 100000);
    ASSERT_EQ(blobs.size(), 6u);  // the six elongated parts of OpenCV's PCA tutorial
    for (RealBlob& b : blobs) {
        SCOPED_TRACE(::testing::Message() << "blob at " << b.bbox.x << "," << b.bbox.y);
        const ShapeDescriptor d = describeAndCompare(b);
        EXPECT_GT(d.elongation, 2.5);
        const ShapeClass c = classifyShape(d);
        EXPECT_TRUE(c == ShapeClass::kRectangle || c == ShapeClass::kEllipse || c == ShapeClass::kUnknown)
            << shapeName(c);
    }
}

TEST(ShapeDifferential, SmartiesAreRound) {
    ST_LOAD_SAMPLE_OR_SKIP(bgr, "smarties.png", cv::IMREAD_COLOR);
    cv::Mat hsv, mask;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 91, 61), cv::Scalar(180, 255, 255), mask);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::Mat::ones(3, 3, CV_8U));
    auto blobs = components(mask, 1500, 3000);  // single sweets (touching pairs are larger)
    ASSERT_GE(blobs.size(), 10u);
    int round = 0;
    for (RealBlob& b : blobs) {
        SCOPED_TRACE(::testing::Message() << "blob at " << b.bbox.x << "," << b.bbox.y);
        const ShapeDescriptor d = describeAndCompare(b);
        const ShapeClass c = classifyShape(d);
        round += c == ShapeClass::kCircle || c == ShapeClass::kEllipse;
        EXPECT_NE(c, ShapeClass::kSquare);
        EXPECT_NE(c, ShapeClass::kTriangle);
    }
    EXPECT_GE(round, int(blobs.size()) - 1);
}

}  // namespace
}  // namespace st::servo
