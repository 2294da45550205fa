#include "core/gripper_controller.h"

namespace st::fw {

namespace {
constexpr uint8_t kSafetyHolds = kHoldNoHeartbeat | kHoldNoPose | kHoldDisarmed | kHoldBoxError;
constexpr uint32_t kMaxStepUs = 100'000;

// Units per second times microseconds, in Q16.16 units.
constexpr int64_t advanceQ16(int64_t perSecond, uint32_t dtUs) {
    return (perSecond * int64_t(dtUs) * kQ16One) / 1'000'000;
}
}  // namespace

GripperController::GripperController(const ControllerConfig& config) : cfg_(config) {
    out_.hold = kHoldNoHeartbeat | kHoldNoPose | kHoldNoSetpoint;
    out_.jaw = JawState::kIdle;
}

void GripperController::onHeartbeat(uint32_t nowUs, bool armed, bool boxFault) {
    haveHeartbeat_ = true;
    lastHeartbeatUs_ = nowUs;
    armed_ = armed;
    boxFault_ = boxFault;
}

void GripperController::onGripperPose(uint32_t nowUs, const Vec3i& measured) {
    havePose_ = true;
    lastPoseUs_ = nowUs;
    measured_ = measured;
}

void GripperController::onSetpoint(const Vec3i& goal) {
    for (int a = 0; a < 3; ++a) goal_[a] = clamp(goal[a], cfg_.workspaceMin[a], cfg_.workspaceMax[a]);
    haveGoal_ = true;
}

void GripperController::onJawGoal(JawGoal goal, int32_t width) {
    jawGoal_ = goal;
    if (goal == JawGoal::kOpen) jawTarget_ = cfg_.maxJawWidth;
    if (goal == JawGoal::kClose) jawTarget_ = clamp(width > 0 ? width : cfg_.closedWidth, 0, cfg_.maxJawWidth);
}

uint8_t GripperController::holdReasons(uint32_t nowUs) const {
    uint8_t h = kHoldNone;
    if (!haveHeartbeat_ || uint32_t(nowUs - lastHeartbeatUs_) > cfg_.heartbeatTimeoutUs) h |= kHoldNoHeartbeat;
    if (!havePose_ || uint32_t(nowUs - lastPoseUs_) > cfg_.poseTimeoutUs) h |= kHoldNoPose;
    if (haveHeartbeat_ && !armed_) h |= kHoldDisarmed;
    if (haveHeartbeat_ && boxFault_) h |= kHoldBoxError;
    if (!haveGoal_) h |= kHoldNoSetpoint;
    return h;
}

void GripperController::stepJaw(uint32_t dtUs) {
    if (jawGoal_ == JawGoal::kNone) return;
    const int64_t target = int64_t(jawTarget_) * kQ16One;
    const int64_t maxStep = advanceQ16(cfg_.jawSpeed, dtUs);
    const int64_t diff = target - jawQ16_;
    jawQ16_ += diff > maxStep ? maxStep : diff < -maxStep ? -maxStep : diff;
    out_.jawWidth = int32_t(jawQ16_ / kQ16One);
    const bool arrived = jawQ16_ == target;
    if (jawGoal_ == JawGoal::kOpen) out_.jaw = arrived ? JawState::kOpen : JawState::kOpening;
    else out_.jaw = arrived ? JawState::kClosed : JawState::kClosing;
}

const ControllerOutput& GripperController::step(uint32_t nowUs, uint32_t dtUs) {
    if (dtUs > kMaxStepUs) dtUs = kMaxStepUs;
    if (!started_ && havePose_) {
        // Start from where the arm is, not from the origin.
        for (int a = 0; a < 3; ++a) {
            const int32_t p = clamp(measured_[a], cfg_.workspaceMin[a], cfg_.workspaceMax[a]);
            positionQ16_[a] = int64_t(p) * kQ16One;
            out_.position[a] = p;
        }
        started_ = true;
    }
    const uint8_t hold = holdReasons(nowUs);
    if ((hold & kSafetyHolds) != 0 && (out_.hold & kSafetyHolds) == 0) ++holdTransitions_;
    out_.hold = hold;
    if (hold != kHoldNone || !started_) {
        out_.velocity = Vec3i{};
        // A safety hold freezes the jaw too; merely having no setpoint does not.
        if ((hold & kSafetyHolds) == 0) stepJaw(dtUs);
        return out_;
    }

    Vec3i desired{};
    for (int a = 0; a < 3; ++a)
        desired[a] = clamp(mulQ16(int64_t(goal_[a]) - measured_[a], cfg_.kpQ16), -int32_t(cfg_.maxSpeed),
                           int32_t(cfg_.maxSpeed));
    desired = limitLength(desired, cfg_.maxSpeed);
    const auto maxDv = uint32_t((uint64_t(cfg_.maxAccel) * dtUs) / 1'000'000);
    Vec3i dv{desired.x - out_.velocity.x, desired.y - out_.velocity.y, desired.z - out_.velocity.z};
    dv = limitLength(dv, maxDv);
    for (int a = 0; a < 3; ++a) {
        int32_t v = out_.velocity[a] + dv[a];
        int64_t p = positionQ16_[a] + advanceQ16(v, dtUs);
        const int64_t lo = int64_t(cfg_.workspaceMin[a]) * kQ16One;
        const int64_t hi = int64_t(cfg_.workspaceMax[a]) * kQ16One;
        // At a workspace face the command stops there instead of winding up beyond it.
        if (p < lo || p > hi) {
            p = p < lo ? lo : hi;
            v = 0;
        }
        positionQ16_[a] = p;
        out_.velocity[a] = v;
        out_.position[a] = int32_t(p / kQ16One);
    }
    stepJaw(dtUs);
    return out_;
}

}  // namespace st::fw
