// The processing stage on the test-pattern rig: every disc is found in both images
// where the rig projects it.
#include "app/vision_processor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "app/test_pattern_source.h"
#ifdef STEREOTRACK_HAVE_STEREO
#include "stereo/calibration_file.h"
#endif

namespace st {
namespace {

// The test pattern's five discs as targets, by colour.
void addDiscTargets(Config& config) {
    config.file = "test";
    for (int i = 0; i < 5; ++i) {
        TargetConfig t;
        t.name = "disc" + std::to_string(i);
        const auto rgb = TestPatternSource::discColour(i);
        t.colour.rgb = {rgb[0], rgb[1], rgb[2]};
        config.targets.push_back(t);
    }
}

// Both cameras of the test pattern, as fast as they are read.
struct PatternPair {
    static TestPatternSource::Options options(bool right) {
        TestPatternSource::Options o;
        o.fps = 0;
        o.right = right;
        return o;
    }
    TestPatternSource left{options(false)}, right{options(true)};
};

TEST(VisionProcessor, FindsEveryTargetWhereTheRigProjectsIt) {
    Config config;
    addDiscTargets(config);
    std::string error;
    auto processor = makeVisionProcessor(config, error);
    ASSERT_TRUE(processor) << error;

    PatternPair pattern;
    TestPatternSource& left = pattern.left;
    TestPatternSource& right = pattern.right;
    ASSERT_EQ(left.start(), 0);
    ASSERT_EQ(right.start(), 0);
    PoseBatch batch;
    const double f = 640 * TestPatternSource::kFocalFactor;
    for (int n = 0; n < 8; ++n) {
        Frame l, r;
        ASSERT_EQ(left.next(l, 100), 0);
        ASSERT_EQ(right.next(r, 100), 0);
        processor->process(l, r, batch);
        ASSERT_EQ(batch.count, 5);
        for (int i = 0; i < 5; ++i) {
            const TargetPose& p = batch.targets[size_t(i)];
            EXPECT_STREQ(p.name.data(), ("disc" + std::to_string(i)).c_str());
            EXPECT_EQ(p.state, PoseState::kTracked) << "frame " << n << " disc " << i;
            EXPECT_FLOAT_EQ(p.confidence, 1.0f);
            const auto pos = TestPatternSource::discPosition(i, n);
            const double ul = f * pos[0] / pos[2] + 320, ur = f * (pos[0] - TestPatternSource::kBaselineM) / pos[2] + 320;
            const double v = f * pos[1] / pos[2] + 240;
            // YUYV shares chroma between pixel pairs: edges are off by up to a pixel
            EXPECT_NEAR(p.left[0], ul, 1.0) << "frame " << n << " disc " << i;
            EXPECT_NEAR(p.right[0], ur, 1.0) << "frame " << n << " disc " << i;
            EXPECT_NEAR(p.left[1], v, 0.6);
            EXPECT_NEAR(p.right[1], v, 0.6);
#ifdef STEREOTRACK_HAVE_STEREO
            // the stereo stage's triangulation on the built-in rig: within 1 px of
            // disparity error at 1-1.5 m (dz = z^2 / (f b) per px, about 3 cm)
            ASSERT_TRUE(p.hasPosition) << "frame " << n << " disc " << i;
            const double dz = pos[2] * pos[2] / (f * TestPatternSource::kBaselineM);
            EXPECT_NEAR(p.position[2], pos[2], dz) << "frame " << n << " disc " << i;
            EXPECT_NEAR(p.position[0], pos[0], 0.01 + dz * std::abs(pos[0]) / pos[2]);
            EXPECT_NEAR(p.position[1], pos[1], 0.01 + dz * std::abs(pos[1]) / pos[2]);
#endif
        }
        left.release(l);
        right.release(r);
    }
}

TEST(VisionProcessor, ATargetNotInTheSceneIsLost) {
    Config config;
    config.file = "test";
    TargetConfig t;
    t.name = "white";
    t.colour.rgb = {255, 255, 255};
    t.colour.tolerance = 10;
    config.targets.push_back(t);
    std::string error;
    auto processor = makeVisionProcessor(config, error);
    ASSERT_TRUE(processor) << error;
    TestPatternSource::Options o;
    o.fps = 0;
    TestPatternSource left(o), right(o);
    ASSERT_EQ(left.start(), 0);
    ASSERT_EQ(right.start(), 0);
    Frame l, r;
    ASSERT_EQ(left.next(l, 100), 0);
    ASSERT_EQ(right.next(r, 100), 0);
    PoseBatch batch;
    processor->process(l, r, batch);
    ASSERT_EQ(batch.count, 1);
    EXPECT_EQ(batch.targets[0].state, PoseState::kLost);
    EXPECT_FALSE(batch.targets[0].seenLeft);
    EXPECT_FALSE(batch.targets[0].hasPosition);
}

#ifdef STEREOTRACK_HAVE_STEREO
// The five discs through `pairs` pairs of the test pattern, with `config`'s calibration.
PoseBatch::Epipolar calibrationCheckAfter(const Config& base, int pairs) {
    Config config = base;
    addDiscTargets(config);
    std::string error;
    auto processor = makeVisionProcessor(config, error);
    EXPECT_TRUE(processor) << error;
    if (!processor) return {};
    PatternPair pattern;
    TestPatternSource& left = pattern.left;
    TestPatternSource& right = pattern.right;
    EXPECT_EQ(left.start(), 0);
    EXPECT_EQ(right.start(), 0);
    PoseBatch batch;
    for (int n = 0; n < pairs; ++n) {
        Frame l, r;
        EXPECT_EQ(left.next(l, 100), 0);
        EXPECT_EQ(right.next(r, 100), 0);
        processor->process(l, r, batch);
        left.release(l);
        right.release(r);
    }
    return batch.epipolar;
}

TEST(VisionProcessor, ReportsACameraThatHasMovedSinceCalibration) {
    // The built-in rig is the one the pattern is drawn with: the matched discs' rectified
    // rows agree. A calibration file that has the right camera's principal point 1.5 px
    // lower (as if it had tilted since) makes every row differ by 1.5 px: drift, well
    // inside the 2 px epipolar gate, so the 3-D positions still come, but wrong.
    const PoseBatch::Epipolar good = calibrationCheckAfter(Config{}, 40);
    EXPECT_TRUE(good.checked) << "40 pairs x 5 discs are enough to judge";
    EXPECT_FALSE(good.drift) << good.medianPx << " px, spread " << good.sigmaPx;
    EXPECT_LT(std::abs(good.medianPx), 0.2f);

    StereoCalibration moved;
    for (CameraIntrinsics* k : {&moved.rig.left, &moved.rig.right}) {
        k->fx = k->fy = 640 * TestPatternSource::kFocalFactor;
        k->cx = 320;
        k->cy = 240;
        k->width = 640;
        k->height = 480;
    }
    moved.rig.right.cy += 1.5;
    moved.rig.leftToRight.T = {-TestPatternSource::kBaselineM, 0, 0};
    const std::string path = ::testing::TempDir() + "moved_camera.yml";
    saveStereoCalibration(moved, path);
    Config config;
    config.calibrationFile = path;
    const PoseBatch::Epipolar bad = calibrationCheckAfter(config, 40);
    EXPECT_TRUE(bad.checked);
    EXPECT_TRUE(bad.drift) << bad.medianPx << " px, spread " << bad.sigmaPx;
    EXPECT_NEAR(std::abs(bad.medianPx), 1.5f, 0.3f);
}
#endif

}  // namespace
}  // namespace st
