#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/image.h"
#include "servo/homography.h"
#include "vision/blob.h"
#include "vision/class_mask.h"

namespace st::servo {

// Shape of one blob for pick-and-place by colour and shape (paper 2: "shape analysis
// based on Principal Component Analysis"). PCA of the second moments gives the
// orientation and elongation; the minimum-area rectangle of the blob (rotating
// calipers over its convex hull) gives the fill ratio that separates round, square
// and triangular parts - which PCA alone cannot: a square, a disc and an equilateral
// triangle all have isotropic second moments.
struct ShapeDescriptor {
    double area = 0;          // pixels
    Point2 centroid;          // pixel coordinates
    double orientationRad = 0;  // major axis angle in the image (x right, y down), (-pi/2, pi/2]
    double majorSigma = 0, minorSigma = 0;  // square roots of the covariance eigenvalues, px
    double elongation = 1;    // majorSigma / minorSigma (>= 1)
    // Minimum-area rectangle of the pixel centres (OpenCV's cv::minAreaRect convention),
    // width >= height, angle of the width side.
    Point2 rectCentre;
    double rectWidth = 0, rectHeight = 0, rectAngleRad = 0;
    double rectFill = 0;      // area / ((width + 1) * (height + 1)): pixel footprint
    double hullArea = 0;      // of the pixel centres
    double solidity = 0;      // area / (hull area of the pixel footprint), ~1 when convex
    // Direction across the part's narrow side, where a parallel gripper closes (image).
    double graspAngleRad = 0;
};

enum class ShapeClass : uint8_t { kUnknown, kCircle, kEllipse, kSquare, kRectangle, kTriangle };
inline constexpr int kShapeClassCount = 6;
std::string_view shapeName(ShapeClass c);

struct ShapeThresholds {
    double minArea = 60;          // smaller blobs are not classified
    double minSolidity = 0.88;    // below: concave or merged blobs -> unknown
    double boxFillMin = 0.86;     // rectangles fill their box (1.0)...
    double roundFillMin = 0.70;   // ...discs and ellipses ~pi/4...
    double triangleFillMax = 0.64;  // ...triangles ~1/2
    double triangleFillMin = 0.40;
    double squareAspectMax = 1.25;  // box aspect below which a rectangle is a square
    double circleElongationMax = 1.15;
};

ShapeClass classifyShape(const ShapeDescriptor& d, const ShapeThresholds& t = {});

// Work buffers for blobs up to maxHeight rows tall, allocated once.
class ShapeAnalyzer {
public:
    explicit ShapeAnalyzer(int maxHeight);

    // The blob: pixels of `mask` inside `bbox` whose value has a bit of `match` set
    // (a label plane, or a class mask with one bit per colour). One pass computes the
    // moments and the row extremes; false for an empty blob or a bbox taller than
    // configured.
    bool describe(const PlaneView& mask, const Rect& bbox, uint8_t match, ShapeDescriptor& out);
    // A vision blob in the segmenter's bit-packed mask of the window at
    // (windowX, windowY) (Segmenter::mask(), lastWindow()); results in frame
    // coordinates. Other blobs of the same class inside the bbox count too: use the
    // tracker's search window, or the largest-only filter, to keep them out.
    bool describe(const ClassMask& mask, int cls, const Blob& blob, int windowX, int windowY,
                  ShapeDescriptor& out);

private:
    template <typename IsSet>
    bool describeImpl(const Rect& bbox, IsSet isSet, ShapeDescriptor& out);

    std::vector<Point2> extremes_, hull_;
};

}  // namespace st::servo
