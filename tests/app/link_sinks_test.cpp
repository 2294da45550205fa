// The serial sink end to end through a real tty (a pty pair): what the controller would
// read, decoded with the protocol's own deframer, must be the batch that went in.
#include <gtest/gtest.h>

#include <cmath>
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>
#include <vector>

#include "app/link_sinks.h"
#include "core/clock.h"
#include "link/protocol/serial_framing.h"
#include "link/protocol/stereotrack_protocol.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st {
namespace {

std::vector<proto::Message> readMessages(int master, size_t want) {
    std::vector<proto::Message> got;
    proto::SerialDeframer deframer;
    const int64_t until = monotonicNs() + 2'000'000'000LL;
    while (got.size() < want && monotonicNs() < until) {
        pollfd p{master, POLLIN, 0};
        if (poll(&p, 1, 50) <= 0) continue;
        uint8_t buf[512];
        const ssize_t n = read(master, buf, sizeof buf);
        for (ssize_t i = 0; i < n; ++i) {
            proto::Message m{};
            if (deframer.push(buf[i], m)) got.push_back(m);
        }
    }
    return got;
}

TEST(SerialSink, WritesHeartbeatFrameInfoAndOneTargetFdPerTarget) {
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    const int slave = open(ptsname(master), O_RDWR | O_NOCTTY);
    ASSERT_GE(slave, 0);
    std::string error;
    SerialOutputConfig config;
    auto sink = adoptSerialSink(slave, config, error);
    ASSERT_TRUE(sink) << error;

    PoseBatch b;
    b.pairSequence = 0;
    b.leftSequence = 1234;
    b.timestampNs = monotonicNs() - 3'000'000;  // exposed 3 ms ago
    b.count = 2;
    b.targets[0].id = 0;
    b.targets[0].state = PoseState::kTracked;
    b.targets[0].seenLeft = b.targets[0].seenRight = true;
    b.targets[0].hasPosition = true;
    b.targets[0].confidence = 0.9f;
    b.targets[0].position = {0.125f, -0.25f, 1.5f};
    b.targets[1].id = 1;
    b.targets[1].state = PoseState::kAcquiring;
    b.targets[1].seenLeft = true;
    ASSERT_EQ(sink->write(b), 0);

    const auto got = readMessages(master, 4);
    ASSERT_EQ(got.size(), 4u);
    EXPECT_EQ(got[0].type, proto::MessageType::kHeartbeat);
    EXPECT_TRUE(got[0].heartbeat.tracking);
    ASSERT_EQ(got[1].type, proto::MessageType::kFrameInfo);
    EXPECT_EQ(got[1].frameInfo.sequence, 1234u);
    EXPECT_EQ(got[1].frameInfo.targetCount, 2);
    // age: capture to send, 10 us units; at least the 3 ms it was old when written
    EXPECT_GE(proto::ageSeconds(got[1].frameInfo.age), 0.003);
    EXPECT_LT(proto::ageSeconds(got[1].frameInfo.age), 0.5);
    ASSERT_EQ(got[2].type, proto::MessageType::kTargetFd);
    const proto::TargetFd& t0 = got[2].targetFd;
    EXPECT_EQ(t0.targetId, 0);
    EXPECT_EQ(t0.state, proto::TargetState::kTracked);
    EXPECT_EQ(t0.flags, proto::kTargetSeenLeft | proto::kTargetSeenRight);
    EXPECT_NEAR(proto::positionMetres(t0.position.x), 0.125, 0.000125);
    EXPECT_NEAR(proto::positionMetres(t0.position.y), -0.25, 0.000125);
    EXPECT_NEAR(proto::positionMetres(t0.position.z), 1.5, 0.000125);
    EXPECT_NEAR(proto::confidenceFraction(t0.confidence), 0.9, 0.005);
    ASSERT_EQ(got[3].type, proto::MessageType::kTargetFd);
    const proto::TargetFd& t1 = got[3].targetFd;
    EXPECT_EQ(t1.state, proto::TargetState::kAcquiring);
    EXPECT_EQ(t1.flags, proto::kTargetSeenLeft);
    // no 3-D fix: "not available", never a zero position
    EXPECT_EQ(t1.position.x, proto::kNotAvailable);
    EXPECT_EQ(t1.position.z, proto::kNotAvailable);

    // Within 100 ms no second heartbeat: the next batch is FrameInfo + targets only.
    b.pairSequence = 1;
    b.leftSequence = 1235;
    ASSERT_EQ(sink->write(b), 0);
    const auto next = readMessages(master, 3);
    ASSERT_EQ(next.size(), 3u);
    EXPECT_EQ(next[0].type, proto::MessageType::kFrameInfo);
    EXPECT_EQ(next[0].frameInfo.sequence, 1235u);
    close(master);
}

TEST(CanSink, NamesTheInterfaceWhenItCannotOpen) {
    std::string error;
    CanOutputConfig config;
    config.interface = "nosuchcan0";
    EXPECT_EQ(openCanSink(config, error), nullptr);
    EXPECT_NE(error.find("output.can.interface: cannot open \"nosuchcan0\""), std::string::npos) << error;
}

}  // namespace
}  // namespace st
