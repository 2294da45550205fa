#include "capture/v4l2_device.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace st {
namespace {

namespace fs = std::filesystem;

int xioctl(int fd, unsigned long request, void* arg) {
    int r;
    do {
        r = ioctl(fd, request, arg);
    } while (r < 0 && errno == EINTR);
    return r;
}

std::string cString(const __u8* s, size_t n) {
    return std::string(reinterpret_cast<const char*>(s), strnlen(reinterpret_cast<const char*>(s), n));
}

void enumerateIntervals(int fd, uint32_t fourcc, int w, int h, V4l2FrameSize& size) {
    v4l2_frmivalenum iv{};
    iv.pixel_format = fourcc;
    iv.width = uint32_t(w);
    iv.height = uint32_t(h);
    for (iv.index = 0; xioctl(fd, VIDIOC_ENUM_FRAMEINTERVALS, &iv) == 0; ++iv.index) {
        if (iv.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
            size.intervals.push_back({iv.discrete.numerator, iv.discrete.denominator});
        } else {  // a range: its two ends
            size.intervals.push_back({iv.stepwise.min.numerator, iv.stepwise.min.denominator});
            size.intervals.push_back({iv.stepwise.max.numerator, iv.stepwise.max.denominator});
            break;
        }
    }
}

void enumerateFormats(int fd, V4l2DeviceInfo& info) {
    v4l2_fmtdesc fd_desc{};
    fd_desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    for (fd_desc.index = 0; xioctl(fd, VIDIOC_ENUM_FMT, &fd_desc) == 0; ++fd_desc.index) {
        V4l2FormatInfo f;
        f.fourcc = fd_desc.pixelformat;
        f.description = cString(fd_desc.description, sizeof fd_desc.description);
        f.compressed = fd_desc.flags & V4L2_FMT_FLAG_COMPRESSED;
        v4l2_frmsizeenum fs_enum{};
        fs_enum.pixel_format = f.fourcc;
        for (fs_enum.index = 0; xioctl(fd, VIDIOC_ENUM_FRAMESIZES, &fs_enum) == 0;
             ++fs_enum.index) {
            V4l2FrameSize s;
            if (fs_enum.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
                s.width = int(fs_enum.discrete.width);
                s.height = int(fs_enum.discrete.height);
                enumerateIntervals(fd, f.fourcc, s.width, s.height, s);
                f.sizes.push_back(std::move(s));
            } else {
                s.stepwise = true;
                s.width = int(fs_enum.stepwise.min_width);
                s.height = int(fs_enum.stepwise.min_height);
                s.maxWidth = int(fs_enum.stepwise.max_width);
                s.maxHeight = int(fs_enum.stepwise.max_height);
                s.stepWidth = int(fs_enum.stepwise.step_width);
                s.stepHeight = int(fs_enum.stepwise.step_height);
                f.sizes.push_back(std::move(s));
                break;
            }
        }
        info.formats.push_back(std::move(f));
    }
}

// sysfs: /sys/class/video4linux/videoN/device is the USB interface (or platform
// device); the USB device carrying "serial" is one or two levels up.
std::string usbSerial(const std::string& node) {
    const std::string base = fs::path(node).filename().string();
    std::error_code ec;
    fs::path dev = fs::canonical("/sys/class/video4linux/" + base + "/device", ec);
    if (ec) return {};
    for (int up = 0; up < 3 && !dev.empty() && dev != dev.root_path(); ++up) {
        std::ifstream in(dev / "serial");
        std::string serial;
        if (in && std::getline(in, serial) && !serial.empty()) return serial;
        dev = dev.parent_path();
    }
    return {};
}

void findLinks(const std::string& node, std::vector<std::string>& links) {
    for (const char* dir : {"/dev/v4l/by-id", "/dev/v4l/by-path"}) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(dir, ec)) {
            std::error_code ec2;
            if (fs::canonical(e.path(), ec2) == fs::path(node)) links.push_back(e.path().string());
        }
    }
    std::sort(links.begin(), links.end());
}

int nodeNumber(const std::string& name) { return std::atoi(name.c_str() + 5); }  // "videoN"

