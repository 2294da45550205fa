// Gripper pose from its blob: a rectangular marker rendered under perspective into a
// binary mask (what the vision stage's largest blob is), corners, quad, pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "servo/gripper_marker.h"

namespace st::servo {
namespace {

CameraIntrinsics camera() {
    CameraIntrinsics k;
    k.fx = 640;
    k.fy = 640;
    k.cx = 320;
    k.cy = 240;
    k.width = 640;
    k.height = 480;
    return k;
}

// Fills pixels whose centre's ray hits the marker rectangle (exact perspective).
Rect renderMarker(Plane& plane, const PlanePose& pose, const MarkerModel& m, const CameraIntrinsics& k) {
    const PlaneView v = plane.view();
    for (int y = 0; y < v.height; ++y) std::fill(v.row(y), v.row(y) + v.width, 0);
    // Only the projected rectangle's box (plus a margin) can be inside.
    int bx0 = v.width, by0 = v.height, bx1 = 0, by1 = 0;
    for (double sx : {-0.5, 0.5})
        for (double sy : {-0.5, 0.5}) {
            const Vec3 q = pose.R * Vec3(sx * m.width, sy * m.height, 0) + pose.t;
            const int px = int(k.fx * q.x() / q.z() + k.cx), py = int(k.fy * q.y() / q.z() + k.cy);
            bx0 = std::min(bx0, px - 2), by0 = std::min(by0, py - 2);
            bx1 = std::max(bx1, px + 3), by1 = std::max(by1, py + 3);
        }
    bx0 = std::max(bx0, 0), by0 = std::max(by0, 0), bx1 = std::min(bx1, v.width), by1 = std::min(by1, v.height);
    int x0 = v.width, y0 = v.height, x1 = -1, y1 = -1;
    const Mat3 rt = pose.R.transpose();
    const Vec3 c = -rt * pose.t;  // camera centre in marker frame
    for (int y = by0; y < by1; ++y)
        for (int x = bx0; x < bx1; ++x) {
            const Vec3 ray = rt * Vec3((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1);
            const double s = -c.z() / ray.z();
            const double px = c.x() + s * ray.x(), py = c.y() + s * ray.y();
            const bool in = s > 0 && std::abs(px) <= m.width / 2 && std::abs(py) <= m.height / 2;
            v.at(x, y) = in ? 255 : 0;
            if (in) {
                x0 = std::min(x0, x), y0 = std::min(y0, y);
                x1 = std::max(x1, x), y1 = std::max(y1, y);
            }
        }
    return Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

TEST(GripperMarker, PoseFromTheBlobMask) {
    std::mt19937 rng(61);
    std::uniform_real_distribution<double> u(-1, 1);
    const CameraIntrinsics k = camera();
    const MarkerModel model;
    GripperMarker marker(model, k, 640, 480);
    Plane plane(640, 480);
    std::vector<double> angles;
    double worstPos = 0;
    int ok = 0;
    const int kTrials = 40;
    for (int trial = 0; trial < kTrials; ++trial) {
        PlanePose truth;
        // Facing the camera, tilted up to 35 degrees, turned about its normal within
        // +-60 degrees (the marker's x axis stays "rightwards" in the image).
        truth.R = Eigen::AngleAxisd(0.6 * u(rng), Vec3(u(rng), u(rng), 0).normalized()).toRotationMatrix() *
                  Eigen::AngleAxisd(1.0 * u(rng), Vec3::UnitZ()).toRotationMatrix();
        truth.t = Vec3(0.1 * u(rng), 0.08 * u(rng), 0.5 + 0.1 * u(rng));
        const Rect bbox = renderMarker(plane, truth, model, k);
        PlanePoseResult pose;
        Point2 quad[4];
        if (!marker.estimate(plane.view(), bbox, pose, quad)) continue;
        ++ok;
        const double angle = Eigen::AngleAxisd(truth.R.transpose() * pose.pose.R).angle();
        angles.push_back(angle);
        worstPos = std::max(worstPos, (pose.pose.t - truth.t).norm());
        EXPECT_LT(pose.rmsPx, 1.0);
    }
    std::sort(angles.begin(), angles.end());
    const double median = angles[angles.size() / 2], worst = angles.back();
    std::printf("marker pose: %d/%d found, rotation median %.2f deg, worst %.2f deg, worst position %.1f mm\n",
                ok, kTrials, median * 180 / M_PI, worst * 180 / M_PI, worstPos * 1e3);
    EXPECT_EQ(ok, kTrials);
    // Four corners of a 60 x 40 mm marker at 0.5 m (about 75 x 50 px): the position is
    // well determined, the tilt less so (the planar pose's known weak direction).
    EXPECT_LT(median, 2.5 * M_PI / 180);
    EXPECT_LT(worst, 10 * M_PI / 180);
    EXPECT_LT(worstPos, 0.01);
}

TEST(GripperMarker, QuadOrderingAndSubPixelCorner) {
    // Candidates: a tilted rectangle's corners plus inner points that must not win.
    const Corner c[] = {{100, 50, 1}, {220, 70, 1}, {210, 130, 1}, {90, 110, 1}, {150, 90, 1}, {120, 80, 1}};
    Point2 q[4];
    ASSERT_TRUE(quadFromCorners(c, 6, q));
    EXPECT_EQ(q[0].x, 100);  // the long top side, pointing right, first
    EXPECT_EQ(q[1].x, 220);
    EXPECT_EQ(q[2].x, 210);
    EXPECT_EQ(q[3].x, 90);
    const Corner line[] = {{0, 0, 1}, {1, 1, 1}, {2, 2, 1}, {3, 3, 1}};
    EXPECT_FALSE(quadFromCorners(line, 4, q));
    // A white square whose corner lies on the pixel grid at (20.5, 20.5) (between pixels
    // 20 and 21): the refinement lands there from an integer start.
    Plane img(48, 48);
    for (int y = 21; y < 48; ++y)
        for (int x = 21; x < 48; ++x) img.view().at(x, y) = 255;
    const PlaneView v = img.view();
    const ImageView iv{v.data, v.width, v.height, v.stride, PixelFormat::kGrey, nullptr, 0};
    const Point2 r = refineCornerSubPix(iv, {22, 22});
    EXPECT_NEAR(r.x, 20.5, 0.1);
    EXPECT_NEAR(r.y, 20.5, 0.1);
}

}  // namespace
}  // namespace st::servo
