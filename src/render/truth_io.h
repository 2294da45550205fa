#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "render/scenario.h"
#include "render/stereo_renderer.h"

namespace st::render {

// The rig as an OpenCV FileStorage YAML file: K1 D1 K2 D2 (intrinsics and distortion of
// the left and right camera), R T (left-to-right, X_r = R X_l + T, metres), image_width,
// image_height. cv::FileStorage reads it back bit-exactly (17 significant digits).
void writeCalibrationYaml(std::ostream& out, const StereoRig& rig);

// One row per frame and object: time, role, colour class, the 3-D centre in the left
// camera frame, and per camera the projection, in-image flag, silhouette and visible
// pixel counts and the names of objects whose visible regions touch it ('|'-separated).
void writeTruthCsvHeader(std::ostream& out);
void writeTruthCsvRows(std::ostream& out, const Scenario& scenario, const FrameTruth& truth);

// The objects of the scenario: name, role, colour class, shape, linear RGB albedo and the
// 8-bit RGB a camera sees under full light, and where to click on each in the first left
// frame (its projection), for teaching colours.
void writeObjectsCsv(std::ostream& out, const Scenario& scenario, const FrameTruth& firstFrame);

std::string_view roleName(Role role);

}  // namespace st::render
