// The libcamera source where there is no camera of that name (the build host has no
// media devices; a developer machine may have a webcam, so "no camera at all" is only
// asserted when libcamera lists none).
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "support/allocation_counter.h"
#include "capture/libcamera_source.h"
#include "core/clock.h"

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

// The source's own side of the helper protocol, with a stand-in helper below it
// (libcamera_fake_helper.cpp: memfd buffers, a camera that is there while a file is).
class LibcameraSourceOnAFakeHelper : public ::testing::Test {
protected:
    void SetUp() override {
        cameraFile_ = ::testing::TempDir() + "fake-camera-" + std::to_string(getpid());
        plug();
        setenv("ST_FAKE_CAMERA", cameraFile_.c_str(), 1);
        cfg_.cameraId = "fake/camera 0";
        cfg_.format = PixelFormat::kGrey;
        cfg_.helper = ST_LIBCAMERA_FAKE_HELPER;
        cfg_.reconnectMinMs = 10;
        cfg_.reconnectMaxMs = 40;
    }
    void TearDown() override { unlink(cameraFile_.c_str()); }
    void plug() { std::ofstream(cameraFile_) << "here"; }
    void unplug() { unlink(cameraFile_.c_str()); }

    std::string cameraFile_;
    LibcameraConfig cfg_;
};

TEST_F(LibcameraSourceOnAFakeHelper, FramesAreThePassedBuffersRecycledWithoutAllocation) {
    LibcameraSource src(cfg_);
    ASSERT_EQ(src.start(), 0) << src.lastError();
    EXPECT_EQ(src.format(), PixelFormat::kGrey);
    EXPECT_EQ(src.width(), 64);
    EXPECT_EQ(src.name(), "fake/camera 0");
    Frame f;
    ASSERT_EQ(src.next(f, 5000), 0) << src.lastError();
    uint64_t previous = f.sequence;
    src.release(f);
    const uint64_t allocations = st::test::threadAllocations;
    for (int i = 0; i < 1000; ++i) {
        ASSERT_EQ(src.next(f, 5000), 0) << src.lastError();
        // the helper filled buffer i with i + 1: the view is of that buffer, mapped here
        const int index = f.bufferId & (LibcameraSource::kMaxBuffers - 1);
        ASSERT_EQ(f.image.row(47)[63], index + 1);
        ASSERT_EQ(f.sequence, previous + 1);
        previous = f.sequence;
        src.release(f);
    }
    EXPECT_EQ(st::test::threadAllocations, allocations) << "heap allocations while streaming";
    EXPECT_EQ(src.counters().delivered, 1001u);
    EXPECT_EQ(src.counters().errors, 0u);
    src.stop();
    EXPECT_EQ(src.helperPid(), -1);
}

TEST_F(LibcameraSourceOnAFakeHelper, TheHelperAbortingIsReportedAndItIsRespawnedWhenTheCameraIsBack) {
    LibcameraSource src(cfg_);
    ASSERT_EQ(src.start(), 0) << src.lastError();
    const pid_t first = src.helperPid();
    Frame held;
    ASSERT_EQ(src.next(held, 5000), 0);
    const uint64_t lastSequence = held.sequence;
    const int heldValue = held.image.row(0)[0];

    unplug();  // the fake helper aborts, as libcamera 0.0.3 does
    Frame f;
    int r = 0;
    for (int i = 0; i < 100 && r != -ENODEV; ++i) {
        r = src.next(f, 100);
        if (r == 0) src.release(f);
    }
    ASSERT_EQ(r, -ENODEV);
    EXPECT_FALSE(src.connected());
    EXPECT_EQ(src.counters().errors, 1u);
    EXPECT_NE(src.lastError().find("SIGABRT"), std::string::npos) << src.lastError();
    EXPECT_EQ(held.image.row(0)[0], heldValue);  // a held frame outlives its helper
    src.release(held);
    // away: each call says so within its timeout, while helpers are tried with backoff
    // and refuse (a helper still starting when a call's time is up is waited for by the
    // next call)
    const int64_t refusedBy = monotonicNs() + 20'000'000'000;
    int calls = 0;
    while (src.lastError().find("fake: no camera") == std::string::npos && monotonicNs() < refusedBy) {
        const int64_t t = monotonicNs();
        EXPECT_EQ(src.next(f, 50), -ENODEV);
        EXPECT_LT(monotonicNs() - t, 3'000'000'000);  // 50 ms asked, + reaping a refusing helper
        ++calls;
    }
    EXPECT_NE(src.lastError().find("fake: no camera"), std::string::npos) << src.lastError();
    EXPECT_GE(calls, 1);

    plug();
    r = -ENODEV;
    for (int i = 0; i < 100 && r != 0; ++i) r = src.next(f, 100);
    ASSERT_EQ(r, 0) << src.lastError();
    EXPECT_TRUE(src.connected());
    EXPECT_NE(src.helperPid(), first);
    EXPECT_EQ(src.counters().reconnects, 1u);
    EXPECT_GT(f.sequence, lastSequence);  // numbering continues
    src.release(f);
    for (int i = 0; i < 10; ++i) {
        ASSERT_EQ(src.next(f, 5000), 0);
        src.release(f);
    }
}

}  // namespace
}  // namespace st
