#pragma once
// A recorded pose sequence in SI units (deterministic: three targets on Lissajous paths
// that leave the +-4.096 m range now and then, a gripper and a setpoint), the protocol
// messages the box sends for it, and the physical values an independent receiver must
// decode (in DBC units: m, m/s, deg, ms, %, mm), so every transport test checks
// "decoded equals input within quantization" the same way.

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "link/protocol/stereotrack_protocol.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st::test {

struct PoseSample {
    uint32_t frame;
    uint8_t id;
    double pos[3];  // m
    double vel[3];  // m/s
    double rpy[3];  // rad (objects only)
    proto::TargetState state;
    uint8_t flags;
    double confidence;   // 0..1
    double age;          // s
    double uncertainty;  // m
    double width;        // m (setpoints)
};

// One physical expectation per signal name, plus the message it belongs to.
struct ExpectedFrame {
    proto::Message message;
    std::map<std::string, double> physical;
};

inline PoseSample targetSample(uint32_t frame, uint8_t id) {
    const double t = frame / 60.0, k = 1.0 + id * 0.37;
    PoseSample s{};
    s.frame = frame;
    s.id = id;
    // Amplitudes above 4.096 m on x for target 2 exercise saturation.
    const double ax = id == 2 ? 4.6 : 1.5 + id;
    s.pos[0] = ax * std::sin(k * t);
    s.pos[1] = 0.8 * std::cos(1.3 * k * t) - 0.2;
    s.pos[2] = 2.0 + 1.2 * std::sin(0.7 * t + id);
    s.vel[0] = ax * k * std::cos(k * t) * (id == 1 ? 5 : 1);  // target 1 also saturates velocity
    s.vel[1] = -0.8 * 1.3 * k * std::sin(1.3 * k * t);
    s.vel[2] = 1.2 * 0.7 * std::cos(0.7 * t + id);
    s.state = proto::TargetState((frame / 7 + id) % (proto::kTargetStateMax + 1));
    s.flags = uint8_t((frame + id) % 8);
    s.confidence = 0.5 + 0.5 * std::sin(t + id);
    s.age = 0.004 + 0.0005 * ((frame * 7 + id) % 60);
    s.uncertainty = 0.0002 + 0.001 * id + 0.0001 * (frame % 13);
    return s;
}

inline PoseSample objectSample(uint32_t frame) {
    PoseSample s = targetSample(frame, 0);
    s.id = proto::kGripperObjectId;
    const double t = frame / 60.0;
    s.rpy[0] = 0.3 * std::sin(t);
    s.rpy[1] = -0.2 * std::cos(2 * t);
    s.rpy[2] = std::fmod(1.7 * t, 2 * proto::kPi) - proto::kPi + 0.01;  // sweeps the whole circle
    s.width = 0.002 + 0.08 * (0.5 + 0.5 * std::sin(3 * t));
    return s;
}

inline double clampTo(double v, double lim) { return v > lim ? lim : v < -lim ? -lim : v; }
inline double degrees(double rad) { return rad * 180.0 / proto::kPi; }

// The classic and FD messages for one target sample, with expectations.
inline std::vector<ExpectedFrame> targetFrames(const PoseSample& s) {
    using namespace proto;
    const double pmax = 32767.0 / kPositionRawPerMetre, vmax = 32767.0 / kVelocityRawPerMetrePerS;
    const Vec3 p = positionRaw(s.pos[0], s.pos[1], s.pos[2]);
    const Vec3 v = velocityRaw(s.vel[0], s.vel[1], s.vel[2]);
    const auto seq8 = uint8_t(s.frame);
    std::map<std::string, double> pos = {{"TargetId", s.id}, {"Seq", seq8}};
    std::map<std::string, double> vel = pos;
    for (int a = 0; a < 3; ++a) {
        const std::string axis(1, char('X' + a));
        pos["Pos" + axis] = clampTo(s.pos[a], pmax);
        vel["Vel" + axis] = clampTo(s.vel[a], vmax);
    }
    std::map<std::string, double> status = {{"TargetId", s.id},
                                            {"Seq", seq8},
                                            {"State", double(s.state)},
                                            {"Flags", s.flags},
                                            {"Confidence", s.confidence * 100},
                                            {"Age", s.age * 1000},
                                            {"Uncertainty", s.uncertainty}};
    std::map<std::string, double> fd = status;
    fd.erase("Seq");
    fd["Sequence"] = s.frame;
    for (const auto& [k, val] : pos)
        if (k.rfind("Pos", 0) == 0) fd[k] = val;
    for (const auto& [k, val] : vel)
        if (k.rfind("Vel", 0) == 0) fd[k] = val;

    std::vector<ExpectedFrame> out(4);
    out[0].message.type = MessageType::kTargetPosition;
    out[0].message.targetPosition = TargetPosition{s.id, seq8, p};
    out[0].physical = pos;
    out[1].message.type = MessageType::kTargetVelocity;
    out[1].message.targetVelocity = TargetVelocity{s.id, seq8, v};
    out[1].physical = vel;
    out[2].message.type = MessageType::kTargetStatus;
    out[2].message.targetStatus = TargetStatus{s.id,       seq8,         s.state,
                                               s.flags,    confidenceRaw(s.confidence),
                                               ageRaw(s.age), uncertaintyRaw(s.uncertainty)};
    out[2].physical = status;
    out[3].message.type = MessageType::kTargetFd;
    out[3].message.targetFd = TargetFd{s.id, s.state, s.flags, confidenceRaw(s.confidence), s.frame,
                                       ageRaw(s.age), uncertaintyRaw(s.uncertainty), p, v};
    out[3].physical = fd;
    return out;
}

