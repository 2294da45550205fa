#pragma once

// Stereo calibration files (OpenCV FileStorage YAML or XML), read and written without
// OpenCV, each value checked before the daemon may use it.
//
// Two layouts are read:
//  - our single file: image_width, image_height, K1, D1, K2, D2, R, T (metres), and
//    optionally R1, R2, P1, P2, Q (rectification), rms, epipolar_error;
//  - the pair that OpenCV's stereo_calib sample writes: intrinsics.yml (M1 D1 M2 D2) and
//    extrinsics.yml (R T R1 R2 P1 P2 Q). These hold no image size and T is in the unit of
//    the board's squares, so both are given in CalibrationLoadOptions.
// Anything unusable throws FileFormatError: "FILE:LINE: key 'K': what is wrong".

#include <limits>
#include <optional>
#include <string>

#include "core/camera_model.h"
#include "stereo/file_storage.h"
#include "stereo/rectification.h"

namespace st {

struct StereoCalibration {
    StereoRig rig;  // intrinsics with their image size; leftToRight.T in metres
    // As stored in the file; when absent, computeRectification(rig) supplies one.
    std::optional<Rectification> rectification;
    double rms = std::numeric_limits<double>::quiet_NaN();             // px, if recorded
    double epipolarError = std::numeric_limits<double>::quiet_NaN();   // px, if recorded
    std::string source;  // the file(s) it came from, for status and messages

    // The stored rectification, or one computed from the rig.
    Rectification rectificationOrComputed() const {
        return rectification ? *rectification : computeRectification(rig);
    }
};

struct CalibrationLoadOptions {
    // The image size the cameras deliver. A file made for another size is refused.
    // 0 x 0: take it from the file (the stereo_calib pair has none, so it is required there).
    int imageWidth = 0;
    int imageHeight = 0;
    // Metres per unit of T in the stereo_calib pair (its square size, e.g. 0.025).
    double lengthUnitMetres = 1.0;
};

// Our single file (YAML or XML, recognised from its content).
StereoCalibration loadStereoCalibration(const std::string& path,
                                        const CalibrationLoadOptions& options = {});

// The intrinsics.yml + extrinsics.yml pair of OpenCV's stereo_calib sample.
StereoCalibration loadStereoCalibrationPair(const std::string& intrinsicsPath,
                                            const std::string& extrinsicsPath,
                                            const CalibrationLoadOptions& options);

// The same from parsed documents (the pair may be one document given twice).
StereoCalibration parseStereoCalibration(const FsDocument& doc,
                                         const CalibrationLoadOptions& options = {});
StereoCalibration parseStereoCalibrationPair(const FsDocument& intrinsics,
                                             const FsDocument& extrinsics,
                                             const CalibrationLoadOptions& options);

// Writes the single-file layout; YAML or XML by the name's extension (.yml/.yaml/.xml).
// The calibration is validated first: a bad one is refused, not written.
void saveStereoCalibration(const StereoCalibration& calibration, const std::string& path);
std::string serializeStereoCalibration(const StereoCalibration& calibration, StorageFormat format);

// The checks loading applies, for calibrations built in memory (e.g. by the calibrate
// command). Throws FileFormatError naming `source` and the offending key.
void validateStereoCalibration(const StereoCalibration& calibration, const std::string& source);

}  // namespace st
