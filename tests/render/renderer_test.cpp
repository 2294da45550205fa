// Rendering properties: culling changes nothing, ground truth matches the pixels, noise,
// blur and lighting do what they claim, frames are independent.
#include <gtest/gtest.h>

#include <cmath>

#include "render/motion.h"
#include "render/stereo_renderer.h"

namespace st::render {
namespace {

bool sameImage(const Image& a, const Image& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 3; ++x)
            if (a.view().row(y)[x] != b.view().row(y)[x]) return false;
    return true;
}

bool samePlane(const Plane& a, const Plane& b) {
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            if (a.view().at(x, y) != b.view().at(x, y)) return false;
    return true;
}

// Small images keep these tests fast; the focal length scales with the width.
const ScenarioOptions kSmall{192, 144, 0};

TEST(StereoRenderer, CullingToProjectedBoundsChangesNoPixel) {
    for (const char* name : {"tpose_hands_cross_face", "feet_stepping", "fast_swings",
                             "gripper_distractors", "occluder_pass"}) {
        const Scenario s = makeScenario(name, kSmall);
        RenderOptions culled, full;
        full.cullToBounds = false;
        const StereoRenderer a(s, culled), b(s, full);
        Image la, ra, lb, rb;
        Plane pa, pb, qa, qb;
        for (int frame : {0, s.frameCount / 3, s.frameCount / 2, 2 * s.frameCount / 3}) {
            FrameTruth ta, tb;
            a.render(frame, la, ra, &ta, &pa, &qa);
            b.render(frame, lb, rb, &tb, &pb, &qb);
            EXPECT_TRUE(sameImage(la, lb)) << name << " frame " << frame;
            EXPECT_TRUE(sameImage(ra, rb)) << name << " frame " << frame;
            EXPECT_TRUE(samePlane(pa, pb)) << name << " frame " << frame;
            EXPECT_TRUE(samePlane(qa, qb)) << name << " frame " << frame;
            for (size_t i = 0; i < ta.objects.size(); ++i)
                for (int c = 0; c < 2; ++c) {
                    EXPECT_EQ(ta.objects[i].camera[c].visiblePx, tb.objects[i].camera[c].visiblePx);
                    EXPECT_EQ(ta.objects[i].camera[c].silhouettePx, tb.objects[i].camera[c].silhouettePx);
                    EXPECT_EQ(ta.objects[i].camera[c].overlaps, tb.objects[i].camera[c].overlaps);
                }
        }
    }
}

TEST(StereoRenderer, FramesAreIndependentAndDeterministic) {
    const Scenario s = makeScenario("hand_over_face", kSmall);
    const StereoRenderer r(s);
    Image l1, r1, l2, r2, scratchL, scratchR;
    r.render(40, l1, r1);
    for (int f = 0; f < 5; ++f) r.render(f * 7, scratchL, scratchR);
    r.render(40, l2, r2);
    EXPECT_TRUE(sameImage(l1, l2));
    EXPECT_TRUE(sameImage(r1, r2));
    RenderOptions other;
    other.seed = 2;
    Image l3, r3;
    StereoRenderer(s, other).render(40, l3, r3);
    EXPECT_FALSE(sameImage(l1, l3));
}

TEST(StereoRenderer, OneViewIsThatCamerasImageOfTheStereoPair) {
    const Scenario s = makeScenario("three_merge", kSmall);
    const StereoRenderer r(s);
    Image left, right, view;
    Plane leftLabels, rightLabels, labels;
    FrameTruth both;
    r.render(60, left, right, &both, &leftLabels, &rightLabels);
    for (int cam : {0, 1}) {
        FrameTruth one;
        r.renderView(cam, 60, view, &one, &labels);
        EXPECT_TRUE(sameImage(view, cam == 0 ? left : right)) << cam;
        EXPECT_TRUE(samePlane(labels, cam == 0 ? leftLabels : rightLabels)) << cam;
        ASSERT_EQ(one.objects.size(), both.objects.size());
        for (size_t o = 0; o < both.objects.size(); ++o) {
            const CameraTruth& a = one.objects[o].camera[size_t(cam)];
            const CameraTruth& b = both.objects[o].camera[size_t(cam)];
            EXPECT_EQ(a.u, b.u);
            EXPECT_EQ(a.v, b.v);
            EXPECT_EQ(a.visiblePx, b.visiblePx);
            EXPECT_EQ(a.touches, b.touches);
            EXPECT_EQ(one.objects[o].centre, both.objects[o].centre);
        }
    }
    EXPECT_THROW(r.renderView(2, 0, view), std::out_of_range);
}

TEST(StereoRenderer, LabelCentroidOfAnUnoccludedSphereIsItsProjectedCentre) {
    const Scenario s = makeScenario("tpose_hands_cross_face");
    const StereoRenderer r(s);
    Image l, rr;
    Plane labels[2];
    FrameTruth t;
    r.render(0, l, rr, &t, &labels[0], &labels[1]);
    for (int cam = 0; cam < 2; ++cam) {
        for (int object = 0; object < 3; ++object) {  // head and hands: spheres
            const CameraTruth& ct = t.objects[object].camera[cam];
            ASSERT_GT(ct.visiblePx, 300);
            ASSERT_EQ(ct.visiblePx, ct.silhouettePx);
            double sx = 0, sy = 0, count = 0;
            for (int y = 0; y < labels[cam].height(); ++y)
                for (int x = 0; x < labels[cam].width(); ++x)
                    if (labels[cam].view().at(x, y) == object + 1) sx += x, sy += y, ++count;
            EXPECT_EQ(count, ct.visiblePx);
            // Perspective and lens distortion move a sphere's image centroid off the
            // projection of its centre by a small fraction of a pixel here.
            EXPECT_NEAR(sx / count, ct.u, 0.35) << "object " << object << " camera " << cam;
            EXPECT_NEAR(sy / count, ct.v, 0.35) << "object " << object << " camera " << cam;
        }
    }
}

Scenario singleBall(double speed, double exposure) {
    Scenario s;
    s.name = "ball";
    s.rig = defaultRig(320, 240);
    s.exposure = exposure;
    s.frameCount = 3;
    SceneObject ball;
    ball.name = "ball";
    ball.shape.radius = 0.05;
    ball.albedo = {0.9f, 0.9f, 0.9f};
    ball.motion = [speed](double t) { return Pose{Eigen::Vector3d(-0.2 + speed * t, 0, 2.0)}; };
    s.scene.objects.push_back(ball);
    s.scene.background.albedo = {0, 0, 0};
    return s;
}

// Variance of the column profile (intensity summed over rows) of a ball on black.
double horizontalVariance(const Image& img) {
    double sw = 0, sx = 0, sxx = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const double w = img.view().row(y)[3 * x];
            sw += w, sx += w * x, sxx += w * x * x;
        }
    const double mean = sx / sw;
    return sxx / sw - mean * mean;
}

