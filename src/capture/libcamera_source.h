#pragma once

#include <sys/types.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "capture/frame_source.h"
#include "core/pixel_format.h"

namespace st {

struct LibcameraCameraInfo {
    std::string id;     // libcamera's stable id, e.g. "platform/vimc.0 Sensor B"
    std::string model;  // properties::Model, if the pipeline says
    std::vector<PixelFormat> formats;  // of a viewfinder stream, those stereotrack reads
};

// Cameras libcamera sees now (MIPI CSI sensors behind an ISP, UVC, vimc). Empty when
// there are none, or libcamera cannot start. Asked through the helper (below).
std::vector<LibcameraCameraInfo> listLibcameraCameras(const std::string& helper = {});

// The st-libcamera-helper program: `configured` if set, else $STEREOTRACK_LIBCAMERA_HELPER,
// else the installed one (libexec/stereotrack), else the one in this build tree.
std::string libcameraHelperPath(const std::string& configured = {});

struct LibcameraConfig {
    std::string cameraId;  // empty: the first camera
    PixelFormat format = PixelFormat::kNv12;
    // If the camera cannot give `format`, take what libcamera proposes instead when it
    // is a format stereotrack reads (NV12, YUYV, UYVY, RGB24, BGR24, GREY); else start()
    // refuses with -EINVAL.
    bool allowOtherFormat = false;
    int width = 0;   // 0: the pipeline's default for a viewfinder stream
    int height = 0;
    double fps = 0;  // 0: the pipeline's; else asked through FrameDurationLimits
    int buffers = 4;
    // After the camera vanished: a new helper is started after this long, doubling ...
    int reconnectMinMs = 100;
    int reconnectMaxMs = 2000;  // ... up to this
    int startTimeoutMs = 30000;  // start(): how long the helper may take to configure
    // No frame for this long while streaming counts as the camera gone (libcamera 0.0.3
    // does not report an unplug mid-stream): the helper is restarted. 0: never; raise it
    // for cameras that wait for an external trigger.
    int stallMs = 3000;
    std::string helper;  // see libcameraHelperPath
};

// A libcamera camera as a FrameSource. libcamera runs in a child process
// (st-libcamera-helper, libcamera_protocol.h) because libcamera 0.0.3 aborts the whole
// process when a camera is unplugged mid-stream. The child hands over the pipeline's
// buffers once, as dmabuf descriptors over a unix socket; they are mapped here at start,
// so a frame is a view of the pipeline's buffer (no copy, no allocation per frame), and
// release() tells the child to recycle its request. When the camera vanishes (or the
// child dies for any reason) next() returns -ENODEV, counts an error, and later calls
// start a new child with backoff until the camera is back; sequence numbers continue.
// One thread drives a source; calls are not synchronised.
class LibcameraSource final : public FrameSource {
public:
    static constexpr int kMaxBuffers = 16;

    explicit LibcameraSource(LibcameraConfig config);
    ~LibcameraSource() override;

    // 0; -ENODEV no camera (or not the one named; lastError() says which are there);
    // -EBUSY the camera is in use by another process; -EINVAL the format or size is not
    // possible; -ENOENT no helper program; other -errno from libcamera.
    [[nodiscard]] int start() override;
    void stop() override;
    // as FrameSource (-ENODEV while the camera is away, reconnecting); -EINVAL not started.
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override;
    std::string_view name() const override { return cameraId_; }

    const std::string& lastError() const { return lastError_; }
    PixelFormat format() const { return format_; }
    int width() const { return width_; }
    int height() const { return height_; }
    int stride() const { return stride_; }
    bool connected() const { return state_ == State::kStreaming; }
    pid_t helperPid() const { return child_; }  // -1 if none (tests, diagnostics)

private:
    enum class State { kIdle, kStarting, kStreaming };
    struct Mapped {
        const uint8_t* plane[2] = {nullptr, nullptr};
        void* base = nullptr;  // one mapping per buffer covering its planes
        size_t length = 0;
        bool held = false;
        uint32_t generation = 0;
        int index = -1;
    };
    int spawn();
    // waits until the child has configured the camera (0), refused (its -errno), died,
    // or the deadline passed (-ETIMEDOUT)
    int awaitConfigured(int64_t deadlineNs);
    int onConfigured(const void* message, size_t size, const int* fds, int fdCount);
    void childGone(const std::string& why);
    void endChild(int graceMs);  // closes the socket (asks it to stop), waits, then kills
    void unmapAll();
    int reconnect(int64_t deadlineNs);
    void sendRelease(int index);

    LibcameraConfig config_;
    std::string helper_;
    std::string cameraId_;
    std::string lastError_;
    State state_ = State::kIdle;
    bool started_ = false;
    pid_t child_ = -1;
    int socket_ = -1;
    std::array<Mapped, kMaxBuffers> mapped_{};
    int bufferCount_ = 0;
    std::array<Mapped, 2 * kMaxBuffers> orphans_{};  // held when the child died
    uint32_t generation_ = 0;
    PixelFormat format_ = PixelFormat::kNv12;
    int width_ = 0, height_ = 0, stride_ = 0;
    SourceCounters counters_;
    bool haveSequence_ = false;
    uint32_t lastDriverSequence_ = 0;
    uint64_t sequenceOffset_ = 0, lastSequence_ = 0;
    int64_t nextAttemptNs_ = 0;
    int backoffMs_ = 0;
};

}  // namespace st
