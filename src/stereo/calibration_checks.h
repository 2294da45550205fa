#pragma once

// Internal: the plausibility and consistency checks every calibration passes before use,
// shared by the file loaders (which know lines) and validateStereoCalibration().

#include <functional>
#include <string>
#include <string_view>

#include "stereo/calibration_file.h"

namespace st {

struct KeyOrigin {
    std::string file;
    int line = 0;
    std::string key;  // the key as spelled in the file (M1 for K1), empty: as asked
};

// Throws FileFormatError at origin(key) for the first problem found. `checkQ`: whether Q
// came from the file (and so must agree with P1/P2).
void checkCalibration(const StereoCalibration& c, bool checkQ,
                      const std::function<KeyOrigin(std::string_view key)>& origin);

}  // namespace st