TEST(StereoRenderer, MotionBlurSpreadsAMovingBallOverItsTravelDuringTheExposure) {
    RenderOptions sharp, blurred;
    sharp.noiseSigma = blurred.noiseSigma = 0;
    sharp.samplesPerPixel = blurred.samplesPerPixel = 16;
    sharp.exposure = 0;
    blurred.exposure = 0.9;
    const Scenario s = singleBall(3.0, 0.9);
    Image a, b, ra, rb;
    StereoRenderer(s, sharp).render(1, a, ra);
    StereoRenderer(s, blurred).render(1, b, rb);
    // Blur convolves the profile with a box as wide as the travel: variance + w^2/12.
    // Travel: 3 m/s * 0.9 / 30 s = 9 cm at 2 m, f = 350 px: 15.75 px.
    const double travelPx = 3.0 * 0.9 / 30 * s.rig.left.fx / 2.0;
    const double measured = std::sqrt(12 * (horizontalVariance(b) - horizontalVariance(a)));
    EXPECT_NEAR(measured, travelPx, 0.05 * travelPx);
    // And without the blur's supersampling band the streak would be cut: the edges of a
    // moving object must be sampled over the whole exposure, not just at mid-time.
    EXPECT_GT(measured, 0.9 * travelPx);
}

TEST(StereoRenderer, IlluminationScalesEveryPixel) {
    const Scenario s = makeScenario("illumination_half", kSmall);
    RenderOptions quiet;
    quiet.noiseSigma = 0;
    const StereoRenderer r(s, quiet);
    Image first, last, scratch;
    FrameTruth t0, t1;
    r.render(0, first, scratch, &t0);
    r.render(s.frameCount - 1, last, scratch, &t1);
    EXPECT_DOUBLE_EQ(t0.illumination, 1.0);
    EXPECT_NEAR(t1.illumination, 0.5, 1e-9);
    double sum0 = 0, sum1 = 0;
    for (int y = 0; y < first.height(); ++y)
        for (int x = 0; x < first.width() * 3; ++x) sum0 += first.view().row(y)[x], sum1 += last.view().row(y)[x];
    EXPECT_NEAR(sum1 / sum0, 0.5, 0.02);
}

