// The pick-and-place planner in closed loop with a simulated arm: rate-limited tool
// motion, jaws that take time to close, objects that are carried when grasped and
// dropped where released, observations with measurement noise.
#include <gtest/gtest.h>

#include <random>

#include "link/protocol/stereotrack_protocol_decode.h"
#include "link/protocol/stereotrack_protocol_units.h"
#include "servo/pick_place.h"

namespace st::servo {
namespace {

struct SimObject {
    ObservedObject obs;
    Vec3 truth;
    bool attached = false;
};

class SimArm {
public:
    Vec3 tool{0.0, 0.0, 0.2};
    double yaw = 0;
    double jaw = 0.08;      // opening, metres
    double maxSpeed = 0.25; // m/s
    double dt = 1.0 / 30;
    int slipsLeft = 0;      // grasps that fail before one holds
    bool graspDecided = false;
    std::vector<SimObject> objects;
    std::mt19937 rng{77};

    void apply(const ServoSetpoint& s) {
        const Vec3 d = s.position - tool;
        const double step = maxSpeed * dt;
        tool += d.norm() > step ? Vec3(d.normalized() * step) : d;
        const double dy = std::remainder(s.yaw - yaw, 2 * M_PI);
        yaw += std::clamp(dy, -0.1, 0.1);
        const double target = s.action == proto::GripAction::kClose ? 0.0 : s.action == proto::GripAction::kOpen ? 0.08 : jaw;
        jaw += std::clamp(target - jaw, -0.02, 0.02);
        if (jaw > 0.03) graspDecided = false;
        for (SimObject& o : objects) {
            if (!o.attached && !graspDecided && jaw < 0.01 && (o.truth - tool).norm() < 0.01) {
                graspDecided = true;  // this closing either holds the object or slips
                if (slipsLeft > 0) {
                    --slipsLeft;
                } else {
                    o.attached = true;
                }
            }
            if (o.attached && jaw > 0.03) {
                o.attached = false;
                o.truth.z() = 0.02;  // drops onto the table (grasp point 2 cm above it)
            }
            if (o.attached) o.truth = tool;
        }
    }

