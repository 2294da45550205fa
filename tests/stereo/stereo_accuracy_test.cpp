// 3-D accuracy on the renderer's depth sweep (three balls of distinct colours from 0.5 m
// to 4 m, f ~ 700 px, B = 0.12 m): rendered images → the vision segmenter → centroids →
// the stereo stage, against the renderer's exact ball centres. Acceptance: the 3-D RMSE
// at most 1% of the distance at every depth from 0.5 m to 4 m; the table (docs/ACCURACY.md)
// with the bound Z^2 sigma_d / (f B) from the disparity noise measured here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "render/stereo_renderer.h"
#include "render/truth_io.h"
#include "stereo/calibration_file.h"
#include "stereo/stereo_triangulator.h"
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

TEST(StereoAccuracy, DepthSweepWithinOnePercentOfDistance) {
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

    // One hue class per ball; the grey background never reaches the saturation floor.
    SegmenterConfig sc;
    sc.classes = {{HueWindow{245, 10, 120}, {}}, {HueWindow{70, 100, 120}, {}}, {HueWindow{150, 175, 120}, {}}};
    Segmenter segmenter[2] = {Segmenter(sc), Segmenter(sc)};
    std::vector<int> objectOfClass = {0, 1, 2};  // scene order: red, green, blue

    Image images[2] = {Image(640, 480, PixelFormat::kRgb24), Image(640, 480, PixelFormat::kRgb24)};
    Plane labels[2] = {Plane(640, 480), Plane(640, 480)};
    BlobList blobs(64);
    std::map<int, DepthBin> bins;  // by half-metre
    std::vector<StereoTarget> out(8);
    int measured = 0;
    for (int frame = 0; frame < scenario.frameCount; ++frame) {
        render::FrameTruth truth;
        renderer.render(frame, images[0], images[1], &truth, &labels[0], &labels[1]);
        TargetObservation obs[2][3];
        int count[2] = {0, 0};
        for (int k = 0; k < 2; ++k) {
            blobs.clear();
            ASSERT_EQ(segmenter[k].process(images[k].view(), Rect{}, blobs), 0);
            for (int cls = 0; cls < 3; ++cls) {
                const Blob* best = nullptr;
                for (const Blob& b : blobs)
                    if (b.cls == cls && (!best || b.area > best->area)) best = &b;
                // A ball cut by the image border has a biased centroid: not a measurement.
                const bool cut = best && (best->bbox.x <= 0 || best->bbox.y <= 0 || best->bbox.right() >= 640 ||
                                          best->bbox.bottom() >= 480);
                if (best && best->area >= 20 && !cut) obs[k][count[k]++] = {uint32_t(cls), {best->cx, best->cy}, 0.1};
            }
        }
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
    std::printf("depth sweep, %d frames, %d target measurements, f*B = %.2f px*m\n", scenario.frameCount, measured,
                g.fx * g.baseline);
    std::printf("  Z (m)      n   3-D RMSE (mm)   RMSE/Z   worst/Z   sigma_d (px)   bound Z^2 sd/(fB) (mm)\n");
    EXPECT_EQ(bins.size(), 7u);
    for (const auto& [index, bin] : bins) {
        const double zMid = 0.75 + 0.5 * index;
        const double rmse = std::sqrt(bin.sumSq / bin.n);
        const double sigmaD = std::sqrt(bin.disparityNoiseSq / bin.n);
        const double bound = zMid * zMid * sigmaD / (g.fx * g.baseline);
        std::printf("  %.1f-%.1f  %4d   %8.2f       %6.3f%%   %6.3f%%   %8.3f       %8.2f\n", zMid - 0.25, zMid + 0.25,
                    bin.n, rmse * 1e3, 100 * rmse / zMid, 100 * bin.worstRel, sigmaD, bound * 1e3);
        EXPECT_GE(bin.n, 10) << "z " << zMid;
        EXPECT_LT(rmse, 0.01 * (zMid - 0.25)) << "z " << zMid;
    }
    EXPECT_EQ(stereo.counters().epipolarRejected, 0u);
    EXPECT_FALSE(stereo.health().stats().drift) << formatEpipolarStats(stereo.health().stats());
    std::printf("  %s\n", formatEpipolarStats(stereo.health().stats()).c_str());
}

}  // namespace
}  // namespace st
