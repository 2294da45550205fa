#pragma once

// Shared fixtures for the stereo tests: a plausible rig like the renderer's (f ~ 700 px,
// 0.12 m baseline, 640x480, mild distortion, a slightly turned right camera) and helpers.

#include <gtest/gtest.h>

#include <stdlib.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <random>
#include <string>

#include "stereo/calibration_file.h"
#include "stereo/geometry.h"

namespace st::test {

// A folder of this test process's own (tests of several worktrees share /tmp and may run
// at the same time), removed with its contents when the process ends.
inline const std::string& scratchDir() {
    struct Folder {
        std::string path;
        Folder() {
            const char* base = std::getenv("TMPDIR");
            std::string pattern = std::string(base && *base ? base : "/tmp") + "/stereotrack-stereo-XXXXXX";
            if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
            path = pattern;
        }
        ~Folder() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Folder folder;
    return folder.path;
}

inline StereoRig makeRig(double baseline = 0.12, bool distorted = true) {
    StereoRig rig;
    rig.left = CameraIntrinsics{702.5, 700.1, 321.3, 238.7, {}, 640, 480};
    rig.right = CameraIntrinsics{698.2, 697.4, 317.9, 242.2, {}, 640, 480};
    if (distorted) {
        rig.left.dist = {-0.21, 0.09, 0.0011, -0.0007, -0.012, 0, 0, 0};
        rig.right.dist = {-0.19, 0.07, -0.0004, 0.0009, -0.008, 0, 0, 0};
    }
    rig.leftToRight.R = rotationFromVector({0.004, -0.012, 0.003});
    // Right camera 0.12 m to the right of the left one: X_right = R X_left + T, T = -R c.
    const Vec3 c{baseline, 0.002, -0.001};
    const Vec3 t = multiply(rig.leftToRight.R, c);
    rig.leftToRight.T = {-t[0], -t[1], -t[2]};
    return rig;
}

inline StereoCalibration makeCalibration(bool withRectification = true) {
    StereoCalibration c;
    c.rig = makeRig();
    if (withRectification) c.rectification = computeRectification(c.rig);
    c.rms = 0.31;
    c.epipolarError = 0.22;
    c.source = "test rig";
    return c;
}

// Runs `f`, expecting FileFormatError whose message contains every one of `parts`.
inline void expectFormatError(const std::function<void()>& f, std::initializer_list<std::string> parts) {
    try {
        f();
        ADD_FAILURE() << "no error thrown, expected one mentioning '" << *parts.begin() << "'";
    } catch (const FileFormatError& e) {
        for (const std::string& p : parts)
            EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
                << "message '" << e.what() << "' lacks '" << p << "'";
    }
}

// A point in front of the rig, inside both images.
inline Vec3 randomVisiblePoint(std::mt19937& rng, const StereoRig& rig, double zMin, double zMax) {
    std::uniform_real_distribution<double> uz(zMin, zMax), uu(0.05, 0.95);
    for (;;) {
        const double z = uz(rng);
        const double x = (uu(rng) * rig.left.width - rig.left.cx) / rig.left.fx * z;
        const double y = (uu(rng) * rig.left.height - rig.left.cy) / rig.left.fy * z;
        const auto pr = rig.leftToRight.apply({x, y, z});
        double u = 0, v = 0;
        if (rig.right.project(pr, u, v) && u > 0 && u < rig.right.width && v > 0 && v < rig.right.height)
            return {x, y, z};
    }
}

}  // namespace st::test
