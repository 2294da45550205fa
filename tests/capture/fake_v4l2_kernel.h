#pragma once
// A model of a V4L2 capture driver behind the V4l2Kernel seam (v4l2_device.h), for the
// benchmark of the V4L2 source's own per-frame work and the unit test that counts its
// allocations. It answers the calls V4l2Source makes the way vb2 does (a FIFO of queued
// buffers, sequence numbers, CLOCK_MONOTONIC start-of-exposure stamps, one exposure
// control) and nothing else. The real driver is tested in v4l2_vm_test (vivid): this
// is never the only test of the source.
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <vector>

#include "capture/v4l2_device.h"

namespace st::test {

class FakeV4l2Kernel final : public V4l2Kernel {
public:
    static constexpr int kFd = 1000;  // never a real descriptor of this process
    static constexpr int32_t kExposure100us = 100;  // 10 ms

    // Every `dropEvery`-th frame (0: none) is lost by the "driver": a sequence gap.
    // Every `notReadyEvery`-th DQBUF (0: none) finds no buffer done yet, so the source
    // goes through poll(), which reports it ready at once.
    int dropEvery = 0;
    int notReadyEvery = 0;
    // DQBUF fails with ENODEV from then on (the device was unplugged); -1: never.
    int64_t vanishAfterFrames = -1;

    int opens = 0, polls = 0, exposureReads = 0;
    int64_t framesDone = 0;

    FakeV4l2Kernel() {
        format_.width = 640;
        format_.height = 480;
        format_.pixelformat = V4L2_PIX_FMT_YUYV;
        format_.field = V4L2_FIELD_NONE;
        format_.bytesperline = 640 * 2;
        format_.sizeimage = imageSize(format_);
    }
    ~FakeV4l2Kernel() override { freeBuffers(); }

    int open(const char*, int) override {
        ++opens;
        open_ = true;
        return kFd;
    }
    int close(int fd) override {
        if (!check(fd)) return -1;
        open_ = false;
        streaming_ = false;
        return 0;
    }
    int poll(pollfd* fds, nfds_t count, int) override {
        ++polls;
        for (nfds_t i = 0; i < count; ++i) fds[i].revents = check(fds[i].fd) ? POLLIN : POLLNVAL;
        return int(count);
    }
    void* mmap(size_t length, int, int fd, off_t offset) override {
        const size_t i = size_t(offset) / kOffsetStep;
        if (!check(fd) || i >= memory_.size() || length > memory_[i].size()) return fail(EINVAL, MAP_FAILED);
        return memory_[i].data();
    }
    int munmap(void*, size_t) override { return 0; }

    int ioctl(int fd, unsigned long request, void* arg) override {
        if (!check(fd)) return -1;
        switch (request) {
            case VIDIOC_G_FMT:
            case VIDIOC_S_FMT: {
                auto* f = static_cast<v4l2_format*>(arg);
                if (request == VIDIOC_S_FMT) format_ = f->fmt.pix;
                f->fmt.pix = format_;
                f->fmt.pix.field = V4L2_FIELD_NONE;
                f->fmt.pix.bytesperline = f->fmt.pix.width * bytesPerPixel(f->fmt.pix.pixelformat);
                f->fmt.pix.sizeimage = imageSize(f->fmt.pix);
                format_ = f->fmt.pix;
                return 0;
            }
            case VIDIOC_S_PARM:
            case VIDIOC_G_PARM: {
                auto* p = static_cast<v4l2_streamparm*>(arg);
                if (request == VIDIOC_S_PARM) timePerFrame_ = p->parm.capture.timeperframe;
                p->parm.capture.timeperframe = timePerFrame_;
                return 0;
            }
            case VIDIOC_REQBUFS: {
                auto* r = static_cast<v4l2_requestbuffers*>(arg);
                freeBuffers();
                memory_.assign(r->count, std::vector<uint8_t>(format_.sizeimage, 0x80));
                queued_.clear();
                return 0;
            }
            case VIDIOC_QUERYBUF: {
                auto* b = static_cast<v4l2_buffer*>(arg);
                if (b->index >= memory_.size()) return fail(EINVAL, -1);
                b->length = uint32_t(memory_[b->index].size());
                b->m.offset = uint32_t(b->index * kOffsetStep);
                b->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
                return 0;
            }
            case VIDIOC_QBUF: {
                auto* b = static_cast<v4l2_buffer*>(arg);
                if (b->index >= memory_.size()) return fail(EINVAL, -1);
                queued_.push(b->index);
                return 0;
            }
            case VIDIOC_DQBUF: return dequeue(*static_cast<v4l2_buffer*>(arg));
            case VIDIOC_STREAMON: streaming_ = true; return 0;
            case VIDIOC_STREAMOFF: streaming_ = false; queued_.clear(); return 0;
            case VIDIOC_QUERYCTRL: {
                auto* q = static_cast<v4l2_queryctrl*>(arg);
                if (q->id != V4L2_CID_EXPOSURE_ABSOLUTE) return fail(EINVAL, -1);
                *q = v4l2_queryctrl{};
                q->id = V4L2_CID_EXPOSURE_ABSOLUTE;
                q->minimum = 1;
                q->maximum = 10000;
                q->step = 1;
                q->default_value = kExposure100us;
                return 0;
            }
            case VIDIOC_G_CTRL: {
                auto* c = static_cast<v4l2_control*>(arg);
                if (c->id != V4L2_CID_EXPOSURE_ABSOLUTE) return fail(EINVAL, -1);
                ++exposureReads;
                c->value = kExposure100us;
                return 0;
            }
            default: return fail(ENOTTY, -1);
        }
    }

