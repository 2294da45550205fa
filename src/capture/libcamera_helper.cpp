// st-libcamera-helper: runs one libcamera camera for LibcameraSource in a child process
// (libcamera_protocol.h says why), or lists the cameras.
//
//   st-libcamera-helper list
//   st-libcamera-helper stream CAMERA_ID FORMAT ALLOW_OTHER WIDTH HEIGHT FPS BUFFERS STALL_MS
//
// talking over the socket it inherits as descriptor 3. In "stream" mode it configures
// the camera, hands the buffers' dmabuf descriptors to the parent once, then reports
// each completed request and requeues a buffer when the parent releases it. The pixels
// are never touched here. When the parent closes the socket it stops the camera and
// exits; when the camera vanishes it says so and exits at once, without Camera::stop()
// (which aborts in libcamera 0.0.3 after an unplug). libcamera 0.0.3 tells of an unplug
// mid-stream in none of its signals (seen with vimc unbound: cameraRemoved never came,
// the camera stayed listed, and the failed requeue was only logged, "Failed to queue
// buffer: No such device"), so it is inferred: no frame for STALL_MS. The signals that
// would say it sooner are watched too: cameraRemoved, the camera leaving the list, a
// request cancelled while streaming.
#include <poll.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <libcamera/libcamera.h>

#include "capture/libcamera_protocol.h"
#include "core/pixel_format.h"

namespace st {
namespace {

namespace lc = libcamera;
namespace ipc = libcamera_ipc;

constexpr int kSocket = ipc::kHelperSocketFd;

// DRM fourcc naming is by the little-endian word: libcamera's RGB888 lies in memory as
// B, G, R (our BGR24), its BGR888 as R, G, B (our RGB24).
struct FormatPair {
    PixelFormat ours;
    lc::PixelFormat theirs;
};
const std::array<FormatPair, 6>& formatTable() {
    static const std::array<FormatPair, 6> table{{
        {PixelFormat::kNv12, lc::formats::NV12},
        {PixelFormat::kYuyv, lc::formats::YUYV},
        {PixelFormat::kUyvy, lc::formats::UYVY},
        {PixelFormat::kGrey, lc::formats::R8},
        {PixelFormat::kRgb24, lc::formats::BGR888},
        {PixelFormat::kBgr24, lc::formats::RGB888},
    }};
    return table;
}

std::optional<PixelFormat> fromLibcamera(const lc::PixelFormat& f) {
    for (const auto& p : formatTable())
        if (p.theirs == f) return p.ours;
    return std::nullopt;
}

std::optional<lc::PixelFormat> toLibcamera(PixelFormat f) {
    for (const auto& p : formatTable())
        if (p.ours == f) return p.theirs;
    return std::nullopt;
}

template <typename Message>
void sendMessage(const Message& m, const int* fds = nullptr, int fdCount = 0) {
    if (!ipc::sendMessage(kSocket, m, fds, fdCount)) _exit(0);  // the parent gone: nothing left to do
}

[[noreturn]] void fail(int error, const std::string& text) {
    ipc::Error e;
    e.error = error < 0 ? error : -EIO;
    std::snprintf(e.text, sizeof e.text, "%s", text.c_str());
    sendMessage(e);
    _exit(1);  // no static destructors: libcamera 0.0.3's manager teardown is fragile
}

std::string cameraList(lc::CameraManager& m) {
    std::string s;
    for (const auto& c : m.cameras()) s += (s.empty() ? "" : ", ") + c->id();
    return s.empty() ? "none" : s;
}

lc::CameraManager& startManager() {
    auto* manager = new lc::CameraManager();  // lives until _exit
    if (const int r = manager->start(); r < 0)
        fail(r, "libcamera: the camera manager does not start (errno " + std::to_string(-r) + ")");
    return *manager;
}

[[noreturn]] void listCameras() {
    lc::CameraManager& m = startManager();
    for (const auto& cam : m.cameras()) {
        ipc::Camera c;
        std::snprintf(c.id, sizeof c.id, "%s", cam->id().c_str());
        if (auto model = cam->properties().get(lc::properties::Model))
            std::snprintf(c.model, sizeof c.model, "%s", model->c_str());
        if (auto cfg = cam->generateConfiguration({lc::StreamRole::Viewfinder}); cfg && !cfg->empty())
            for (const auto& f : cfg->at(0).formats().pixelformats())
                if (auto ours = fromLibcamera(f); ours && c.formatCount < 16) c.formats[c.formatCount++] = int(*ours);
        sendMessage(c);
    }
    sendMessage(ipc::Camera{ipc::Type::kListEnd});
    _exit(0);
}

struct StreamArgs {
    std::string cameraId;
    PixelFormat format = PixelFormat::kNv12;
    bool allowOther = false;
    int width = 0, height = 0;
    double fps = 0;
    int buffers = 4;
    int stallMs = 0;  // 0: never give up on a quiet camera
};

std::atomic<bool> gRemoved{false};
std::atomic<bool> gStopping{false};
std::atomic<int64_t> gLastFrameNs{0};

int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

class Streamer {
public:
    Streamer(lc::CameraManager& m, std::shared_ptr<lc::Camera> camera) : manager_(m), camera_(std::move(camera)) {}

