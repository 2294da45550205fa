#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "capture/frame_source.h"
#include "capture/jpeg_decoder.h"
#include "capture/v4l2_controls.h"
#include "capture/v4l2_device.h"
#include "core/image.h"
#include "core/pixel_format.h"

struct v4l2_buffer;  // linux/videodev2.h, kept out of this header

namespace st {

// Formats the V4L2 source negotiates. MJPEG frames are decoded to RGB24 (JpegDecoder);
// the others are handed over in the driver's buffer as they are.
enum class V4l2Format { kYuyv, kMjpeg, kNv12, kGrey, kRgb24 };
uint32_t v4l2FormatFourcc(V4l2Format f);

struct V4l2Config {
    std::string device;  // a stable name, see resolveV4l2Device (v4l2_device.h)
    V4l2Format format = V4l2Format::kYuyv;
    int width = 0;    // 0: keep the driver's
    int height = 0;
    double fps = 0;   // 0: keep the driver's; else must be met within 5 %
    int buffers = 4;  // mmap buffers (2..kMaxBuffers); more absorb consumer stalls
    CaptureControls controls;
    int reconnectMinMs = 50;  // backoff after an unplug doubles from this ...
    int reconnectMaxMs = 2000;  // ... up to this
    // The system calls on the node (v4l2_device.h); null: the kernel's. Not owned.
    V4l2Kernel* kernel = nullptr;
};

// What start() agreed with the driver.
struct V4l2Negotiated {
    std::string path;  // /dev/videoN behind the stable name, now
    uint32_t fourcc = 0;
    int width = 0, height = 0;
    int stride = 0;         // bytes per line of the driver's buffer
    size_t imageSize = 0;   // bytes per buffer the driver reports
    double fps = 0;         // 0 if the driver does not say
    int buffers = 0;
    bool timestampStartOfExposure = false;  // else end of frame
};

// A V4L2 capture device streaming through mmap'd driver buffers: next() hands out a
// view of the driver's buffer (no copy), release() queues it back. When the device
// vanishes (unplug, driver unbind) next() returns -ENODEV, later calls reopen the same
// stable name with exponential backoff, and streaming resumes with the same format and
// controls; sequence numbers continue across the gap. No heap allocation per frame.
// One thread drives a source; calls are not synchronised.
class V4l2Source final : public FrameSource {
public:
    static constexpr int kMaxBuffers = 16;

    explicit V4l2Source(V4l2Config config);
    ~V4l2Source() override;

    // 0; -ENODEV no such device; -EINVAL format, size or rate not supported (see
    // lastError()); -ENOTSUP a requested control is absent; other -errno from the driver.
    [[nodiscard]] int start() override;
    void stop() override;
    // as FrameSource; also -EINVAL when not started
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override { return counters_; }
    std::string_view name() const override { return config_.device; }

    const V4l2Negotiated& negotiated() const { return negotiated_; }
    // Why the last start() or reconnect failed, for the status line and logs.
    const std::string& lastError() const { return lastError_; }
    bool connected() const { return fd_ >= 0; }
    // The open node (for controls at run time: setControl(source.fd(), ...)); -1 if none.
    int fd() const { return fd_; }

private:
    struct Buffer {
        void* data = nullptr;
        size_t length = 0;
        bool held = false;  // handed out by next(), not yet released
        uint32_t generation = 0;  // orphans: the open they belonged to
        int index = -1;
    };
    int openAndStream();
    int negotiate();
    int mapBuffers();
    void closeDevice(bool keepHeldMappings);
    void lost();
    int tryReconnect(int64_t deadlineNs);
    void requeue(int index);
    int fillFrame(int index, const ::v4l2_buffer& b, Frame& frame);

    V4l2Config config_;
    V4l2Kernel& kernel_;
    V4l2Negotiated negotiated_;
    SourceCounters counters_;
    std::string lastError_;
    int fd_ = -1;
    bool started_ = false;
    bool streaming_ = false;
    std::array<Buffer, kMaxBuffers> buffers_{};
    int bufferCount_ = 0;
    // mappings still held by the consumer when the device vanished; unmapped on release
    std::array<Buffer, 2 * kMaxBuffers> orphans_{};
    uint32_t generation_ = 0;  // bumps at each (re)open; part of Frame::bufferId
    // sequence numbers continue across reconnects: driver's counter + offset
    uint64_t sequenceOffset_ = 0;
    uint64_t lastSequence_ = 0;  // last handed out, continued numbering
    uint32_t lastDriverSequence_ = 0;
    bool haveSequence_ = false;
    uint32_t framesSinceExposureRead_ = 0;
    int64_t halfExposureNs_ = 0;
    int64_t nextAttemptNs_ = 0;
    int backoffMs_ = 0;
    int64_t lockAtNs_ = 0;  // when to freeze auto exposure/white balance, 0 = done/never
    // MJPEG: one decoded image per driver buffer, so that a held frame stays valid
    std::unique_ptr<JpegDecoder> decoder_;
    std::array<Image, kMaxBuffers> decoded_{};
};

}  // namespace st
