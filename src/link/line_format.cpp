#include "link/line_format.h"

#include <cctype>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "link/protocol/stereotrack_protocol_units.h"

namespace st::link {

using namespace proto;

const char* profileName(Profile p) {
    switch (p) {
        case Profile::kNone: return "none";
        case Profile::kTrack: return "track";
        case Profile::kMocap: return "mocap";
        case Profile::kServo: return "servo";
    }
    return "?";
}

const char* targetStateName(TargetState s) {
    switch (s) {
        case TargetState::kLost: return "lost";
        case TargetState::kAcquiring: return "acquiring";
        case TargetState::kTracked: return "tracked";
        case TargetState::kPredicted: return "predicted";
        case TargetState::kMerged: return "merged";
    }
    return "?";
}

namespace {

const char* kindName(SetpointKind k) {
    switch (k) {
        case SetpointKind::kNone: return "none";
        case SetpointKind::kApproach: return "approach";
        case SetpointKind::kPick: return "pick";
        case SetpointKind::kPlace: return "place";
        case SetpointKind::kRetreat: return "retreat";
    }
    return "?";
}

const char* actionName(GripAction a) {
    switch (a) {
        case GripAction::kNone: return "none";
        case GripAction::kOpen: return "open";
        case GripAction::kClose: return "close";
    }
    return "?";
}

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
    char buf[256];
    va_list ap;
    va_start(ap, f);
    vsnprintf(buf, sizeof(buf), f, ap);
    va_end(ap);
    return buf;
}

std::string pos(const Vec3& p) {
    return fmt("x=%.6f y=%.6f z=%.6f", positionMetres(p.x), positionMetres(p.y), positionMetres(p.z));
}
std::string vel(const Vec3& v) {
    return fmt("vx=%.4f vy=%.4f vz=%.4f", velocityMetresPerSecond(v.x), velocityMetresPerSecond(v.y),
               velocityMetresPerSecond(v.z));
}
std::string rot(int16_t r, int16_t p, int16_t y) {
    constexpr double kDeg = 180.0 / kPi;
    return fmt("roll=%.3f pitch=%.3f yaw=%.3f", angleRadians(r) * kDeg, angleRadians(p) * kDeg,
               angleRadians(y) * kDeg);
}

}  // namespace

std::string formatLine(const Message& m) {
    const std::string node = fmt("node=%u ", m.node);
    switch (m.type) {
        case MessageType::kHeartbeat: {
            const Heartbeat& h = m.heartbeat;
            return "HB " + node +
                   fmt("n=%u profile=%s armed=%d tracking=%d health=0x%02x fps=%.2f errors=0x%04x\n", h.counter,
                       profileName(h.profile), h.armed, h.tracking, h.health, fpsHertz(h.fps), h.errors);
        }
        case MessageType::kFrameInfo: {
            const FrameInfo& f = m.frameInfo;
            return "FRAME " + node + fmt("seq=%u age_ms=%.2f targets=%u objects=%u\n", f.sequence,
                                         ageSeconds(f.age) * 1000, f.targetCount, f.objectCount);
        }
        case MessageType::kTargetPosition:
            return "TPOS " + node + fmt("id=%u seq=%u ", m.targetPosition.targetId, m.targetPosition.seq) +
                   pos(m.targetPosition.position) + "\n";
        case MessageType::kTargetVelocity:
            return "TVEL " + node + fmt("id=%u seq=%u ", m.targetVelocity.targetId, m.targetVelocity.seq) +
                   vel(m.targetVelocity.velocity) + "\n";
        case MessageType::kTargetStatus: {
            const TargetStatus& t = m.targetStatus;
            return "TSTAT " + node +
                   fmt("id=%u seq=%u state=%s flags=0x%x conf=%.3f age_ms=%.2f unc_m=%.6f\n", t.targetId, t.seq,
                       targetStateName(t.state), t.flags, confidenceFraction(t.confidence), ageSeconds(t.age) * 1000,
                       uncertaintyMetres(t.uncertainty));
        }
        case MessageType::kObjectPosition:
            return "OPOS " + node + fmt("id=%u seq=%u ", m.objectPosition.objectId, m.objectPosition.seq) +
                   pos(m.objectPosition.position) + "\n";
        case MessageType::kObjectOrientation: {
            const ObjectOrientation& o = m.objectOrientation;
            return "OROT " + node + fmt("id=%u seq=%u ", o.objectId, o.seq) + rot(o.roll, o.pitch, o.yaw) + "\n";
        }
        case MessageType::kSetpoint:
            return "SP " + node + fmt("kind=%s seq=%u ", kindName(m.setpoint.kind), m.setpoint.seq) +
                   pos(m.setpoint.position) + "\n";
        case MessageType::kSetpointGrip: {
            const SetpointGrip& g = m.setpointGrip;
            return "SPGRIP " + node +
                   fmt("kind=%s seq=%u yaw=%.3f width_mm=%.2f action=%s object=%u\n", kindName(g.kind), g.seq,
                       angleRadians(g.yaw) * 180.0 / kPi, widthMetres(g.width) * 1000, actionName(g.action),
                       g.objectId);
        }
        case MessageType::kCommand:
            return "CMD " + node + fmt("code=%u arg=%u ", unsigned(m.command.code), m.command.arg) +
                   pos(m.command.position) + "\n";
        case MessageType::kTargetFd: {
            const TargetFd& t = m.targetFd;
            return "TFD " + node +
                   fmt("id=%u seq=%u state=%s flags=0x%x conf=%.3f age_ms=%.2f unc_m=%.6f ", t.targetId, t.sequence,
                       targetStateName(t.state), t.flags, confidenceFraction(t.confidence), ageSeconds(t.age) * 1000,
                       uncertaintyMetres(t.uncertainty)) +
                   pos(t.position) + " " + vel(t.velocity) + "\n";
        }
        case MessageType::kObjectFd: {
            const ObjectFd& o = m.objectFd;
            return "OFD " + node + fmt("id=%u seq=%u ", o.objectId, o.seq) + pos(o.position) + " " +
                   rot(o.roll, o.pitch, o.yaw) + fmt(" age_ms=%.2f\n", ageSeconds(o.age) * 1000);
        }
        case MessageType::kSetpointFd: {
            const SetpointFd& g = m.setpointFd;
            return "SPFD " + node + fmt("kind=%s seq=%u ", kindName(g.kind), g.seq) + pos(g.position) +
                   fmt(" yaw=%.3f width_mm=%.2f action=%s object=%u\n", angleRadians(g.yaw) * 180.0 / kPi,
                       widthMetres(g.width) * 1000, actionName(g.action), g.objectId);
        }
    }
    return "UNKNOWN " + node + "\n";
}

