#include <gtest/gtest.h>

#include "test_images.h"
#include "vision/labeler.h"

namespace st {
namespace {

void expectMatches(const std::vector<test::NaiveComponent>& want, const BlobList& got, int dx, int dy) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < want.size(); ++i) {
        const Blob& b = got[i];
        const test::NaiveComponent& c = want[i];
        ASSERT_EQ(b.area, c.area) << i;
        ASSERT_EQ(b.bbox, (Rect{c.x0 + dx, c.y0 + dy, c.x1 - c.x0 + 1, c.y1 - c.y0 + 1})) << i;
        const double mx = c.sx / c.area, my = c.sy / c.area;
        ASSERT_NEAR(b.cx, mx + dx, 1e-9);
        ASSERT_NEAR(b.cy, my + dy, 1e-9);
        ASSERT_NEAR(b.mu20, c.sxx / c.area - mx * mx, 1e-6);
        ASSERT_NEAR(b.mu02, c.syy / c.area - my * my, 1e-6);
        ASSERT_NEAR(b.mu11, c.sxy / c.area - mx * my, 1e-6);
    }
}

TEST(Labeler, EqualsFloodFillForBothConnectivities) {
    const std::pair<int, int> sizes[] = {{1, 1}, {7, 1}, {1, 7}, {63, 17}, {64, 64}, {65, 30}, {257, 41}};
    for (auto [w, h] : sizes)
        for (double density : {0.05, 0.3, 0.5, 0.62, 0.9})
            for (bool eight : {false, true}) {
                const auto bytes = test::randomMask(w, h, density, 2, unsigned(w * 7 + h));
                const ClassMask mask = test::toClassMask(bytes, w, h, 2);
                Labeler labeler(w, h);
                for (int cls = 0; cls < 2; ++cls) {
                    BlobList out(size_t(w) * h);
                    labeler.label(mask, cls, eight ? Connectivity::k8 : Connectivity::k4, {}, out, 3, 5);
                    expectMatches(test::naiveLabel(bytes, w, h, cls, eight), out, 3, 5);
                }
                EXPECT_EQ(labeler.overflowedRuns(), 0u);
            }
}

TEST(Labeler, CheckerboardIsTheWorstCaseItIsSizedFor) {
    const int w = 33, h = 9;
    std::vector<uint8_t> bytes(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) bytes[size_t(y) * w + x] = (x + y) % 2 == 0;
    const ClassMask mask = test::toClassMask(bytes, w, h, 1);
    Labeler labeler(w, h);
    BlobList four(1000), eight(1000);
    labeler.label(mask, 0, Connectivity::k4, {}, four);
    labeler.label(mask, 0, Connectivity::k8, {}, eight);
    EXPECT_EQ(four.size(), size_t((w * h + 1) / 2));
    EXPECT_EQ(eight.size(), 1u);
    EXPECT_EQ(labeler.overflowedRuns(), 0u);
}

TEST(Labeler, UShapesMergeAndKeepTheirFirstPixelOrder) {
    // Two prongs joined at the bottom, then a spiral-like shape needing chained unions.
    const char* rows[] = {
        "#.#.#.#...##",
        "#.#.#.#...#.",
        "#######...##",
        "..........#.",
        ".#.........#",
    };
    const int w = 12, h = 5;
    std::vector<uint8_t> bytes(size_t(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) bytes[size_t(y) * w + x] = rows[y][x] == '#';
    const ClassMask mask = test::toClassMask(bytes, w, h, 1);
    Labeler labeler(w, h);
    for (bool eight : {false, true}) {
        BlobList out(10);
        labeler.label(mask, 0, eight ? Connectivity::k8 : Connectivity::k4, {}, out);
        expectMatches(test::naiveLabel(bytes, w, h, 0, eight), out, 0, 0);
    }
}

TEST(Labeler, FiltersByMinimumAreaAndLargest) {
    const auto bytes = test::randomMask(100, 50, 0.45, 1, 3);
    const ClassMask mask = test::toClassMask(bytes, 100, 50, 1);
    const auto all = test::naiveLabel(bytes, 100, 50, 0, true);
    Labeler labeler(100, 50);
    BlobList big(1000), largest(10);
    labeler.label(mask, 0, Connectivity::k8, BlobFilter{5, false}, big);
    size_t expect = 0;
    int64_t maxArea = 0;
    for (const auto& c : all) expect += c.area >= 5, maxArea = std::max(maxArea, c.area);
    EXPECT_EQ(big.size(), expect);
    for (const Blob& b : big) EXPECT_GE(b.area, 5);
    labeler.label(mask, 0, Connectivity::k8, BlobFilter{1, true}, largest);
    ASSERT_EQ(largest.size(), 1u);
    EXPECT_EQ(largest[0].area, maxArea);
}

TEST(Labeler, ShapeOfAnAxisAlignedRectangle) {
    // 40 x 10 rectangle: orientation 0, axes 4 sqrt(var + 1/12) = the side lengths.
    const int w = 60, h = 20;
    std::vector<uint8_t> bytes(size_t(w) * h);
    for (int y = 5; y < 15; ++y)
        for (int x = 10; x < 50; ++x) bytes[size_t(y) * w + x] = 1;
    const ClassMask mask = test::toClassMask(bytes, w, h, 1);
    Labeler labeler(w, h);
    BlobList out(4);
    labeler.label(mask, 0, Connectivity::k8, {}, out);
    ASSERT_EQ(out.size(), 1u);
    const Blob& b = out[0];
    EXPECT_DOUBLE_EQ(b.cx, 29.5);
    EXPECT_DOUBLE_EQ(b.cy, 9.5);
    EXPECT_NEAR(b.orientation, 0, 1e-12);
    EXPECT_NEAR(b.majorAxis, 40 * 4 / std::sqrt(12.0), 1e-9);
    EXPECT_NEAR(b.minorAxis, 10 * 4 / std::sqrt(12.0), 1e-9);
    EXPECT_NEAR(b.elongation, 4, 1e-9);
}

TEST(Labeler, CountsRunsThatFindNoLabel) {
    const auto bytes = test::randomMask(64, 64, 0.3, 1, 8);
    const ClassMask mask = test::toClassMask(bytes, 64, 64, 1);
    Labeler labeler(64, 64, 10);
    BlobList out(100);
    labeler.label(mask, 0, Connectivity::k4, {}, out);
    EXPECT_LE(out.size(), 10u);
    EXPECT_GT(labeler.overflowedRuns(), 0u);
}

TEST(BlobList, CountsWhatDoesNotFit) {
    BlobList list(2);
    EXPECT_TRUE(list.push(Blob{}));
    EXPECT_TRUE(list.push(Blob{}));
    EXPECT_FALSE(list.push(Blob{}));
    EXPECT_EQ(list.size(), 2u);
    EXPECT_EQ(list.dropped(), 1u);
    list.clear();
    EXPECT_EQ(list.dropped(), 0u);
}

}  // namespace
}  // namespace st