std::vector<std::string> videoNodes() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/dev", ec)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("video", 0) == 0 && n.size() > 5 && std::isdigit(uint8_t(n[5])))
            names.push_back(n);
    }
    std::sort(names.begin(), names.end(),
              [](const std::string& a, const std::string& b) { return nodeNumber(a) < nodeNumber(b); });
    for (auto& n : names) n = "/dev/" + n;
    return names;
}

class SystemV4l2Kernel final : public V4l2Kernel {
public:
    int open(const char* path, int flags) override { return ::open(path, flags); }
    int close(int fd) override { return ::close(fd); }
    int ioctl(int fd, unsigned long request, void* arg) override { return xioctl(fd, request, arg); }
    int poll(pollfd* fds, nfds_t count, int timeoutMs) override { return ::poll(fds, count, timeoutMs); }
    void* mmap(size_t length, int prot, int fd, off_t offset) override {
        return ::mmap(nullptr, length, prot, MAP_SHARED, fd, offset);
    }
    int munmap(void* address, size_t length) override { return ::munmap(address, length); }
};

}  // namespace

V4l2Kernel& systemV4l2Kernel() {
    static SystemV4l2Kernel kernel;
    return kernel;
}

std::string fourccString(uint32_t fourcc) {
    std::string s(4, ' ');
    for (int i = 0; i < 4; ++i) {
        const char c = char((fourcc >> (8 * i)) & 0xff);
        s[size_t(i)] = (c >= 32 && c < 127) ? c : '?';
    }
    return s;
}

int queryV4l2Device(const std::string& path, V4l2DeviceInfo& info, bool withFormats) {
    const int fd = open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return -errno;
    v4l2_capability cap{};
    if (xioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) {
        const int err = errno == EINVAL ? ENOTTY : errno;
        close(fd);
        return -err;
    }
    const uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
        close(fd);
        return -ENODEV;
    }
    std::error_code ec;
    info = V4l2DeviceInfo{};
    info.path = fs::canonical(path, ec).string();
    if (ec) info.path = path;
    info.driver = cString(cap.driver, sizeof cap.driver);
    info.card = cString(cap.card, sizeof cap.card);
    info.busInfo = cString(cap.bus_info, sizeof cap.bus_info);
    info.serial = usbSerial(info.path);
    findLinks(info.path, info.links);
    if (withFormats) enumerateFormats(fd, info);
    close(fd);
    return 0;
}

std::vector<V4l2DeviceInfo> listV4l2Devices(bool withFormats) {
    std::vector<V4l2DeviceInfo> out;
    for (const auto& node : videoNodes()) {
        V4l2DeviceInfo info;
        if (queryV4l2Device(node, info, withFormats) == 0) out.push_back(std::move(info));
    }
    return out;
}

int resolveV4l2Device(std::string_view name, std::string& path) {
    if (name.empty()) return -EINVAL;
    if (name.front() == '/') {
        std::error_code ec;
        const fs::path real = fs::canonical(fs::path(name), ec);
        if (ec) return -ENODEV;  // a by-id link vanishes with the device
        path = real.string();
        return 0;
    }
    const size_t colon = name.find(':');
    if (colon == std::string_view::npos) return -EINVAL;
    const std::string_view kind = name.substr(0, colon), value = name.substr(colon + 1);
    if (value.empty() || (kind != "serial" && kind != "bus" && kind != "card")) return -EINVAL;
    for (const auto& d : listV4l2Devices(false)) {
        const std::string& field = kind == "serial" ? d.serial : kind == "bus" ? d.busInfo : d.card;
        if (field == value) {
            path = d.path;
            return 0;
        }
    }
    return -ENODEV;
}

std::string stableV4l2Name(const V4l2DeviceInfo& info) {
    for (const auto& l : info.links)
        if (l.rfind("/dev/v4l/by-id/", 0) == 0) return l;
    if (!info.serial.empty()) return "serial:" + info.serial;
    for (const auto& l : info.links)
        if (l.rfind("/dev/v4l/by-path/", 0) == 0) return l;
    return "bus:" + info.busInfo;
}

}  // namespace st