    // The stamp the "driver" put on the last frame it handed out.
    int64_t lastStampNs() const { return lastStampNs_; }

private:
    static constexpr size_t kOffsetStep = 1 << 24;

    // A ring of buffer indices: no allocation in the per-frame path of the model either,
    // so the allocation count is the source's alone.
    struct Fifo {
        std::array<uint32_t, 64> slots{};
        size_t head = 0, size = 0;
        void clear() { head = size = 0; }
        void push(uint32_t v) { slots[(head + size++) % slots.size()] = v; }
        uint32_t pop() {
            const uint32_t v = slots[head];
            head = (head + 1) % slots.size();
            --size;
            return v;
        }
    };

    static uint32_t bytesPerPixel(uint32_t fourcc) {
        switch (fourcc) {
            case V4L2_PIX_FMT_RGB24: return 3;
            case V4L2_PIX_FMT_YUYV: return 2;
            default: return 1;  // GREY, NV12 (luma plane)
        }
    }
    static uint32_t imageSize(const v4l2_pix_format& p) {
        const uint32_t plane = p.width * bytesPerPixel(p.pixelformat) * p.height;
        return p.pixelformat == V4L2_PIX_FMT_NV12 ? plane + plane / 2 : plane;
    }
    template <typename T>
    static T fail(int err, T value) {
        errno = err;
        return value;
    }
    bool check(int fd) const {
        if (fd == kFd && open_) return true;
        errno = EBADF;
        return false;
    }
    void freeBuffers() { memory_.clear(); }

    int dequeue(v4l2_buffer& b) {
        if (vanishAfterFrames >= 0 && framesDone >= vanishAfterFrames) return fail(ENODEV, -1);
        if (!streaming_ || queued_.size == 0) return fail(EAGAIN, -1);
        if (notReadyEvery > 0 && ++dequeueCalls_ % notReadyEvery == 0) return fail(EAGAIN, -1);
        if (dropEvery > 0 && (sequence_ + 1) % uint32_t(dropEvery) == 0) ++sequence_;
        timespec now{};
        clock_gettime(CLOCK_MONOTONIC, &now);
        const uint32_t index = queued_.pop();
        b.index = index;
        b.bytesused = format_.sizeimage;
        b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE | V4L2_BUF_FLAG_DONE;
        b.field = V4L2_FIELD_NONE;
        b.timestamp.tv_sec = now.tv_sec;
        b.timestamp.tv_usec = now.tv_nsec / 1000;
        lastStampNs_ = int64_t(now.tv_sec) * 1'000'000'000 + (now.tv_nsec / 1000) * 1000;
        b.sequence = sequence_++;
        ++framesDone;
        return 0;
    }

    bool open_ = false, streaming_ = false;
    v4l2_pix_format format_{};
    v4l2_fract timePerFrame_{1, 60};
    std::vector<std::vector<uint8_t>> memory_;
    Fifo queued_;
    uint32_t sequence_ = 0;
    uint64_t dequeueCalls_ = 0;
    int64_t lastStampNs_ = 0;
};

}  // namespace st::test