    GripperState observeGripper() {
        std::normal_distribution<double> n(0, 0.0005);
        return {tool + Vec3(n(rng), n(rng), n(rng)), yaw, jaw < 0.01, true};
    }
    std::vector<ObservedObject> observeObjects() {
        std::normal_distribution<double> n(0, 0.0005);
        std::vector<ObservedObject> out;
        for (const SimObject& o : objects) {
            ObservedObject ob = o.obs;
            ob.position = o.truth + Vec3(n(rng), n(rng), n(rng));
            out.push_back(ob);
        }
        return out;
    }
};

PickPlaceConfig config() {
    PickPlaceConfig c;
    c.rules = {{1, ShapeClass::kCircle, Vec3(0.30, 0.20, 0.02), 0.0},
               {1, ShapeClass::kSquare, Vec3(0.30, -0.20, 0.02), M_PI / 2},
               {2, ShapeClass::kUnknown, Vec3(-0.30, 0.20, 0.02), 0.0}};
    return c;
}

SimObject object(uint8_t id, uint8_t colour, ShapeClass shape, double x, double y, double yaw) {
    SimObject o;
    o.obs.id = id;
    o.obs.colourClass = colour;
    o.obs.shape = shape;
    o.obs.graspYaw = yaw;
    o.truth = Vec3(x, y, 0.02);
    return o;
}

int run(SimArm& arm, PickPlacePlanner& planner, int maxFrames) {
    for (int f = 0; f < maxFrames; ++f) {
        const auto objs = arm.observeObjects();
        const ServoSetpoint& s = planner.step(objs.data(), int(objs.size()), arm.observeGripper());
        if (s.phase == PickPhase::kDone) return f;
        arm.apply(s);
    }
    return -1;
}

TEST(PickPlace, SortsObjectsByColourAndShapeInClosedLoop) {
    SimArm arm;
    arm.objects = {object(1, 1, ShapeClass::kCircle, 0.05, 0.10, 0.3),
                   object(2, 1, ShapeClass::kSquare, -0.10, 0.05, 1.2),
                   object(3, 2, ShapeClass::kTriangle, 0.10, -0.12, -0.4),
                   object(4, 3, ShapeClass::kCircle, -0.05, -0.08, 0.0)};  // no rule: stays
    PickPlacePlanner planner(config());
    const int frames = run(arm, planner, 3000);
    ASSERT_GT(frames, 0) << "not done; phase " << phaseName(planner.phase());
    EXPECT_EQ(planner.placed(), 3);
    EXPECT_EQ(planner.failed(), 0);
    const auto cfg = config();
    EXPECT_LT((arm.objects[0].truth - cfg.rules[0].place).head<2>().norm(), 0.01);
    EXPECT_LT((arm.objects[1].truth - cfg.rules[1].place).head<2>().norm(), 0.01);
    EXPECT_LT((arm.objects[2].truth - cfg.rules[2].place).head<2>().norm(), 0.01);
    EXPECT_LT((arm.objects[3].truth - Vec3(-0.05, -0.08, 0.02)).norm(), 1e-12);  // untouched
    std::printf("three objects sorted in %d frames (%.1f s at 30 fps)\n", frames, frames / 30.0);
    // Once done it keeps watching: an object put back is picked again.
    arm.objects[0].truth = Vec3(0.0, 0.0, 0.02);
    const int again = run(arm, planner, 1500);
    EXPECT_GT(again, 0);
    EXPECT_EQ(planner.placed(), 4);
}

TEST(PickPlace, ASlippedGraspIsRetriedThenAbandoned) {
    SimArm arm;
    arm.slipsLeft = 1;
    arm.objects = {object(7, 2, ShapeClass::kSquare, 0.05, 0.05, 0.0)};
    PickPlacePlanner planner(config());
    ASSERT_GT(run(arm, planner, 3000), 0);
    EXPECT_EQ(planner.placed(), 1);
    EXPECT_EQ(planner.failed(), 0);
    EXPECT_EQ(planner.aborts(), 1);  // the slip was noticed after lifting, then retried

    SimArm hopeless;
    hopeless.slipsLeft = 100;
    hopeless.objects = {object(8, 2, ShapeClass::kSquare, 0.05, 0.05, 0.0)};
    PickPlacePlanner p2(config());
    ASSERT_GT(run(hopeless, p2, 3000), 0);
    EXPECT_EQ(p2.placed(), 0);
    EXPECT_EQ(p2.failed(), 1);
    EXPECT_EQ(p2.attempts(8), 2);
}

TEST(PickPlace, FollowsAMovingTargetAndReselectsWhenItVanishes) {
    SimArm arm;
    arm.maxSpeed = 0.05;  // slow arm: still approaching after 100 frames
    arm.objects = {object(1, 1, ShapeClass::kCircle, 0.15, 0.0, 0.0),
                   object(2, 1, ShapeClass::kCircle, -0.20, 0.0, 0.0)};
    PickPlacePlanner planner(config());
    for (int f = 0; f < 100; ++f) {  // approaching object 1 (the nearer one)
        const auto objs = arm.observeObjects();
        arm.apply(planner.step(objs.data(), int(objs.size()), arm.observeGripper()));
        arm.objects[0].truth.x() += 0.0003;  // it is pushed along the table
    }
    EXPECT_EQ(planner.phase(), PickPhase::kApproach);
    EXPECT_EQ(planner.setpoint().objectId, 1);
    EXPECT_NEAR(planner.setpoint().position.x(), arm.objects[0].truth.x(), 0.003);
    // Object 1 is taken away: after lostFrames the planner goes for object 2.
    arm.objects.erase(arm.objects.begin());
    for (int k = 0; k < 40; ++k) {
        const auto objs = arm.observeObjects();
        arm.apply(planner.step(objs.data(), int(objs.size()), arm.observeGripper()));
    }
    EXPECT_EQ(planner.setpoint().objectId, 2);
}

TEST(PickPlace, ServoErrorIsDesiredMinusMeasured) {
    PickPlacePlanner planner(config());
    ObservedObject o;
    o.id = 5;
    o.colourClass = 2;
    o.position = Vec3(0.1, 0.2, 0.02);
    GripperState g;
    g.position = Vec3(0.0, 0.0, 0.3);
    planner.step(&o, 1, g);
    EXPECT_EQ(planner.phase(), PickPhase::kApproach);
    const Vec3 expected = Vec3(0.1, 0.2, 0.02 + 0.08) - g.position;
    EXPECT_LT((planner.error().position - expected).norm(), 1e-12);
    EXPECT_NEAR(planner.error().distance, expected.norm(), 1e-12);
}

TEST(PickPlace, SetpointsEncodeIntoTheWireProtocol) {
    ServoSetpoint s;
    s.kind = proto::SetpointKind::kPick;
    s.position = Vec3(0.125, -0.5, 0.0203);
    s.yaw = -M_PI / 4;
    s.jawWidth = 0.0425;
    s.action = proto::GripAction::kClose;
    s.objectId = 9;
    const proto::SetpointFd fd = toProtocolFd(s, 17);
    uint8_t buf[proto::SetpointFd::kLength];
    ASSERT_EQ(proto::encode(fd, buf), proto::SetpointFd::kLength);
    proto::SetpointFd back{};
    ASSERT_EQ(proto::decode(buf, sizeof buf, back), proto::DecodeStatus::kOk);
    EXPECT_EQ(back, fd);
    EXPECT_NEAR(proto::positionMetres(back.position.x), 0.125, 0.0000625);
    EXPECT_NEAR(proto::positionMetres(back.position.y), -0.5, 0.0000625);
    EXPECT_NEAR(proto::positionMetres(back.position.z), 0.0203, 0.0000625);
    EXPECT_NEAR(proto::angleRadians(back.yaw), -M_PI / 4, 1e-4);
    EXPECT_NEAR(proto::widthMetres(back.width), 0.0425, 1e-5);
    EXPECT_EQ(back.action, proto::GripAction::kClose);
    EXPECT_EQ(back.objectId, 9);
    const proto::Setpoint sp = toProtocolSetpoint(s, 17);
    const proto::SetpointGrip gr = toProtocolGrip(s, 17);
    EXPECT_EQ(sp.position, fd.position);
    EXPECT_EQ(gr.yaw, fd.yaw);
    EXPECT_EQ(gr.width, fd.width);
}

TEST(PickPlace, BadConfigIsRefusedWithTheField) {
    PickPlaceConfig c = config();
    c.hoverHeight = -1;
    try {
        PickPlacePlanner p(c);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("hover_height"), std::string::npos) << e.what();
    }
    c = config();
    c.rules.clear();
    EXPECT_THROW(PickPlacePlanner{c}, std::invalid_argument);
}

}  // namespace
}  // namespace st::servo
