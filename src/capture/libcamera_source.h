#pragma once

#include <array>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "capture/frame_source.h"
#include "core/pixel_format.h"

namespace libcamera {
class Camera;
class CameraManager;
class FrameBufferAllocator;
class Request;
class Stream;
}  // namespace libcamera

namespace st {

struct LibcameraCameraInfo {
    std::string id;     // libcamera's stable id, e.g. "platform/vimc.0 Sensor B"
    std::string model;  // properties::Model, if the pipeline says
    std::vector<PixelFormat> formats;  // of a viewfinder stream, those stereotrack reads
};

// Cameras libcamera sees now (MIPI CSI sensors behind an ISP, UVC, vimc). Empty when
// there are none, or libcamera cannot start.
std::vector<LibcameraCameraInfo> listLibcameraCameras();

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
};

// A libcamera camera as a FrameSource: a request per buffer, requests recycled on
// release() (the buffer stays the pipeline's, mmap'd once at start: no copy, no
// allocation per frame). Completed requests arrive on libcamera's thread and are handed
// to next() through a fixed ring. The camera manager is shared by all sources of the
// process (libcamera allows one).
class LibcameraSource final : public FrameSource {
public:
    static constexpr int kMaxBuffers = 16;

    explicit LibcameraSource(LibcameraConfig config);
    ~LibcameraSource() override;

    // 0; -ENODEV no camera (or not the one named; lastError() says which are there);
    // -EBUSY the camera is in use by another process; -EINVAL the format or size is not
    // possible; other -errno from libcamera.
    [[nodiscard]] int start() override;
    void stop() override;
    // as FrameSource; -ENODEV once the camera is unplugged (a new start() is needed when
    // it is back: libcamera gives it a new Camera object); -EINVAL not started.
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override;
    std::string_view name() const override { return cameraId_; }

    const std::string& lastError() const { return lastError_; }
    PixelFormat format() const { return format_; }
    int width() const { return width_; }
    int height() const { return height_; }
    int stride() const { return stride_; }

private:
    struct Mapped {
        const uint8_t* plane[2] = {nullptr, nullptr};
        void* base = nullptr;  // one mapping per buffer covering its planes
        size_t length = 0;
    };
    void onRequestCompleted(libcamera::Request* request);
    void onCameraRemoved(std::shared_ptr<libcamera::Camera> camera);
    int mapBuffers();
    void teardown();

    LibcameraConfig config_;
    std::string cameraId_;
    std::string lastError_;
    std::shared_ptr<libcamera::CameraManager> manager_;
    std::shared_ptr<libcamera::Camera> camera_;
    std::unique_ptr<libcamera::FrameBufferAllocator> allocator_;
    libcamera::Stream* stream_ = nullptr;
    std::vector<std::unique_ptr<libcamera::Request>> requests_;  // sized at start
    std::array<Mapped, kMaxBuffers> mapped_{};
    PixelFormat format_ = PixelFormat::kNv12;
    int width_ = 0, height_ = 0, stride_ = 0;
    bool acquired_ = false, running_ = false;

    // filled by libcamera's thread, drained by next()
    mutable std::mutex mutex_;
    std::condition_variable completed_;
    std::array<libcamera::Request*, kMaxBuffers> ring_{};
    int ringHead_ = 0, ringSize_ = 0;
    bool removed_ = false;
    SourceCounters counters_;
    bool haveSequence_ = false;
    uint32_t lastSequence_ = 0;
};

}  // namespace st
