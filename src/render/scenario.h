#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/camera_model.h"
#include "render/scene.h"

namespace st::render {

// What a scenario exercises, so tests and reports can pick the relevant ones.
struct ScenarioTraits {
    bool crossing = false;        // same-colour targets merge in the image and separate
    bool fastMotion = false;      // >= 3 m/s at about 2 m, with reversals
    bool fullOcclusion = false;   // targets disappear behind a prop and come back
    bool illumination = false;    // lighting intensity changes over the sequence
    int maxMergedTargets = 0;     // most targets in one merged blob (Fig. 8 case d: 3)
};

// A rendered sequence: rig, timing and a scene whose objects move with time.
struct Scenario {
    std::string name;
    std::string description;
    ScenarioTraits traits;
    StereoRig rig;
    double fps = 30;
    int frameCount = 150;
    double exposure = 0.5;  // fraction of the frame interval the shutter is open (motion blur)
    Scene scene;

    double frameTime(int frame) const { return frame / fps; }
};

// Size and timing knobs every scenario honours (0 keeps the scenario's default).
struct ScenarioOptions {
    int width = 640;   // the focal length scales with the width (700 px at 640)
    int height = 480;
    int frameCount = 0;
};

// The default rig: f ~ 700 px at VGA, baseline 0.12 m, mild OpenCV distortion (barrel
// k1, k2, small tangential terms) that differs slightly between the cameras, and a
// right camera rotated by a fraction of a degree, as a real bolted rig is.
StereoRig defaultRig(int width = 640, int height = 480);

// The scenario library (names: scenarioNames()). Throws std::invalid_argument naming
// the unknown scenario and listing the known ones.
Scenario makeScenario(std::string_view name, const ScenarioOptions& options = {});
std::span<const std::string_view> scenarioNames();

// Scenario builders, one per file family (registered in scenario.cpp).
Scenario scenarioTposeHandsCrossFace(const ScenarioOptions&);
Scenario scenarioHandOverFace(const ScenarioOptions&);
Scenario scenarioHandsClapCross(const ScenarioOptions&);
Scenario scenarioFastSwings(const ScenarioOptions&);
Scenario scenarioFeetStepping(const ScenarioOptions&);
Scenario scenarioIlluminationHalf(const ScenarioOptions&);
Scenario scenarioGripperDistractors(const ScenarioOptions&);
Scenario scenarioThreeMerge(const ScenarioOptions&);
Scenario scenarioOccluderPass(const ScenarioOptions&);
Scenario scenarioDepthSweep(const ScenarioOptions&);

}  // namespace st::render
