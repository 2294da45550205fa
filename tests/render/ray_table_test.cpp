// The renderer's inverse lens model must be the exact inverse of the shared forward model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/ray_table.h"
#include "render/scenario.h"

namespace st::render {
namespace {

TEST(RayTable, EveryEntryReprojectsOntoItsPixelCorner) {
    const StereoRig rig = defaultRig();
    for (const CameraIntrinsics& cam : {rig.left, rig.right}) {
        const RayTable table(cam);
        EXPECT_EQ(table.invalidCorners(), 0);
        EXPECT_LT(table.maxReprojectionErrorPx(), 1e-4);
        EXPECT_GT(table.maxNormalisedRadius(), 0.5);
    }
}

TEST(RayTable, InterpolatedRaysReprojectWithinATenThousandthOfAPixel) {
    const CameraIntrinsics cam = defaultRig().left;
    const RayTable table(cam);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.5, cam.width - 0.5), v(-0.5, cam.height - 0.5);
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        const double pu = u(rng), pv = v(rng);
        double x, y;
        ASSERT_TRUE(table.ray(pu, pv, x, y));
        double qu, qv;
        ASSERT_TRUE(cam.project({x * 2.5, y * 2.5, 2.5}, qu, qv));
        worst = std::max(worst, std::hypot(qu - pu, qv - pv));
    }
    EXPECT_LT(worst, 1e-4);
}

TEST(RayTable, OutsideTheImageThereIsNoRay) {
    const RayTable table(defaultRig().left);
    double x, y;
    EXPECT_FALSE(table.ray(-0.6, 10, x, y));
    EXPECT_FALSE(table.ray(10, 479.6, x, y));
    EXPECT_TRUE(table.ray(-0.5, -0.5, x, y));
}

TEST(Undistort, InvertsRandomLensesOfEveryTermKind) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> k(-0.25, 0.25), small(-0.005, 0.005), xy(-0.6, 0.6);
    for (int lens = 0; lens < 200; ++lens) {
        CameraIntrinsics cam{700, 700, 320, 240, {}, 640, 480};
        cam.dist = {k(rng), 0.3 * k(rng), small(rng), small(rng), 0.1 * k(rng), 0.1 * k(rng),
                    0.05 * k(rng), 0.02 * k(rng)};
        for (int i = 0; i < 50; ++i) {
            const double x0 = xy(rng), y0 = xy(rng);
            double xd, yd;
            cam.distortNormalized(x0, y0, xd, yd);
            double x, y;
            // Far out, a strong lens may fold over; then there is no unique inverse and
            // the function must say so rather than return another preimage.
            if (!undistortNormalized(cam, xd, yd, x, y)) continue;
            double rx, ry;
            cam.distortNormalized(x, y, rx, ry);
            ASSERT_NEAR(rx, xd, 1e-11);
            ASSERT_NEAR(ry, yd, 1e-11);
        }
    }
}

TEST(Undistort, RefusesBeyondTheFoldOfABarrelLens) {
    // k1 = -0.5: r_d = r (1 - 0.5 r^2) peaks at r = 0.816 (r_d = 0.544); beyond that
    // distorted radius no physical ray exists.
    CameraIntrinsics cam{700, 700, 320, 240, {-0.5, 0, 0, 0, 0, 0, 0, 0}, 640, 480};
    double x, y;
    EXPECT_TRUE(undistortNormalized(cam, 0.5, 0.0, x, y));
    EXPECT_NEAR(x * (1 - 0.5 * x * x), 0.5, 1e-12);
    EXPECT_FALSE(undistortNormalized(cam, 0.6, 0.0, x, y));
}

}  // namespace
}  // namespace st::render
