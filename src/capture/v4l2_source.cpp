#include "capture/v4l2_source.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>

#include "capture/v4l2_device.h"
#include "core/clock.h"

namespace st {
namespace {

// Errors that mean the device is gone rather than that a call was wrong.
bool isGone(int err) { return err == ENODEV || err == ENXIO || err == EIO || err == ESHUTDOWN; }

void sleepNs(int64_t ns) {
    if (ns <= 0) return;
    timespec ts{time_t(ns / 1'000'000'000), long(ns % 1'000'000'000)};
    while (nanosleep(&ts, &ts) < 0 && errno == EINTR) {
    }
}

constexpr int kIdShift = 4;  // bufferId = generation << kIdShift | index
static_assert((1 << kIdShift) == V4l2Source::kMaxBuffers);

}  // namespace

uint32_t v4l2FormatFourcc(V4l2Format f) {
    switch (f) {
        case V4l2Format::kYuyv: return V4L2_PIX_FMT_YUYV;
        case V4l2Format::kMjpeg: return V4L2_PIX_FMT_MJPEG;
        case V4l2Format::kNv12: return V4L2_PIX_FMT_NV12;
        case V4l2Format::kGrey: return V4L2_PIX_FMT_GREY;
        case V4l2Format::kRgb24: return V4L2_PIX_FMT_RGB24;
    }
    return 0;
}

V4l2Source::V4l2Source(V4l2Config config)
    : config_(std::move(config)), kernel_(config_.kernel ? *config_.kernel : systemV4l2Kernel()) {
    config_.buffers = std::clamp(config_.buffers, 2, kMaxBuffers);
}

V4l2Source::~V4l2Source() {
    stop();
    for (auto& o : orphans_)
        if (o.data) kernel_.munmap(o.data, o.length);
}

int V4l2Source::start() {
    if (started_) return 0;
    lastError_.clear();
    if (config_.format == V4l2Format::kMjpeg && !decoder_) decoder_ = std::make_unique<JpegDecoder>();
    const int r = openAndStream();
    if (r < 0) return r;
    started_ = true;
    backoffMs_ = config_.reconnectMinMs;
    return 0;
}

void V4l2Source::stop() {
    closeDevice(false);
    started_ = false;
}

int V4l2Source::openAndStream() {
    std::string path;
    if (int r = resolveV4l2Device(config_.device, path); r < 0) {
        lastError_ = "camera " + config_.device +
                     (r == -EINVAL ? ": not a device name (/dev/..., serial:, bus:, card:)"
                                   : ": no such V4L2 capture device now");
        return r;
    }
    fd_ = kernel_.open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        const int err = errno;
        lastError_ = "camera " + config_.device + ": cannot open " + path;
        return err == ENOENT ? -ENODEV : -err;
    }
    negotiated_ = V4l2Negotiated{};
    negotiated_.path = path;
    ++generation_;
    int r = negotiate();
    if (r == 0) {
        std::string error;
        r = applyControls(fd_, config_.controls, error, kernel_);
        if (r < 0) lastError_ = "camera " + config_.device + ": " + error;
    }
    if (r == 0) r = mapBuffers();
    if (r == 0) {
        v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        if (kernel_.ioctl(fd_, VIDIOC_STREAMON, &type) < 0) {
            r = -errno;
            lastError_ = "camera " + config_.device + ": STREAMON failed";
        }
    }
    if (r < 0) {
        closeDevice(true);
        return r;
    }
    streaming_ = true;
    haveSequence_ = false;
    framesSinceExposureRead_ = 0;
    lockAtNs_ = config_.controls.lockAfterMs > 0
                    ? monotonicNs() + int64_t(config_.controls.lockAfterMs) * 1'000'000
                    : 0;
    return 0;
}