std::optional<Command> parseCommandLine(const std::string& line, std::string& error) {
    std::string lower;
    for (char c : line) lower += char(std::tolower(static_cast<unsigned char>(c)));
    std::istringstream in(lower);
    std::string word;
    in >> word;
    std::string rest, extra;
    Command c{CommandCode::kArm, 0, Vec3{0, 0, 0}};
    if (word == "arm" || word == "disarm") {
        c.code = word == "arm" ? CommandCode::kArm : CommandCode::kDisarm;
    } else if (word == "profile") {
        in >> rest;
        c.code = CommandCode::kSelectProfile;
        if (rest == "none") c.arg = uint8_t(Profile::kNone);
        else if (rest == "track") c.arg = uint8_t(Profile::kTrack);
        else if (rest == "mocap") c.arg = uint8_t(Profile::kMocap);
        else if (rest == "servo") c.arg = uint8_t(Profile::kServo);
        else {
            error = "profile: expected none, track, mocap or servo, got '" + rest + "'";
            return std::nullopt;
        }
    } else if (word == "reinit") {
        in >> rest;
        c.code = CommandCode::kReinitTargets;
        char* end = nullptr;
        const long id = std::strtol(rest.c_str(), &end, 10);
        if (rest == "all") c.arg = kAllTargets;
        else if (!rest.empty() && *end == '\0' && id >= 0 && id < kAllTargets) c.arg = uint8_t(id);
        else {
            error = "reinit: expected 'all' or a target id 0..254, got '" + rest + "'";
            return std::nullopt;
        }
    } else if (word == "goto") {
        double xyz[3];
        for (double& v : xyz) {
            if (!(in >> v)) {
                error = "goto: expected three numbers x y z in metres";
                return std::nullopt;
            }
            if (v < -4.095875 || v > 4.095875) {
                error = "goto: coordinate outside +-4.095875 m";
                return std::nullopt;
            }
        }
        c.code = CommandCode::kSetDesiredPosition;
        c.position = positionRaw(xyz[0], xyz[1], xyz[2]);
    } else {
        error = "expected arm, disarm, profile, reinit or goto, got '" + word + "'";
        return std::nullopt;
    }
    if (in >> extra) {
        error = "unexpected '" + extra + "' after the command";
        return std::nullopt;
    }
    return c;
}

}  // namespace st::link
