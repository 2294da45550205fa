#pragma once

// One vivid instance as a camera the test controls: its HDMI output is looped into its
// HDMI capture (vivid's loop_video), so whatever image this side queues on the output
// node is what a program streaming the capture node receives - through the real V4L2
// capture path, driver buffers and timestamps included.
//
// vivid keeps showing the last output buffer queued (it retires the head only when a
// newer one is waiting), so show() queues one buffer and waits for vivid to retire the
// previous one: that buffer's timestamp (vivid's clock, CLOCK_MONOTONIC) is the moment
// the capture side started copying the new image.
#include <fcntl.h>
#include <linux/v4l2-dv-timings.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>

namespace st::test {

class VividLoop {
public:
    // vivid's private loop_video control (drivers/media/test-drivers/vivid/vivid-ctrls.c)
    static constexpr uint32_t kLoopVideoControl = 0x00f0f000 + 37;
    // ... and its OSD text mode: 2 = none (by default it writes lines of status text over
    // the top left of every captured frame, loop or not)
    static constexpr uint32_t kOsdTextModeControl = 0x00f0f000 + 1;
    static constexpr int kBuffers = 3;

    ~VividLoop() { close(); }

    // Finds the capture and output nodes of instance `instance` (bus platform:vivid-00N),
    // sets both to 640x480p59.94 and `width`x`height` RGB24 and switches the loop on.
    // Returns "" or what failed.
    std::string open(int instance, int width, int height) {
        char bus[32];
        snprintf(bus, sizeof bus, "platform:vivid-%03d", instance);
        for (int n = 0; n < 64 && (capturePath_.empty() || outFd_ < 0); ++n) {
            const std::string path = "/dev/video" + std::to_string(n);
            const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
            if (fd < 0) continue;
            v4l2_capability cap{};
            const bool ours = ioctl(fd, VIDIOC_QUERYCAP, &cap) == 0 &&
                              std::strcmp(reinterpret_cast<const char*>(cap.bus_info), bus) == 0;
            const uint32_t caps = cap.capabilities & V4L2_CAP_DEVICE_CAPS ? cap.device_caps : cap.capabilities;
            if (ours && (caps & V4L2_CAP_VIDEO_OUTPUT) && outFd_ < 0) {
                outFd_ = fd;
                continue;
            }
            if (ours && (caps & V4L2_CAP_VIDEO_CAPTURE) && capturePath_.empty()) capturePath_ = path;
            ::close(fd);
        }
        if (capturePath_.empty() || outFd_ < 0)
            return std::string("no vivid capture and output node on ") + bus + " (module parameters?)";
        bus_ = bus;

        const int capFd = ::open(capturePath_.c_str(), O_RDWR | O_NONBLOCK);
        if (capFd < 0) return capturePath_ + ": " + strerror(errno);
        v4l2_dv_timings timings = V4L2_DV_BT_CEA_640X480P59_94;
        std::string error;
        if (ioctl(capFd, VIDIOC_S_DV_TIMINGS, &timings) != 0) error = "capture S_DV_TIMINGS: " + errnoText();
        timings = V4L2_DV_BT_CEA_640X480P59_94;
        if (error.empty() && ioctl(outFd_, VIDIOC_S_DV_TIMINGS, &timings) != 0)
            error = "output S_DV_TIMINGS: " + errnoText();
        v4l2_control loop{kLoopVideoControl, 1};
        if (error.empty() && ioctl(capFd, VIDIOC_S_CTRL, &loop) != 0) error = "loop_video control: " + errnoText();
        v4l2_control osd{kOsdTextModeControl, 2};
        if (error.empty() && ioctl(capFd, VIDIOC_S_CTRL, &osd) != 0) error = "OSD text mode control: " + errnoText();
        for (const uint32_t type : {V4L2_BUF_TYPE_VIDEO_CAPTURE, V4L2_BUF_TYPE_VIDEO_OUTPUT}) {
            v4l2_format f{};
            f.type = type;
            f.fmt.pix.width = uint32_t(width);
            f.fmt.pix.height = uint32_t(height);
            f.fmt.pix.pixelformat = V4L2_PIX_FMT_RGB24;
            f.fmt.pix.field = V4L2_FIELD_NONE;
            const int fd = type == V4L2_BUF_TYPE_VIDEO_CAPTURE ? capFd : outFd_;
            if (error.empty() && ioctl(fd, VIDIOC_S_FMT, &f) != 0) error = "S_FMT: " + errnoText();
            if (error.empty() && (f.fmt.pix.width != uint32_t(width) || f.fmt.pix.height != uint32_t(height) ||
                                  f.fmt.pix.pixelformat != V4L2_PIX_FMT_RGB24))
                error = "the driver changed the format to " + std::to_string(f.fmt.pix.width) + "x" +
                        std::to_string(f.fmt.pix.height);
            if (type == V4L2_BUF_TYPE_VIDEO_OUTPUT) {
                stride_ = int(f.fmt.pix.bytesperline);
                imageSize_ = f.fmt.pix.sizeimage;
            }
        }
        ::close(capFd);
        if (!error.empty()) return capturePath_ + ": " + error;
        width_ = width;
        height_ = height;

        v4l2_requestbuffers req{};
        req.count = kBuffers;
        req.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
        req.memory = V4L2_MEMORY_MMAP;
        if (ioctl(outFd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2) return "output REQBUFS: " + errnoText();
        for (int i = 0; i < kBuffers && i < int(req.count); ++i) {
            v4l2_buffer b{};
            b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
            b.memory = V4L2_MEMORY_MMAP;
            b.index = uint32_t(i);
            if (ioctl(outFd_, VIDIOC_QUERYBUF, &b) != 0) return "output QUERYBUF: " + errnoText();
            void* p = mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, outFd_, b.m.offset);
            if (p == MAP_FAILED) return "output mmap: " + errnoText();
            maps_[size_t(i)] = {static_cast<uint8_t*>(p), b.length};
        }
        bufferCount_ = int(req.count < kBuffers ? req.count : kBuffers);
        return "";
    }

