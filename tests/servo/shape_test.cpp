#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "servo/shape.h"
#include "vision/segmenter.h"

namespace st::servo {
namespace {

struct Drawn {
    ShapeClass truth;
    double angle;  // of the long axis (rectangles, ellipses)
    Rect bbox;
};

// Rasterise a filled shape by testing pixel centres (no OpenCV in unit tests).
Drawn draw(Plane& plane, ShapeClass c, double cx, double cy, double size, double aspect, double angle) {
    const PlaneView v = plane.view();
    for (int y = 0; y < v.height; ++y) std::fill(v.row(y), v.row(y) + v.width, 0);
    const double ca = std::cos(angle), sa = std::sin(angle);
    auto inside = [&](double x, double y) {
        const double u = (x - cx) * ca + (y - cy) * sa, w = -(x - cx) * sa + (y - cy) * ca;
        switch (c) {
            case ShapeClass::kCircle: return u * u + w * w <= size * size;
            case ShapeClass::kEllipse: return (u / size) * (u / size) + (w * aspect / size) * (w * aspect / size) <= 1;
            case ShapeClass::kSquare: return std::abs(u) <= size && std::abs(w) <= size;
            case ShapeClass::kRectangle: return std::abs(u) <= size && std::abs(w) <= size / aspect;
            case ShapeClass::kTriangle: {
                // Equilateral, circumradius `size`: inside all three edge half-planes.
                for (int k = 0; k < 3; ++k) {
                    const double a = 2 * M_PI * k / 3;
                    if (u * std::cos(a) + w * std::sin(a) > size / 2) return false;
                }
                return true;
            }
            default: return false;
        }
    };
    int x0 = v.width, y0 = v.height, x1 = -1, y1 = -1;
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x)
            if (inside(x, y)) {
                v.at(x, y) = 0x04;  // a class bit, as in the vision stage's masks
                x0 = std::min(x0, x);
                y0 = std::min(y0, y);
                x1 = std::max(x1, x);
                y1 = std::max(y1, y);
            }
    return {c, angle, Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1}};
}

double axisError(double a, double b) {  // between two axis directions (mod pi)
    return std::abs(std::remainder(a - b, M_PI));
}

TEST(Shape, SyntheticShapesAreClassifiedAndOriented) {
    std::mt19937 rng(51);
    std::uniform_real_distribution<double> uni(0, 1);
    Plane plane(160, 160);
    ShapeAnalyzer analyzer(160);
    int confusion[kShapeClassCount][kShapeClassCount] = {};
    double worstAxis = 0;
    const ShapeClass classes[] = {ShapeClass::kCircle, ShapeClass::kEllipse, ShapeClass::kSquare,
                                  ShapeClass::kRectangle, ShapeClass::kTriangle};
    for (int trial = 0; trial < 500; ++trial) {
        const ShapeClass c = classes[trial % 5];
        const double size = 12 + 38 * uni(rng);  // radius / half side / circumradius, px
        const double aspect = 1.6 + 1.4 * uni(rng);
        const double angle = (uni(rng) - 0.5) * M_PI;
        const Drawn dr = draw(plane, c, 80 + uni(rng) - 0.5, 80 + uni(rng) - 0.5, size, aspect, angle);
        ShapeDescriptor d;
        ASSERT_TRUE(analyzer.describe(plane.view(), dr.bbox, 0x04, d));
        const ShapeClass got = classifyShape(d);
        ++confusion[int(c)][int(got)];
        EXPECT_EQ(got, c) << shapeName(c) << " size " << size << " aspect " << aspect << " fill " << d.rectFill
                          << " elong " << d.elongation << " solidity " << d.solidity;
        if (c == ShapeClass::kRectangle || c == ShapeClass::kEllipse) {
            worstAxis = std::max(worstAxis, axisError(d.orientationRad, angle));
            // The gripper closes across the narrow side.
            EXPECT_LT(axisError(d.graspAngleRad, angle + M_PI / 2), 3 * M_PI / 180);
        }
    }
    EXPECT_LT(worstAxis, 2 * M_PI / 180);
    std::printf("orientation: worst %.2f deg\n", worstAxis * 180 / M_PI);
}

