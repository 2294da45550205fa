#include "capture/libcamera_source.h"

#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <thread>

#include <libcamera/libcamera.h>

#include "core/clock.h"

namespace st {
namespace {

namespace lc = libcamera;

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

// libcamera allows one CameraManager per process, and in 0.0.3 a second one after the
// first was destroyed crashed in its device enumerator: every source shares one that
// lives as long as the process (its thread ends with it).
std::shared_ptr<lc::CameraManager> sharedManager(int& error) {
    static std::mutex mutex;
    static lc::CameraManager* manager = nullptr;
    static int startError = 0;
    std::lock_guard lock(mutex);
    if (!manager) {
        manager = new lc::CameraManager();
        startError = manager->start();
    }
    error = startError;
    if (startError < 0) return nullptr;
    return std::shared_ptr<lc::CameraManager>(manager, [](lc::CameraManager*) {});
}

std::string cameraList(lc::CameraManager& m) {
    std::string s;
    for (const auto& c : m.cameras()) s += (s.empty() ? "" : ", ") + c->id();
    return s.empty() ? "none" : s;
}

}  // namespace

std::vector<LibcameraCameraInfo> listLibcameraCameras() {
    std::vector<LibcameraCameraInfo> out;
    int error = 0;
    auto m = sharedManager(error);
    if (!m) return out;
    for (const auto& cam : m->cameras()) {
        LibcameraCameraInfo info;
        info.id = cam->id();
        if (auto model = cam->properties().get(lc::properties::Model)) info.model = *model;
        if (auto cfg = cam->generateConfiguration({lc::StreamRole::Viewfinder}); cfg && !cfg->empty())
            for (const auto& f : cfg->at(0).formats().pixelformats())
                if (auto ours = fromLibcamera(f)) info.formats.push_back(*ours);
        out.push_back(std::move(info));
    }
    return out;
}

LibcameraSource::LibcameraSource(LibcameraConfig config) : config_(std::move(config)) {
    config_.buffers = std::clamp(config_.buffers, 2, kMaxBuffers);
    cameraId_ = config_.cameraId.empty() ? "libcamera:first" : config_.cameraId;
}

LibcameraSource::~LibcameraSource() { stop(); }

int LibcameraSource::start() {
    if (running_) return 0;
    lastError_.clear();
    int error = 0;
    manager_ = sharedManager(error);
    if (!manager_) {
        lastError_ = "libcamera: the camera manager does not start (errno " + std::to_string(-error) + ")";
        return error < 0 ? error : -ENODEV;
    }
    auto cameras = manager_->cameras();
    if (config_.cameraId.empty()) {
        if (!cameras.empty()) camera_ = cameras.front();
    } else {
        camera_ = manager_->get(config_.cameraId);
    }
    if (!camera_) {
        lastError_ = "libcamera: no camera" +
                     (config_.cameraId.empty() ? std::string() : " '" + config_.cameraId + "'") +
                     "; there are: " + cameraList(*manager_) +
                     (cameras.empty() ? " (is the sensor's driver loaded, and udev running?)" : "");
        manager_.reset();
        return -ENODEV;
    }
    cameraId_ = camera_->id();
    if (const int r = camera_->acquire(); r < 0) {
        lastError_ = "libcamera: camera " + cameraId_ + " is in use";
        camera_.reset();
        return r;
    }
    acquired_ = true;

    auto cfg = camera_->generateConfiguration({lc::StreamRole::Viewfinder});
    if (!cfg || cfg->empty()) {
        lastError_ = "libcamera: camera " + cameraId_ + " offers no viewfinder stream";
        teardown();
        return -EINVAL;
    }
    lc::StreamConfiguration& sc = cfg->at(0);
    const auto wanted = toLibcamera(config_.format);
    if (wanted) sc.pixelFormat = *wanted;
    if (config_.width > 0 && config_.height > 0)
        sc.size = lc::Size(unsigned(config_.width), unsigned(config_.height));
    sc.bufferCount = unsigned(config_.buffers);
    const auto status = cfg->validate();
    const auto got = fromLibcamera(sc.pixelFormat);
    const bool sizeChanged = config_.width > 0 && (int(sc.size.width) != config_.width ||
                                                   int(sc.size.height) != config_.height);
    if (status == lc::CameraConfiguration::Invalid || !got || sizeChanged ||
        (*got != config_.format && !config_.allowOtherFormat)) {
        lastError_ = "libcamera: camera " + cameraId_ + " cannot give " + std::string(st::name(config_.format)) +
                     " " + std::to_string(config_.width) + "x" + std::to_string(config_.height) +
                     "; it proposes " + sc.toString();
        teardown();
        return -EINVAL;
    }
    if (const int r = camera_->configure(cfg.get()); r < 0) {
        lastError_ = "libcamera: configuring " + sc.toString() + " failed";
        teardown();
        return r;
    }
    stream_ = sc.stream();
    format_ = *got;
    width_ = int(sc.size.width);
    height_ = int(sc.size.height);
    stride_ = int(sc.stride);

    if (const int r = mapBuffers(); r < 0) {
        teardown();
        return r;
    }
    {
        std::lock_guard lock(mutex_);
        ringHead_ = ringSize_ = 0;
        removed_ = false;
        haveSequence_ = false;
    }
    camera_->requestCompleted.connect(this, &LibcameraSource::onRequestCompleted);
    manager_->cameraRemoved.connect(this, &LibcameraSource::onCameraRemoved);
    lc::ControlList controls(lc::controls::controls);
    if (config_.fps > 0) {
        const auto us = int64_t(std::lround(1e6 / config_.fps));
        controls.set(lc::controls::FrameDurationLimits, lc::Span<const int64_t, 2>({us, us}));
    }
    if (const int r = camera_->start(&controls); r < 0) {
        lastError_ = "libcamera: camera " + cameraId_ + " does not start";
        teardown();
        return r;
    }
    running_ = true;
    for (auto& req : requests_) {
        if (const int r = camera_->queueRequest(req.get()); r < 0) {
            lastError_ = "libcamera: queueing a request failed";
            teardown();
            return r;
        }
    }
    return 0;
}

int LibcameraSource::mapBuffers() {
    allocator_ = std::make_unique<lc::FrameBufferAllocator>(camera_);
    const int n = allocator_->allocate(stream_);
    if (n < 2) {
        lastError_ = "libcamera: no buffers for " + cameraId_;
        return n < 0 ? n : -ENOMEM;
    }
    const auto& buffers = allocator_->buffers(stream_);
    const int count = std::min(int(buffers.size()), kMaxBuffers);
    requests_.clear();
    for (int i = 0; i < count; ++i) {
        lc::FrameBuffer* fb = buffers[size_t(i)].get();
        const auto& planes = fb->planes();
        if (planes.empty() || planes.size() > 2) return -EINVAL;
        // one mapping over all planes (they share the dmabuf in every pipeline we drive)
        size_t end = 0;
        for (const auto& p : planes) {
            if (p.fd.get() != planes[0].fd.get()) return -EINVAL;
            end = std::max(end, size_t(p.offset) + p.length);
        }
        void* base = mmap(nullptr, end, PROT_READ, MAP_SHARED, planes[0].fd.get(), 0);
        if (base == MAP_FAILED) return -errno;
        Mapped& m = mapped_[size_t(i)];
        m.base = base;
        m.length = end;
        for (size_t p = 0; p < planes.size(); ++p) m.plane[p] = static_cast<const uint8_t*>(base) + planes[p].offset;
        if (format_ == PixelFormat::kNv12 && planes.size() == 1)  // contiguous NV12
            m.plane[1] = m.plane[0] + size_t(stride_) * size_t(height_);
        auto req = camera_->createRequest(uint64_t(i));
        if (!req || req->addBuffer(stream_, fb) < 0) return -ENOMEM;
        requests_.push_back(std::move(req));
    }
    return 0;
}

void LibcameraSource::teardown() {
    if (camera_) {
        if (running_) camera_->stop();  // cancels what is queued, synchronously
        camera_->requestCompleted.disconnect(this);
    }
    if (manager_) manager_->cameraRemoved.disconnect(this);
    running_ = false;
    {
        std::lock_guard lock(mutex_);
        ringHead_ = ringSize_ = 0;
    }
    requests_.clear();
    for (auto& m : mapped_) {
        if (m.base) munmap(m.base, m.length);
        m = Mapped{};
    }
    if (allocator_ && stream_) allocator_->free(stream_);
    allocator_.reset();
    stream_ = nullptr;
    if (camera_ && acquired_) camera_->release();
    acquired_ = false;
    camera_.reset();
}

void LibcameraSource::stop() {
    teardown();
    manager_.reset();
    std::lock_guard lock(mutex_);
    removed_ = false;
}

void LibcameraSource::onRequestCompleted(lc::Request* request) {
    if (request->status() == lc::Request::RequestCancelled) return;  // stop()
    std::lock_guard lock(mutex_);
    if (ringSize_ == kMaxBuffers) return;  // cannot happen: one slot per request
    ring_[size_t((ringHead_ + ringSize_) % kMaxBuffers)] = request;
    ++ringSize_;
    completed_.notify_one();
}

void LibcameraSource::onCameraRemoved(std::shared_ptr<lc::Camera> camera) {
    if (camera != camera_) return;
    std::lock_guard lock(mutex_);
    removed_ = true;
    completed_.notify_one();
}

int LibcameraSource::next(Frame& frame, int timeoutMs) {
    if (!camera_ && !removed_) return -EINVAL;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(std::max(timeoutMs, 0));
    while (true) {
        lc::Request* req = nullptr;
        {
            std::unique_lock lock(mutex_);
            if (!completed_.wait_until(lock, deadline, [&] { return ringSize_ > 0 || removed_; })) {
                // libcamera 0.0.3 does not always signal cameraRemoved for a camera in
                // use; its camera list does change, so a quiet camera is looked up
                lock.unlock();
                if (!manager_ || !camera_ || manager_->get(cameraId_)) return -ETIMEDOUT;
                std::lock_guard relock(mutex_);
                removed_ = true;
                continue;
            }
            if (removed_) {
                lastError_ = "libcamera: camera " + cameraId_ + " was unplugged";
                lock.unlock();
                if (camera_) teardown();
                // back (libcamera saw it through udev)? then stream again, same settings
                if (manager_ && manager_->get(cameraId_) && start() == 0) {
                    std::lock_guard relock(mutex_);
                    ++counters_.reconnects;
                    continue;
                }
                if (std::chrono::steady_clock::now() < deadline)
                    std::this_thread::sleep_until(std::min(deadline, std::chrono::steady_clock::now() +
                                                                         std::chrono::milliseconds(100)));
                if (std::chrono::steady_clock::now() < deadline) continue;
                return -ENODEV;
            }
            req = ring_[size_t(ringHead_)];
            ringHead_ = (ringHead_ + 1) % kMaxBuffers;
            --ringSize_;
        }
        const lc::FrameBuffer* fb = req->findBuffer(stream_);
        const int index = int(req->cookie());
        if (!fb || index >= int(requests_.size())) continue;
        const lc::FrameMetadata& md = fb->metadata();
        std::lock_guard lock(mutex_);
        if (haveSequence_ && md.sequence > lastSequence_ + 1) counters_.dropped += md.sequence - lastSequence_ - 1;
        haveSequence_ = true;
        lastSequence_ = md.sequence;
        if (md.status != lc::FrameMetadata::FrameSuccess) {
            ++counters_.errors;
            req->reuse(lc::Request::ReuseBuffers);
            camera_->queueRequest(req);
            continue;
        }
        const Mapped& m = mapped_[size_t(index)];
        frame = Frame{};
        frame.image = ImageView{m.plane[0], width_, height_, stride_, format_};
        if (format_ == PixelFormat::kNv12) {
            frame.image.plane1 = m.plane[1];
            frame.image.stride1 = stride_;
        }
        frame.timestampNs = int64_t(md.timestamp);  // the V4L2 buffer's CLOCK_MONOTONIC stamp
        frame.sequence = md.sequence;
        frame.handoverNs = monotonicNs();
        frame.bufferId = index;
        ++counters_.delivered;
        return 0;
    }
}

void LibcameraSource::release(const Frame& frame) {
    if (!camera_ || !running_ || frame.bufferId < 0 || frame.bufferId >= int(requests_.size())) return;
    lc::Request* req = requests_[size_t(frame.bufferId)].get();
    req->reuse(lc::Request::ReuseBuffers);
    if (camera_->queueRequest(req) < 0) {
        std::lock_guard lock(mutex_);
        ++counters_.errors;
    }
}

SourceCounters LibcameraSource::counters() const {
    std::lock_guard lock(mutex_);
    return counters_;
}

}  // namespace st
