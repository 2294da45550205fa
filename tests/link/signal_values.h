#pragma once
// Hand-written view of each message's fields by signal name, the test's independent
// mapping between the C++ structs and the signal tables (spec header, DBC, PROTOCOL.md).

#include <cstdint>
#include <map>
#include <string>

#include "link/protocol/stereotrack_protocol.h"

namespace st::test {

using RawSignals = std::map<std::string, int64_t>;

inline void addVec(RawSignals& s, const char* prefix, const proto::Vec3& v) {
    s[std::string(prefix) + "X"] = v.x;
    s[std::string(prefix) + "Y"] = v.y;
    s[std::string(prefix) + "Z"] = v.z;
}

inline RawSignals rawSignals(const proto::Message& m) {
    using proto::MessageType;
    RawSignals s;
    switch (m.type) {
        case MessageType::kCommand:
            s = {{"Code", int(m.command.code)}, {"Arg", m.command.arg}};
            addVec(s, "Pos", m.command.position);
            break;
        case MessageType::kHeartbeat: {
            const auto& h = m.heartbeat;
            s = {{"Version", proto::kProtocolVersion}, {"Counter", h.counter}, {"Profile", int(h.profile)},
                 {"Armed", h.armed}, {"Tracking", h.tracking}, {"Health", h.health}, {"Fps", h.fps},
                 {"Errors", h.errors}};
            break;
        }
        case MessageType::kFrameInfo:
            s = {{"Sequence", m.frameInfo.sequence}, {"Age", m.frameInfo.age},
                 {"TargetCount", m.frameInfo.targetCount}, {"ObjectCount", m.frameInfo.objectCount}};
            break;
        case MessageType::kTargetPosition:
            s = {{"TargetId", m.targetPosition.targetId}, {"Seq", m.targetPosition.seq}};
            addVec(s, "Pos", m.targetPosition.position);
            break;
        case MessageType::kTargetVelocity:
            s = {{"TargetId", m.targetVelocity.targetId}, {"Seq", m.targetVelocity.seq}};
            addVec(s, "Vel", m.targetVelocity.velocity);
            break;
        case MessageType::kTargetStatus: {
            const auto& t = m.targetStatus;
            s = {{"TargetId", t.targetId}, {"Seq", t.seq},           {"State", int(t.state)},
                 {"Flags", t.flags},       {"Confidence", t.confidence}, {"Age", t.age},
                 {"Uncertainty", t.uncertainty}};
            break;
        }
        case MessageType::kObjectPosition:
            s = {{"ObjectId", m.objectPosition.objectId}, {"Seq", m.objectPosition.seq}};
            addVec(s, "Pos", m.objectPosition.position);
            break;
        case MessageType::kObjectOrientation: {
            const auto& o = m.objectOrientation;
            s = {{"ObjectId", o.objectId}, {"Seq", o.seq}, {"Roll", o.roll}, {"Pitch", o.pitch}, {"Yaw", o.yaw}};
            break;
        }
        case MessageType::kSetpoint:
            s = {{"Kind", int(m.setpoint.kind)}, {"Seq", m.setpoint.seq}};
            addVec(s, "Pos", m.setpoint.position);
            break;
        case MessageType::kSetpointGrip: {
            const auto& g = m.setpointGrip;
            s = {{"Kind", int(g.kind)},    {"Seq", g.seq},       {"Yaw", g.yaw},
                 {"Width", g.width},       {"Action", int(g.action)}, {"ObjectId", g.objectId}};
            break;
        }
        case MessageType::kTargetFd: {
            const auto& t = m.targetFd;
            s = {{"TargetId", t.targetId}, {"State", int(t.state)}, {"Flags", t.flags},
                 {"Confidence", t.confidence}, {"Sequence", t.sequence}, {"Age", t.age},
                 {"Uncertainty", t.uncertainty}};
            addVec(s, "Pos", t.position);
            addVec(s, "Vel", t.velocity);
            break;
        }
        case MessageType::kObjectFd: {
            const auto& o = m.objectFd;
            s = {{"ObjectId", o.objectId}, {"Seq", o.seq}, {"Roll", o.roll}, {"Pitch", o.pitch},
                 {"Yaw", o.yaw},           {"Age", o.age}};
            addVec(s, "Pos", o.position);
            break;
        }
        case MessageType::kSetpointFd: {
            const auto& g = m.setpointFd;
            s = {{"Kind", int(g.kind)}, {"Seq", g.seq}, {"Yaw", g.yaw}, {"Width", g.width},
                 {"Action", int(g.action)}, {"ObjectId", g.objectId}};
            addVec(s, "Pos", g.position);
            break;
        }
    }
    return s;
}

// Extracts an Intel (little-endian) signal from a payload.
inline int64_t extractSignal(const uint8_t* data, unsigned startBit, unsigned bitLength, bool isSigned) {
    uint64_t v = 0;
    for (unsigned i = 0; i < bitLength; ++i) {
        const unsigned bit = startBit + i;
        v |= uint64_t((data[bit / 8] >> (bit % 8)) & 1u) << i;
    }
    if (isSigned && bitLength < 64 && (v >> (bitLength - 1)) & 1u) v |= ~uint64_t(0) << bitLength;
    return int64_t(v);
}

}  // namespace st::test
