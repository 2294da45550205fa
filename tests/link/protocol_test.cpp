// Exact-byte tests: every message encoded to a hand-written hex string and decoded back,
// the rejection of bad lengths and values, and CAN addressing.

#include <gtest/gtest.h>

#include "hex.h"
#include "link/protocol/stereotrack_protocol.h"

namespace st::proto {
namespace {

using test::hexify;
using test::unhex;

template <class T>
void expectBytes(const T& msg, const std::string& hex) {
    uint8_t buf[64] = {};
    ASSERT_EQ(encode(msg, buf), T::kLength);
    EXPECT_EQ(hexify(buf, T::kLength), hex);
    const auto bytes = unhex(hex);
    T back{};
    ASSERT_EQ(decode(bytes.data(), bytes.size(), back), DecodeStatus::kOk) << hex;
    EXPECT_TRUE(back == msg) << hex;
}

TEST(ProtocolBytes, Heartbeat) {
    expectBytes(Heartbeat{0x2A, Profile::kServo, true, true, 0x1F, 6000, 0x0108}, "012a1b1f70170801");
    expectBytes(Heartbeat{0, Profile::kNone, false, false, 0, 0, 0}, "0100000000000000");
    expectBytes(Heartbeat{0xFF, Profile::kMocap, false, true, 0x03, 0xFFFF, 0x8000},
                "01ff1203ffff0080");
}

TEST(ProtocolBytes, FrameInfo) {
    expectBytes(FrameInfo{0x01020304, 3000, 5, 2}, "04030201b80b0502");
}

TEST(ProtocolBytes, TargetPosition) {
    expectBytes(TargetPosition{3, 0x11, Vec3{0x1234, -2, -32767}}, "03113412feff0180");
    expectBytes(TargetPosition{0, 0, Vec3{kNotAvailable, 0, 32767}}, "000000800000ff7f");
}

TEST(ProtocolBytes, TargetVelocity) {
    expectBytes(TargetVelocity{0xFE, 0xFF, Vec3{1, -1, 32767}}, "feff0100ffffff7f");
}

TEST(ProtocolBytes, TargetStatus) {
    expectBytes(TargetStatus{7, 0x80, TargetState::kPredicted, kTargetSeenLeft | kTargetCrossing,
                             200, 0x0102, 0x0040},
                "078053c802014000");
}

TEST(ProtocolBytes, ObjectPosition) {
    expectBytes(ObjectPosition{kGripperObjectId, 1, Vec3{8000, 0, -8000}}, "0001401f0000c0e0");
}

TEST(ProtocolBytes, ObjectOrientation) {
    expectBytes(ObjectOrientation{2, 3, 16384, -16384, -32768}, "0203004000c00080");
}

TEST(ProtocolBytes, Setpoint) {
    expectBytes(Setpoint{SetpointKind::kPick, 9, Vec3{100, 200, 300}}, "02096400c8002c01");
}

TEST(ProtocolBytes, SetpointGrip) {
    expectBytes(SetpointGrip{SetpointKind::kPlace, 10, 0x0800, 5000, GripAction::kClose, 4},
                "030a000888130204");
}

TEST(ProtocolBytes, Command) {
    expectBytes(Command{CommandCode::kSetDesiredPosition, 0, Vec3{-1, 2, 0x7FFF}},
                "0300ffff0200ff7f");
    expectBytes(Command{CommandCode::kSelectProfile, 3, Vec3{0, 0, 0}}, "0103000000000000");
    expectBytes(Command{CommandCode::kReinitTargets, kAllTargets, Vec3{0, 0, 0}},
                "02ff000000000000");
    expectBytes(Command{CommandCode::kArm, 0, Vec3{0, 0, 0}}, "0400000000000000");
    expectBytes(Command{CommandCode::kDisarm, 0, Vec3{0, 0, 0}}, "0500000000000000");
}

TEST(ProtocolBytes, TargetFd) {
    expectBytes(TargetFd{1, TargetState::kTracked, 3, 150, 0xDEADBEEF, 100, 16, Vec3{1, 2, 3},
                         Vec3{-1, -2, -3}},
                "01329600efbeadde64001000010002000300fffffefffdff");
}

TEST(ProtocolBytes, ObjectFd) {
    expectBytes(ObjectFd{0, 0x42, Vec3{0x0102, 0x0304, 0x0506}, 0x0708, 0x090A, 0x0B0C, 0x0D0E},
                "004202010403060508070a090c0b0e0d");
}

TEST(ProtocolBytes, SetpointFd) {
    expectBytes(SetpointFd{SetpointKind::kApproach, 5, Vec3{0x10, 0x20, 0x30}, -2, 0xFFFF,
                           GripAction::kOpen, 9},
                "0105100020003000feffffff01090000");
}

TEST(ProtocolDecode, RejectsWrongLength) {
    const auto b = unhex("03113412feff0180");
    TargetPosition p{};
    EXPECT_EQ(decode(b.data(), 7, p), DecodeStatus::kWrongLength);
    TargetFd fd{};
    EXPECT_EQ(decode(b.data(), b.size(), fd), DecodeStatus::kWrongLength);
}

TEST(ProtocolDecode, RejectsValuesOutsideTheirEnums) {
    Heartbeat hb{};
    EXPECT_EQ(decode(unhex("0100040000000000").data(), 8, hb), DecodeStatus::kBadValue);
    EXPECT_EQ(decode(unhex("0200000000000000").data(), 8, hb), DecodeStatus::kVersionMismatch);
    EXPECT_EQ(decode(unhex("01002000000000e0").data(), 8, hb), DecodeStatus::kOk)
        << "reserved mode bits are ignored";
    TargetStatus ts{};
    EXPECT_EQ(decode(unhex("0000050000000000").data(), 8, ts), DecodeStatus::kBadValue);
    EXPECT_EQ(decode(unhex("000004c900000000").data(), 8, ts), DecodeStatus::kBadValue)
        << "confidence 201 > 100 %";
    Command c{};
    EXPECT_EQ(decode(unhex("0000000000000000").data(), 8, c), DecodeStatus::kBadValue);
    EXPECT_EQ(decode(unhex("0600000000000000").data(), 8, c), DecodeStatus::kBadValue);
    EXPECT_EQ(decode(unhex("0104000000000000").data(), 8, c), DecodeStatus::kBadValue)
        << "profile 4 does not exist";
    SetpointGrip g{};
    EXPECT_EQ(decode(unhex("0500000000000000").data(), 8, g), DecodeStatus::kBadValue);
    EXPECT_EQ(decode(unhex("0000000000000300").data(), 8, g), DecodeStatus::kBadValue);
    Setpoint s{};
    EXPECT_EQ(decode(unhex("0500000000000000").data(), 8, s), DecodeStatus::kBadValue);
}

TEST(ProtocolDecode, FailedDecodeLeavesOutputUntouched) {
    TargetStatus ts{9, 9, TargetState::kTracked, 1, 1, 1, 1};
    const TargetStatus before = ts;
    EXPECT_NE(decode(unhex("0000050000000000").data(), 8, ts), DecodeStatus::kOk);
    EXPECT_TRUE(ts == before);
}

TEST(CanAddressing, IdsFollowBaseNodeAndType) {
    EXPECT_EQ(canId(CanAddress{kDefaultBaseId, 0}, MessageType::kCommand), 0x100u);
    EXPECT_EQ(canId(CanAddress{kDefaultBaseId, 0}, MessageType::kTargetPosition), 0x103u);
    EXPECT_EQ(canId(CanAddress{kDefaultBaseId, 2}, MessageType::kHeartbeat), 0x141u);
    EXPECT_EQ(canId(CanAddress{0x600, 3}, MessageType::kTargetFd), 0x670u);
    EXPECT_TRUE(isValid(CanAddress{0x100, 15}));
    EXPECT_FALSE(isValid(CanAddress{0x100, 16}));
    EXPECT_TRUE(isValid(CanAddress{0x7E0, 0}));
    EXPECT_FALSE(isValid(CanAddress{0x7E0, 1}));
    EXPECT_FALSE(isValid(CanAddress{0x7E1, 0}));
}

TEST(CanAddressing, FramesCarryIdLengthAndFdFlag) {
    const CanFrame f = toCanFrame(CanAddress{0x200, 1},
                                  TargetPosition{3, 0x11, Vec3{0x1234, -2, -32767}});
    EXPECT_EQ(f.id, 0x223u);
    EXPECT_EQ(f.len, 8);
    EXPECT_FALSE(f.fd);
    EXPECT_EQ(hexify(f.data, f.len), "03113412feff0180");
    const CanFrame fd = toCanFrame(CanAddress{0x200, 1}, TargetFd{});
    EXPECT_EQ(fd.id, 0x230u);
    EXPECT_EQ(fd.len, 24);
    EXPECT_TRUE(fd.fd);
}

TEST(CanAddressing, DecoderSeparatesNodesAndDirections) {
    const TargetPosition tp{3, 0x11, Vec3{0x1234, -2, -32767}};
    Message m{};
    for (uint8_t node = 0; node < kMaxNodes; ++node) {
        const CanFrame f = toCanFrame(CanAddress{0x300, node}, tp);
        ASSERT_EQ(decodeCanFrame(0x300, Receiver::kController, f, m), DecodeStatus::kOk);
        EXPECT_EQ(m.node, node);
        EXPECT_EQ(m.type, MessageType::kTargetPosition);
        EXPECT_TRUE(m.targetPosition == tp);
        EXPECT_EQ(decodeCanFrame(0x300, Receiver::kBox, f, m), DecodeStatus::kWrongDirection);
        EXPECT_EQ(decodeCanFrame(0x100, Receiver::kController, f, m), DecodeStatus::kNotForUs);
    }
    const CanFrame cmd = toCanFrame(CanAddress{0x300, 4}, Command{CommandCode::kArm, 0, {}});
    ASSERT_EQ(decodeCanFrame(0x300, Receiver::kBox, cmd, m), DecodeStatus::kOk);
    EXPECT_EQ(m.node, 4);
    EXPECT_EQ(m.command.code, CommandCode::kArm);
    EXPECT_EQ(decodeCanFrame(0x300, Receiver::kController, cmd, m), DecodeStatus::kWrongDirection);
    CanFrame unknown = cmd;
    unknown.id = 0x300 + 0x0F;
    EXPECT_EQ(decodeCanFrame(0x300, Receiver::kController, unknown, m), DecodeStatus::kUnknownType);
    CanFrame oversized = cmd;
    oversized.len = 65;
    EXPECT_EQ(decodeCanFrame(0x300, Receiver::kBox, oversized, m), DecodeStatus::kWrongLength);
}

// The header is usable in constant expressions, as the firmware's tables need.
static_assert([] {
    uint8_t b[8] = {};
    encode(TargetPosition{1, 2, Vec3{3, 4, 5}}, b);
    TargetPosition p{};
    return decode(b, 8, p) == DecodeStatus::kOk && p.position.z == 5;
}());

}  // namespace
}  // namespace st::proto
