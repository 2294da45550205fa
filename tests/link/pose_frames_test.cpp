// SI poses to the messages of one frame, classic and FD layouts.

#include <gtest/gtest.h>

#include <cmath>

#include "link/pose_frames.h"

namespace st::link {
namespace {

using namespace proto;

const TargetPose kTargets[] = {
    {3, TargetState::kTracked, kTargetSeenLeft | kTargetSeenRight, 0.5, {0.1, -0.2, 1.5}, {1.0, 0, -0.25}, 0.0005},
    {7, TargetState::kPredicted, kTargetSeenLeft, 1.0, {std::nan(""), 5.0, -5.0}, {0, 20, 0}, 0.002},
};

TEST(PoseFrames, ClassicLayoutIsFrameInfoThenThreeMessagesPerTarget) {
    const FramePoses frame{0x01020304, 1'000'000'000, kTargets, 2, 1};
    Message out[16];
    const size_t n = encodeFrame(frame, Layout::kClassic, 1'004'200'000, out, 16);
    ASSERT_EQ(n, messagesFor(Layout::kClassic, 2));
    ASSERT_EQ(out[0].type, MessageType::kFrameInfo);
    EXPECT_TRUE(out[0].frameInfo == (FrameInfo{0x01020304, 420, 2, 1})) << "age 4.2 ms = 420 x 10 us";
    ASSERT_EQ(out[1].type, MessageType::kTargetPosition);
    EXPECT_TRUE(out[1].targetPosition == (TargetPosition{3, 0x04, Vec3{800, -1600, 12000}}));
    ASSERT_EQ(out[2].type, MessageType::kTargetVelocity);
    EXPECT_TRUE(out[2].targetVelocity == (TargetVelocity{3, 0x04, Vec3{2000, 0, -500}}));
    ASSERT_EQ(out[3].type, MessageType::kTargetStatus);
    EXPECT_TRUE(out[3].targetStatus == (TargetStatus{3, 0x04, TargetState::kTracked, 3, 100, 420, 4}));
    EXPECT_TRUE(out[4].targetPosition == (TargetPosition{7, 0x04, Vec3{kNotAvailable, 32767, -32767}}))
        << "NaN is 'not available', beyond 4.096 m saturates";
    EXPECT_EQ(out[5].targetVelocity.velocity.y, 32767);
}

TEST(PoseFrames, FdLayoutIsOneFramePerTarget) {
    const FramePoses frame{77, 0, kTargets, 2, 0};
    Message out[4];
    ASSERT_EQ(encodeFrame(frame, Layout::kFd, 10'000'000'000, out, 4), 3u);
    EXPECT_EQ(out[0].frameInfo.age, 0xFFFF) << "10 s saturates the age";
    ASSERT_EQ(out[1].type, MessageType::kTargetFd);
    EXPECT_TRUE(out[1].targetFd == (TargetFd{3, TargetState::kTracked, 3, 100, 77, 0xFFFF, 4, Vec3{800, -1600, 12000},
                                             Vec3{2000, 0, -500}}));
}

TEST(PoseFrames, TargetsBeyondTheBufferAreLeftOut) {
    const FramePoses frame{1, 0, kTargets, 2, 0};
    Message out[5];
    EXPECT_EQ(encodeFrame(frame, Layout::kClassic, 0, out, 5), 4u);
    EXPECT_EQ(out[0].frameInfo.targetCount, 1) << "FrameInfo counts what is sent";
    EXPECT_EQ(encodeFrame(frame, Layout::kClassic, 0, out, 0), 0u);
}

}  // namespace
}  // namespace st::link
