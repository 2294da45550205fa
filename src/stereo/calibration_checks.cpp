#include "stereo/calibration_checks.h"

#include <cmath>
#include <cstdio>

#include "stereo/undistort.h"

namespace st {
namespace {

// Tolerances. Files written by OpenCV keep 17 digits; 'f' (float) matrices keep ~7, so
// structural checks allow 1e-5 and reject only real inconsistencies.
constexpr double kRotationTolerance = 1e-5;     // |R^T R - I| and rectification angles (rad)
constexpr double kMinBaselineM = 1e-3;          // 1 mm .. 10 m between the cameras
constexpr double kMaxBaselineM = 10.0;
constexpr double kMaxRigAngleRad = M_PI / 2;    // cameras of a stereo pair face the same way

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

class Checker {
public:
    Checker(const StereoCalibration& c, const std::function<KeyOrigin(std::string_view)>& origin)
        : c_(c), origin_(origin) {}

    [[noreturn]] void fail(std::string_view key, const std::string& reason) const {
        const KeyOrigin o = origin_(key);
        throw FileFormatError(o.file, o.line, o.key.empty() ? std::string(key) : o.key, reason);
    }

    void imageSize() const {
        const auto& l = c_.rig.left;
        const auto& r = c_.rig.right;
        for (const CameraIntrinsics* cam : {&l, &r})
            if (cam->width < 16 || cam->height < 16 || cam->width > 32768 || cam->height > 32768)
                fail("image_width", "image size " + std::to_string(cam->width) + "x" +
                                        std::to_string(cam->height) + " is outside 16..32768 pixels");
        if (l.width != r.width || l.height != r.height)
            fail("image_width", "left and right image sizes differ");
    }

    void camera(const CameraIntrinsics& cam, const char* kKey, const char* dKey) const {
        for (double v : {cam.fx, cam.fy, cam.cx, cam.cy})
            if (!std::isfinite(v)) fail(kKey, "camera matrix holds a non-finite value");
        for (double v : cam.dist)
            if (!std::isfinite(v)) fail(dKey, "distortion holds a non-finite value");
        if (!(cam.fx > 0) || !(cam.fy > 0))
            fail(kKey, "focal lengths must be positive (fx = " + fmt(cam.fx) + ", fy = " + fmt(cam.fy) + ")");
        const double size = std::max(cam.width, cam.height);
        // 0.1x the image size is beyond any fisheye; 100x beyond any telephoto.
        for (double f : {cam.fx, cam.fy})
            if (f < 0.1 * size || f > 100 * size)
                fail(kKey, "focal length " + fmt(f) + " px is implausible for a " +
                               std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                               " image (expected " + fmt(0.1 * size) + ".." + fmt(100 * size) + ")");
        if (cam.fx / cam.fy > 2 || cam.fy / cam.fx > 2)
            fail(kKey, "pixel aspect fx/fy = " + fmt(cam.fx / cam.fy) + " is implausible (0.5..2)");
        if (cam.cx < 0 || cam.cx > cam.width || cam.cy < 0 || cam.cy > cam.height)
            fail(kKey, "principal point (" + fmt(cam.cx) + ", " + fmt(cam.cy) + ") lies outside the " +
                           std::to_string(cam.width) + "x" + std::to_string(cam.height) + " image");
        distortionInvertible(cam, dKey);
    }

    // The lens model must map the image one-to-one: undistortion converges everywhere on
    // a grid over the image and keeps the grid's order (no folding).
    void distortionInvertible(const CameraIntrinsics& cam, const char* dKey) const {
        constexpr int kCols = 17, kRows = 13;
        Point2 prevRow[kCols];
        for (int j = 0; j < kRows; ++j) {
            Point2 prev{};
            for (int i = 0; i < kCols; ++i) {
                const Point2 px{(cam.width - 1) * double(i) / (kCols - 1),
                                (cam.height - 1) * double(j) / (kRows - 1)};
                const UndistortResult u = undistortExact(cam, px);
                const bool folds = (i > 0 && !(u.normalized.x > prev.x)) ||
                                   (j > 0 && !(u.normalized.y > prevRow[i].y));
                if (!u.converged || folds)
                    fail(dKey, "the distortion model cannot be inverted at pixel (" + fmt(px.x) + ", " +
                                   fmt(px.y) + ") of the " + std::to_string(cam.width) + "x" +
                                   std::to_string(cam.height) +
                                   " image (the lens model folds over): implausible coefficients");
                prev = u.normalized;
                prevRow[i] = u.normalized;
            }
        }
    }

    void rotation(const Mat3& R, const char* key, const char* what) const {
        for (double v : R)
            if (!std::isfinite(v)) fail(key, std::string(what) + " holds a non-finite value");
        const double e = orthonormalityError(R);
        if (e > kRotationTolerance)
            fail(key, std::string(what) + " is not a rotation: max |R^T R - I| = " + fmt(e) +
                          " (tolerance " + fmt(kRotationTolerance) + ")");
        if (determinant(R) < 0)
            fail(key, std::string(what) + " has determinant -1: a reflection, not a rotation");
    }

