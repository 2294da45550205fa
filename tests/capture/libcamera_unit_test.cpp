// The libcamera source where there is no camera of that name (the build host has no
// media devices; a developer machine may have a webcam, so "no camera at all" is only
// asserted when libcamera lists none).
#include <cerrno>

#include <gtest/gtest.h>

#include "capture/libcamera_source.h"

namespace st {
namespace {

TEST(LibcameraSource, AnAbsentCameraIsNoDeviceWithTheReason) {
    LibcameraConfig cfg;
    cfg.cameraId = "platform/no-such-sensor.0 Sensor Z";
    LibcameraSource src(cfg);
    EXPECT_EQ(src.start(), -ENODEV);
    EXPECT_NE(src.lastError().find("no-such-sensor"), std::string::npos) << src.lastError();
    Frame f;
    EXPECT_EQ(src.next(f, 10), -EINVAL);  // not started
    src.stop();
}

TEST(LibcameraSource, NoCameraAtAllSaysSoAndWhatToCheck) {
    if (!listLibcameraCameras().empty()) GTEST_SKIP() << "this machine has a camera";
    LibcameraSource src(LibcameraConfig{});
    EXPECT_EQ(src.start(), -ENODEV);
    EXPECT_NE(src.lastError().find("no camera"), std::string::npos) << src.lastError();
    EXPECT_NE(src.lastError().find("udev"), std::string::npos) << src.lastError();
}

}  // namespace
}  // namespace st
