// 3-D accuracy on the renderer's depth sweep (three balls of distinct colours from 0.5 m
// to 4 m, f ~ 700 px, B = 0.12 m): rendered images → centroids (the vision segmenter on
// whole frames, or the tracker in its search windows, as the daemon runs it) → the stereo
// stage, against the renderer's exact ball centres. Acceptance: the 3-D RMSE
// at most 1% of the distance at every depth from 0.5 m to 4 m; the table (docs/ACCURACY.md)
// with the bound Z^2 sigma_d / (f B) from the disparity noise measured here.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "render/stereo_renderer.h"
#include "render/truth_io.h"
#include "stereo/calibration_file.h"
#include "stereo/stereo_triangulator.h"
#include "track/tracker.h"
#include "vision/segmenter.h"

namespace st {
namespace {

// Centroid of the pixels an ideal segmentation gives object `index` (label planes).
bool idealCentroid(const Plane& labels, int index, Point2& c) {
    double sx = 0, sy = 0, n = 0;
    const PlaneView v = labels.view();
    for (int y = 0; y < v.height; ++y)
        for (int x = 0; x < v.width; ++x)
            if (v.row(y)[x] == index + 1) {
                sx += x;
                sy += y;
                ++n;
            }
    if (n == 0) return false;
    c = {sx / n, sy / n};
    return true;
}

struct DepthBin {
    double sumSq = 0, worstRel = 0;
    int n = 0;
    double disparityNoiseSq = 0;  // (measured - ideal) disparity, px^2
};

// Centroids of the three balls in camera k's image: (ball index, centroid) pairs, only
// for balls that are a clean measurement (whole, not cut by the image border).
using Centroids = std::function<int(int k, const ImageView& image, TargetObservation* out)>;

constexpr int kWidth = 640, kHeight = 480;

// One hue class per ball; the grey background never reaches the saturation floor.
SegmenterConfig ballClasses() {
    SegmenterConfig sc;
    sc.classes = {{HueWindow{245, 10, 120}, {}}, {HueWindow{70, 100, 120}, {}}, {HueWindow{150, 175, 120}, {}}};
    return sc;
}

// everyDepth: every half-metre bin from 0.5 m to 4 m must hold >= 10 measurements; else
// only the bins that do are held to the 1 % floor.
void depthSweepWithinOnePercent(const char* what, const Centroids& centroids, bool everyDepth) {
    render::ScenarioOptions so;
    so.frameCount = 90;  // the full 0.5 → 4 → 0.5 m sweep, in fewer frames
    const render::Scenario scenario = render::makeScenario("depth_sweep", so);
    render::RenderOptions ro;
    const render::StereoRenderer renderer(scenario, ro);

    // The rig reaches the stage through the renderer's calibration file, as in the product.
    std::ostringstream yaml;
    render::writeCalibrationYaml(yaml, scenario.rig);
    const StereoCalibration calibration = parseStereoCalibration(parseFileStorage(yaml.str(), "render.yml"));
    StereoOptions options;
    options.minDepthM = 0.3;
    options.maxDepthM = 6;
    StereoTriangulator stereo(calibration, options);
    const RectifiedGeometry& g = stereo.rectifier().geometry();

    std::vector<int> objectOfClass = {0, 1, 2};  // scene order: red, green, blue

    Image images[2] = {Image(640, 480, PixelFormat::kRgb24), Image(640, 480, PixelFormat::kRgb24)};
    Plane labels[2] = {Plane(640, 480), Plane(640, 480)};
    std::map<int, DepthBin> bins;  // by half-metre
    std::vector<StereoTarget> out(8);
    int measured = 0;
    for (int frame = 0; frame < scenario.frameCount; ++frame) {
        render::FrameTruth truth;
        renderer.render(frame, images[0], images[1], &truth, &labels[0], &labels[1]);
        TargetObservation obs[2][3];
        int count[2];
        for (int k = 0; k < 2; ++k) count[k] = centroids(k, images[k].view(), obs[k]);
        const size_t n = stereo.process({obs[0], size_t(count[0])}, {obs[1], size_t(count[1])}, out);
        for (size_t i = 0; i < n; ++i) {
            if (out[i].status != MatchStatus::kOk) continue;
            const int object = objectOfClass[out[i].id];
            const Eigen::Vector3d c = truth.objects[size_t(object)].centre;
            const double z = c.z();
            if (z < 0.5 || z > 4.0) continue;
            const double e = std::sqrt(std::pow(out[i].position[0] - c.x(), 2) + std::pow(out[i].position[1] - c.y(), 2) +
                                       std::pow(out[i].position[2] - c.z(), 2));
            DepthBin& bin = bins[std::min(6, int((z - 0.5) / 0.5))];
            bin.sumSq += e * e;
            bin.worstRel = std::max(bin.worstRel, e / c.norm());
            ++bin.n;
            ++measured;
            // Disparity noise: measured centroids against those of the ideal segmentation.
            Point2 il, ir, rl, rr;
            if (idealCentroid(labels[0], object, il) && idealCentroid(labels[1], object, ir) &&
                stereo.rectifier().rectify(0, il, rl) && stereo.rectifier().rectify(1, ir, rr)) {
                const double ideal = (rl.x - g.cxLeft) - (rr.x - g.cxRight);
                bin.disparityNoiseSq += std::pow(out[i].disparityPx - ideal, 2);
            }
        }
    }
    std::printf("depth sweep (%s), %d frames, %d target measurements, f*B = %.2f px*m\n", what, scenario.frameCount,
                measured, g.fx * g.baseline);
    std::printf("  Z (m)      n   3-D RMSE (mm)   RMSE/Z   worst/Z   sigma_d (px)   bound Z^2 sd/(fB) (mm)\n");
    if (everyDepth) {
        EXPECT_EQ(bins.size(), 7u);
    }
    for (const auto& [index, bin] : bins) {
        const double zMid = 0.75 + 0.5 * index;
        const double rmse = std::sqrt(bin.sumSq / bin.n);
        const double sigmaD = std::sqrt(bin.disparityNoiseSq / bin.n);
        const double bound = zMid * zMid * sigmaD / (g.fx * g.baseline);
        std::printf("  %.1f-%.1f  %4d   %8.2f       %6.3f%%   %6.3f%%   %8.3f       %8.2f\n", zMid - 0.25, zMid + 0.25,
                    bin.n, rmse * 1e3, 100 * rmse / zMid, 100 * bin.worstRel, sigmaD, bound * 1e3);
        if (everyDepth) {
            EXPECT_GE(bin.n, 10) << "z " << zMid;
        }
        if (bin.n >= 10) {
            EXPECT_LT(rmse, 0.01 * (zMid - 0.25)) << "z " << zMid;
        }
    }
    EXPECT_EQ(stereo.counters().epipolarRejected, 0u);
    EXPECT_FALSE(stereo.health().stats().drift) << formatEpipolarStats(stereo.health().stats());
    std::printf("  %s\n", formatEpipolarStats(stereo.health().stats()).c_str());
}

TEST(StereoAccuracy, DepthSweepWithinOnePercentOfDistance) {
    Segmenter segmenter[2] = {Segmenter(ballClasses()), Segmenter(ballClasses())};
    BlobList blobs(64);
    depthSweepWithinOnePercent("whole-frame segmentation", [&](int k, const ImageView& image, TargetObservation* out) {
        blobs.clear();
        EXPECT_EQ(segmenter[k].process(image, Rect{}, blobs), 0);
        int n = 0;
        for (int cls = 0; cls < 3; ++cls) {
            const Blob* best = nullptr;
            for (const Blob& b : blobs)
                if (b.cls == cls && (!best || b.area > best->area)) best = &b;
            // A ball cut by the image border has a biased centroid: not a measurement.
            const bool cut = best && (best->bbox.x <= 0 || best->bbox.y <= 0 || best->bbox.right() >= kWidth ||
                                      best->bbox.bottom() >= kHeight);
            if (best && best->area >= 20 && !cut) out[n++] = {uint32_t(cls), {best->cx, best->cy}, 0.1};
        }
        return n;
    }, /*everyDepth=*/true);
}

// The same through the tracker (one per camera, search windows, prediction), as the
// daemon measures: only targets the tracker reports as measured and alone count.
// A ball growing as it nears the camera is told from a merge by its shape (the tracker's
// scaled-shape rule), so every half-metre bin from 0.5 m to 4 m holds measurements.
// Still missing against whole-frame segmentation (180 of 249 stereo measurements): the
// right camera's red ball entering past the image border is reported merged for about
// 25 frames after it is whole (docs/TRACKING.md, not done).
TEST(StereoAccuracy, TrackedTargetsWithinOnePercentOfDistance) {
    track::TrackerConfig tc;
    tc.segmenter = ballClasses();
    tc.width = kWidth;
    tc.height = kHeight;
    for (int cls = 0; cls < 3; ++cls) tc.targets.push_back({"ball" + std::to_string(cls), cls, {}, {}});
    track::Tracker tracker[2] = {track::Tracker(tc), track::Tracker(tc)};
    uint64_t tracked = 0;
    depthSweepWithinOnePercent("tracker", [&](int k, const ImageView& image, TargetObservation* out) {
        int n = 0;
        for (const track::Observation& o : tracker[k].update(image)) {
            if (o.state != track::TargetState::kTracked || o.merged) continue;
            // Cut by the border (the blob's radius from its expected area): not a measurement.
            const double r = std::sqrt(double(o.area) / M_PI) + 2;
            if (o.position.x < r || o.position.y < r || o.position.x > kWidth - 1 - r || o.position.y > kHeight - 1 - r)
                continue;
            out[n++] = {uint32_t(o.id), {o.position.x, o.position.y}, 0.1};
            ++tracked;
        }
        return n;
    }, /*everyDepth=*/true);
    std::printf("  %llu of 540 target-frames measured alone by the tracker\n", (unsigned long long)tracked);
    EXPECT_GT(tracker[0].stats().windowPixels, 0u);
    EXPECT_GE(tracked, 500u);  // of 2 x 3 x 90 target-frames; measured 519
}

}  // namespace
}  // namespace st