int V4l2Source::negotiate() {
    const uint32_t want = v4l2FormatFourcc(config_.format);
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (kernel_.ioctl(fd_, VIDIOC_G_FMT, &fmt) < 0) {
        lastError_ = "camera " + config_.device + ": not a video capture device";
        return -errno;
    }
    fmt.fmt.pix.pixelformat = want;
    if (config_.width > 0) fmt.fmt.pix.width = uint32_t(config_.width);
    if (config_.height > 0) fmt.fmt.pix.height = uint32_t(config_.height);
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    fmt.fmt.pix.bytesperline = 0;  // the driver's natural stride
    if (kernel_.ioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) {
        const int err = errno;
        lastError_ = "camera " + config_.device + ": S_FMT " + fourccString(want) + " refused";
        return isGone(err) ? -ENODEV : -EINVAL;
    }
    const auto& p = fmt.fmt.pix;
    // drivers adjust rather than refuse: anything but what was asked is a refusal
    if (p.pixelformat != want || (config_.width > 0 && int(p.width) != config_.width) ||
        (config_.height > 0 && int(p.height) != config_.height) ||
        (p.field != V4L2_FIELD_NONE && p.field != V4L2_FIELD_ANY)) {
        lastError_ = "camera " + config_.device + ": asked for " + fourccString(want) + " " +
                     std::to_string(config_.width) + "x" + std::to_string(config_.height) +
                     " progressive, the driver offers " + fourccString(p.pixelformat) + " " +
                     std::to_string(p.width) + "x" + std::to_string(p.height) +
                     (p.field == V4L2_FIELD_NONE ? "" : " interlaced");
        return -EINVAL;
    }
    negotiated_.fourcc = p.pixelformat;
    negotiated_.width = int(p.width);
    negotiated_.height = int(p.height);
    negotiated_.stride = int(p.bytesperline);
    negotiated_.imageSize = p.sizeimage;
    if (config_.format != V4l2Format::kMjpeg) {
        const int minStride = negotiated_.width * bytesPerPixel(*fromV4l2Fourcc(want));
        if (negotiated_.stride < minStride) negotiated_.stride = minStride;
    }

    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (config_.fps > 0) {
        parm.parm.capture.timeperframe = {1000, uint32_t(std::lround(config_.fps * 1000))};
        if (kernel_.ioctl(fd_, VIDIOC_S_PARM, &parm) < 0 && errno != ENOTTY) {
            lastError_ = "camera " + config_.device + ": frame rate cannot be set";
            return isGone(errno) ? -ENODEV : -EINVAL;
        }
    }
    parm = v4l2_streamparm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (kernel_.ioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator)
        negotiated_.fps = double(parm.parm.capture.timeperframe.denominator) /
                          parm.parm.capture.timeperframe.numerator;
    if (config_.fps > 0 && negotiated_.fps > 0 &&
        std::abs(negotiated_.fps - config_.fps) > 0.05 * config_.fps) {
        lastError_ = "camera " + config_.device + ": asked for " + std::to_string(config_.fps) +
                     " fps, the driver offers " + std::to_string(negotiated_.fps);
        return -EINVAL;
    }

    if (config_.format == V4l2Format::kMjpeg) {
        // decode targets sized once here, reused across reconnects at the same size
        for (int i = 0; i < config_.buffers; ++i)
            if (decoded_[size_t(i)].width() != negotiated_.width ||
                decoded_[size_t(i)].height() != negotiated_.height)
                decoded_[size_t(i)] = Image(negotiated_.width, negotiated_.height, PixelFormat::kRgb24);
    }
    return 0;
}