TEST(Shape, MomentsAndRectangleOfAnAxisAlignedBox) {
    Plane plane(64, 64);
    const PlaneView v = plane.view();
    for (int y = 10; y < 20; ++y)
        for (int x = 5; x < 45; ++x) v.at(x, y) = 1;
    v.at(50, 50) = 1;  // another blob outside the bbox is ignored
    ShapeAnalyzer analyzer(64);
    ShapeDescriptor d;
    ASSERT_TRUE(analyzer.describe(v, Rect{0, 0, 48, 30}, 0xff, d));
    EXPECT_EQ(d.area, 400);
    EXPECT_DOUBLE_EQ(d.centroid.x, 24.5);
    EXPECT_DOUBLE_EQ(d.centroid.y, 14.5);
    EXPECT_NEAR(d.orientationRad, 0, 1e-12);
    EXPECT_NEAR(d.majorSigma, std::sqrt((40.0 * 40 - 1) / 12), 1e-9);  // discrete uniform
    EXPECT_NEAR(d.minorSigma, std::sqrt((10.0 * 10 - 1) / 12), 1e-9);
    EXPECT_NEAR(d.rectWidth, 39, 1e-9);
    EXPECT_NEAR(d.rectHeight, 9, 1e-9);
    EXPECT_NEAR(d.rectFill, 1.0, 1e-12);
    EXPECT_EQ(classifyShape(d), ShapeClass::kRectangle);
    EXPECT_NEAR(axisError(d.graspAngleRad, M_PI / 2), 0, 1e-9);
    // Empty blob and an oversized bbox are refused.
    EXPECT_FALSE(analyzer.describe(v, Rect{50, 0, 10, 10}, 0xff, d));
    ShapeAnalyzer small(8);
    EXPECT_FALSE(small.describe(v, Rect{0, 0, 48, 30}, 0xff, d));
}

TEST(Shape, ConcaveOrMergedBlobsAreUnknown) {
    Plane plane(100, 100);
    const PlaneView v = plane.view();
    // Two discs touching: one blob, concave.
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 100; ++x)
            if (std::hypot(x - 30, y - 50) <= 18 || std::hypot(x - 64, y - 50) <= 18) v.at(x, y) = 1;
    ShapeAnalyzer analyzer(100);
    ShapeDescriptor d;
    ASSERT_TRUE(analyzer.describe(v, v.bounds(), 1, d));
    EXPECT_LT(d.solidity, 0.88);
    EXPECT_EQ(classifyShape(d), ShapeClass::kUnknown);
}

}  // namespace
}  // namespace st::servo

namespace st::servo {
namespace {

// The vision stage's segmenter finds the coloured parts; their shapes come from its
// bit-packed mask. The moments must agree with the vision blob's own.
TEST(Shape, ClassifiesBlobsFromTheVisionSegmenter) {
    const int w = 320, h = 200;
    Image img(w, h, PixelFormat::kRgb24);
    for (int y = 0; y < h; ++y) std::fill(img.mutableRow(y), img.mutableRow(y) + 3 * w, uint8_t(128));
    Plane scratch(w, h);
    struct Part {
        ShapeClass shape;
        double x, y, size, aspect, angle;
        Rgb colour;
    };
    const Part parts[] = {{ShapeClass::kCircle, 50, 50, 25, 1, 0, {220, 30, 40}},
                          {ShapeClass::kSquare, 150, 60, 22, 1, 0.4, {40, 70, 210}},
                          {ShapeClass::kRectangle, 250, 60, 35, 2.5, -0.7, {220, 30, 40}},
                          {ShapeClass::kTriangle, 80, 140, 30, 1, 0.2, {40, 70, 210}},
                          {ShapeClass::kEllipse, 220, 145, 40, 2, 1.0, {220, 30, 40}}};
    for (const Part& p : parts) {
        Plane one(w, h);
        draw(one, p.shape, p.x, p.y, p.size, p.aspect, p.angle);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if (one.view().at(x, y)) {
                    uint8_t* px = img.mutableRow(y) + 3 * x;
                    px[0] = p.colour.r, px[1] = p.colour.g, px[2] = p.colour.b;
                }
    }
    SegmenterConfig cfg;
    cfg.classes = {{HueWindow{245, 10, 100}, {50}}, {HueWindow{150, 180, 100}, {50}}};
    cfg.maxWidth = w;
    cfg.maxHeight = h;
    cfg.openKernel = 1;
    Segmenter seg(cfg);
    BlobList blobs(16);
    ASSERT_EQ(seg.process(img.view(), Rect{}, blobs), 0);
    ASSERT_EQ(blobs.size(), std::size(parts));
    ShapeAnalyzer analyzer(h);
    for (const Part& p : parts) {
        const Blob* match = nullptr;
        for (const Blob& b : blobs)
            if (std::hypot(b.cx - p.x, b.cy - p.y) < 5) match = &b;
        ASSERT_NE(match, nullptr) << shapeName(p.shape);
        ShapeDescriptor d;
        ASSERT_TRUE(analyzer.describe(seg.mask(), match->cls, *match, 0, 0, d));
        EXPECT_EQ(d.area, double(match->area));
        EXPECT_NEAR(d.centroid.x, match->cx, 1e-9);
        EXPECT_NEAR(d.centroid.y, match->cy, 1e-9);
        EXPECT_NEAR(d.majorSigma * d.majorSigma + d.minorSigma * d.minorSigma, match->mu20 + match->mu02, 1e-6);
        EXPECT_EQ(classifyShape(d), p.shape) << shapeName(p.shape);
    }
}

}  // namespace
}  // namespace st::servo
