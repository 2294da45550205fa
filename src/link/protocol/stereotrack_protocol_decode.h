#pragma once
// Decoding, the message union and CAN addressing of the stereotrack wire protocol.
// Part of stereotrack_protocol.h (include that); freestanding like it.

#include <cstddef>
#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::proto {

// ---------------------------------------------------------------- decode
// Each checks the exact length and the enum ranges, and fills `out` only on kOk.
namespace detail {
constexpr bool stateValid(uint8_t packed) { return (packed & 0x0Fu) <= kTargetStateMax; }
constexpr TargetState unpackState(uint8_t packed) { return TargetState(packed & 0x0Fu); }
constexpr uint8_t unpackFlags(uint8_t packed) { return uint8_t(packed >> 4); }
}  // namespace detail

constexpr DecodeStatus decode(const uint8_t* in, size_t len, Heartbeat& out) {
    if (len != Heartbeat::kLength) return DecodeStatus::kWrongLength;
    if (in[0] != kProtocolVersion) return DecodeStatus::kVersionMismatch;
    if ((in[2] & 0x07u) > kProfileMax) return DecodeStatus::kBadValue;
    out = Heartbeat{in[1],      Profile(in[2] & 0x07u), (in[2] & 0x08u) != 0,    (in[2] & 0x10u) != 0,
                    in[3],      detail::get16(in + 4),  detail::get16(in + 6)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, FrameInfo& out) {
    if (len != FrameInfo::kLength) return DecodeStatus::kWrongLength;
    out = FrameInfo{detail::get32(in), detail::get16(in + 4), in[6], in[7]};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, TargetPosition& out) {
    if (len != TargetPosition::kLength) return DecodeStatus::kWrongLength;
    out = TargetPosition{in[0], in[1], detail::getVec(in + 2)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, TargetVelocity& out) {
    if (len != TargetVelocity::kLength) return DecodeStatus::kWrongLength;
    out = TargetVelocity{in[0], in[1], detail::getVec(in + 2)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, TargetStatus& out) {
    if (len != TargetStatus::kLength) return DecodeStatus::kWrongLength;
    if (!detail::stateValid(in[2]) || in[3] > kConfidenceMax) return DecodeStatus::kBadValue;
    out = TargetStatus{in[0], in[1], detail::unpackState(in[2]), detail::unpackFlags(in[2]),
                       in[3], detail::get16(in + 4), detail::get16(in + 6)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, ObjectPosition& out) {
    if (len != ObjectPosition::kLength) return DecodeStatus::kWrongLength;
    out = ObjectPosition{in[0], in[1], detail::getVec(in + 2)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, ObjectOrientation& out) {
    if (len != ObjectOrientation::kLength) return DecodeStatus::kWrongLength;
    out = ObjectOrientation{in[0], in[1], detail::getS16(in + 2), detail::getS16(in + 4),
                            detail::getS16(in + 6)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, Setpoint& out) {
    if (len != Setpoint::kLength) return DecodeStatus::kWrongLength;
    if (in[0] > kSetpointKindMax) return DecodeStatus::kBadValue;
    out = Setpoint{SetpointKind(in[0]), in[1], detail::getVec(in + 2)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, SetpointGrip& out) {
    if (len != SetpointGrip::kLength) return DecodeStatus::kWrongLength;
    if (in[0] > kSetpointKindMax || in[6] > kGripActionMax) return DecodeStatus::kBadValue;
    out = SetpointGrip{SetpointKind(in[0]), in[1], detail::getS16(in + 2), detail::get16(in + 4),
                       GripAction(in[6]), in[7]};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, Command& out) {
    if (len != Command::kLength) return DecodeStatus::kWrongLength;
    if (in[0] < kCommandCodeMin || in[0] > kCommandCodeMax) return DecodeStatus::kBadValue;
    if (CommandCode(in[0]) == CommandCode::kSelectProfile && in[1] > kProfileMax)
        return DecodeStatus::kBadValue;
    out = Command{CommandCode(in[0]), in[1], detail::getVec(in + 2)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, TargetFd& out) {
    if (len != TargetFd::kLength) return DecodeStatus::kWrongLength;
    if (!detail::stateValid(in[1]) || in[2] > kConfidenceMax) return DecodeStatus::kBadValue;
    out = TargetFd{in[0],
                   detail::unpackState(in[1]),
                   detail::unpackFlags(in[1]),
                   in[2],
                   detail::get32(in + 4),
                   detail::get16(in + 8),
                   detail::get16(in + 10),
                   detail::getVec(in + 12),
                   detail::getVec(in + 18)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, ObjectFd& out) {
    if (len != ObjectFd::kLength) return DecodeStatus::kWrongLength;
    out = ObjectFd{in[0],
                   in[1],
                   detail::getVec(in + 2),
                   detail::getS16(in + 8),
                   detail::getS16(in + 10),
                   detail::getS16(in + 12),
                   detail::get16(in + 14)};
    return DecodeStatus::kOk;
}
constexpr DecodeStatus decode(const uint8_t* in, size_t len, SetpointFd& out) {
    if (len != SetpointFd::kLength) return DecodeStatus::kWrongLength;
    if (in[0] > kSetpointKindMax || in[12] > kGripActionMax) return DecodeStatus::kBadValue;
    out = SetpointFd{SetpointKind(in[0]), in[1], detail::getVec(in + 2), detail::getS16(in + 8),
                     detail::get16(in + 10), GripAction(in[12]), in[13]};
    return DecodeStatus::kOk;
}

// ---------------------------------------------------------------- any message
struct Message {
    MessageType type;
    uint8_t node;  // CAN node id (or serial packet node byte) of the box
    union {
        Heartbeat heartbeat;
        FrameInfo frameInfo;
        TargetPosition targetPosition;
        TargetVelocity targetVelocity;
        TargetStatus targetStatus;
        ObjectPosition objectPosition;
        ObjectOrientation objectOrientation;
        Setpoint setpoint;
        SetpointGrip setpointGrip;
        Command command;
        TargetFd targetFd;
        ObjectFd objectFd;
        SetpointFd setpointFd;
    };
};

// Payload length of a message type, 0 if the type is unknown.
constexpr uint8_t payloadLength(MessageType t) {
    switch (t) {
        case MessageType::kTargetFd: return TargetFd::kLength;
        case MessageType::kObjectFd: return ObjectFd::kLength;
        case MessageType::kSetpointFd: return SetpointFd::kLength;
        case MessageType::kCommand:
        case MessageType::kHeartbeat:
        case MessageType::kFrameInfo:
        case MessageType::kTargetPosition:
        case MessageType::kTargetVelocity:
        case MessageType::kTargetStatus:
        case MessageType::kObjectPosition:
        case MessageType::kObjectOrientation:
        case MessageType::kSetpoint:
        case MessageType::kSetpointGrip: return 8;
    }
    return 0;
}

// Decodes a payload of the given type; out.type is set on kOk, out.node is left alone.
constexpr DecodeStatus decodePayload(MessageType t, const uint8_t* in, size_t len, Message& out) {
    DecodeStatus s = DecodeStatus::kUnknownType;
    switch (t) {
        case MessageType::kCommand: s = decode(in, len, out.command); break;
        case MessageType::kHeartbeat: s = decode(in, len, out.heartbeat); break;
        case MessageType::kFrameInfo: s = decode(in, len, out.frameInfo); break;
        case MessageType::kTargetPosition: s = decode(in, len, out.targetPosition); break;
        case MessageType::kTargetVelocity: s = decode(in, len, out.targetVelocity); break;
        case MessageType::kTargetStatus: s = decode(in, len, out.targetStatus); break;
        case MessageType::kObjectPosition: s = decode(in, len, out.objectPosition); break;
        case MessageType::kObjectOrientation: s = decode(in, len, out.objectOrientation); break;
        case MessageType::kSetpoint: s = decode(in, len, out.setpoint); break;
        case MessageType::kSetpointGrip: s = decode(in, len, out.setpointGrip); break;
        case MessageType::kTargetFd: s = decode(in, len, out.targetFd); break;
        case MessageType::kObjectFd: s = decode(in, len, out.objectFd); break;
        case MessageType::kSetpointFd: s = decode(in, len, out.setpointFd); break;
    }
    if (s == DecodeStatus::kOk) out.type = t;
    return s;
}

// Encodes any message's payload; returns its length (0 for an unknown type).
constexpr size_t encodePayload(const Message& m, uint8_t* out) {
    switch (m.type) {
        case MessageType::kCommand: return encode(m.command, out);
        case MessageType::kHeartbeat: return encode(m.heartbeat, out);
        case MessageType::kFrameInfo: return encode(m.frameInfo, out);
        case MessageType::kTargetPosition: return encode(m.targetPosition, out);
        case MessageType::kTargetVelocity: return encode(m.targetVelocity, out);
        case MessageType::kTargetStatus: return encode(m.targetStatus, out);
        case MessageType::kObjectPosition: return encode(m.objectPosition, out);
        case MessageType::kObjectOrientation: return encode(m.objectOrientation, out);
        case MessageType::kSetpoint: return encode(m.setpoint, out);
        case MessageType::kSetpointGrip: return encode(m.setpointGrip, out);
        case MessageType::kTargetFd: return encode(m.targetFd, out);
        case MessageType::kObjectFd: return encode(m.objectFd, out);
        case MessageType::kSetpointFd: return encode(m.setpointFd, out);
    }
    return 0;
}

// ---------------------------------------------------------------- CAN addressing
inline constexpr uint16_t kDefaultBaseId = 0x100;
inline constexpr uint8_t kMaxNodes = 16;
inline constexpr uint8_t kTypeSlots = 32;  // ids per node block
inline constexpr uint16_t kMaxStandardId = 0x7FF;

struct CanAddress {
    uint16_t baseId;
    uint8_t nodeId;
};

constexpr bool isValid(CanAddress a) {
    return a.nodeId < kMaxNodes && uint32_t(a.baseId) + uint32_t(a.nodeId + 1) * kTypeSlots - 1 <=
                                       kMaxStandardId;
}
constexpr uint32_t canId(CanAddress a, MessageType t) {
    return uint32_t(a.baseId) + uint32_t(a.nodeId) * kTypeSlots + uint32_t(t);
}

// A CAN or CAN FD frame as both ends see it (the Linux side converts to struct can_frame
// / canfd_frame). len is the data length in bytes (0..8 classic, up to 64 FD).
struct CanFrame {
    uint32_t id;  // 11-bit standard identifier
    uint8_t len;
    bool fd;
    uint8_t data[64];
};

template <class T>
constexpr CanFrame toCanFrame(CanAddress a, const T& m) {
    CanFrame f{canId(a, T::kType), T::kLength, T::kLength > 8, {}};
    encode(m, f.data);
    return f;
}

// Which end decodes: a box accepts only Commands, a controller everything else.
enum class Receiver : uint8_t { kController, kBox };

// Decodes a frame addressed to any node of the block starting at baseId. On kOk,
// out.node is the sender's (or, for commands, the addressed box's) node id.
constexpr DecodeStatus decodeCanFrame(uint16_t baseId, Receiver who, const CanFrame& f,
                                      Message& out) {
    if (f.id < baseId || f.id >= uint32_t(baseId) + uint32_t(kMaxNodes) * kTypeSlots ||
        f.id > kMaxStandardId)
        return DecodeStatus::kNotForUs;
    const uint32_t rel = f.id - baseId;
    const auto type = MessageType(rel % kTypeSlots);
    if (payloadLength(type) == 0) return DecodeStatus::kUnknownType;
    if ((type == MessageType::kCommand) != (who == Receiver::kBox))
        return DecodeStatus::kWrongDirection;
    if (f.len > sizeof(f.data)) return DecodeStatus::kWrongLength;
    const DecodeStatus s = decodePayload(type, f.data, f.len, out);
    if (s == DecodeStatus::kOk) out.node = uint8_t(rel / kTypeSlots);
    return s;
}

}  // namespace st::proto