    void extrinsics() const {
        const Mat3& R = c_.rig.leftToRight.R;
        rotation(R, "R", "R");
        const double angle = norm(vectorFromRotation(R));
        if (angle > kMaxRigAngleRad)
            fail("R", "the cameras are turned " + fmt(angle * 180 / M_PI) +
                          " degrees apart: not a stereo pair (at most 90)");
        const auto& T = c_.rig.leftToRight.T;
        for (double v : T)
            if (!std::isfinite(v)) fail("T", "holds a non-finite value");
        const double b = norm(Vec3{T[0], T[1], T[2]});
        if (b < kMinBaselineM || b > kMaxBaselineM)
            fail("T", "baseline |T| = " + fmt(b) + " m is implausible (expected " + fmt(kMinBaselineM) +
                          ".." + fmt(kMaxBaselineM) + " m); is T in metres?");
        // Only side-by-side rigs, with the right camera on the right: the rectified
        // baseline runs along -x of the right camera.
        const Vec3 c2 = multiply(transpose(R), Vec3{-T[0], -T[1], -T[2]});  // right centre
        if (std::fabs(c2[1]) > std::fabs(c2[0]))
            fail("T", "the cameras are stacked vertically; only side-by-side rigs are supported");
        if (c2[0] < 0)
            fail("T", "the right camera sits to the left of the left one (T.x > 0): left and "
                      "right are swapped");
    }

    void rectification(bool checkQ) const {
        if (!c_.rectification) return;
        const Rectification& r = *c_.rectification;
        rotation(r.R1, "R1", "R1");
        rotation(r.R2, "R2", "R2");
        for (const auto* P : {&r.P1, &r.P2})
            for (double v : *P)
                if (!std::isfinite(v)) fail(P == &r.P1 ? "P1" : "P2", "holds a non-finite value");
        const auto& P1 = r.P1;
        const auto& P2 = r.P2;
        if (std::fabs(P2[7]) > std::fabs(P2[3]))
            fail("P2", "describes a vertical (top-bottom) rectification; only side-by-side rigs "
                       "are supported");
        auto zero = [&](double v, double scale) { return std::fabs(v) <= 1e-9 * scale; };
        for (const auto* P : {&P1, &P2}) {
            const char* key = P == &P1 ? "P1" : "P2";
            const auto& p = *P;
            const double f = std::fabs(p[0]);
            if (!(p[0] > 0) || !(p[5] > 0))
                fail(key, "rectified focal lengths must be positive");
            if (!zero(p[1], f) || !zero(p[4], f) || !zero(p[8], f) || !zero(p[9], f) ||
                p[10] != 1 || !zero(p[11], f) || !zero(p[7], f) || (P == &P1 && !zero(p[3], f)))
                fail(key, "a rectified projection has the form [f 0 cx tx; 0 f cy 0; 0 0 1 0]"
                          " (tx = 0 for P1)");
            const double size = std::max(c_.rig.left.width, c_.rig.left.height);
            if (p[0] < 0.1 * size || p[0] > 100 * size)
                fail(key, "rectified focal length " + fmt(p[0]) + " px is implausible");
        }
        auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-9 * std::fabs(a); };
        if (!same(P1[0], P2[0]) || !same(P1[5], P2[5]) || !same(P1[6], P2[6]))
            fail("P2", "P1 and P2 must share f and cy (rectified images have common rows)");
        if (std::fabs(P2[3]) < 1e-12 * P2[0]) fail("P2", "has no baseline term P2[0][3]");

        // Consistency with R, T: the rectified cameras must be parallel (R2 * R = R1)...
        const Mat3& R = c_.rig.leftToRight.R;
        const double misalign = rotationAngleBetween(r.R1, multiply(r.R2, R));
        if (misalign > kRotationTolerance)
            fail("R2", "R1, R2 and R disagree: the rectified cameras differ by " +
                           fmt(misalign * 180 / M_PI) + " degrees (R2 * R must equal R1)");
        // ... and the baseline must lie along the rectified rows with P2's length.
        const auto& T = c_.rig.leftToRight.T;
        const Vec3 t2 = multiply(r.R2, Vec3{T[0], T[1], T[2]});
        const double b = norm(t2);
        if (std::hypot(t2[1], t2[2]) > kRotationTolerance * b)
            fail("R2", "R2 does not align the baseline T with the image rows");
        const double tx = P2[3] / P2[0];
        if (std::fabs(tx - t2[0]) > 1e-5 * b)
            fail("P2", "baseline term P2[0][3]/f = " + fmt(tx) + " disagrees with R2*T = " +
                           fmt(t2[0]) + " (same unit as T)");
        if (checkQ) {
            const auto expected = disparityToDepthMatrix(P1, P2);
            for (int i = 0; i < 16; ++i)
                if (!std::isfinite(r.Q[i]) ||
                    std::fabs(r.Q[i] - expected[i]) > 1e-6 * std::fmax(1.0, std::fabs(expected[i])))
                    fail("Q", "Q[" + std::to_string(i / 4) + "][" + std::to_string(i % 4) + "] = " +
                                  fmt(r.Q[i]) + " does not match P1/P2 (expected " + fmt(expected[i]) +
                                  ")");
        }
    }

    void metadata() const {
        auto check = [&](double v, const char* key) {
            if (std::isnan(v)) return;  // not recorded
            if (!std::isfinite(v) || v < 0 || v > 100)
                fail(key, "must be a pixel error in 0..100, found " + fmt(v));
        };
        check(c_.rms, "rms");
        check(c_.epipolarError, "epipolar_error");
    }

private:
    const StereoCalibration& c_;
    const std::function<KeyOrigin(std::string_view)>& origin_;
};

}  // namespace

void checkCalibration(const StereoCalibration& c, bool checkQ,
                      const std::function<KeyOrigin(std::string_view key)>& origin) {
    const Checker check(c, origin);
    check.imageSize();
    check.camera(c.rig.left, "K1", "D1");
    check.camera(c.rig.right, "K2", "D2");
    check.extrinsics();
    check.rectification(checkQ);
    check.metadata();
}

}  // namespace st
