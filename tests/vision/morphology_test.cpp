#include <gtest/gtest.h>

#include "test_images.h"
#include "vision/morphology.h"

namespace st {
namespace {

struct Size {
    int w, h;
};

// Word boundaries (63/64/65/128), single rows and columns, kernels up to 9.
TEST(Morphology, EqualsNaiveByteMorphologyWithNeutralBorder) {
    const Size sizes[] = {{1, 1}, {1, 9}, {9, 1}, {63, 5}, {64, 7}, {65, 6}, {130, 11}, {200, 40}};
    for (Size s : sizes)
        for (int k : {1, 3, 5, 9})
            for (double density : {0.3, 0.7, 0.95}) {
                const auto bytes = test::randomMask(s.w, s.h, density, 3, unsigned(s.w * 31 + k));
                ClassMask src = test::toClassMask(bytes, s.w, s.h, 3);
                ClassMask dst(s.w, s.h, 3), scratch(s.w, s.h, 3);
                auto check = [&](MorphOp op, const std::vector<uint8_t>& want) {
                    morphology(op, k, src, dst, scratch);
                    ASSERT_EQ(test::toBytes(dst), want) << s.w << "x" << s.h << " k" << k << " op" << int(op);
                };
                const auto er = test::naiveMorph(bytes, s.w, s.h, k, true);
                const auto di = test::naiveMorph(bytes, s.w, s.h, k, false);
                check(MorphOp::kErode, er);
                check(MorphOp::kDilate, di);
                check(MorphOp::kOpen, test::naiveMorph(er, s.w, s.h, k, false));
                check(MorphOp::kClose, test::naiveMorph(di, s.w, s.h, k, true));
                // In place gives the same.
                ClassMask inPlace = test::toClassMask(bytes, s.w, s.h, 3);
                morphology(MorphOp::kOpen, k, inPlace, inPlace, scratch);
                ASSERT_EQ(test::toBytes(inPlace), test::naiveMorph(er, s.w, s.h, k, false));
            }
}

TEST(Morphology, WorksOnASmallerExtentOfALargeMask) {
    const auto bytes = test::randomMask(70, 20, 0.6, 1, 5);
    ClassMask src(640, 480, 1), dst(640, 480, 1), scratch(640, 480, 1);
    src.fromBytes(PlaneView{const_cast<uint8_t*>(bytes.data()), 70, 20, 70});
    morphology(MorphOp::kErode, 3, src, dst, scratch);
    EXPECT_EQ(dst.width(), 70);
    EXPECT_EQ(test::toBytes(dst), test::naiveMorph(bytes, 70, 20, 3, true));
}

}  // namespace
}  // namespace st
