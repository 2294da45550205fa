#pragma once

#include <array>
#include <string>
#include <vector>

namespace st {

// A stereo sequence rendered by src/render with exact ground truth, written as a
// replayable recording: DIR/left/NNNNNN.ppm, DIR/right/..., DIR/calibration.yml (the
// rendered rig, distortion included), DIR/truth.csv and DIR/stereotrackd.toml, which
// replays it with one target per scenario target, each taught by a click on its
// projection in the first left frame. The demo's default input.
struct RenderedSequence {
    std::string dir;
    std::string config;  // DIR/stereotrackd.toml
    int frames = 0;
    std::vector<std::string> targets;  // target names, config order
    // truth[frame][target]: centre in the left camera frame, metres
    std::vector<std::vector<std::array<double, 3>>> truth;
};

// Renders `scenario` (src/render's library) into `dir` unless a complete rendering of
// the same scenario, size and frame count is already there. Returns false and sets
// `error` for an unknown scenario or an unwritable folder.
bool renderSequence(const std::string& scenario, int frames, int width, int height, const std::string& dir,
                    RenderedSequence& out, std::string& error);

// The default place for rendered sequences: $XDG_CACHE_HOME/stereotrack, else
// ~/.cache/stereotrack, else /tmp/stereotrack-cache.
std::string renderCacheDir();

}  // namespace st
