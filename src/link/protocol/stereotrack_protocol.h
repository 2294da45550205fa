#pragma once
// stereotrack wire protocol, version 1.
//
// One definition shared by the daemon (src/link) and the reference gripper-controller
// firmware (firmware/). Freestanding C++20: no heap, no exceptions, no library beyond
// <cstdint>/<cstddef>, so it builds unchanged with arm-none-eabi-gcc for a Cortex-M4
// without FPU. The controller side only ever touches the raw integer fields; the
// floating-point helpers at the end are for the daemon and tests.
//
// Conventions (every message):
// - Little-endian, fields byte-aligned unless a bit field is stated (bit 0 = LSB).
// - Fixed point; each field's unit is "raw * LSB". Signed 16-bit physical fields reserve
//   -32768 as "not available" (kNotAvailable); encoders saturate to +-32767 instead.
//   Unsigned fields saturate at their maximum (0xFFFF means ">= max").
// - Frame of reference for positions: metres in the box's output frame (the left
//   camera's optical frame x right, y down, z forward, or the robot base frame when the
//   box is configured with a transform).
// - Timestamps: frames carry the camera frame sequence number (`seq`, low 8 bits on
//   classic CAN, full 32 bits in FrameInfo and in CAN FD frames) and the frame age:
//   time from the exposure's monotonic timestamp to the moment the frame was handed to
//   the transport (capture -> send latency), LSB 10 us.
// - Reserved bits/bytes are sent as 0 and ignored on receipt; enum values outside the
//   listed ones make the decoder reject the frame (DecodeStatus::kBadValue).
// - The protocol version is carried in every Heartbeat and in every serial packet; a
//   receiver of another version rejects them, so a version mismatch looks like a lost
//   heartbeat to the controller and it holds.
//
// CAN addressing: 11-bit identifiers, id = baseId + nodeId * 32 + MessageType.
// Default baseId 0x100; nodeId 0..15 lets several boxes share one bus (a lower node id
// wins arbitration). A configuration must keep baseId + nodeId * 32 + 31 <= 0x7FF.
// Classic CAN messages are 8 data bytes (DLC 8); the *Fd messages need CAN FD
// (DLC 16 or 24). Commands (MessageType::kCommand) travel from the controller to the box
// on the box's own node block.
//
// Units summary (LSB and range):
//   position      int16  0.125 mm          +-4.095875 m
//   velocity      int16  0.5 mm/s          +-16.3835 m/s
//   angle         int16  pi/32768 rad      [-pi, pi) (binary angle, wraps, no saturation)
//   uncertainty   uint16 0.125 mm          0 .. 8.191875 m
//   width         uint16 0.01 mm           0 .. 655.35 mm (gripper jaw opening)
//   age           uint16 10 us             0 .. 655.35 ms
//   confidence    uint8  0.5 %             0 .. 100 % (raw 0..200)
//   fps           uint16 0.01 Hz           0 .. 655.35 Hz
//
// docs/PROTOCOL.md and docs/stereotrack.dbc describe the same layouts; tests in
// tests/link check both against this header (stereotrack_protocol_spec.h).

#include <cstddef>
#include <cstdint>