    void configure(const StreamArgs& a) {
        stallMs_ = a.stallMs;
        const std::string id = camera_->id();
        if (camera_->acquire() < 0) fail(-EBUSY, "libcamera: camera " + id + " is in use");
        auto cfg = camera_->generateConfiguration({lc::StreamRole::Viewfinder});
        if (!cfg || cfg->empty()) fail(-EINVAL, "libcamera: camera " + id + " offers no viewfinder stream");
        lc::StreamConfiguration& sc = cfg->at(0);
        if (const auto wanted = toLibcamera(a.format)) sc.pixelFormat = *wanted;
        if (a.width > 0 && a.height > 0) sc.size = lc::Size(unsigned(a.width), unsigned(a.height));
        sc.bufferCount = unsigned(a.buffers);
        const auto status = cfg->validate();
        const auto got = fromLibcamera(sc.pixelFormat);
        const bool sizeChanged =
            a.width > 0 && (int(sc.size.width) != a.width || int(sc.size.height) != a.height);
        if (status == lc::CameraConfiguration::Invalid || !got || sizeChanged || (*got != a.format && !a.allowOther))
            fail(-EINVAL, "libcamera: camera " + id + " cannot give " + std::string(name(a.format)) + " " +
                              std::to_string(a.width) + "x" + std::to_string(a.height) + "; it proposes " +
                              sc.toString());
        if (const int r = camera_->configure(cfg.get()); r < 0)
            fail(r, "libcamera: configuring " + sc.toString() + " failed");
        stream_ = sc.stream();
        allocator_ = std::make_unique<lc::FrameBufferAllocator>(camera_);
        if (const int n = allocator_->allocate(stream_); n < 2)
            fail(n < 0 ? n : -ENOMEM, "libcamera: no buffers for " + id);

        ipc::Configured c;
        c.format = int(*got);
        c.width = int(sc.size.width);
        c.height = int(sc.size.height);
        c.stride = int(sc.stride);
        std::snprintf(c.cameraId, sizeof c.cameraId, "%s", id.c_str());
        int fds[ipc::kMaxBuffers] = {};
        const auto& buffers = allocator_->buffers(stream_);
        const int count = std::min(int(buffers.size()), ipc::kMaxBuffers);
        for (int i = 0; i < count; ++i) {
            lc::FrameBuffer* fb = buffers[size_t(i)].get();
            const auto& planes = fb->planes();
            if (planes.empty() || planes.size() > 2) fail(-EINVAL, "libcamera: " + id + ": more than two planes");
            // one mapping over all planes (they share the dmabuf in every pipeline we drive)
            uint64_t end = 0;
            for (const auto& p : planes) {
                if (p.fd.get() != planes[0].fd.get()) fail(-EINVAL, "libcamera: " + id + ": planes in separate buffers");
                end = std::max<uint64_t>(end, uint64_t(p.offset) + p.length);
            }
            c.length[i] = end;
            c.plane1Offset[i] = planes.size() == 2 ? planes[1].offset
                                : *got == PixelFormat::kNv12 ? uint64_t(c.stride) * uint64_t(c.height)  // contiguous
                                                             : 0;
            fds[i] = planes[0].fd.get();
            auto req = camera_->createRequest(uint64_t(i));
            if (!req || req->addBuffer(stream_, fb) < 0) fail(-ENOMEM, "libcamera: no request for " + id);
            requests_.push_back(std::move(req));
        }
        c.buffers = count;
        camera_->requestCompleted.connect(this, &Streamer::onRequestCompleted);
        manager_.cameraRemoved.connect(this, &Streamer::onCameraRemoved);
        lc::ControlList controls(lc::controls::controls);
        if (a.fps > 0) {
            const auto us = int64_t(std::lround(1e6 / a.fps));
            controls.set(lc::controls::FrameDurationLimits, lc::Span<const int64_t, 2>({us, us}));
        }
        if (camera_->start(&controls) < 0) fail(-EIO, "libcamera: camera " + id + " does not start");
        started_ = true;
        sendMessage(c, fds, count);  // before any frame: the parent maps first
        gLastFrameNs = nowNs();
        for (auto& req : requests_)
            if (camera_->queueRequest(req.get()) < 0) {
                sendRemoved("a request was refused at start");
            }
    }