int V4l2Source::mapBuffers() {
    v4l2_requestbuffers req{};
    req.count = uint32_t(config_.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (kernel_.ioctl(fd_, VIDIOC_REQBUFS, &req) < 0 || req.count < 2) {
        lastError_ = "camera " + config_.device + ": no mmap streaming buffers";
        return req.count < 2 ? -ENOMEM : -errno;
    }
    bufferCount_ = std::min(int(req.count), kMaxBuffers);
    for (int i = 0; i < bufferCount_; ++i) {
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        b.index = uint32_t(i);
        if (kernel_.ioctl(fd_, VIDIOC_QUERYBUF, &b) < 0) return -errno;
        void* p = kernel_.mmap(b.length, PROT_READ | PROT_WRITE, fd_, b.m.offset);
        if (p == MAP_FAILED) return -errno;
        buffers_[size_t(i)] = Buffer{p, b.length, false};
        if (i == 0) negotiated_.timestampStartOfExposure =
                        (b.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
        if (kernel_.ioctl(fd_, VIDIOC_QBUF, &b) < 0) return -errno;
    }
    negotiated_.buffers = bufferCount_;
    return 0;
}

void V4l2Source::closeDevice(bool keepHeldMappings) {
    if (fd_ >= 0 && streaming_) {
        v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        kernel_.ioctl(fd_, VIDIOC_STREAMOFF, &type);
    }
    for (int i = 0; i < bufferCount_; ++i) {
        Buffer& b = buffers_[size_t(i)];
        if (!b.data) continue;
        if (b.held && keepHeldMappings) {
            // the consumer still reads it: the mapping outlives the closed fd until release
            auto slot = std::find_if(orphans_.begin(), orphans_.end(),
                                     [](const Buffer& o) { return o.data == nullptr; });
            if (slot != orphans_.end()) {
                *slot = b;
                slot->generation = generation_;
                slot->index = i;
            }
        } else {
            kernel_.munmap(b.data, b.length);
        }
        b = Buffer{};
    }
    bufferCount_ = 0;
    if (fd_ >= 0) kernel_.close(fd_);
    fd_ = -1;
    streaming_ = false;
}

void V4l2Source::lost() {
    closeDevice(true);
    nextAttemptNs_ = monotonicNs() + int64_t(backoffMs_) * 1'000'000;
    lastError_ = "camera " + config_.device + ": device vanished, reconnecting";
}

int V4l2Source::tryReconnect(int64_t deadlineNs) {
    while (true) {
        const int64_t now = monotonicNs();
        if (now >= nextAttemptNs_) {
            if (counters_.delivered) sequenceOffset_ = lastSequence_ + 1;
            if (openAndStream() == 0) {
                ++counters_.reconnects;
                backoffMs_ = config_.reconnectMinMs;
                return 0;
            }
            nextAttemptNs_ = monotonicNs() + int64_t(backoffMs_) * 1'000'000;
            backoffMs_ = std::min(backoffMs_ * 2, config_.reconnectMaxMs);
            continue;
        }
        if (now >= deadlineNs) return -ENODEV;
        sleepNs(std::min(nextAttemptNs_, deadlineNs) - now);
    }
}

void V4l2Source::requeue(int index) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = uint32_t(index);
    if (kernel_.ioctl(fd_, VIDIOC_QBUF, &b) < 0) {
        if (isGone(errno)) lost();
        else ++counters_.errors;
    }
}

int V4l2Source::fillFrame(int index, const v4l2_buffer& b, Frame& frame) {
    Buffer& buf = buffers_[size_t(index)];
    frame = Frame{};
    const auto* data = static_cast<const uint8_t*>(buf.data);
    const int w = negotiated_.width, h = negotiated_.height;
    if (config_.format == V4l2Format::kMjpeg) {
        Image& out = decoded_[size_t(index)];
        if (decoder_->decode(data, b.bytesused, out) < 0) return -EBADMSG;
        frame.image = out.view();
    } else {
        const PixelFormat pf = *fromV4l2Fourcc(negotiated_.fourcc);
        size_t need = size_t(negotiated_.stride) * size_t(h);
        if (pf == PixelFormat::kNv12) need += need / 2;
        if ((b.bytesused && b.bytesused < need) || buf.length < need)
            return -EBADMSG;  // a short frame: the driver lost part of it
        frame.image = ImageView{data, w, h, negotiated_.stride, pf};
        if (pf == PixelFormat::kNv12) {
            frame.image.plane1 = data + size_t(negotiated_.stride) * size_t(h);
            frame.image.stride1 = negotiated_.stride;
        }
    }
    const int64_t now = monotonicNs();
    if ((b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) {
        frame.timestampNs = int64_t(b.timestamp.tv_sec) * 1'000'000'000 + b.timestamp.tv_usec * 1000;
        // mid-exposure: half an exposure after its start, or before the end of the frame.
        // The exposure is re-read now and then only (auto exposure moves it slowly): an
        // ioctl per frame would be most of this function's cost.
        if ((framesSinceExposureRead_++ & 31) == 0) {
            int32_t exposure = 0;
            halfExposureNs_ = getControl(fd_, CameraControl::kExposure, exposure, kernel_) == 0 && exposure > 0
                                  ? int64_t(exposure) * 50'000  // 100 us units / 2
                                  : 0;
        }
        frame.timestampNs += negotiated_.timestampStartOfExposure ? halfExposureNs_ : -halfExposureNs_;
    } else {
        frame.timestampNs = now;  // the driver gives no usable clock
    }
    frame.sequence = sequenceOffset_ + b.sequence;
    lastSequence_ = frame.sequence;
    frame.handoverNs = now;
    frame.bufferId = int(((generation_ & 0xffffff) << kIdShift) | uint32_t(index));
    return 0;
}

int V4l2Source::next(Frame& frame, int timeoutMs) {
    if (!started_) return -EINVAL;
    const int64_t deadline = monotonicNs() + int64_t(std::max(timeoutMs, 0)) * 1'000'000;
    while (true) {
        if (fd_ < 0) {
            if (const int r = tryReconnect(deadline); r < 0) return r;
        }
        if (lockAtNs_ && monotonicNs() >= lockAtNs_) {
            lockAtNs_ = 0;
            if (lockExposureAndWhiteBalance(fd_, kernel_) < 0) ++counters_.errors;
            framesSinceExposureRead_ = 0;
        }
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        if (kernel_.ioctl(fd_, VIDIOC_DQBUF, &b) < 0) {
            const int err = errno;
            if (isGone(err)) {
                lost();
                return -ENODEV;
            }
            if (err != EAGAIN) {
                ++counters_.errors;
                return -err;
            }
            const int64_t left = deadline - monotonicNs();
            if (left <= 0) return -ETIMEDOUT;
            pollfd p{fd_, POLLIN, 0};
            const int n = kernel_.poll(&p, 1, int((left + 999'999) / 1'000'000));
            if (n < 0 && errno != EINTR) return -errno;
            if (n == 0) return -ETIMEDOUT;
            // POLLERR/POLLHUP: the next DQBUF says whether the device is gone
            continue;
        }
        const int index = int(b.index);
        if (index >= bufferCount_) {
            ++counters_.errors;
            continue;
        }
        if (haveSequence_ && b.sequence > lastDriverSequence_ + 1)
            counters_.dropped += b.sequence - lastDriverSequence_ - 1;
        haveSequence_ = true;
        lastDriverSequence_ = b.sequence;
        if ((b.flags & V4L2_BUF_FLAG_ERROR) || fillFrame(index, b, frame) < 0) {
            ++counters_.errors;
            requeue(index);
            continue;
        }
        buffers_[size_t(index)].held = true;
        ++counters_.delivered;
        return 0;
    }
}

void V4l2Source::release(const Frame& frame) {
    if (frame.bufferId < 0) return;
    const int index = frame.bufferId & (kMaxBuffers - 1);
    const uint32_t gen = uint32_t(frame.bufferId) >> kIdShift;
    if (gen != (generation_ & 0xffffff) || fd_ < 0) {
        // from before the device vanished: only its mapping is left to drop
        for (Buffer& o : orphans_) {
            if (o.data && o.index == index && (o.generation & 0xffffff) == gen) {
                kernel_.munmap(o.data, o.length);
                o = Buffer{};
            }
        }
        return;
    }
    Buffer& b = buffers_[size_t(index)];
    if (!b.held) return;
    b.held = false;
    requeue(index);
}

}  // namespace st
