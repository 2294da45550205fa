#pragma once
// From SI poses to protocol messages: what the daemon sends for one processed frame
// pair. Classic CAN gets FrameInfo then TargetPosition/Velocity/Status per target; CAN FD
// (and serial, which carries either) gets FrameInfo then one TargetFd per target.
// Fills a caller-provided array: no allocation per frame.

#include <cstddef>
#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::link {

struct TargetPose {
    uint8_t id;
    proto::TargetState state;
    uint8_t flags;         // proto::kTarget* bits
    double confidence;     // 0..1
    double position[3];    // m, NaN for an axis not available
    double velocity[3];    // m/s
    double uncertainty;    // m, 1 sigma of the worst axis
};

struct FramePoses {
    uint32_t sequence;     // camera frame sequence number
    int64_t captureNs;     // exposure timestamp, CLOCK_MONOTONIC
    const TargetPose* targets;
    size_t targetCount;
    uint8_t objectCount;   // objects sent separately for this frame (servo profile)
};

enum class Layout { kClassic, kFd };

// Messages needed for a frame: 1 + 3 * targets (classic) or 1 + targets (FD).
constexpr size_t messagesFor(Layout layout, size_t targets) {
    return 1 + targets * (layout == Layout::kClassic ? 3 : 1);
}

// Writes the frame's messages (node 0; transports set their own) into out, which has room
// for `capacity`; targets beyond the room are left out. Age is sendNs - captureNs.
// Returns the number written.
size_t encodeFrame(const FramePoses& frame, Layout layout, int64_t sendNs, proto::Message* out, size_t capacity);

}  // namespace st::link
