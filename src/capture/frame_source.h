#pragma once

#include <cstdint>
#include <string_view>

#include "core/image.h"

namespace st {

// One frame as handed over by a camera. The pixels stay in the driver's buffer
// (V4L2 mmap, Aravis stream buffer, libcamera FrameBuffer, replay file) until the frame
// is given back with FrameSource::release(); no copy is made on the way.
struct Frame {
    ImageView image;
    int64_t timestampNs = 0;   // CLOCK_MONOTONIC; mid-exposure where the driver says
    uint64_t sequence = 0;     // the driver's frame counter (gaps = frames it dropped)
    int64_t handoverNs = 0;    // CLOCK_MONOTONIC when next() returned it (latency origin)
    uint32_t triggerCount = 0; // hardware trigger counter, valid if hasTriggerCount
    bool hasTriggerCount = false;
    int bufferId = -1;         // source-private handle for release()
};

struct SourceCounters {
    uint64_t delivered = 0;   // frames handed out by next()
    uint64_t dropped = 0;     // frames the driver or the source lost (sequence gaps)
    uint64_t errors = 0;      // failed or corrupt frames
    uint64_t reconnects = 0;  // successful reopenings after the device vanished
};

// A camera. Calls return 0 or a negative errno, documented per call; nothing throws
// across this boundary.
class FrameSource {
public:
    virtual ~FrameSource() = default;

    // Opens the device (if needed) and starts streaming.
    // -ENODEV: no such device; -EINVAL: the requested format/size/rate is unsupported.
    [[nodiscard]] virtual int start() = 0;
    virtual void stop() = 0;

    // Waits up to timeoutMs for the next frame.
    // 0: `frame` holds a frame that must be released; -ETIMEDOUT: none arrived;
    // -ENODEV: the device went away (the source keeps trying to reopen it with backoff
    // on later calls); -EPIPE: end of a finite source (replay).
    [[nodiscard]] virtual int next(Frame& frame, int timeoutMs) = 0;

    // Gives the frame's buffer back to the driver. Every frame from next() is released
    // exactly once, before stop().
    virtual void release(const Frame& frame) = 0;

    virtual SourceCounters counters() const = 0;
    virtual std::string_view name() const = 0;
};

}  // namespace st