TEST(StereoRenderer, NoiseHasTheRequestedSpread) {
    const Scenario s = makeScenario("three_merge", kSmall);
    RenderOptions clean, noisy;
    clean.noiseSigma = 0;
    noisy.noiseSigma = 3;
    Image a, b, ra, rb;
    StereoRenderer(s, clean).render(0, a, ra);
    StereoRenderer(s, noisy).render(0, b, rb);
    double sum = 0, sum2 = 0, n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width() * 3; ++x) {
            const double d = double(b.view().row(y)[x]) - a.view().row(y)[x];
            sum += d, sum2 += d * d, ++n;
        }
    EXPECT_NEAR(sum / n, 0, 0.1);
    EXPECT_NEAR(std::sqrt(sum2 / n), 3.0, 0.15);
}

TEST(StereoRenderer, OcclusionIsInTheGroundTruth) {
    const Scenario s = makeScenario("occluder_pass", kSmall);
    const StereoRenderer r(s);
    bool sawHidden = false, sawBack = false;
    for (int f = 0; f < s.frameCount; ++f) {
        const FrameTruth t = r.truth(f);
        const CameraTruth& hand = t.objects[1].camera[0];  // left hand
        EXPECT_GT(hand.silhouettePx, 0);
        if (hand.fullyOccluded()) sawHidden = true;
        if (sawHidden && hand.visibleFraction() > 0.95) sawBack = true;
    }
    EXPECT_TRUE(sawHidden);
    EXPECT_TRUE(sawBack);
}

// A far ball, a nearer ball of its colour class over its right side, a board attached
// to the ball (its holder) over its bottom and a second board, not attached, over its
// top; `withTwin` false leaves the nearer ball and the loose board out.
Scenario ownRegionScene(bool withTwin) {
    Scenario s;
    s.name = "own";
    s.rig = defaultRig(320, 240);
    s.frameCount = 1;
    auto object = [](const char* name, Role role, const char* cls, Shape shape, Eigen::Vector3d at) {
        SceneObject o;
        o.name = name;
        o.role = role;
        o.colourClass = cls;
        o.shape = shape;
        o.motion = [at](double) { return Pose{at}; };
        return o;
    };
    Shape ball, twin, board;
    ball.radius = 0.10;
    twin.radius = 0.07;
    board.kind = ShapeKind::kBox;
    board.halfSize = {0.3, 0.04, 0.01};
    s.scene.objects.push_back(object("ball", Role::kTarget, "skin", ball, {0, 0, 2.2}));
    s.scene.objects.push_back(object("holder", Role::kProp, "grey", board, {0, 0.09, 1.8}));
    s.scene.objects.back().attachedTo = "ball";
    if (withTwin) {
        s.scene.objects.push_back(object("twin", Role::kTarget, "skin", twin, {0.08, 0, 2.0}));
        s.scene.objects.push_back(object("board", Role::kProp, "grey", board, {0, -0.09, 1.8}));
    }
    return s;
}

TEST(StereoRenderer, OwnRegionIsWhatIsVisibleWithNothingButWhatIsAttachedToIt) {
    // The own region of an object is hidden by the props attached to it only: exactly
    // its visible region in the scene without the look-alike and the loose board.
    const StereoRenderer with(ownRegionScene(true)), without(ownRegionScene(false));
    Image image;
    Plane labels;
    FrameTruth a, b;
    for (int cam = 0; cam < 2; ++cam) {
        with.renderView(cam, 0, image, &a);
        without.renderView(cam, 0, image, &b, &labels);
        const CameraTruth& ball = a.objects[0].camera[cam];
        const CameraTruth& alone = b.objects[0].camera[cam];
        ASSERT_LT(ball.visiblePx, alone.visiblePx) << "the twin and the board hide part of the ball";
        ASSERT_LT(alone.visiblePx, alone.silhouettePx) << "the holder hides part of the ball";
        EXPECT_EQ(ball.ownPx, alone.visiblePx);
        double sx = 0, sy = 0;
        for (int y = 0; y < labels.height(); ++y)
            for (int x = 0; x < labels.width(); ++x)
                if (labels.view().at(x, y) == 1) sx += x, sy += y;
        EXPECT_NEAR(ball.ownU, sx / alone.visiblePx, 1e-9);
        EXPECT_NEAR(ball.ownV, sy / alone.visiblePx, 1e-9);
        // The holder hides the bottom: the own centroid is above the centre's projection.
        EXPECT_LT(ball.ownV, ball.v - 1.0);
        // Nothing is attached to the twin: its own region is its silhouette, the part the
        // loose board hides included.
        const CameraTruth& twin = a.objects[2].camera[cam];
        EXPECT_LT(twin.visiblePx, twin.silhouettePx);
        EXPECT_EQ(twin.ownPx, twin.silhouettePx);
    }
}

TEST(StereoRenderer, RejectsMismatchedCameras) {
    Scenario s = makeScenario("three_merge", kSmall);
    s.rig.right.width = 100;
    EXPECT_THROW(StereoRenderer{s}, std::invalid_argument);
}

}  // namespace
}  // namespace st::render
