#pragma once

#include <array>
#include <cstdint>

#include "app/config.h"

namespace st {

// What the pipeline knows about one target after a frame pair.
enum class PoseState : uint8_t {  // same numbering as the wire protocol's TargetState
    kLost = 0,
    kAcquiring = 1,
    kTracked = 2,
    kPredicted = 3,
    kMerged = 4,
};
const char* toString(PoseState state);

struct TargetPose {
    uint8_t id = 0;                       // index into Config::targets
    std::array<char, 32> name{};          // NUL-terminated copy: outputs outlive reloads
    PoseState state = PoseState::kLost;
    bool seenLeft = false, seenRight = false;
    bool hasPosition = false;             // position valid (triangulated or predicted)
    float confidence = 0;                 // 0..1
    std::array<float, 3> position{};      // metres, left camera optical frame
    std::array<float, 3> velocity{};      // metres per second
    float uncertainty = 0;                // metres (1 sigma along the depth axis)
    std::array<float, 2> left{}, right{}; // centroids in pixels, each image
};

// The result of one stereo pair: fixed size so it moves through the output queue
// without allocating.
struct PoseBatch {
    uint64_t pairSequence = 0;    // counts processed pairs from 0
    uint64_t leftSequence = 0;    // camera frame sequence numbers of the pair
    uint64_t rightSequence = 0;
    int64_t timestampNs = 0;      // left exposure timestamp (CLOCK_MONOTONIC)
    int64_t handoverNs = 0;       // earlier handover of the two frames: latency origin
    int64_t processedNs = 0;      // when processing finished
    int count = 0;
    std::array<TargetPose, kMaxTargets> targets{};
    // The stereo stage's calibration check: the rectified row difference of matched
    // targets over its window (stereo/epipolar_health.h), refreshed every few pairs.
    struct Epipolar {
        bool checked = false;      // enough matches in the window to judge
        bool drift = false;        // bias or spread over the threshold: a camera moved
        float medianPx = 0, sigmaPx = 0;
    } epipolar;
};

}  // namespace st
