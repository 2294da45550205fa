// Closed loop on the host: a simulated box observes a simulated arm at 60 Hz, encodes the
// gripper pose, setpoint and heartbeats into real CAN frames with the shared protocol
// header; the firmware's receiver and controller turn them into arm and jaw commands;
// the arm follows its command through a first-order servo lag. Stated performance (the
// test's floor): a 300 mm step settles to within 1 mm in 2.5 s with at most 1 mm (0.33 %)
// overshoot (30 fps, 45 ms latency and a 80 ms servo: 3.5 s, 10 mm); without heartbeats the controller holds within the timeout and resumes after.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>

#include "core/protocol_receiver.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st::fw {
namespace {

using namespace st::proto;

constexpr double kUnitsPerMetre = kPositionRawPerMetre;

struct Sim {
    // Plant and box parameters.
    double servoTauS = 0.040;      // arm joint servo lag
    uint32_t framePeriodUs = 16'667;  // 60 fps
    uint32_t latencyUs = 20'000;   // capture -> frame on the bus
    uint32_t heartbeatPeriodUs = 100'000;
    bool heartbeats = true;
    bool boxArmed = false;         // the firmware must arm the box itself

    GripperController controller{defaultControllerConfig()};
    ProtocolReceiver receiver{defaultReceiverConfig(), controller};
    CanAddress box{kDefaultBaseId, 0};

    double arm[3] = {0.0, 0.0, 0.5};  // metres
    double jawM = 0;
    double goal[3] = {0.2, -0.1, 0.7};
    double goalWidthM = 0.03;
    uint32_t now = 0;
    uint32_t nextFrame = 0, nextHeartbeat = 0;
    uint32_t seq = 0;
    uint8_t hbCounter = 0;
    struct Pending {
        uint32_t due;
        CanFrame frame;
    };
    std::deque<Pending> bus;
    size_t framesDelivered = 0, commandsReceived = 0;

    void boxSends(uint32_t due, const CanFrame& f) { bus.push_back({due, f}); }