namespace st::proto {

inline constexpr uint8_t kProtocolVersion = 1;

// ---------------------------------------------------------------- units
inline constexpr int16_t kNotAvailable = -32768;
inline constexpr int16_t kSignedMax = 32767;
inline constexpr uint16_t kUnsignedMax = 0xFFFF;
inline constexpr int32_t kPositionRawPerMetre = 8000;       // LSB 0.125 mm
inline constexpr int32_t kVelocityRawPerMetrePerS = 2000;   // LSB 0.5 mm/s
inline constexpr int32_t kUncertaintyRawPerMetre = 8000;    // LSB 0.125 mm
inline constexpr int32_t kWidthRawPerMetre = 100000;        // LSB 0.01 mm
inline constexpr int32_t kAgeRawPerSecond = 100000;         // LSB 10 us
inline constexpr int32_t kFpsRawPerHz = 100;                // LSB 0.01 Hz
inline constexpr uint8_t kConfidenceMax = 200;              // LSB 0.5 %, 200 = 100 %
inline constexpr int32_t kAngleRawPerHalfTurn = 32768;      // LSB pi/32768 rad

// ---------------------------------------------------------------- identifiers
// Numbered once, never reused: a retired type keeps its number.
enum class MessageType : uint8_t {
    kCommand = 0x00,            // controller -> box
    kHeartbeat = 0x01,          // box status, at least every 100 ms
    kFrameInfo = 0x02,          // once per processed frame pair, before its targets
    kTargetPosition = 0x03,     // per target, per frame
    kTargetVelocity = 0x04,
    kTargetStatus = 0x05,
    kObjectPosition = 0x06,     // servo profile: gripper (object 0) and objects
    kObjectOrientation = 0x07,
    kSetpoint = 0x08,           // servo profile: pick/place setpoint position
    kSetpointGrip = 0x09,       // servo profile: setpoint yaw, jaw width and action
    kTargetFd = 0x10,           // CAN FD: TargetPosition+Velocity+Status in one frame
    kObjectFd = 0x11,           // CAN FD: ObjectPosition+Orientation+age
    kSetpointFd = 0x12,         // CAN FD: Setpoint+SetpointGrip
};

enum class TargetState : uint8_t {
    kLost = 0,
    kAcquiring = 1,
    kTracked = 2,
    kPredicted = 3,  // not seen this frame (occluded), position extrapolated
    kMerged = 4,     // overlapping a same-colour target, position from the merge split
};
inline constexpr uint8_t kTargetStateMax = 4;

// TargetStatus/TargetFd flags (4 bits).
inline constexpr uint8_t kTargetSeenLeft = 1u << 0;
inline constexpr uint8_t kTargetSeenRight = 1u << 1;
inline constexpr uint8_t kTargetCrossing = 1u << 2;

enum class Profile : uint8_t { kNone = 0, kTrack = 1, kMocap = 2, kServo = 3 };
inline constexpr uint8_t kProfileMax = 3;

// Heartbeat health bits: set means healthy.
inline constexpr uint8_t kHealthCameraLeft = 1u << 0;
inline constexpr uint8_t kHealthCameraRight = 1u << 1;
inline constexpr uint8_t kHealthCalibrationLoaded = 1u << 2;
inline constexpr uint8_t kHealthCalibrationConsistent = 1u << 3;  // epipolar residual in bounds
inline constexpr uint8_t kHealthPairingSynced = 1u << 4;

// Heartbeat error bits: set means the condition is present. Never renumbered.
inline constexpr uint16_t kErrorCameraLeftLost = 1u << 0;
inline constexpr uint16_t kErrorCameraRightLost = 1u << 1;
inline constexpr uint16_t kErrorFramesDropped = 1u << 2;
inline constexpr uint16_t kErrorCanQueueOverflow = 1u << 3;
inline constexpr uint16_t kErrorCanBusOff = 1u << 4;
inline constexpr uint16_t kErrorCalibration = 1u << 5;
inline constexpr uint16_t kErrorSerialFraming = 1u << 6;
inline constexpr uint16_t kErrorPipelineOverrun = 1u << 7;

enum class CommandCode : uint8_t {
    kSelectProfile = 1,       // arg = Profile
    kReinitTargets = 2,       // arg = target id, 0xFF = all
    kSetDesiredPosition = 3,  // position = desired position (servo profile goal)
    kArm = 4,
    kDisarm = 5,
};
inline constexpr uint8_t kCommandCodeMin = 1;
inline constexpr uint8_t kCommandCodeMax = 5;
inline constexpr uint8_t kAllTargets = 0xFF;

enum class SetpointKind : uint8_t { kNone = 0, kApproach = 1, kPick = 2, kPlace = 3, kRetreat = 4 };
inline constexpr uint8_t kSetpointKindMax = 4;

enum class GripAction : uint8_t { kNone = 0, kOpen = 1, kClose = 2 };
inline constexpr uint8_t kGripActionMax = 2;

inline constexpr uint8_t kGripperObjectId = 0;  // ObjectPosition/Orientation id of the gripper

// ---------------------------------------------------------------- messages
// Aggregates of raw fields (no default initialisers, so they can live in a union).
struct Vec3 {
    int16_t x, y, z;  // unit given by the message (position or velocity)
    friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

// 0x01, 8 bytes. [0] version [1] counter [2] bits0-2 profile, bit3 armed, bit4 tracking
// [3] health bits [4..5] fps [6..7] error bits.
struct Heartbeat {
    static constexpr MessageType kType = MessageType::kHeartbeat;
    static constexpr uint8_t kLength = 8;
    uint8_t counter;  // +1 per heartbeat, wraps: lets the controller count missed ones
    Profile profile;
    bool armed;
    bool tracking;
    uint8_t health;
    uint16_t fps;  // 0.01 Hz
    uint16_t errors;
    friend constexpr bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

// 0x02, 8 bytes. [0..3] sequence [4..5] age [6] targets [7] objects in this frame.
struct FrameInfo {
    static constexpr MessageType kType = MessageType::kFrameInfo;
    static constexpr uint8_t kLength = 8;
    uint32_t sequence;
    uint16_t age;  // 10 us
    uint8_t targetCount;
    uint8_t objectCount;
    friend constexpr bool operator==(const FrameInfo&, const FrameInfo&) = default;
};

// 0x03, 8 bytes. [0] target id [1] seq [2..7] x y z (0.125 mm).
struct TargetPosition {
    static constexpr MessageType kType = MessageType::kTargetPosition;
    static constexpr uint8_t kLength = 8;
    uint8_t targetId;
    uint8_t seq;
    Vec3 position;
    friend constexpr bool operator==(const TargetPosition&, const TargetPosition&) = default;
};

// 0x04, 8 bytes. [0] target id [1] seq [2..7] vx vy vz (0.5 mm/s).
struct TargetVelocity {
    static constexpr MessageType kType = MessageType::kTargetVelocity;
    static constexpr uint8_t kLength = 8;
    uint8_t targetId;
    uint8_t seq;
    Vec3 velocity;
    friend constexpr bool operator==(const TargetVelocity&, const TargetVelocity&) = default;
};

// 0x05, 8 bytes. [0] target id [1] seq [2] bits0-3 state, bits4-7 flags [3] confidence
// [4..5] age (10 us) [6..7] position uncertainty, 1 sigma of the worst axis (0.125 mm).
struct TargetStatus {
    static constexpr MessageType kType = MessageType::kTargetStatus;
    static constexpr uint8_t kLength = 8;
    uint8_t targetId;
    uint8_t seq;
    TargetState state;
    uint8_t flags;       // kTarget* bits, 4 bits
    uint8_t confidence;  // 0.5 %, 0..200
    uint16_t age;
    uint16_t uncertainty;
    friend constexpr bool operator==(const TargetStatus&, const TargetStatus&) = default;
};

// 0x06, 8 bytes. [0] object id (0 = gripper) [1] seq [2..7] x y z (0.125 mm).
struct ObjectPosition {
    static constexpr MessageType kType = MessageType::kObjectPosition;
    static constexpr uint8_t kLength = 8;
    uint8_t objectId;
    uint8_t seq;
    Vec3 position;
    friend constexpr bool operator==(const ObjectPosition&, const ObjectPosition&) = default;
};

// 0x07, 8 bytes. [0] object id [1] seq [2..7] roll pitch yaw (pi/32768 rad), Z-Y-X
// Tait-Bryan angles of the object frame in the output frame.
struct ObjectOrientation {
    static constexpr MessageType kType = MessageType::kObjectOrientation;
    static constexpr uint8_t kLength = 8;
    uint8_t objectId;
    uint8_t seq;
    int16_t roll, pitch, yaw;
    friend constexpr bool operator==(const ObjectOrientation&, const ObjectOrientation&) = default;
};

// 0x08, 8 bytes. [0] kind [1] seq [2..7] x y z (0.125 mm): where the gripper should go.
struct Setpoint {
    static constexpr MessageType kType = MessageType::kSetpoint;
    static constexpr uint8_t kLength = 8;
    SetpointKind kind;
    uint8_t seq;
    Vec3 position;
    friend constexpr bool operator==(const Setpoint&, const Setpoint&) = default;
};

// 0x09, 8 bytes. [0] kind [1] seq [2..3] yaw (pi/32768 rad) [4..5] jaw width (0.01 mm)
// [6] action [7] object id the setpoint refers to.
struct SetpointGrip {
    static constexpr MessageType kType = MessageType::kSetpointGrip;
    static constexpr uint8_t kLength = 8;
    SetpointKind kind;
    uint8_t seq;
    int16_t yaw;
    uint16_t width;
    GripAction action;
    uint8_t objectId;
    friend constexpr bool operator==(const SetpointGrip&, const SetpointGrip&) = default;
};

// 0x00, 8 bytes, controller -> box. [0] code [1] argument [2..7] x y z (0.125 mm), zero
// unless code is kSetDesiredPosition.
struct Command {
    static constexpr MessageType kType = MessageType::kCommand;
    static constexpr uint8_t kLength = 8;
    CommandCode code;
    uint8_t arg;
    Vec3 position;
    friend constexpr bool operator==(const Command&, const Command&) = default;
};

// 0x10, 24 bytes (CAN FD). [0] target id [1] bits0-3 state, 4-7 flags [2] confidence
// [3] reserved [4..7] sequence [8..9] age [10..11] uncertainty [12..17] position
// [18..23] velocity.
struct TargetFd {
    static constexpr MessageType kType = MessageType::kTargetFd;
    static constexpr uint8_t kLength = 24;
    uint8_t targetId;
    TargetState state;
    uint8_t flags;
    uint8_t confidence;
    uint32_t sequence;
    uint16_t age;
    uint16_t uncertainty;
    Vec3 position;
    Vec3 velocity;
    friend constexpr bool operator==(const TargetFd&, const TargetFd&) = default;
};

// 0x11, 16 bytes (CAN FD). [0] object id [1] seq [2..7] position [8..13] roll pitch yaw
// [14..15] age.
struct ObjectFd {
    static constexpr MessageType kType = MessageType::kObjectFd;
    static constexpr uint8_t kLength = 16;
    uint8_t objectId;
    uint8_t seq;
    Vec3 position;
    int16_t roll, pitch, yaw;
    uint16_t age;
    friend constexpr bool operator==(const ObjectFd&, const ObjectFd&) = default;
};

// 0x12, 16 bytes (CAN FD). [0] kind [1] seq [2..7] position [8..9] yaw [10..11] width
// [12] action [13] object id [14..15] reserved.
struct SetpointFd {
    static constexpr MessageType kType = MessageType::kSetpointFd;
    static constexpr uint8_t kLength = 16;
    SetpointKind kind;
    uint8_t seq;
    Vec3 position;
    int16_t yaw;
    uint16_t width;
    GripAction action;
    uint8_t objectId;
    friend constexpr bool operator==(const SetpointFd&, const SetpointFd&) = default;
};

inline constexpr uint8_t kMaxPayload = 24;

enum class DecodeStatus : uint8_t {
    kOk = 0,
    kWrongLength,      // payload length differs from the message's
    kBadValue,         // an enum field outside its listed values
    kVersionMismatch,  // heartbeat or serial packet of another protocol version
    kUnknownType,      // message type number not defined in this version
    kNotForUs,         // CAN id outside the configured base block
    kWrongDirection,   // e.g. a Command arriving at a controller
};

// ---------------------------------------------------------------- byte helpers
namespace detail {
constexpr void put16(uint8_t* p, uint16_t v) {
    p[0] = uint8_t(v);
    p[1] = uint8_t(v >> 8);
}
constexpr void put32(uint8_t* p, uint32_t v) {
    put16(p, uint16_t(v));
    put16(p + 2, uint16_t(v >> 16));
}
constexpr void putS16(uint8_t* p, int16_t v) { put16(p, uint16_t(v)); }
constexpr uint16_t get16(const uint8_t* p) { return uint16_t(p[0] | (p[1] << 8)); }
constexpr uint32_t get32(const uint8_t* p) { return get16(p) | (uint32_t(get16(p + 2)) << 16); }
constexpr int16_t getS16(const uint8_t* p) { return int16_t(get16(p)); }
constexpr void putVec(uint8_t* p, const Vec3& v) {
    putS16(p, v.x);
    putS16(p + 2, v.y);
    putS16(p + 4, v.z);
}
constexpr Vec3 getVec(const uint8_t* p) { return Vec3{getS16(p), getS16(p + 2), getS16(p + 4)}; }
constexpr void zero(uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) p[i] = 0;
}
}  // namespace detail

// ---------------------------------------------------------------- encode
// Each writes exactly T::kLength bytes to out and returns that length.
constexpr size_t encode(const Heartbeat& m, uint8_t* out) {
    out[0] = kProtocolVersion;
    out[1] = m.counter;
    out[2] = uint8_t((uint8_t(m.profile) & 0x07u) | (m.armed ? 0x08u : 0u) |
                     (m.tracking ? 0x10u : 0u));
    out[3] = m.health;
    detail::put16(out + 4, m.fps);
    detail::put16(out + 6, m.errors);
    return Heartbeat::kLength;
}
constexpr size_t encode(const FrameInfo& m, uint8_t* out) {
    detail::put32(out, m.sequence);
    detail::put16(out + 4, m.age);
    out[6] = m.targetCount;
    out[7] = m.objectCount;
    return FrameInfo::kLength;
}
constexpr size_t encode(const TargetPosition& m, uint8_t* out) {
    out[0] = m.targetId;
    out[1] = m.seq;
    detail::putVec(out + 2, m.position);
    return TargetPosition::kLength;
}
constexpr size_t encode(const TargetVelocity& m, uint8_t* out) {
    out[0] = m.targetId;
    out[1] = m.seq;
    detail::putVec(out + 2, m.velocity);
    return TargetVelocity::kLength;
}
constexpr uint8_t packStateFlags(TargetState s, uint8_t flags) {
    return uint8_t((uint8_t(s) & 0x0Fu) | ((flags & 0x0Fu) << 4));
}
constexpr size_t encode(const TargetStatus& m, uint8_t* out) {
    out[0] = m.targetId;
    out[1] = m.seq;
    out[2] = packStateFlags(m.state, m.flags);
    out[3] = m.confidence;
    detail::put16(out + 4, m.age);
    detail::put16(out + 6, m.uncertainty);
    return TargetStatus::kLength;
}
constexpr size_t encode(const ObjectPosition& m, uint8_t* out) {
    out[0] = m.objectId;
    out[1] = m.seq;
    detail::putVec(out + 2, m.position);
    return ObjectPosition::kLength;
}
constexpr size_t encode(const ObjectOrientation& m, uint8_t* out) {
    out[0] = m.objectId;
    out[1] = m.seq;
    detail::putVec(out + 2, Vec3{m.roll, m.pitch, m.yaw});
    return ObjectOrientation::kLength;
}
constexpr size_t encode(const Setpoint& m, uint8_t* out) {
    out[0] = uint8_t(m.kind);
    out[1] = m.seq;
    detail::putVec(out + 2, m.position);
    return Setpoint::kLength;
}
constexpr size_t encode(const SetpointGrip& m, uint8_t* out) {
    out[0] = uint8_t(m.kind);
    out[1] = m.seq;
    detail::putS16(out + 2, m.yaw);
    detail::put16(out + 4, m.width);
    out[6] = uint8_t(m.action);
    out[7] = m.objectId;
    return SetpointGrip::kLength;
}
constexpr size_t encode(const Command& m, uint8_t* out) {
    out[0] = uint8_t(m.code);
    out[1] = m.arg;
    detail::putVec(out + 2, m.position);
    return Command::kLength;
}
constexpr size_t encode(const TargetFd& m, uint8_t* out) {
    out[0] = m.targetId;
    out[1] = packStateFlags(m.state, m.flags);
    out[2] = m.confidence;
    out[3] = 0;
    detail::put32(out + 4, m.sequence);
    detail::put16(out + 8, m.age);
    detail::put16(out + 10, m.uncertainty);
    detail::putVec(out + 12, m.position);
    detail::putVec(out + 18, m.velocity);
    return TargetFd::kLength;
}
constexpr size_t encode(const ObjectFd& m, uint8_t* out) {
    out[0] = m.objectId;
    out[1] = m.seq;
    detail::putVec(out + 2, m.position);
    detail::putVec(out + 8, Vec3{m.roll, m.pitch, m.yaw});
    detail::put16(out + 14, m.age);
    return ObjectFd::kLength;
}
constexpr size_t encode(const SetpointFd& m, uint8_t* out) {
    out[0] = uint8_t(m.kind);
    out[1] = m.seq;
    detail::putVec(out + 2, m.position);
    detail::putS16(out + 8, m.yaw);
    detail::put16(out + 10, m.width);
    out[12] = uint8_t(m.action);
    out[13] = m.objectId;
    out[14] = 0;
    out[15] = 0;
    return SetpointFd::kLength;
}

}  // namespace st::proto

#include "link/protocol/stereotrack_protocol_decode.h"  // IWYU pragma: export