    // Queues an RGB24 image (rows `stride` bytes apart). The first call also starts the
    // output; later ones wait (up to timeoutMs) until vivid retires the previously shown
    // buffer and return its timestamp in `switchedNs`. Returns "" or what failed.
    std::string show(const uint8_t* rgb, int stride, int64_t& switchedNs, int timeoutMs = 3000) {
        const int index = next_;
        next_ = (next_ + 1) % bufferCount_;
        uint8_t* dst = maps_[size_t(index)].data;
        for (int y = 0; y < height_; ++y) std::memcpy(dst + size_t(y) * size_t(stride_), rgb + size_t(y) * size_t(stride), size_t(width_) * 3);
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
        b.memory = V4L2_MEMORY_MMAP;
        b.index = uint32_t(index);
        b.bytesused = imageSize_;
        b.field = V4L2_FIELD_NONE;
        if (ioctl(outFd_, VIDIOC_QBUF, &b) != 0) return "output QBUF: " + errnoText();
        switchedNs = 0;
        if (!streaming_) {
            int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
            if (ioctl(outFd_, VIDIOC_STREAMON, &type) != 0) return "output STREAMON: " + errnoText();
            streaming_ = true;
            return "";
        }
        pollfd p{outFd_, POLLOUT, 0};
        if (poll(&p, 1, timeoutMs) <= 0) return bus_ + ": vivid did not take up the new output buffer";
        v4l2_buffer done{};
        done.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
        done.memory = V4L2_MEMORY_MMAP;
        if (ioctl(outFd_, VIDIOC_DQBUF, &done) != 0) return "output DQBUF: " + errnoText();
        switchedNs = int64_t(done.timestamp.tv_sec) * 1'000'000'000 + int64_t(done.timestamp.tv_usec) * 1000;
        return "";
    }

    const std::string& capturePath() const { return capturePath_; }
    const std::string& bus() const { return bus_; }

    void close() {
        if (outFd_ >= 0 && streaming_) {
            int type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
            ioctl(outFd_, VIDIOC_STREAMOFF, &type);
        }
        for (auto& m : maps_)
            if (m.data) munmap(m.data, m.length);
        maps_ = {};
        if (outFd_ >= 0) ::close(outFd_);
        outFd_ = -1;
        streaming_ = false;
    }

private:
    static std::string errnoText() { return strerror(errno); }

    struct Map {
        uint8_t* data = nullptr;
        size_t length = 0;
    };
    std::string bus_, capturePath_;
    int outFd_ = -1;
    int width_ = 0, height_ = 0, stride_ = 0;
    uint32_t imageSize_ = 0;
    std::array<Map, kBuffers> maps_{};
    int bufferCount_ = 0;
    int next_ = 0;
    bool streaming_ = false;
};

}  // namespace st::test
