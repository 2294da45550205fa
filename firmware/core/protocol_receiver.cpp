#include "core/protocol_receiver.h"

namespace st::fw {

ProtocolReceiver::ProtocolReceiver(const ReceiverConfig& config, GripperController& controller)
    : cfg_(config), controller_(controller) {}

void ProtocolReceiver::onCanFrame(uint32_t nowUs, const proto::CanFrame& frame) {
    proto::Message m{};
    const proto::DecodeStatus s = proto::decodeCanFrame(cfg_.baseId, proto::Receiver::kController, frame, m);
    if (s == proto::DecodeStatus::kNotForUs || s == proto::DecodeStatus::kWrongDirection) {
        ++counters_.notForUs;
        return;
    }
    if (s != proto::DecodeStatus::kOk) {
        ++counters_.rejected;
        return;
    }
    dispatch(nowUs, m);
}

void ProtocolReceiver::onSerialByte(uint32_t nowUs, uint8_t byte) {
    proto::Message m{};
    if (deframer_.push(byte, m)) {
        if (m.type == proto::MessageType::kCommand) {
            ++counters_.notForUs;
            return;
        }
        dispatch(nowUs, m);
    }
}

void ProtocolReceiver::dispatch(uint32_t nowUs, const proto::Message& m) {
    if (m.node != cfg_.boxNode) {
        ++counters_.otherNode;
        return;
    }
    ++counters_.accepted;
    using proto::MessageType;
    switch (m.type) {
        case MessageType::kHeartbeat: {
            const proto::Heartbeat& h = m.heartbeat;
            if (haveHeartbeat_) counters_.heartbeatsMissed += uint8_t(h.counter - lastHeartbeat_.counter - 1);
            haveHeartbeat_ = true;
            lastHeartbeat_ = h;
            controller_.onHeartbeat(nowUs, h.armed, (h.errors & kBoxFaultErrors) != 0);
            break;
        }
        case MessageType::kObjectPosition:
            onPose(nowUs, m.objectPosition.objectId, m.objectPosition.position);
            break;
        case MessageType::kObjectFd: onPose(nowUs, m.objectFd.objectId, m.objectFd.position); break;
        case MessageType::kSetpoint:
            if (m.setpoint.kind != proto::SetpointKind::kNone) {
                const auto& p = m.setpoint.position;
                controller_.onSetpoint(Vec3i{p.x, p.y, p.z});
            }
            break;
        case MessageType::kSetpointGrip:
            if (m.setpointGrip.kind != proto::SetpointKind::kNone)
                onGrip(m.setpointGrip.action, m.setpointGrip.width);
            break;
        case MessageType::kSetpointFd:
            if (m.setpointFd.kind != proto::SetpointKind::kNone) {
                const auto& p = m.setpointFd.position;
                controller_.onSetpoint(Vec3i{p.x, p.y, p.z});
                onGrip(m.setpointFd.action, m.setpointFd.width);
            }
            break;
        // Targets and frame info are for other profiles; the gripper ignores them.
        case MessageType::kFrameInfo:
        case MessageType::kTargetPosition:
        case MessageType::kTargetVelocity:
        case MessageType::kTargetStatus:
        case MessageType::kObjectOrientation:
        case MessageType::kTargetFd:
        case MessageType::kCommand: break;
    }
}

void ProtocolReceiver::onPose(uint32_t nowUs, uint8_t objectId, const proto::Vec3& p) {
    if (objectId != proto::kGripperObjectId) return;
    if (p.x == proto::kNotAvailable || p.y == proto::kNotAvailable || p.z == proto::kNotAvailable) {
        ++counters_.posesUnavailable;  // stays stale; the pose timeout will hold
        return;
    }
    controller_.onGripperPose(nowUs, Vec3i{p.x, p.y, p.z});
}

void ProtocolReceiver::onGrip(proto::GripAction action, uint16_t width) {
    using Goal = GripperController::JawGoal;
    if (action == proto::GripAction::kOpen) controller_.onJawGoal(Goal::kOpen, 0);
    if (action == proto::GripAction::kClose) controller_.onJawGoal(Goal::kClose, width);
}

bool ProtocolReceiver::pollOutgoing(uint32_t nowUs, proto::CanFrame& out) {
    if (!wantArmed_ || !haveHeartbeat_ || lastHeartbeat_.armed) return false;
    if (armSentOnce_ && uint32_t(nowUs - lastArmSentUs_) < cfg_.armRetryUs) return false;
    armSentOnce_ = true;
    lastArmSentUs_ = nowUs;
    ++counters_.commandsSent;
    out = proto::toCanFrame(proto::CanAddress{cfg_.baseId, cfg_.boxNode},
                            proto::Command{proto::CommandCode::kArm, 0, proto::Vec3{0, 0, 0}});
    return true;
}

}  // namespace st::fw
