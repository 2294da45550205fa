#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "link/protocol/stereotrack_protocol.h"
#include "servo/plane_pose.h"
#include "servo/shape.h"

namespace st::servo {

// Pick-and-place of coloured objects by colour and shape (paper 2, Fig. 6c/6d): a
// state machine that turns per-frame observations of the objects and the gripper into
// gripper setpoints for the wire protocol. All positions are metres in one planning
// frame whose +Z points up from the table (the table frame of TablePlane, or the
// robot base); the daemon transforms setpoints into the protocol's output frame.

struct ObservedObject {
    uint8_t id = 0;            // tracker identity (1..255; 0 is the gripper on the wire)
    uint8_t colourClass = 0;   // vision colour class index
    ShapeClass shape = ShapeClass::kUnknown;
    Vec3 position = Vec3::Zero();  // grasp point (top centre) in the planning frame
    double graspYaw = 0;       // closing direction of the jaws, radians about +Z
    bool visible = true;
};

struct GripperState {
    Vec3 position = Vec3::Zero();  // tool centre point, measured (vision or stereo)
    double yaw = 0;
    bool closed = false;           // jaws reported closed by the controller (or vision)
    bool valid = true;             // false: not seen this frame
};

// Where objects of a colour (and optionally a shape) go.
struct PlaceRule {
    uint8_t colourClass = 0;
    ShapeClass shape = ShapeClass::kUnknown;  // kUnknown: any shape of that colour
    Vec3 place = Vec3::Zero();
    double placeYaw = 0;
};

struct PickPlaceConfig {
    std::vector<PlaceRule> rules;   // first matching rule wins
    double hoverHeight = 0.08;      // above the grasp / place point while approaching
    double liftHeight = 0.12;       // carry height above the place point and grasp point
    double positionTolerance = 0.004;  // servo error below which a waypoint is reached
    double yawTolerance = 0.05;     // rad
    int settleFrames = 3;           // consecutive frames within tolerance
    int gripFrames = 8;             // frames to wait for the jaws to close or open
    int lostFrames = 15;            // target unseen this long: choose again
    int phaseTimeoutFrames = 300;   // a waypoint not reached in time aborts the attempt
    int maxAttempts = 2;            // per object, then it is left alone
    double openWidth = 0.08, closedWidth = 0.0;  // jaw opening commanded, metres
    double placedTolerance = 0.02;  // an object this close to its place counts as placed
    double graspCheckDistance = 0.03;  // after lifting, the object must be this close to the jaws

    // Throws std::invalid_argument naming the field and the expectation.
    void validate() const;
};

enum class PickPhase : uint8_t {
    kIdle,      // choosing a target
    kApproach,  // above the target, jaws open
    kDescend,   // down to the grasp point
    kGrasp,     // closing
    kLift,      // up with the object
    kTransfer,  // above the place point
    kLower,     // down to the place point
    kRelease,   // opening
    kRetreat,   // back up
    kAbort,     // attempt given up: up, jaws open
    kDone,      // nothing left to do (holds position, keeps watching)
};
std::string_view phaseName(PickPhase p);

struct ServoSetpoint {
    PickPhase phase = PickPhase::kIdle;
    proto::SetpointKind kind = proto::SetpointKind::kNone;
    Vec3 position = Vec3::Zero();
    double yaw = 0;
    double jawWidth = 0;
    proto::GripAction action = proto::GripAction::kNone;
    uint8_t objectId = 0;
};

// Position-based servo error (desired - measured) of the current waypoint.
struct ServoError {
    Vec3 position = Vec3::Zero();
    double yaw = 0;           // wrapped to (-pi, pi]
    double distance = 0;      // |position|
    bool valid = false;       // gripper seen
};

class PickPlacePlanner {
public:
    static constexpr int kMaxObjectIds = 256;

    explicit PickPlacePlanner(PickPlaceConfig config);

    // One call per frame. `objects`: this frame's observations (any order).
    const ServoSetpoint& step(const ObservedObject* objects, int count, const GripperState& gripper);

    const ServoSetpoint& setpoint() const { return setpoint_; }
    const ServoError& error() const { return error_; }
    PickPhase phase() const { return setpoint_.phase; }
    int placed() const { return placed_; }
    int failed() const { return failed_; }
    int aborts() const { return aborts_; }  // attempts given up (slips, timeouts)
    int attempts(uint8_t id) const { return attempts_[id]; }

private:
    const PlaceRule* ruleFor(const ObservedObject& o) const;
    const ObservedObject* find(const ObservedObject* objects, int count, uint8_t id) const;
    bool reached(const GripperState& g, const Vec3& target, double yaw);
    void enter(PickPhase p);
    void giveUp();
    void selectTarget(const ObservedObject* objects, int count, const GripperState& g);

    PickPlaceConfig cfg_;
    ServoSetpoint setpoint_;
    ServoError error_;
    std::array<uint8_t, kMaxObjectIds> attempts_{};
    std::array<bool, kMaxObjectIds> done_{};
    int placed_ = 0, failed_ = 0, aborts_ = 0;
    bool holding_ = false;  // a position has been commanded (kDone holds it)
    int settled_ = 0, phaseFrames_ = 0, unseenFrames_ = 0;
    uint8_t target_ = 0;
    Vec3 targetPos_ = Vec3::Zero();
    double targetYaw_ = 0;
    Vec3 place_ = Vec3::Zero();
    double placeYaw_ = 0;
};

// Setpoint -> protocol messages (classic CAN pair, and the CAN FD frame).
proto::Setpoint toProtocolSetpoint(const ServoSetpoint& s, uint8_t seq);
proto::SetpointGrip toProtocolGrip(const ServoSetpoint& s, uint8_t seq);
proto::SetpointFd toProtocolFd(const ServoSetpoint& s, uint8_t seq);

// Image-based servo error: the desired point projected into the image minus the
// gripper blob's measured centroid, pixels. False if the point is behind the camera.
bool imageServoError(const TablePlane& table, const Vec3& desired, const Point2& measuredPx,
                     Point2& errorPx);

}  // namespace st::servo
