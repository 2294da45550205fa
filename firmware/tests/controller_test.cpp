// The control law alone: holds, rate, acceleration and range limits, the jaw, time wrap.

#include <gtest/gtest.h>

#include "core/gripper_controller.h"

namespace st::fw {
namespace {

struct Fixture {
    ControllerConfig cfg = defaultControllerConfig();
    GripperController c{cfg};
    uint32_t now = 1'000;

    void feed(const Vec3i& measured) {
        c.onHeartbeat(now, true, false);
        c.onGripperPose(now, measured);
    }
    const ControllerOutput& tick(uint32_t dt = 1000) {
        now += dt;
        return c.step(now, dt);
    }
};

TEST(GripperController, HoldsUntilHeartbeatPoseAndSetpointArrive) {
    Fixture f;
    EXPECT_EQ(f.tick().hold, kHoldNoHeartbeat | kHoldNoPose | kHoldNoSetpoint);
    f.c.onHeartbeat(f.now, true, false);
    EXPECT_EQ(f.tick().hold, kHoldNoPose | kHoldNoSetpoint);
    f.c.onGripperPose(f.now, Vec3i{0, 0, 4000});
    EXPECT_EQ(f.tick().hold, kHoldNoSetpoint);
    EXPECT_EQ(f.c.output().position, (Vec3i{0, 0, 4000})) << "starts where the arm is";
    f.c.onSetpoint(Vec3i{800, 0, 4000});
    EXPECT_EQ(f.tick().hold, kHoldNone);
    EXPECT_GT(f.c.output().velocity.x, 0);
}

TEST(GripperController, VelocityIsLimitedInLengthAndChange) {
    Fixture f;
    f.feed(Vec3i{-3000, -3000, 1000});
    f.c.onSetpoint(Vec3i{3000, 3000, 9000});
    Vec3i prev{};
    uint32_t maxSpeed = 0;
    for (int i = 0; i < 2000; ++i) {
        f.feed(Vec3i{-3000, -3000, 1000});  // arm not moving: error stays large
        const ControllerOutput& o = f.tick();
        ASSERT_EQ(o.hold, kHoldNone);
        const uint32_t speed = norm(o.velocity);
        ASSERT_LE(speed, f.cfg.maxSpeed + 1);
        const Vec3i dv{o.velocity.x - prev.x, o.velocity.y - prev.y, o.velocity.z - prev.z};
        ASSERT_LE(norm(dv), f.cfg.maxAccel / 1000 + 1) << "tick " << i;
        if (speed > maxSpeed) maxSpeed = speed;
        prev = o.velocity;
    }
    EXPECT_GE(maxSpeed, f.cfg.maxSpeed - 2) << "reaches the speed limit";
}

TEST(GripperController, PositionCommandStaysInsideTheWorkspace) {
    Fixture f;
    f.feed(Vec3i{0, 0, 4000});
    f.c.onSetpoint(Vec3i{30000, -30000, 20000});  // far outside
    for (int i = 0; i < 8000; ++i) {
        f.feed(f.c.output().position);  // ideal arm
        const ControllerOutput& o = f.tick();
        for (int a = 0; a < 3; ++a) {
            ASSERT_GE(o.position[a], f.cfg.workspaceMin[a]);
            ASSERT_LE(o.position[a], f.cfg.workspaceMax[a]);
        }
    }
    // Ends at the corner of the workspace nearest to the goal (the goal is clamped first).
    EXPECT_EQ(f.c.output().position.x, f.cfg.workspaceMax.x);
    EXPECT_EQ(f.c.output().position.y, f.cfg.workspaceMin.y);
    EXPECT_NEAR(f.c.output().position.z, f.cfg.workspaceMax.z, 2);
    EXPECT_LE(norm(f.c.output().velocity), 8u);
}

TEST(GripperController, JawMovesAtItsRateWithinRange) {
    Fixture f;
    f.feed(Vec3i{0, 0, 4000});
    f.c.onSetpoint(Vec3i{0, 0, 4000});
    f.c.onJawGoal(GripperController::JawGoal::kOpen, 0);
    int32_t prev = 0;
    int ticks = 0;
    while (f.c.output().jaw != JawState::kOpen && ticks < 5000) {
        f.feed(Vec3i{0, 0, 4000});
        const ControllerOutput& o = f.tick();
        ASSERT_LE(o.jawWidth - prev, f.cfg.jawSpeed / 1000 + 1);
        prev = o.jawWidth;
        ++ticks;
    }
    EXPECT_EQ(f.c.output().jawWidth, f.cfg.maxJawWidth);
    EXPECT_NEAR(ticks, 1000 * f.cfg.maxJawWidth / f.cfg.jawSpeed, 2) << "80 mm at 100 mm/s";
    f.c.onJawGoal(GripperController::JawGoal::kClose, 99999);  // wider than the jaw
    for (int i = 0; i < 100; ++i) {
        f.feed(Vec3i{0, 0, 4000});
        f.tick();
    }
    EXPECT_EQ(f.c.output().jawWidth, f.cfg.maxJawWidth) << "clamped to range, nothing to do";
    f.c.onJawGoal(GripperController::JawGoal::kClose, 2500);
    for (int i = 0; i < 1000; ++i) {
        f.feed(Vec3i{0, 0, 4000});
        f.tick();
    }
    EXPECT_EQ(f.c.output().jawWidth, 2500);
    EXPECT_EQ(f.c.output().jaw, JawState::kClosed);
}

TEST(GripperController, HoldReasonsFromTheBox) {
    Fixture f;
    f.feed(Vec3i{0, 0, 4000});
    f.c.onSetpoint(Vec3i{800, 0, 4000});
    EXPECT_EQ(f.tick().hold, kHoldNone);
    f.c.onHeartbeat(f.now, false, false);
    EXPECT_EQ(f.tick().hold, kHoldDisarmed);
    EXPECT_EQ(f.c.output().velocity, (Vec3i{0, 0, 0}));
    f.c.onHeartbeat(f.now, true, true);
    EXPECT_EQ(f.tick().hold, kHoldBoxError);
    f.c.onHeartbeat(f.now, true, false);
    EXPECT_EQ(f.tick().hold, kHoldNone);
    EXPECT_EQ(f.c.holdTransitions(), 1u) << "disarmed -> box error is one hold";
}

TEST(GripperController, TimeoutsWorkAcrossTheClockWrap) {
    Fixture f;
    f.now = 0xFFFFFFFFu - 50'000;
    f.feed(Vec3i{0, 0, 4000});
    f.c.onSetpoint(Vec3i{800, 0, 4000});
    for (int i = 0; i < 90; ++i) {
        f.c.onGripperPose(f.now, Vec3i{0, 0, 4000});
        ASSERT_EQ(f.tick().hold, kHoldNone) << "tick " << i << " at " << f.now;
    }
    // No heartbeat for 250 ms (the clock wrapped meanwhile): hold.
    for (int i = 0; i < 200; ++i) {
        f.c.onGripperPose(f.now, Vec3i{0, 0, 4000});
        f.tick();
    }
    EXPECT_EQ(f.c.output().hold, kHoldNoHeartbeat);
}

}  // namespace
}  // namespace st::fw
