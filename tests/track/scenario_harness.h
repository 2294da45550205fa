#pragma once
// Runs the tracker and the naive baseline side by side on a rendered scenario, with
// colours taught from clicks on the first frame as a user would, and scores both
// against the renderer's exact ground truth.

#include <map>
#include <string>
#include <vector>

#include "render/scenario.h"
#include "render/stereo_renderer.h"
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
    // Per target, for the report: median offset of its own region's centroid (the truth
    // scored against) from its centre's projection while alone.
    std::vector<Point2> offset;
};

struct ScenarioRun {
    std::string scenario;
    std::vector<std::string> targetNames;
    std::vector<CameraRun> cameras;
};

ScenarioRun runScenario(const std::string& name, const RunOptions& options = {});

// The scenario's targets (scene order) and colour classes (order of first appearance).
struct ScenarioTargets {
    std::vector<int> objectOf;           // per target: scene object index
    std::map<std::string, int> classOf;  // colour class name -> class index
    std::vector<int> classTarget;        // per class: the first target of it
    std::vector<std::string> names;
};
ScenarioTargets targetsOf(const render::Scenario& scenario);

// A tracker configuration for camera `cam` of the rendered scenario: colour classes
// taught from clicks on the first frame, one target per scene target (body parts by
// name); `firstPositions` gets each target's click in the first frame (its projection, or
// the centroid of what shows of it when that is outside the image).
TrackerConfig taughtConfig(const render::StereoRenderer& renderer, int cam, const TrackerConfig& base = {},
                           std::vector<Point2>* firstPositions = nullptr);

// One line per target and camera, for test logs and the docs' tables.
std::string describe(const ScenarioRun& run);

}  // namespace st::track::testing
