#pragma once
// The reference controller's control law, hardware-free and fixed-point.
//
// Inputs (from the box, via ProtocolReceiver): heartbeats, the measured gripper position
// (ObjectPosition of object 0), the setpoint position and the jaw goal (width + action).
// Output every control tick: a Cartesian position command for the arm's own joint
// servo, its velocity, and a jaw width command with the open/close state.
//
// Law: visual servoing on the measured gripper position. The velocity command is
// Kp * (setpoint - measured), limited in length (max speed) and in change per tick (max
// acceleration); the position command integrates it and is clamped to the workspace box
// (range limit); the setpoint itself is clamped to the workspace before use. The jaw
// width moves towards its goal at a limited rate within [0, max width].
//
// Safe hold: when the last valid heartbeat is older than heartbeatTimeoutUs, the last
// gripper pose older than poseTimeoutUs, the box reports itself disarmed or a camera
// lost, the controller stops: the velocity command drops to zero at once, the position
// command freezes where it is and the jaw keeps its width (an object in the gripper is
// not dropped). It resumes when fresh heartbeats and poses arrive again.

#include <cstdint>

#include "core/fixed_point.h"

namespace st::fw {

struct ControllerConfig {
    uint32_t heartbeatTimeoutUs;
    uint32_t poseTimeoutUs;
    int32_t kpQ16;           // 1/s in Q16.16
    uint32_t maxSpeed;       // position units (0.125 mm) per second
    uint32_t maxAccel;       // position units per second^2
    Vec3i workspaceMin;      // position units
    Vec3i workspaceMax;
    int32_t maxJawWidth;     // jaw units (0.01 mm)
    int32_t jawSpeed;        // jaw units per second
    int32_t closedWidth;     // jaw width commanded by a close without a width
};

// A reasonable default: 250 mm/s, 2 m/s^2, Kp 4/s, +-0.5 m x/y, 0.1..1.2 m z, 80 mm jaw.
constexpr ControllerConfig defaultControllerConfig() {
    return ControllerConfig{250'000,
                            100'000,
                            4 * kQ16One,
                            2'000,
                            16'000,
                            Vec3i{-4'000, -4'000, 800},
                            Vec3i{4'000, 4'000, 9'600},
                            8'000,
                            10'000,
                            0};
}

// Why the controller holds (bit set = condition present).
enum HoldReason : uint8_t {
    kHoldNone = 0,
    kHoldNoHeartbeat = 1u << 0,
    kHoldNoPose = 1u << 1,
    kHoldDisarmed = 1u << 2,
    kHoldBoxError = 1u << 3,
    kHoldNoSetpoint = 1u << 4,
};

enum class JawState : uint8_t { kIdle, kOpening, kClosing, kOpen, kClosed };

struct ControllerOutput {
    Vec3i position;   // arm position command
    Vec3i velocity;   // units per second
    int32_t jawWidth; // jaw command
    JawState jaw;
    uint8_t hold;     // HoldReason bits, 0 = moving under control
};

class GripperController {
public:
    explicit GripperController(const ControllerConfig& config);

    // Inputs, each stamped with the receive time (us, free-running, may wrap).
    // boxFault: the box reports a condition that makes its poses untrustworthy.
    void onHeartbeat(uint32_t nowUs, bool armed, bool boxFault);
    void onGripperPose(uint32_t nowUs, const Vec3i& measured);
    void onSetpoint(const Vec3i& goal);
    enum class JawGoal : uint8_t { kNone, kOpen, kClose };
    void onJawGoal(JawGoal goal, int32_t width);

    // One control period; dtUs is the time since the previous call (<= 100 ms honoured).
    const ControllerOutput& step(uint32_t nowUs, uint32_t dtUs);

    const ControllerOutput& output() const { return out_; }
    const ControllerConfig& config() const { return cfg_; }
    uint32_t holdTransitions() const { return holdTransitions_; }

private:
    uint8_t holdReasons(uint32_t nowUs) const;
    void stepJaw(uint32_t dtUs);

    ControllerConfig cfg_;
    ControllerOutput out_{};
    int64_t positionQ16_[3] = {};  // integrated position command, Q16.16 position units
    Vec3i measured_{};
    Vec3i goal_{};
    bool haveGoal_ = false;
    bool havePose_ = false;
    bool haveHeartbeat_ = false;
    bool started_ = false;
    bool armed_ = false;
    bool boxFault_ = false;
    int64_t jawQ16_ = 0;
    uint32_t lastHeartbeatUs_ = 0;
    uint32_t lastPoseUs_ = 0;
    JawGoal jawGoal_ = JawGoal::kNone;
    int32_t jawTarget_ = 0;
    uint32_t holdTransitions_ = 0;
};

}  // namespace st::fw
