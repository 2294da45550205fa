#pragma once
// The protocol's layouts as data: every message's signals with bit position, width,
// scaling and unit. This table is the third description of the wire format next to the
// hand-written encoders (stereotrack_protocol.h) and docs/stereotrack.dbc; tests check
// that all three agree (tests/link/protocol_spec_test.cpp, dbc_test.cpp) and generate
// the tables in docs/PROTOCOL.md from it (protocol_doc_test.cpp). Freestanding.

#include <cstddef>
#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::proto::spec {

// Bit numbering as in DBC "@1" (Intel): startBit = byte * 8 + bit, counting from the LSB.
struct Signal {
    const char* name;
    uint16_t startBit;
    uint8_t bitLength;
    bool isSigned;
    double factor;  // physical = raw * factor + offset
    double offset;
    double minimum;  // physical range the encoder produces (saturation limits)
    double maximum;
    const char* unit;
    const char* description;
};

struct Message {
    const char* name;
    MessageType type;
    uint8_t length;
    bool fd;
    bool fromController;
    const Signal* signals;
    size_t signalCount;
    const char* description;
};

inline constexpr double kPosLsb = 0.000125, kPosMax = 4.095875;
inline constexpr double kVelLsb = 0.0005, kVelMax = 16.3835;
inline constexpr double kAngLsb = 0.0054931640625, kAngMin = -180.0, kAngMax = 179.9945068359375;
inline constexpr double kAgeLsb = 0.01, kAgeMax = 655.35;

#define ST_SIG_POS(name, bit, what) \
    {name, bit, 16, true, kPosLsb, 0, -kPosMax, kPosMax, "m", what}
#define ST_SIG_VEL(name, bit, what) \
    {name, bit, 16, true, kVelLsb, 0, -kVelMax, kVelMax, "m/s", what}
#define ST_SIG_ANG(name, bit, what) \
    {name, bit, 16, true, kAngLsb, 0, kAngMin, kAngMax, "deg", what}
#define ST_SIG_U8(name, bit, what) {name, bit, 8, false, 1, 0, 0, 255, "", what}
#define ST_SIG_AGE(bit) {"Age", bit, 16, false, kAgeLsb, 0, 0, kAgeMax, "ms", "capture -> send latency"}
#define ST_SIG_UNC(bit) \
    {"Uncertainty", bit, 16, false, kPosLsb, 0, 0, 8.191875, "m", "1-sigma position, worst axis"}

