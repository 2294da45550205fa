#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace st {

// The system calls the V4L2 source and the control helpers make on an open node: the
// thinnest interface between them and the kernel. systemV4l2Kernel() is the kernel;
// a benchmark may put a model of the driver here to time the user-space path alone
// (tests/capture/fake_v4l2_kernel.h). Calls follow the libc convention: -1 and errno.
class V4l2Kernel {
public:
    virtual ~V4l2Kernel() = default;
    virtual int open(const char* path, int flags) = 0;
    virtual int close(int fd) = 0;
    virtual int ioctl(int fd, unsigned long request, void* arg) = 0;  // retried on EINTR
    virtual int poll(pollfd* fds, nfds_t count, int timeoutMs) = 0;
    virtual void* mmap(size_t length, int prot, int fd, off_t offset) = 0;  // MAP_SHARED
    virtual int munmap(void* address, size_t length) = 0;
};
V4l2Kernel& systemV4l2Kernel();

// What a V4L2 capture node offers, as the driver enumerates it (VIDIOC_ENUM_FMT,
// VIDIOC_ENUM_FRAMESIZES, VIDIOC_ENUM_FRAMEINTERVALS).
struct V4l2FrameInterval {
    uint32_t numerator = 0;  // seconds per frame = numerator / denominator
    uint32_t denominator = 0;
    double fps() const { return numerator ? double(denominator) / numerator : 0.0; }
};

struct V4l2FrameSize {
    int width = 0;  // for a stepwise/continuous range: the smallest size
    int height = 0;
    bool stepwise = false;
    int maxWidth = 0, maxHeight = 0, stepWidth = 0, stepHeight = 0;
    std::vector<V4l2FrameInterval> intervals;  // discrete ones; empty if a range
};

struct V4l2FormatInfo {
    uint32_t fourcc = 0;
    std::string description;
    bool compressed = false;
    std::vector<V4l2FrameSize> sizes;
};

struct V4l2DeviceInfo {
    std::string path;     // /dev/videoN
    std::string driver;   // "uvcvideo", "vivid"
    std::string card;     // product name
    std::string busInfo;  // "usb-0000:00:14.0-1", "platform:vivid-000"
    std::string serial;   // USB serial number, when the device has one
    // udev's persistent links to this node (/dev/v4l/by-id/..., /dev/v4l/by-path/...)
    std::vector<std::string> links;
    std::vector<V4l2FormatInfo> formats;  // filled when asked for
};

// The capture nodes present now (nodes without V4L2_CAP_VIDEO_CAPTURE, such as metadata
// or output nodes, are left out), in /dev/videoN order.
std::vector<V4l2DeviceInfo> listV4l2Devices(bool withFormats = true);

// Describes one node. 0, -ENOENT/-EACCES (open failed), -ENOTTY (not a V4L2 node),
// -ENODEV (not a capture node).
[[nodiscard]] int queryV4l2Device(const std::string& path, V4l2DeviceInfo& info,
                                  bool withFormats = true);

// Finds the node a stable name refers to now; node numbers change across unplugs and
// boots, these names do not:
//   "/dev/v4l/by-id/usb-..." or "/dev/v4l/by-path/..." (udev links), or any path
//   "serial:SERIAL"   the USB serial number (read from sysfs; no udev needed)
//   "bus:BUS_INFO"    QUERYCAP bus_info, e.g. "bus:platform:vivid-000"
//   "card:NAME"       QUERYCAP card (first match)
// 0 and `path` set, -ENODEV: nothing matches now, -EINVAL: malformed name.
[[nodiscard]] int resolveV4l2Device(std::string_view name, std::string& path);

// The most stable name for a device: its by-id link, else "serial:", else its by-path
// link, else "bus:".
std::string stableV4l2Name(const V4l2DeviceInfo& info);

// "YUYV" from V4L2_PIX_FMT_YUYV, for messages.
std::string fourccString(uint32_t fourcc);

}  // namespace st
