#include "link/pose_frames.h"

#include "link/protocol/stereotrack_protocol_units.h"

namespace st::link {

size_t encodeFrame(const FramePoses& frame, Layout layout, int64_t sendNs, proto::Message* out, size_t capacity) {
    using namespace proto;
    if (capacity == 0) return 0;
    const uint16_t age = ageRawFromNs(sendNs - frame.captureNs);
    const size_t perTarget = layout == Layout::kClassic ? 3 : 1;
    const size_t fits = (capacity - 1) / perTarget;
    const size_t count = frame.targetCount < fits ? frame.targetCount : fits;
    size_t n = 0;
    out[n] = Message{};
    out[n].type = MessageType::kFrameInfo;
    out[n++].frameInfo = FrameInfo{frame.sequence, age, uint8_t(count > 255 ? 255 : count), frame.objectCount};
    for (size_t i = 0; i < count; ++i) {
        const TargetPose& t = frame.targets[i];
        const Vec3 p = positionRaw(t.position[0], t.position[1], t.position[2]);
        const Vec3 v = velocityRaw(t.velocity[0], t.velocity[1], t.velocity[2]);
        const uint8_t conf = confidenceRaw(t.confidence);
        const uint16_t unc = uncertaintyRaw(t.uncertainty);
        const auto seq8 = uint8_t(frame.sequence);
        if (layout == Layout::kFd) {
            out[n] = Message{};
            out[n].type = MessageType::kTargetFd;
            out[n++].targetFd = TargetFd{t.id, t.state, uint8_t(t.flags & 0x0F), conf, frame.sequence, age, unc, p, v};
            continue;
        }
        out[n] = Message{};
        out[n].type = MessageType::kTargetPosition;
        out[n++].targetPosition = TargetPosition{t.id, seq8, p};
        out[n] = Message{};
        out[n].type = MessageType::kTargetVelocity;
        out[n++].targetVelocity = TargetVelocity{t.id, seq8, v};
        out[n] = Message{};
        out[n].type = MessageType::kTargetStatus;
        out[n++].targetStatus = TargetStatus{t.id, seq8, t.state, uint8_t(t.flags & 0x0F), conf, age, unc};
    }
    return n;
}

}  // namespace st::link