    // Until the parent closes the socket (stop) or the camera goes.
    void run() {
        while (true) {
            pollfd p{kSocket, POLLIN, 0};
            const int n = poll(&p, 1, 200);
            if (gRemoved) sendRemoved("the pipeline could not queue a request (the device is gone)");
            if (n > 0) {
                alignas(8) char buffer[ipc::kMaxMessage];
                const ssize_t got = recv(kSocket, buffer, sizeof buffer, 0);
                if (got == 0 || (got < 0 && errno != EINTR && errno != EAGAIN)) return;  // stop
                ipc::Release r;
                if (got == ssize_t(sizeof r)) {
                    std::memcpy(&r, buffer, sizeof r);
                    if (r.type == ipc::Type::kRelease && r.index >= 0 && r.index < int(requests_.size())) {
                        lc::Request* req = requests_[size_t(r.index)].get();
                        req->reuse(lc::Request::ReuseBuffers);
                        if (camera_->queueRequest(req) < 0 && !manager_.get(camera_->id()))
                            sendRemoved("the camera is no longer listed");
                    }
                }
            }
            const int64_t quietNs = nowNs() - gLastFrameNs;
            if (quietNs > 500'000'000 && !manager_.get(camera_->id()))
                sendRemoved("the camera is no longer listed");
            if (stallMs_ > 0 && quietNs > int64_t(stallMs_) * 1'000'000)
                sendRemoved("no frame for " + std::to_string(stallMs_) + " ms");
        }
    }

    void stop() {
        gStopping = true;
        if (started_) camera_->stop();  // cancels what is queued, synchronously
        requests_.clear();
        if (allocator_) allocator_->free(stream_);
        camera_->release();
    }

private:
    void onRequestCompleted(lc::Request* request) {
        if (request->status() == lc::Request::RequestCancelled) {
            if (!gStopping) gRemoved = true;  // not by stop(): the pipeline failed to queue it
            return;
        }
        const lc::FrameBuffer* fb = request->findBuffer(stream_);
        if (!fb) return;
        const lc::FrameMetadata& md = fb->metadata();
        ipc::FrameDone f;
        f.index = int(request->cookie());
        f.ok = md.status == lc::FrameMetadata::FrameSuccess;
        f.sequence = md.sequence;
        f.timestampNs = int64_t(md.timestamp);
        gLastFrameNs = nowNs();
        sendMessage(f);
    }
    void onCameraRemoved(std::shared_ptr<lc::Camera> camera) {
        if (camera == camera_) gRemoved = true;
    }
    [[noreturn]] void sendRemoved(const std::string& why) {
        ipc::Error e{ipc::Type::kRemoved, -ENODEV, {}};
        std::snprintf(e.text, sizeof e.text, "%s", why.c_str());
        sendMessage(e);
        _exit(3);  // no Camera::stop(): it aborts after an unplug
    }

    lc::CameraManager& manager_;
    std::shared_ptr<lc::Camera> camera_;
    std::unique_ptr<lc::FrameBufferAllocator> allocator_;
    lc::Stream* stream_ = nullptr;
    std::vector<std::unique_ptr<lc::Request>> requests_;
    bool started_ = false;
    int stallMs_ = 0;
};

[[noreturn]] void stream(const StreamArgs& a) {
    lc::CameraManager& m = startManager();
    auto cameras = m.cameras();
    std::shared_ptr<lc::Camera> camera;
    if (a.cameraId.empty()) {
        if (!cameras.empty()) camera = cameras.front();
    } else {
        camera = m.get(a.cameraId);
    }
    if (!camera)
        fail(-ENODEV, "libcamera: no camera" + (a.cameraId.empty() ? std::string() : " '" + a.cameraId + "'") +
                          "; there are: " + cameraList(m) +
                          (cameras.empty() ? " (is the sensor's driver loaded, and udev running?)" : ""));
    auto* streamer = new Streamer(m, camera);  // lives until _exit: libcamera's thread calls it
    streamer->configure(a);
    streamer->run();
    streamer->stop();
    _exit(0);
}

}  // namespace
}  // namespace st

int main(int argc, char** argv) {
    using namespace st;
    // the socket is ours; anything else the parent left open is not
    close_range(kSocket + 1, ~0U, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // the parent gone: release the camera
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "list" && argc == 2) listCameras();
    if (mode == "stream" && argc == 10) {
        StreamArgs a;
        a.cameraId = argv[2];
        a.format = PixelFormat(std::atoi(argv[3]));
        a.allowOther = std::atoi(argv[4]) != 0;
        a.width = std::atoi(argv[5]);
        a.height = std::atoi(argv[6]);
        a.fps = std::atof(argv[7]);
        a.buffers = std::atoi(argv[8]);
        a.stallMs = std::atoi(argv[9]);
        stream(a);
    }
    std::fprintf(stderr,
                 "usage: st-libcamera-helper list | stream CAMERA_ID FORMAT ALLOW_OTHER WIDTH HEIGHT FPS BUFFERS "
                 "STALL_MS\n"
                 "(started by stereotrack's LibcameraSource with its socket as descriptor 3)\n");
    return 2;
}
