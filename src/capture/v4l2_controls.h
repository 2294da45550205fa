#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "capture/v4l2_device.h"

namespace st {

// The camera controls colour tracking needs: colours only stay put in the classifier's
// tables when exposure, gain and white balance stop wandering.
enum class CameraControl {
    kAutoExposure,       // V4L2_CID_EXPOSURE_AUTO: 1 = automatic, 0 = manual
    kExposure,           // V4L2_CID_EXPOSURE_ABSOLUTE, units of 100 us
    kAutoWhiteBalance,   // V4L2_CID_AUTO_WHITE_BALANCE
    kWhiteBalance,       // V4L2_CID_WHITE_BALANCE_TEMPERATURE, kelvin
    kAutoGain,           // V4L2_CID_AUTOGAIN
    kGain,               // V4L2_CID_GAIN
    kBrightness,         // V4L2_CID_BRIGHTNESS
};

std::string_view controlName(CameraControl c);
uint32_t v4l2ControlId(CameraControl c);

struct ControlRange {
    int32_t minimum = 0, maximum = 0, step = 1, defaultValue = 0;
};

// What start() applies, in this order, after every (re)open. Unset fields are left as
// the device has them.
struct CaptureControls {
    std::optional<bool> autoExposure;
    std::optional<int32_t> exposure100us;  // implies manual exposure
    std::optional<bool> autoWhiteBalance;
    std::optional<int32_t> whiteBalanceKelvin;  // implies manual white balance
    std::optional<bool> autoGain;
    std::optional<int32_t> gain;  // implies manual gain
    std::optional<int32_t> brightness;
    // Let the automatic algorithms settle for this long after streaming starts, then
    // freeze them at their current values (lockExposureAndWhiteBalance). 0 = no lock.
    int lockAfterMs = 0;
};

// All on an open V4L2 node (through `kernel`, see V4l2Kernel). 0 or: -ENOTSUP the device has no such control (or it is
// disabled/read-only), -ERANGE value outside [minimum, maximum], other -errno from the
// driver (-EBUSY while streaming, -ENODEV unplugged).
[[nodiscard]] int queryControl(int fd, CameraControl c, ControlRange& range,
                               V4l2Kernel& kernel = systemV4l2Kernel());
[[nodiscard]] int getControl(int fd, CameraControl c, int32_t& value,
                             V4l2Kernel& kernel = systemV4l2Kernel());
[[nodiscard]] int setControl(int fd, CameraControl c, int32_t value,
                             V4l2Kernel& kernel = systemV4l2Kernel());

// Applies `controls`; on failure `error` names the control and the reason.
[[nodiscard]] int applyControls(int fd, const CaptureControls& controls, std::string& error,
                                V4l2Kernel& kernel = systemV4l2Kernel());

// Freezes auto exposure, auto white balance and auto gain at the values they have now:
// through V4L2_CID_3A_LOCK where the driver has it, else by reading the current manual
// value, switching the automatic mode off and writing the value back. 0 if at least one
// of them was locked, -ENOTSUP if the device has none of them.
[[nodiscard]] int lockExposureAndWhiteBalance(int fd, V4l2Kernel& kernel = systemV4l2Kernel());

}  // namespace st