    void tick() {
        now += 1000;
        // Box: capture, encode (delivered after the latency), heartbeats.
        if (now >= nextFrame) {
            nextFrame += framePeriodUs;
            const auto s8 = uint8_t(seq++);
            boxSends(now + latencyUs,
                     toCanFrame(box, ObjectPosition{kGripperObjectId, s8, positionRaw(arm[0], arm[1], arm[2])}));
            boxSends(now + latencyUs,
                     toCanFrame(box, Setpoint{SetpointKind::kPick, s8, positionRaw(goal[0], goal[1], goal[2])}));
            boxSends(now + latencyUs, toCanFrame(box, SetpointGrip{SetpointKind::kPick, s8, 0, widthRaw(goalWidthM),
                                                                   GripAction::kClose, 1}));
        }
        if (now >= nextHeartbeat) {
            nextHeartbeat += heartbeatPeriodUs;
            if (heartbeats)
                boxSends(now, toCanFrame(box, Heartbeat{hbCounter++, Profile::kServo, boxArmed, true, 0x1F,
                                                        6000, 0}));
        }
        // Every frame whose latency has passed, in send order (a heartbeat sent now does
        // not queue behind poses still in flight).
        for (auto it = bus.begin(); it != bus.end();) {
            if (it->due > now) {
                ++it;
                continue;
            }
            receiver.onCanFrame(now, it->frame);
            it = bus.erase(it);
            ++framesDelivered;
        }
        // Controller -> box: commands decoded with the box-side decoder.
        CanFrame out{};
        if (receiver.pollOutgoing(now, out)) {
            Message m{};
            if (decodeCanFrame(kDefaultBaseId, Receiver::kBox, out, m) == DecodeStatus::kOk &&
                m.command.code == CommandCode::kArm) {
                boxArmed = true;
                ++commandsReceived;
            }
        }
        const ControllerOutput& o = controller.step(now, 1000);
        // Plant.
        const double alpha = 0.001 / servoTauS;
        for (int a = 0; a < 3; ++a) arm[a] += (o.position[a] / kUnitsPerMetre - arm[a]) * alpha;
        jawM = o.jawWidth / double(kWidthRawPerMetre);
    }
    double distance() const {
        return std::sqrt(std::pow(arm[0] - goal[0], 2) + std::pow(arm[1] - goal[1], 2) +
                         std::pow(arm[2] - goal[2], 2));
    }
};

struct StepResponse {
    double settleS = -1;   // last entry into the 1 mm band
    double overshootM = 0; // largest excursion beyond the goal along the step direction
    double finalErrorM = 0;
    double jawSettleS = -1;
};

StepResponse runStep(Sim& sim, double seconds) {
    double dir[3], len = 0;
    for (int a = 0; a < 3; ++a) len += std::pow(sim.goal[a] - sim.arm[a], 2);
    len = std::sqrt(len);
    for (int a = 0; a < 3; ++a) dir[a] = (sim.goal[a] - sim.arm[a]) / len;
    StepResponse r;
    bool inside = false;
    const int ticks = int(seconds * 1000);
    for (int i = 0; i < ticks; ++i) {
        sim.tick();
        const double t = sim.now / 1e6;
        double along = 0;
        for (int a = 0; a < 3; ++a) along += (sim.arm[a] - sim.goal[a]) * dir[a];
        if (along > r.overshootM) r.overshootM = along;
        const bool in = sim.distance() <= 0.001;
        if (in && !inside) r.settleS = t;
        if (!in) r.settleS = -1;
        inside = in;
        if (std::fabs(sim.jawM - sim.goalWidthM) > 0.0001) r.jawSettleS = -1;
        else if (r.jawSettleS < 0) r.jawSettleS = t;
    }
    r.finalErrorM = sim.distance();
    return r;
}

TEST(ClosedLoop, StepConvergesWithinStatedTimeAndOvershoot) {
    Sim sim;
    const StepResponse r = runStep(sim, 4.0);
    std::printf("closed loop 300 mm step: settle(1 mm) %.3f s, overshoot %.4f mm, final error %.4f mm, "
                "jaw settle %.3f s, frames %zu\n",
                r.settleS, r.overshootM * 1000, r.finalErrorM * 1000, r.jawSettleS, sim.framesDelivered);
    RecordProperty("settle_ms", int(r.settleS * 1000));
    RecordProperty("overshoot_um", int(r.overshootM * 1e6));
    EXPECT_EQ(sim.commandsReceived, 1u) << "the firmware armed the box once";
    ASSERT_GT(r.settleS, 0) << "never settled within 1 mm";
    EXPECT_LE(r.settleS, 2.5);
    EXPECT_LE(r.overshootM, 0.001);
    EXPECT_LE(r.finalErrorM, 0.0005);
    EXPECT_GT(r.jawSettleS, 0);
    EXPECT_LE(r.jawSettleS, 1.0);
    EXPECT_EQ(sim.receiver.counters().rejected, 0u);
}

TEST(ClosedLoop, SlowerServoAndLongerLatencyStillConverge) {
    Sim sim;
    sim.servoTauS = 0.080;
    sim.latencyUs = 45'000;
    sim.framePeriodUs = 33'333;  // 30 fps
    const StepResponse r = runStep(sim, 5.0);
    std::printf("closed loop, 30 fps, 45 ms latency, 80 ms servo: settle %.3f s, overshoot %.3f mm\n", r.settleS,
                r.overshootM * 1000);
    ASSERT_GT(r.settleS, 0);
    EXPECT_LE(r.settleS, 3.5);
    EXPECT_LE(r.overshootM, 0.010) << "3.3 % of the step: the price of 3x the lag at the same gain";
}

TEST(ClosedLoop, MissingHeartbeatHoldsAndRecovers) {
    Sim sim;
    for (int i = 0; i < 800; ++i) sim.tick();  // mid-move
    ASSERT_EQ(sim.controller.output().hold, kHoldNone);
    ASSERT_GT(norm(sim.controller.output().velocity), 0u);
    sim.heartbeats = false;
    const uint32_t lastHeartbeat = sim.nextHeartbeat - sim.heartbeatPeriodUs;
    uint32_t heldAt = 0;
    while (sim.now < lastHeartbeat + 400'000) {
        sim.tick();
        if (!heldAt && (sim.controller.output().hold & kHoldNoHeartbeat)) heldAt = sim.now;
    }
    ASSERT_NE(heldAt, 0u) << "never held";
    const uint32_t reaction = heldAt - lastHeartbeat;
    std::printf("heartbeat lost: hold %.1f ms after the last heartbeat\n", reaction / 1000.0);
    EXPECT_LE(reaction, defaultControllerConfig().heartbeatTimeoutUs + 1000);
    EXPECT_GT(reaction, defaultControllerConfig().heartbeatTimeoutUs);
    // Holding: the command is frozen, velocity zero, the arm settles on the frozen command.
    const ControllerOutput frozen = sim.controller.output();
    EXPECT_EQ(frozen.velocity, (Vec3i{0, 0, 0}));
    const double before = sim.distance();
    for (int i = 0; i < 1000; ++i) {
        sim.tick();
        ASSERT_EQ(sim.controller.output().position, frozen.position);
        ASSERT_EQ(sim.controller.output().jawWidth, frozen.jawWidth);
    }
    EXPECT_GT(sim.distance(), 0.01) << "stopped short of the goal";
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(sim.arm[a], frozen.position[a] / kUnitsPerMetre, 0.0002);
    EXPECT_LT(std::fabs(before - sim.distance()), 0.02) << "arm stopped (only servo lag left)";
    // Heartbeats back: moves on and converges.
    sim.heartbeats = true;
    const StepResponse r = runStep(sim, 3.0);
    EXPECT_EQ(sim.controller.output().hold, kHoldNone);
    EXPECT_GT(r.settleS, 0);
    EXPECT_LE(r.finalErrorM, 0.0005);
    EXPECT_EQ(sim.controller.holdTransitions(), 1u);
}

}  // namespace
}  // namespace st::fw
