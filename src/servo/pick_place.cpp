#include "servo/pick_place.h"

#include <cmath>
#include <stdexcept>

#include "link/protocol/stereotrack_protocol_units.h"

namespace st::servo {

namespace {

double wrapPi(double a) { return std::remainder(a, 2 * M_PI); }

// A parallel gripper closing along yaw and yaw + pi is the same grasp: take the one
// nearer the current yaw.
double nearestEquivalentYaw(double yaw, double current) {
    return current + std::remainder(yaw - current, M_PI);
}

[[noreturn]] void bad(const std::string& what) {
    throw std::invalid_argument("pick-and-place config: " + what);
}

}  // namespace

std::string_view phaseName(PickPhase p) {
    switch (p) {
        case PickPhase::kIdle: return "idle";
        case PickPhase::kApproach: return "approach";
        case PickPhase::kDescend: return "descend";
        case PickPhase::kGrasp: return "grasp";
        case PickPhase::kLift: return "lift";
        case PickPhase::kTransfer: return "transfer";
        case PickPhase::kLower: return "lower";
        case PickPhase::kRelease: return "release";
        case PickPhase::kRetreat: return "retreat";
        case PickPhase::kAbort: return "abort";
        case PickPhase::kDone: return "done";
    }
    return "?";
}

void PickPlaceConfig::validate() const {
    if (rules.empty()) bad("rules: expected at least one colour/shape -> place rule");
    for (size_t i = 0; i < rules.size(); ++i)
        if (!rules[i].place.allFinite() || !std::isfinite(rules[i].placeYaw))
            bad("rules[" + std::to_string(i) + "].place: expected finite metres");
    const std::pair<const char*, double> positive[] = {
        {"hover_height", hoverHeight}, {"lift_height", liftHeight},
        {"position_tolerance", positionTolerance}, {"yaw_tolerance", yawTolerance},
        {"placed_tolerance", placedTolerance}, {"grasp_check_distance", graspCheckDistance}};
    for (const auto& [key, v] : positive)
        if (!(std::isfinite(v) && v > 0)) bad(std::string(key) + ": expected a positive number");
    if (settleFrames < 1 || gripFrames < 0 || lostFrames < 1 || phaseTimeoutFrames < 1 || maxAttempts < 1)
        bad("settle/grip/lost/timeout frames and max_attempts: expected positive counts");
    if (!(openWidth > closedWidth && closedWidth >= 0)) bad("open_width: expected > closed_width >= 0");
}

PickPlacePlanner::PickPlacePlanner(PickPlaceConfig config) : cfg_(std::move(config)) {
    cfg_.validate();
    setpoint_.jawWidth = cfg_.openWidth;
}

const PlaceRule* PickPlacePlanner::ruleFor(const ObservedObject& o) const {
    for (const PlaceRule& r : cfg_.rules)
        if (r.colourClass == o.colourClass && (r.shape == ShapeClass::kUnknown || r.shape == o.shape)) return &r;
    return nullptr;
}

const ObservedObject* PickPlacePlanner::find(const ObservedObject* objects, int count, uint8_t id) const {
    for (int i = 0; i < count; ++i)
        if (objects[i].id == id && objects[i].visible) return &objects[i];
    return nullptr;
}

void PickPlacePlanner::enter(PickPhase p) {
    setpoint_.phase = p;
    settled_ = 0;
    phaseFrames_ = 0;
}

void PickPlacePlanner::giveUp() {
    ++aborts_;
    if (++attempts_[target_] >= cfg_.maxAttempts) {
        done_[target_] = true;
        ++failed_;
    }
    enter(PickPhase::kAbort);
}

bool PickPlacePlanner::reached(const GripperState& g, const Vec3& target, double yaw) {
    error_.valid = g.valid;
    if (!g.valid) {
        settled_ = 0;
        return false;
    }
    error_.position = target - g.position;
    error_.yaw = wrapPi(yaw - g.yaw);
    error_.distance = error_.position.norm();
    if (error_.distance <= cfg_.positionTolerance && std::abs(error_.yaw) <= cfg_.yawTolerance)
        ++settled_;
    else
        settled_ = 0;
    return settled_ >= cfg_.settleFrames;
}

void PickPlacePlanner::selectTarget(const ObservedObject* objects, int count, const GripperState& g) {
    const ObservedObject* best = nullptr;
    const PlaceRule* bestRule = nullptr;
    double bestD = INFINITY;
    for (int i = 0; i < count; ++i) {
        const ObservedObject& o = objects[i];
        if (!o.visible || o.id == 0 || done_[o.id]) continue;
        const PlaceRule* r = ruleFor(o);
        if (!r) continue;
        // Already where it belongs (placed earlier, or put there by hand).
        if ((o.position.head<2>() - r->place.head<2>()).norm() <= cfg_.placedTolerance) continue;
        const double d = (o.position - g.position).norm();
        if (d < bestD) {
            bestD = d;
            best = &o;
            bestRule = r;
        }
    }
    if (!best) {
        enter(PickPhase::kDone);
        return;
    }
    target_ = best->id;
    targetPos_ = best->position;
    targetYaw_ = nearestEquivalentYaw(best->graspYaw, g.yaw);
    place_ = bestRule->place;
    placeYaw_ = nearestEquivalentYaw(bestRule->placeYaw, targetYaw_);
    unseenFrames_ = 0;
    holding_ = true;
    enter(PickPhase::kApproach);
}

const ServoSetpoint& PickPlacePlanner::step(const ObservedObject* objects, int count,
                                            const GripperState& g) {
    ++phaseFrames_;
    const Vec3 up(0, 0, 1);
    // While the object sits on the table, follow it (visual servoing on a moving or
    // re-measured target); once grasped it moves with the jaws.
    const bool onTable = setpoint_.phase == PickPhase::kApproach || setpoint_.phase == PickPhase::kDescend;
    if (onTable) {
        if (const ObservedObject* o = find(objects, count, target_)) {
            targetPos_ = o->position;
            targetYaw_ = nearestEquivalentYaw(o->graspYaw, targetYaw_);
            unseenFrames_ = 0;
        } else if (++unseenFrames_ > cfg_.lostFrames) {
            enter(PickPhase::kIdle);
        }
    }
    if (phaseFrames_ > cfg_.phaseTimeoutFrames && setpoint_.phase != PickPhase::kDone &&
        setpoint_.phase != PickPhase::kIdle && setpoint_.phase != PickPhase::kAbort)
        giveUp();

    ServoSetpoint& s = setpoint_;
    switch (s.phase) {
        case PickPhase::kIdle:
        case PickPhase::kDone:
            selectTarget(objects, count, g);
            if (s.phase == PickPhase::kDone) {
                // Hold where the gripper is (or was last commanded), jaws open.
                if (!holding_ && g.valid) s.position = g.position;  // never commanded yet
                holding_ = true;
                s.kind = proto::SetpointKind::kNone;
                s.action = proto::GripAction::kOpen;
                s.jawWidth = cfg_.openWidth;
                s.objectId = 0;
                return s;
            }
            [[fallthrough]];
        case PickPhase::kApproach:
            s.kind = proto::SetpointKind::kApproach;
            s.position = targetPos_ + cfg_.hoverHeight * up;
            s.yaw = targetYaw_;
            s.action = proto::GripAction::kOpen;
            s.jawWidth = cfg_.openWidth;
            s.objectId = target_;
            if (reached(g, s.position, s.yaw)) enter(PickPhase::kDescend);
            break;
        case PickPhase::kDescend:
            s.kind = proto::SetpointKind::kPick;
            s.position = targetPos_;
            s.yaw = targetYaw_;
            if (reached(g, s.position, s.yaw)) enter(PickPhase::kGrasp);
            break;
        case PickPhase::kGrasp:
            s.action = proto::GripAction::kClose;
            s.jawWidth = cfg_.closedWidth;
            reached(g, s.position, s.yaw);
            if (phaseFrames_ >= cfg_.gripFrames && g.closed) enter(PickPhase::kLift);
            break;
        case PickPhase::kLift: {
            s.position = targetPos_ + cfg_.liftHeight * up;
            if (reached(g, s.position, s.yaw)) {
                // Did the object come along? Seen near the jaws, or hidden by them.
                const ObservedObject* o = find(objects, count, target_);
                const Vec3 expected = g.position;
                if (o && (o->position - expected).norm() > cfg_.graspCheckDistance) {
                    giveUp();  // slipped: open, go up, try again (or leave it)
                    break;
                }
                enter(PickPhase::kTransfer);
            }
            break;
        }
        case PickPhase::kTransfer:
            s.kind = proto::SetpointKind::kPlace;
            s.position = place_ + cfg_.liftHeight * up;
            s.yaw = placeYaw_;
            if (reached(g, s.position, s.yaw)) enter(PickPhase::kLower);
            break;
        case PickPhase::kLower:
            s.position = place_;
            if (reached(g, s.position, s.yaw)) enter(PickPhase::kRelease);
            break;
        case PickPhase::kRelease:
            s.action = proto::GripAction::kOpen;
            s.jawWidth = cfg_.openWidth;
            reached(g, s.position, s.yaw);
            if (phaseFrames_ >= cfg_.gripFrames && !g.closed) enter(PickPhase::kRetreat);
            break;
        case PickPhase::kRetreat:
            s.kind = proto::SetpointKind::kRetreat;
            s.position = place_ + cfg_.hoverHeight * up;
            if (reached(g, s.position, s.yaw)) {
                // Not marked done: if it is moved away again it is picked again.
                attempts_[target_] = 0;
                ++placed_;
                enter(PickPhase::kIdle);
            }
            break;
        case PickPhase::kAbort:
            s.kind = proto::SetpointKind::kRetreat;
            s.action = proto::GripAction::kOpen;
            s.jawWidth = cfg_.openWidth;
            if (phaseFrames_ == 1) s.position = (g.valid ? g.position : s.position) + cfg_.hoverHeight * up;
            if (reached(g, s.position, s.yaw) || phaseFrames_ > cfg_.phaseTimeoutFrames) enter(PickPhase::kIdle);
            break;
    }
    return s;
}

proto::Setpoint toProtocolSetpoint(const ServoSetpoint& s, uint8_t seq) {
    return proto::Setpoint{s.kind, seq, proto::positionRaw(s.position.x(), s.position.y(), s.position.z())};
}

proto::SetpointGrip toProtocolGrip(const ServoSetpoint& s, uint8_t seq) {
    return proto::SetpointGrip{s.kind, seq, proto::angleRaw(s.yaw), proto::widthRaw(s.jawWidth), s.action,
                               s.objectId};
}

proto::SetpointFd toProtocolFd(const ServoSetpoint& s, uint8_t seq) {
    return proto::SetpointFd{s.kind,
                             seq,
                             proto::positionRaw(s.position.x(), s.position.y(), s.position.z()),
                             proto::angleRaw(s.yaw),
                             proto::widthRaw(s.jawWidth),
                             s.action,
                             s.objectId};
}

bool imageServoError(const TablePlane& table, const Vec3& desired, const Point2& measuredPx,
                     Point2& errorPx) {
    Point2 px;
    if (!table.tableToPixel(desired, px)) return false;
    errorPx = {px.x - measuredPx.x, px.y - measuredPx.y};
    return true;
}

}  // namespace st::servo
