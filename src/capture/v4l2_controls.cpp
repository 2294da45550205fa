#include "capture/v4l2_controls.h"

#include <linux/videodev2.h>

#include <cerrno>
#include <tuple>

namespace st {
namespace {

bool present(int fd, CameraControl c, V4l2Kernel& k) {
    ControlRange r;
    return queryControl(fd, c, r, k) == 0;
}

// Reads the manual value, switches the automatic mode off, writes the value back, so
// the picture does not jump when the lock engages.
int freeze(int fd, CameraControl autoCtl, int32_t manualOff, CameraControl valueCtl, V4l2Kernel& k) {
    if (!present(fd, autoCtl, k)) return -ENOTSUP;
    int32_t value = 0;
    const bool haveValue = present(fd, valueCtl, k) && getControl(fd, valueCtl, value, k) == 0;
    if (const int r = setControl(fd, autoCtl, manualOff, k); r < 0) return r;
    if (haveValue)
        if (const int r = setControl(fd, valueCtl, value, k); r < 0) return r;
    return 0;
}

}  // namespace

std::string_view controlName(CameraControl c) {
    switch (c) {
        case CameraControl::kAutoExposure: return "auto_exposure";
        case CameraControl::kExposure: return "exposure";
        case CameraControl::kAutoWhiteBalance: return "auto_white_balance";
        case CameraControl::kWhiteBalance: return "white_balance";
        case CameraControl::kAutoGain: return "auto_gain";
        case CameraControl::kGain: return "gain";
        case CameraControl::kBrightness: return "brightness";
    }
    return "?";
}

uint32_t v4l2ControlId(CameraControl c) {
    switch (c) {
        case CameraControl::kAutoExposure: return V4L2_CID_EXPOSURE_AUTO;
        case CameraControl::kExposure: return V4L2_CID_EXPOSURE_ABSOLUTE;
        case CameraControl::kAutoWhiteBalance: return V4L2_CID_AUTO_WHITE_BALANCE;
        case CameraControl::kWhiteBalance: return V4L2_CID_WHITE_BALANCE_TEMPERATURE;
        case CameraControl::kAutoGain: return V4L2_CID_AUTOGAIN;
        case CameraControl::kGain: return V4L2_CID_GAIN;
        case CameraControl::kBrightness: return V4L2_CID_BRIGHTNESS;
    }
    return 0;
}

int queryControl(int fd, CameraControl c, ControlRange& range, V4l2Kernel& k) {
    v4l2_queryctrl q{};
    q.id = v4l2ControlId(c);
    if (k.ioctl(fd, VIDIOC_QUERYCTRL, &q) < 0) return errno == EINVAL ? -ENOTSUP : -errno;
    if (q.flags & (V4L2_CTRL_FLAG_DISABLED | V4L2_CTRL_FLAG_READ_ONLY)) return -ENOTSUP;
    range = ControlRange{q.minimum, q.maximum, q.step ? q.step : 1, q.default_value};
    return 0;
}

int getControl(int fd, CameraControl c, int32_t& value, V4l2Kernel& k) {
    v4l2_control ctl{};
    ctl.id = v4l2ControlId(c);
    if (k.ioctl(fd, VIDIOC_G_CTRL, &ctl) < 0) return errno == EINVAL ? -ENOTSUP : -errno;
    value = c == CameraControl::kAutoExposure ? (ctl.value != V4L2_EXPOSURE_MANUAL) : ctl.value;
    return 0;
}

int setControl(int fd, CameraControl c, int32_t value, V4l2Kernel& k) {
    ControlRange range;
    if (const int r = queryControl(fd, c, range, k); r < 0) return r;
    v4l2_control ctl{};
    ctl.id = v4l2ControlId(c);
    if (c == CameraControl::kAutoExposure) {
        // a menu: most UVC cameras offer only manual and aperture priority
        ctl.value = value ? V4L2_EXPOSURE_AUTO : V4L2_EXPOSURE_MANUAL;
        if (k.ioctl(fd, VIDIOC_S_CTRL, &ctl) == 0) return 0;
        if (!value || errno != EINVAL) return -errno;
        ctl.value = V4L2_EXPOSURE_APERTURE_PRIORITY;
    } else {
        if (value < range.minimum || value > range.maximum) return -ERANGE;
        ctl.value = value;
    }
    return k.ioctl(fd, VIDIOC_S_CTRL, &ctl) < 0 ? -errno : 0;
}

int applyControls(int fd, const CaptureControls& controls, std::string& error, V4l2Kernel& kernel) {
    const CaptureControls& k = controls;
    auto apply = [&](CameraControl c, int32_t v) {
        const int r = setControl(fd, c, v, kernel);
        if (r < 0) {
            error = "control " + std::string(controlName(c)) + "=" + std::to_string(v) + ": " +
                    (r == -ENOTSUP ? "not supported by this device"
                     : r == -ERANGE ? "out of the device's range"
                                    : "rejected by the driver (errno " + std::to_string(-r) + ")");
        }
        return r;
    };
    // the automatic modes first: a manual value is refused while its auto mode is on
    if (k.autoExposure || k.exposure100us)
        if (int r = apply(CameraControl::kAutoExposure, k.exposure100us ? 0 : *k.autoExposure); r < 0)
            return r;
    if (k.exposure100us)
        if (int r = apply(CameraControl::kExposure, *k.exposure100us); r < 0) return r;
    if (k.autoWhiteBalance || k.whiteBalanceKelvin)
        if (int r = apply(CameraControl::kAutoWhiteBalance,
                          k.whiteBalanceKelvin ? 0 : *k.autoWhiteBalance);
            r < 0)
            return r;
    if (k.whiteBalanceKelvin)
        if (int r = apply(CameraControl::kWhiteBalance, *k.whiteBalanceKelvin); r < 0) return r;
    if (k.autoGain || k.gain)
        if (int r = apply(CameraControl::kAutoGain, k.gain ? 0 : *k.autoGain); r < 0) {
            // a device with a gain but no auto gain still takes a manual gain
            if (!(r == -ENOTSUP && k.gain)) return r;
            error.clear();
        }
    if (k.gain)
        if (int r = apply(CameraControl::kGain, *k.gain); r < 0) return r;
    if (k.brightness)
        if (int r = apply(CameraControl::kBrightness, *k.brightness); r < 0) return r;
    return 0;
}

int lockExposureAndWhiteBalance(int fd, V4l2Kernel& k) {
    v4l2_queryctrl q{};
    q.id = V4L2_CID_3A_LOCK;
    if (k.ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED)) {
        v4l2_control ctl{V4L2_CID_3A_LOCK, V4L2_LOCK_EXPOSURE | V4L2_LOCK_WHITE_BALANCE};
        if (k.ioctl(fd, VIDIOC_S_CTRL, &ctl) == 0) return 0;
    }
    int locked = 0, failure = -ENOTSUP;
    for (const auto& [autoCtl, off, valueCtl] :
         {std::tuple{CameraControl::kAutoExposure, 0, CameraControl::kExposure},
          std::tuple{CameraControl::kAutoWhiteBalance, 0, CameraControl::kWhiteBalance},
          std::tuple{CameraControl::kAutoGain, 0, CameraControl::kGain}}) {
        const int r = freeze(fd, autoCtl, off, valueCtl, k);
        if (r == 0) ++locked;
        else if (r != -ENOTSUP) failure = r;
    }
    return locked ? 0 : failure;
}

}  // namespace st