inline constexpr Signal kCommand[] = {
    {"Code", 0, 8, false, 1, 0, 1, 5, "", "1 select profile, 2 reinit targets, 3 set desired position, 4 arm, 5 disarm"},
    ST_SIG_U8("Arg", 8, "profile (code 1) or target id, 255 = all (code 2)"),
    ST_SIG_POS("PosX", 16, "desired position x (code 3)"),
    ST_SIG_POS("PosY", 32, "desired position y (code 3)"),
    ST_SIG_POS("PosZ", 48, "desired position z (code 3)"),
};
inline constexpr Signal kHeartbeat[] = {
    {"Version", 0, 8, false, 1, 0, 1, 1, "", "protocol version, 1"},
    ST_SIG_U8("Counter", 8, "+1 per heartbeat, wraps"),
    {"Profile", 16, 3, false, 1, 0, 0, 3, "", "0 none, 1 track, 2 mocap, 3 servo"},
    {"Armed", 19, 1, false, 1, 0, 0, 1, "", "outputs armed by the controller"},
    {"Tracking", 20, 1, false, 1, 0, 0, 1, "", "pipeline producing poses"},
    {"Health", 24, 8, false, 1, 0, 0, 255, "", "bit0 cam L, 1 cam R, 2 calib loaded, 3 calib consistent, 4 pairing synced"},
    {"Fps", 32, 16, false, 0.01, 0, 0, 655.35, "Hz", "processed frame pairs per second"},
    {"Errors", 48, 16, false, 1, 0, 0, 65535, "", "bit0 cam L lost, 1 cam R lost, 2 frames dropped, 3 CAN queue overflow, 4 CAN bus-off, 5 calibration, 6 serial framing, 7 pipeline overrun"},
};
inline constexpr Signal kFrameInfo[] = {
    {"Sequence", 0, 32, false, 1, 0, 0, 4294967295.0, "", "camera frame sequence number"},
    ST_SIG_AGE(32),
    ST_SIG_U8("TargetCount", 48, "targets sent for this frame"),
    ST_SIG_U8("ObjectCount", 56, "objects sent for this frame"),
};
inline constexpr Signal kTargetPosition[] = {
    ST_SIG_U8("TargetId", 0, "target identity, kept through crossings"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_POS("PosX", 16, "position x"),
    ST_SIG_POS("PosY", 32, "position y"),
    ST_SIG_POS("PosZ", 48, "position z"),
};
inline constexpr Signal kTargetVelocity[] = {
    ST_SIG_U8("TargetId", 0, "target identity"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_VEL("VelX", 16, "velocity x"),
    ST_SIG_VEL("VelY", 32, "velocity y"),
    ST_SIG_VEL("VelZ", 48, "velocity z"),
};
inline constexpr Signal kTargetStatus[] = {
    ST_SIG_U8("TargetId", 0, "target identity"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    {"State", 16, 4, false, 1, 0, 0, 4, "", "0 lost, 1 acquiring, 2 tracked, 3 predicted, 4 merged"},
    {"Flags", 20, 4, false, 1, 0, 0, 15, "", "bit0 seen left, 1 seen right, 2 crossing"},
    {"Confidence", 24, 8, false, 0.5, 0, 0, 100, "%", "track confidence"},
    ST_SIG_AGE(32),
    ST_SIG_UNC(48),
};
inline constexpr Signal kObjectPosition[] = {
    ST_SIG_U8("ObjectId", 0, "0 = gripper, else object"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_POS("PosX", 16, "position x"),
    ST_SIG_POS("PosY", 32, "position y"),
    ST_SIG_POS("PosZ", 48, "position z"),
};
inline constexpr Signal kObjectOrientation[] = {
    ST_SIG_U8("ObjectId", 0, "0 = gripper, else object"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_ANG("Roll", 16, "rotation about x (Z-Y-X order)"),
    ST_SIG_ANG("Pitch", 32, "rotation about y"),
    ST_SIG_ANG("Yaw", 48, "rotation about z"),
};
inline constexpr Signal kSetpoint[] = {
    {"Kind", 0, 8, false, 1, 0, 0, 4, "", "0 none, 1 approach, 2 pick, 3 place, 4 retreat"},
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_POS("PosX", 16, "gripper goal x"),
    ST_SIG_POS("PosY", 32, "gripper goal y"),
    ST_SIG_POS("PosZ", 48, "gripper goal z"),
};
inline constexpr Signal kSetpointGrip[] = {
    {"Kind", 0, 8, false, 1, 0, 0, 4, "", "as Setpoint"},
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_ANG("Yaw", 16, "gripper goal yaw"),
    {"Width", 32, 16, false, 0.01, 0, 0, 655.35, "mm", "jaw opening goal"},
    {"Action", 48, 8, false, 1, 0, 0, 2, "", "0 none, 1 open, 2 close"},
    ST_SIG_U8("ObjectId", 56, "object the setpoint refers to"),
};
inline constexpr Signal kTargetFd[] = {
    ST_SIG_U8("TargetId", 0, "target identity"),
    {"State", 8, 4, false, 1, 0, 0, 4, "", "as TargetStatus"},
    {"Flags", 12, 4, false, 1, 0, 0, 15, "", "as TargetStatus"},
    {"Confidence", 16, 8, false, 0.5, 0, 0, 100, "%", "track confidence"},
    {"Sequence", 32, 32, false, 1, 0, 0, 4294967295.0, "", "camera frame sequence number"},
    ST_SIG_AGE(64),
    ST_SIG_UNC(80),
    ST_SIG_POS("PosX", 96, "position x"),
    ST_SIG_POS("PosY", 112, "position y"),
    ST_SIG_POS("PosZ", 128, "position z"),
    ST_SIG_VEL("VelX", 144, "velocity x"),
    ST_SIG_VEL("VelY", 160, "velocity y"),
    ST_SIG_VEL("VelZ", 176, "velocity z"),
};
inline constexpr Signal kObjectFd[] = {
    ST_SIG_U8("ObjectId", 0, "0 = gripper, else object"),
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_POS("PosX", 16, "position x"),
    ST_SIG_POS("PosY", 32, "position y"),
    ST_SIG_POS("PosZ", 48, "position z"),
    ST_SIG_ANG("Roll", 64, "rotation about x"),
    ST_SIG_ANG("Pitch", 80, "rotation about y"),
    ST_SIG_ANG("Yaw", 96, "rotation about z"),
    ST_SIG_AGE(112),
};
inline constexpr Signal kSetpointFd[] = {
    {"Kind", 0, 8, false, 1, 0, 0, 4, "", "as Setpoint"},
    ST_SIG_U8("Seq", 8, "frame sequence, low 8 bits"),
    ST_SIG_POS("PosX", 16, "gripper goal x"),
    ST_SIG_POS("PosY", 32, "gripper goal y"),
    ST_SIG_POS("PosZ", 48, "gripper goal z"),
    ST_SIG_ANG("Yaw", 64, "gripper goal yaw"),
    {"Width", 80, 16, false, 0.01, 0, 0, 655.35, "mm", "jaw opening goal"},
    {"Action", 96, 8, false, 1, 0, 0, 2, "", "0 none, 1 open, 2 close"},
    ST_SIG_U8("ObjectId", 104, "object the setpoint refers to"),
};

#undef ST_SIG_POS
#undef ST_SIG_VEL
#undef ST_SIG_ANG
#undef ST_SIG_U8
#undef ST_SIG_AGE
#undef ST_SIG_UNC

#define ST_MSG(name, T, fd, ctl, sigs, what) \
    {name, T::kType, T::kLength, fd, ctl, sigs, sizeof(sigs) / sizeof(sigs[0]), what}
inline constexpr Message kMessages[] = {
    ST_MSG("Command", proto::Command, false, true, kCommand, "controller -> box command"),
    ST_MSG("Heartbeat", proto::Heartbeat, false, false, kHeartbeat, "box status, >= 10 Hz"),
    ST_MSG("FrameInfo", proto::FrameInfo, false, false, kFrameInfo, "per frame, before its targets"),
    ST_MSG("TargetPosition", proto::TargetPosition, false, false, kTargetPosition, "per target"),
    ST_MSG("TargetVelocity", proto::TargetVelocity, false, false, kTargetVelocity, "per target"),
    ST_MSG("TargetStatus", proto::TargetStatus, false, false, kTargetStatus, "per target"),
    ST_MSG("ObjectPosition", proto::ObjectPosition, false, false, kObjectPosition, "servo: gripper and objects"),
    ST_MSG("ObjectOrientation", proto::ObjectOrientation, false, false, kObjectOrientation, "servo: gripper and objects"),
    ST_MSG("Setpoint", proto::Setpoint, false, false, kSetpoint, "servo: pick/place goal position"),
    ST_MSG("SetpointGrip", proto::SetpointGrip, false, false, kSetpointGrip, "servo: goal yaw, jaw width, action"),
    ST_MSG("TargetFd", proto::TargetFd, true, false, kTargetFd, "CAN FD: whole target in one frame"),
    ST_MSG("ObjectFd", proto::ObjectFd, true, false, kObjectFd, "CAN FD: object pose and age"),
    ST_MSG("SetpointFd", proto::SetpointFd, true, false, kSetpointFd, "CAN FD: whole setpoint"),
};
#undef ST_MSG

}  // namespace st::proto::spec
