#pragma once

#include <array>
#include <string_view>

#include "capture/frame_source.h"
#include "capture/stereo_pairer.h"

namespace st {

struct StereoCounters {
    SourceCounters left;
    SourceCounters right;
    std::array<int, 2> lastResult{};  // last next() result per camera: 0 or -errno
    PairingCounters pairing;
    SkewStats skew;
};

// Synchronised frame pairs, whatever the cameras: two cameras paired by trigger count
// or timestamp (PairedStereoSource), or one side-by-side camera or video split into
// halves (SideBySideSource). This is what the pipeline above capture consumes.
// Calls return 0 or a negative errno; nothing throws.
class StereoSource {
public:
    virtual ~StereoSource() = default;

    // Starts both cameras. -ENODEV / -EINVAL / -ENOENT as the failing camera reports.
    [[nodiscard]] virtual int start() = 0;
    // Stops both cameras. Every pair from next() must have been released before.
    virtual void stop() = 0;

    // 0: `pair` holds two frames, to be given back with release(); -ETIMEDOUT: no pair
    // within timeoutMs (a vanished camera shows as timeouts while it is being reopened;
    // counters() tells which); -EPIPE: a finite source (replay) has no pair left, or
    // the source is not started; -ENOBUFS: the caller holds too many pairs.
    [[nodiscard]] virtual int next(StereoPair& pair, int timeoutMs) = 0;
    virtual void release(const StereoPair& pair) = 0;

    virtual StereoCounters counters() const = 0;
    virtual std::string_view name() const = 0;
};

}  // namespace st
