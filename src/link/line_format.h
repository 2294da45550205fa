#pragma once
// Line mode for bring-up: every message as one readable line in SI units, and typed
// commands parsed back. Not for production: a line costs an allocation and ~80 bytes.
//
// Output lines (one per message, "\n"-terminated):
//   HB node=0 n=42 profile=servo armed=1 tracking=1 health=0x1f fps=60.00 errors=0x0000
//   FRAME node=0 seq=1234 age_ms=4.20 targets=3 objects=1
//   TPOS node=0 id=3 seq=17 x=0.123375 y=-0.500000 z=1.250000
//   TVEL node=0 id=3 seq=17 vx=0.1000 vy=0.0000 vz=-0.0500
//   TSTAT node=0 id=3 seq=17 state=tracked flags=0x3 conf=0.950 age_ms=4.20 unc_m=0.000250
//   OPOS / OROT / SP / SPGRIP / TFD / OFD / SPFD / CMD similarly (see formatLine).
// Positions in m, velocities in m/s, angles in degrees, "nan" for not available.
//
// Commands (case-insensitive, one per line):
//   arm | disarm | profile none|track|mocap|servo | reinit all|<id> | goto <x> <y> <z>

#include <optional>
#include <string>

#include "link/protocol/stereotrack_protocol.h"

namespace st::link {

std::string formatLine(const proto::Message& message);

// Parses a typed command; nullopt with `error` set (what was expected) otherwise.
std::optional<proto::Command> parseCommandLine(const std::string& line, std::string& error);

const char* profileName(proto::Profile p);
const char* targetStateName(proto::TargetState s);

}  // namespace st::link
