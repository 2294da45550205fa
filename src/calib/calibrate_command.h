#pragma once

#include <string>

namespace st {

// The calibrate command (st-calibrate and `stereotrack calibrate`): calibrates a stereo
// rig from image pairs of a pattern and writes the calibration file, or checks files
// the way the daemon loads them. argv holds the options only; `prog` names the command
// in messages. Returns the exit status: 0 done, 1 calibration or check failed, 2 usage.
int runCalibrateCommand(const std::string& prog, int argc, char** argv);

}  // namespace st
