#pragma once
// Runs the tracker and the naive baseline side by side on a rendered scenario, with
// colours taught from clicks on the first frame as a user would, and scores both
// against the renderer's exact ground truth.

#include <string>
#include <vector>

#include "render/scenario.h"
#include "track/metrics.h"
#include "track/tracker.h"

namespace st::track::testing {

struct RunOptions {
    int cameras = 1;          // 1: left only, 2: both
    bool naive = true;        // also run the baseline
    int frameCount = 0;       // 0: the scenario's
    TrackerConfig base;       // motion and window parameters (targets/classes filled in)
};

struct CameraRun {
    TrackingMetrics tracker, naive;
    int64_t maxWindowArea = 0;       // largest per-target search window
    double meanWindowPixels = 0;     // segmented pixels per frame
    bool tposeInitialised = false;
};

struct ScenarioRun {
    std::string scenario;
    std::vector<std::string> targetNames;
    std::vector<CameraRun> cameras;
};

ScenarioRun runScenario(const std::string& name, const RunOptions& options = {});

// One line per target and camera, for test logs and the docs' tables.
std::string describe(const ScenarioRun& run);

}  // namespace st::track::testing