// Gripper pose and a pick setpoint derived from it (classic and FD).
inline std::vector<ExpectedFrame> objectFrames(const PoseSample& s) {
    using namespace proto;
    const double pmax = 32767.0 / kPositionRawPerMetre;
    const Vec3 p = positionRaw(s.pos[0], s.pos[1], s.pos[2]);
    const auto seq8 = uint8_t(s.frame);
    std::map<std::string, double> pos = {{"ObjectId", s.id}, {"Seq", seq8}};
    for (int a = 0; a < 3; ++a) pos[std::string("Pos") + char('X' + a)] = clampTo(s.pos[a], pmax);
    std::map<std::string, double> rot = {{"ObjectId", s.id}, {"Seq", seq8}, {"Roll", degrees(s.rpy[0])},
                                         {"Pitch", degrees(s.rpy[1])}, {"Yaw", degrees(s.rpy[2])}};
    std::map<std::string, double> objFd = pos;
    for (const char* k : {"Roll", "Pitch", "Yaw"}) objFd[k] = rot[k];
    objFd["Age"] = s.age * 1000;
    std::map<std::string, double> sp = {{"Kind", double(SetpointKind::kPick)}, {"Seq", seq8}};
    for (int a = 0; a < 3; ++a) sp[std::string("Pos") + char('X' + a)] = pos[std::string("Pos") + char('X' + a)];
    std::map<std::string, double> grip = {{"Kind", double(SetpointKind::kPick)}, {"Seq", seq8},
                                          {"Yaw", degrees(s.rpy[2])},           {"Width", s.width * 1000},
                                          {"Action", double(GripAction::kClose)}, {"ObjectId", 1}};
    std::map<std::string, double> spFd = sp;
    for (const char* k : {"Yaw", "Width", "Action", "ObjectId"}) spFd[k] = grip[k];

    std::vector<ExpectedFrame> out(6);
    out[0].message.type = MessageType::kObjectPosition;
    out[0].message.objectPosition = ObjectPosition{s.id, seq8, p};
    out[0].physical = pos;
    out[1].message.type = MessageType::kObjectOrientation;
    out[1].message.objectOrientation =
        ObjectOrientation{s.id, seq8, angleRaw(s.rpy[0]), angleRaw(s.rpy[1]), angleRaw(s.rpy[2])};
    out[1].physical = rot;
    out[2].message.type = MessageType::kObjectFd;
    out[2].message.objectFd = ObjectFd{s.id, seq8, p, angleRaw(s.rpy[0]), angleRaw(s.rpy[1]),
                                       angleRaw(s.rpy[2]), ageRaw(s.age)};
    out[2].physical = objFd;
    out[3].message.type = MessageType::kSetpoint;
    out[3].message.setpoint = Setpoint{SetpointKind::kPick, seq8, p};
    out[3].physical = sp;
    out[4].message.type = MessageType::kSetpointGrip;
    out[4].message.setpointGrip = SetpointGrip{SetpointKind::kPick, seq8, angleRaw(s.rpy[2]),
                                               widthRaw(s.width), GripAction::kClose, 1};
    out[4].physical = grip;
    out[5].message.type = MessageType::kSetpointFd;
    out[5].message.setpointFd = SetpointFd{SetpointKind::kPick, seq8, p, angleRaw(s.rpy[2]),
                                           widthRaw(s.width), GripAction::kClose, 1};
    out[5].physical = spFd;
    return out;
}

inline ExpectedFrame heartbeatFrame(uint32_t n) {
    using namespace proto;
    ExpectedFrame f;
    const double fps = 30 + (n % 40) * 0.7;
    f.message.type = MessageType::kHeartbeat;
    f.message.heartbeat = Heartbeat{uint8_t(n), Profile::kServo, n % 2 == 0, true, 0x1F, fpsRaw(fps),
                                    uint16_t(n % 3 == 0 ? kErrorFramesDropped : 0)};
    f.physical = {{"Version", 1},           {"Counter", double(uint8_t(n))},
                  {"Profile", 3},           {"Armed", double(n % 2 == 0)},
                  {"Tracking", 1},          {"Health", 0x1F},
                  {"Fps", fps},             {"Errors", n % 3 == 0 ? double(kErrorFramesDropped) : 0}};
    return f;
}

// The whole recording: per frame a FrameInfo, every target (classic + FD), the gripper
// object and setpoint, and a heartbeat every sixth frame.
inline std::vector<ExpectedFrame> recordedSequence(uint32_t frames, uint8_t targets) {
    using namespace proto;
    std::vector<ExpectedFrame> out;
    for (uint32_t f = 0; f < frames; ++f) {
        const uint32_t seq = 1000 + f;
        if (f % 6 == 0) out.push_back(heartbeatFrame(f / 6));
        ExpectedFrame info;
        info.message.type = MessageType::kFrameInfo;
        const double age = 0.003 + 0.0001 * (f % 50);
        info.message.frameInfo = FrameInfo{seq, ageRaw(age), targets, 1};
        info.physical = {{"Sequence", seq}, {"Age", age * 1000}, {"TargetCount", targets}, {"ObjectCount", 1}};
        out.push_back(info);
        for (uint8_t id = 0; id < targets; ++id)
            for (auto& e : targetFrames(targetSample(seq, id))) out.push_back(e);
        for (auto& e : objectFrames(objectSample(seq))) out.push_back(e);
    }
    return out;
}

}  // namespace st::test
