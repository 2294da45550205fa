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

std::vector<proto::Message> readMessages(int master, size_t want, int64_t timeoutNs = 2'000'000'000LL) {
    std::vector<proto::Message> got;
    proto::SerialDeframer deframer;
    const int64_t until = monotonicNs() + timeoutNs;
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

// A serial sink on a pty; `master` is the controller's end.
std::unique_ptr<PoseSink> serialSinkOnPty(int& master) {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    EXPECT_GE(master, 0);
    EXPECT_EQ(grantpt(master), 0);
    EXPECT_EQ(unlockpt(master), 0);
    const int slave = open(ptsname(master), O_RDWR | O_NOCTTY);
    EXPECT_GE(slave, 0);
    std::string error;
    SerialOutputConfig config;
    auto sink = adoptSerialSink(slave, config, error);
    EXPECT_TRUE(sink) << error;
    return sink;
}

LinkHealth allWell() {
    LinkHealth h;
    h.cameraStreaming = {true, true};
    h.pairing = true;
    return h;
}

TEST(SerialSink, WritesHeartbeatFrameInfoAndOneTargetFdPerTarget) {
    int master = -1;
    auto sink = serialSinkOnPty(master);
    ASSERT_TRUE(sink);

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
    // The output thread's order: the tick (a heartbeat when due), then the batch.
    ASSERT_EQ(sink->tick(allWell(), monotonicNs()), 0);
    ASSERT_EQ(sink->write(b), 0);

    const auto got = readMessages(master, 4);
    ASSERT_EQ(got.size(), 4u);
    EXPECT_EQ(got[0].type, proto::MessageType::kHeartbeat);
    EXPECT_EQ(got[0].heartbeat.errors, 0);
    EXPECT_EQ(got[0].heartbeat.health, proto::kHealthCameraLeft | proto::kHealthCameraRight |
                                           proto::kHealthCalibrationLoaded | proto::kHealthPairingSynced);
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
    ASSERT_EQ(sink->tick(allWell(), monotonicNs()), 0);
    ASSERT_EQ(sink->write(b), 0);
    const auto next = readMessages(master, 3);
    ASSERT_EQ(next.size(), 3u);
    EXPECT_EQ(next[0].type, proto::MessageType::kFrameInfo);
    EXPECT_EQ(next[0].frameInfo.sequence, 1235u);
    // The next heartbeat says "tracking": target 0 had a fix in the last batch.
    ASSERT_EQ(sink->tick(allWell(), monotonicNs() + 95'000'000), 0);
    const auto beat = readMessages(master, 1);
    ASSERT_EQ(beat.size(), 1u);
    EXPECT_EQ(beat[0].type, proto::MessageType::kHeartbeat);
    EXPECT_TRUE(beat[0].heartbeat.tracking);
    EXPECT_EQ(beat[0].heartbeat.counter, uint8_t(got[0].heartbeat.counter + 1));
    close(master);
}

TEST(SerialSink, HeartbeatsGoOnWithoutFramesAndSayWhatIsWrong) {
    // A camera unplugged: no pairs, so no batches. The controller still gets a heartbeat
    // every 90-100 ms of ticks (the output thread ticks every 10 ms), which says the left
    // camera is lost and nothing is tracked, so it holds for that reason (the firmware
    // treats a lost camera as a box fault), and says when the camera is back.
    int master = -1;
    auto sink = serialSinkOnPty(master);
    ASSERT_TRUE(sink);
    PoseBatch b;
    b.count = 1;
    b.targets[0].hasPosition = true;
    const int64_t t0 = monotonicNs();
    ASSERT_EQ(sink->tick(allWell(), t0), 0);
    ASSERT_EQ(sink->write(b), 0);
    ASSERT_EQ(readMessages(master, 3).size(), 3u);  // heartbeat, FrameInfo, TargetFd

    LinkHealth lost = allWell();
    lost.cameraStreaming[0] = false;
    lost.cameraLost[0] = true;
    lost.pairing = false;
    lost.framesDropped = 3;
    int heartbeats = 0;
    for (int64_t t = t0 + 10'000'000; t <= t0 + 1'000'000'000; t += 10'000'000) ASSERT_EQ(sink->tick(lost, t), 0);
    const auto got = readMessages(master, 12, 300'000'000);  // one more than expected: none
    for (const proto::Message& m : got) {
        ASSERT_EQ(m.type, proto::MessageType::kHeartbeat);
        ++heartbeats;
        // The first (90 ms after the batch) still counts it; then nothing is tracked.
        if (heartbeats > 1) {
            EXPECT_FALSE(m.heartbeat.tracking) << "no batch for " << heartbeats * 90 << " ms";
            EXPECT_EQ(m.heartbeat.fps, 0);
        }
        EXPECT_EQ(m.heartbeat.health & (proto::kHealthCameraLeft | proto::kHealthPairingSynced), 0);
        EXPECT_NE(m.heartbeat.health & proto::kHealthCameraRight, 0);
        EXPECT_NE(m.heartbeat.errors & proto::kErrorCameraLeftLost, 0);
        EXPECT_EQ(m.heartbeat.errors & proto::kErrorCameraRightLost, 0);
    }
    // 990 ms of ticks 10 ms apart, a heartbeat when 90 ms have passed: 11, none late.
    EXPECT_EQ(heartbeats, 11);
    // Frames dropped: flagged in the heartbeat after the count grew, not forever.
    EXPECT_NE(got.front().heartbeat.errors & proto::kErrorFramesDropped, 0);
    EXPECT_EQ(got.back().heartbeat.errors & proto::kErrorFramesDropped, 0);

    ASSERT_EQ(sink->tick(allWell(), t0 + 1'100'000'000), 0);
    const auto back = readMessages(master, 1);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].heartbeat.errors, 0);
    EXPECT_NE(back[0].heartbeat.health & proto::kHealthCameraLeft, 0);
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
