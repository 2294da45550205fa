// ProtocolReceiver: which frames reach the controller, over CAN and over serial.

#include <gtest/gtest.h>

#include "core/protocol_receiver.h"

namespace st::fw {
namespace {

using namespace st::proto;

struct Rig {
    GripperController controller{defaultControllerConfig()};
    ProtocolReceiver receiver{ReceiverConfig{0x200, 3, 500'000}, controller};
    CanAddress box{0x200, 3};
    uint32_t now = 10'000;

    template <class T>
    void can(const T& m, CanAddress from) { receiver.onCanFrame(now, toCanFrame(from, m)); }
    template <class T>
    void can(const T& m) { can(m, box); }
    void serial(const Message& m) {
        uint8_t wire[kMaxWireFrame];
        const size_t n = encodeSerialPacket(m, wire);
        for (size_t i = 0; i < n; ++i) receiver.onSerialByte(now, wire[i]);
    }
    void readyToMove() {
        can(Heartbeat{0, Profile::kServo, true, true, 0x1F, 6000, 0});
        can(ObjectPosition{kGripperObjectId, 0, Vec3{0, 0, 4000}});
        can(Setpoint{SetpointKind::kPick, 0, Vec3{800, 0, 4000}});
    }
    uint8_t step() {
        now += 1000;
        return controller.step(now, 1000).hold;
    }
};

TEST(ProtocolReceiver, FollowsOnlyItsBox) {
    Rig r;
    r.can(Heartbeat{0, Profile::kServo, true, true, 0x1F, 6000, 0}, CanAddress{0x200, 4});
    r.can(Heartbeat{0, Profile::kServo, true, true, 0x1F, 6000, 0}, CanAddress{0x100, 3});
    EXPECT_EQ(r.receiver.counters().otherNode, 1u);
    EXPECT_EQ(r.receiver.counters().notForUs, 1u);
    EXPECT_TRUE(r.step() & kHoldNoHeartbeat);
    r.readyToMove();
    EXPECT_EQ(r.step(), kHoldNone);
    EXPECT_EQ(r.receiver.counters().accepted, 3u);
}

TEST(ProtocolReceiver, UsesOnlyTheGripperPoseAndAvailableAxes) {
    Rig r;
    r.readyToMove();
    r.step();
    const Vec3i before = r.controller.output().position;
    r.can(ObjectPosition{5, 1, Vec3{-4000, 0, 4000}});                // another object
    r.can(ObjectPosition{kGripperObjectId, 1, Vec3{kNotAvailable, 0, 4000}});
    EXPECT_EQ(r.receiver.counters().posesUnavailable, 1u);
    for (int i = 0; i < 150; ++i) r.step();
    EXPECT_TRUE(r.controller.output().hold & kHoldNoPose) << "no usable pose for 150 ms";
    EXPECT_GT(r.controller.output().position.x, before.x) << "moved towards +x before holding";
}

TEST(ProtocolReceiver, CountsHeartbeatGapsAndRejectsOtherVersions) {
    Rig r;
    for (uint8_t c : {1, 2, 5, 6, 255, 0}) r.can(Heartbeat{c, Profile::kServo, true, true, 0, 0, 0});
    EXPECT_EQ(r.receiver.counters().heartbeatsMissed, 2u + 248u);
    CanFrame f = toCanFrame(r.box, Heartbeat{1, Profile::kServo, true, true, 0, 0, 0});
    f.data[0] = 2;  // protocol version 2
    Rig fresh;
    fresh.receiver.onCanFrame(fresh.now, f);
    EXPECT_EQ(fresh.receiver.counters().rejected, 1u);
    EXPECT_TRUE(fresh.step() & kHoldNoHeartbeat);
}

TEST(ProtocolReceiver, SerialBytesDriveTheControllerLikeCan) {
    Rig r;
    Message hb{};
    hb.type = MessageType::kHeartbeat;
    hb.node = 3;
    hb.heartbeat = Heartbeat{0, Profile::kServo, true, true, 0x1F, 6000, 0};
    Message pose{};
    pose.type = MessageType::kObjectFd;
    pose.node = 3;
    pose.objectFd = ObjectFd{kGripperObjectId, 0, Vec3{0, 0, 4000}, 0, 0, 0, 100};
    Message sp{};
    sp.type = MessageType::kSetpointFd;
    sp.node = 3;
    sp.setpointFd = SetpointFd{SetpointKind::kPick, 0, Vec3{800, 0, 4000}, 0, 2500, GripAction::kClose, 1};
    r.serial(hb);
    r.serial(pose);
    r.serial(sp);
    EXPECT_EQ(r.step(), kHoldNone);
    EXPECT_EQ(r.controller.output().jaw, JawState::kClosing);
    EXPECT_EQ(r.receiver.serial().counters().packets, 3u);
}

TEST(ProtocolReceiver, RequestsArmingUntilTheBoxReportsArmed) {
    Rig r;
    CanFrame out{};
    EXPECT_FALSE(r.receiver.pollOutgoing(r.now, out)) << "nothing before the first heartbeat";
    r.can(Heartbeat{0, Profile::kServo, false, true, 0x1F, 6000, 0});
    ASSERT_TRUE(r.receiver.pollOutgoing(r.now, out));
    Message cmd{};
    ASSERT_EQ(decodeCanFrame(0x200, Receiver::kBox, out, cmd), DecodeStatus::kOk);
    EXPECT_EQ(cmd.node, 3);
    EXPECT_EQ(cmd.command.code, CommandCode::kArm);
    EXPECT_FALSE(r.receiver.pollOutgoing(r.now + 100'000, out)) << "rate limited";
    EXPECT_TRUE(r.receiver.pollOutgoing(r.now + 500'000, out));
    r.can(Heartbeat{1, Profile::kServo, true, true, 0x1F, 6000, 0});
    EXPECT_FALSE(r.receiver.pollOutgoing(r.now + 2'000'000, out));
    EXPECT_EQ(r.receiver.counters().commandsSent, 2u);
}

}  // namespace
}  // namespace st::fw
