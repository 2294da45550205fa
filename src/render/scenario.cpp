#include "render/scenario.h"

#include <Eigen/Geometry>
#include <array>
#include <stdexcept>

namespace st::render {

StereoRig defaultRig(int width, int height) {
    const double scale = width / 640.0;
    StereoRig rig;
    CameraIntrinsics& l = rig.left;
    l.fx = 700.0 * scale;
    l.fy = 700.6 * scale;
    l.cx = (width - 1) / 2.0 + 3.2 * scale;
    l.cy = (height - 1) / 2.0 - 2.1 * scale;
    l.dist = {-0.11, 0.06, 0.0008, -0.0005, -0.01, 0, 0, 0};
    l.width = width;
    l.height = height;
    CameraIntrinsics& r = rig.right;
    r.fx = 703.5 * scale;
    r.fy = 703.9 * scale;
    r.cx = (width - 1) / 2.0 - 2.4 * scale;
    r.cy = (height - 1) / 2.0 + 1.7 * scale;
    r.dist = {-0.10, 0.05, -0.0006, 0.0004, 0.0, 0, 0, 0};
    r.width = width;
    r.height = height;
    // Right camera 0.12 m to the right, toed in by 0.3 degrees, with a little pitch and roll.
    const double deg = M_PI / 180;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(-0.3 * deg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.15 * deg, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(0.1 * deg, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    const Eigen::Vector3d centre(0.12, 0.0008, -0.0015);  // right camera centre, left frame
    const Eigen::Vector3d T = -R * centre;
    for (int i = 0; i < 9; ++i) rig.leftToRight.R[i] = R(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) rig.leftToRight.T[i] = T[i];
    return rig;
}

namespace {

struct Entry {
    std::string_view name;
    Scenario (*build)(const ScenarioOptions&);
};

constexpr std::array kScenarios{
    Entry{"tpose_hands_cross_face", scenarioTposeHandsCrossFace},
    Entry{"hand_over_face", scenarioHandOverFace},
    Entry{"hands_clap_cross", scenarioHandsClapCross},
    Entry{"fast_swings", scenarioFastSwings},
    Entry{"feet_stepping", scenarioFeetStepping},
    Entry{"illumination_half", scenarioIlluminationHalf},
    Entry{"gripper_distractors", scenarioGripperDistractors},
    Entry{"three_merge", scenarioThreeMerge},
    Entry{"occluder_pass", scenarioOccluderPass},
    Entry{"depth_sweep", scenarioDepthSweep},
};

constexpr auto kNames = [] {
    std::array<std::string_view, kScenarios.size()> names{};
    for (size_t i = 0; i < kScenarios.size(); ++i) names[i] = kScenarios[i].name;
    return names;
}();

}  // namespace

std::span<const std::string_view> scenarioNames() { return kNames; }

Scenario makeScenario(std::string_view name, const ScenarioOptions& options) {
    if (options.width < 16 || options.height < 16)
        throw std::invalid_argument("scenario image size must be at least 16x16");
    for (const Entry& e : kScenarios) {
        if (e.name != name) continue;
        Scenario s = e.build(options);
        s.name = std::string(name);
        s.rig = defaultRig(options.width, options.height);
        if (options.frameCount > 0) s.frameCount = options.frameCount;
        return s;
    }
    std::string known;
    for (std::string_view n : kNames) known += (known.empty() ? "" : ", ") + std::string(n);
    throw std::invalid_argument("unknown scenario '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace st::render
