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

TEST(LibcameraSource, AMissingHelperIsNamed) {
    LibcameraConfig cfg;
    cfg.helper = "/no/such/st-libcamera-helper";
    LibcameraSource src(cfg);
    EXPECT_EQ(src.start(), -ENOENT);
    EXPECT_NE(src.lastError().find("/no/such/st-libcamera-helper"), std::string::npos) << src.lastError();
}

// The helper ending before it configured the camera (here: a program that just exits)
// is an error that says how it ended, not a hang or a crash of this process.
TEST(LibcameraSource, AHelperThatEndsEarlyIsAnErrorSayingHow) {
    LibcameraConfig cfg;
    cfg.helper = "/bin/false";
    LibcameraSource src(cfg);
    EXPECT_EQ(src.start(), -EIO);
    EXPECT_NE(src.lastError().find("exited with status 1"), std::string::npos) << src.lastError();
    EXPECT_EQ(src.helperPid(), -1);
}

}  // namespace
}  // namespace st
