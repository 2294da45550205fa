// The V4L2 source against a real V4L2 driver: vivid in the x86-64 guest (st-vm), one
// webcam-type capture input. vivid draws a known test pattern (100 % colour bars), so
// the content of each frame is checked, not only its shape.
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture/v4l2_controls.h"
#include "capture/v4l2_device.h"
#include "capture/v4l2_source.h"
#include "core/clock.h"
#include "support/allocation_counter.h"


namespace st {
namespace {

constexpr const char* kVivid = "bus:platform:vivid-000";
constexpr uint32_t kVividTestPattern = 0x00f0f000;  // vivid's private controls
constexpr uint32_t kVividOsdTextMode = 0x00f0f001;
constexpr int kPattern100Colorbar = 1;
constexpr int kOsdNone = 2;

struct Rgb {
    int r, g, b;
};
// 100 % colour bars, left to right
constexpr std::array<Rgb, 8> kBars{{{255, 255, 255}, {255, 255, 0}, {0, 255, 255}, {0, 255, 0},
                                    {255, 0, 255}, {255, 0, 0}, {0, 0, 255}, {0, 0, 0}}};

void setVividControl(const std::string& path, uint32_t id, int value) {
    const int fd = open(path.c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    v4l2_control c{id, value};
    ASSERT_EQ(ioctl(fd, VIDIOC_S_CTRL, &c), 0) << strerror(errno);
    close(fd);
}

std::string vividPath() {
    std::string path;
    EXPECT_EQ(resolveV4l2Device(kVivid, path), 0) << "vivid not loaded?";
    return path;
}

void showColourBars() {
    const std::string path = vividPath();
    setVividControl(path, kVividTestPattern, kPattern100Colorbar);
    setVividControl(path, kVividOsdTextMode, kOsdNone);
    setVividControl(path, V4L2_CID_BRIGHTNESS, 128);  // earlier tests change it
}

// BT.601 limited range, as vivid encodes sRGB to YCbCr by default
Rgb yuvToRgb(int y, int u, int v) {
    const double c = (y - 16) * 255.0 / 219, d = (u - 128) * 255.0 / 224, e = (v - 128) * 255.0 / 224;
    auto clip = [](double x) { return std::clamp(int(x + 0.5), 0, 255); };
    return {clip(c + 1.402 * e), clip(c - 0.344136 * d - 0.714136 * e), clip(c + 1.772 * d)};
}

Rgb pixelAt(const ImageView& im, int x, int y) {
    switch (im.format) {
        case PixelFormat::kRgb24: {
            const uint8_t* p = im.row(y) + 3 * x;
            return {p[0], p[1], p[2]};
        }
        case PixelFormat::kYuyv: {
            const uint8_t* p = im.row(y) + 4 * (x / 2);
            return yuvToRgb(p[(x & 1) * 2], p[1], p[3]);
        }
        case PixelFormat::kNv12: {
            const uint8_t* uv = im.row1(y / 2) + 2 * (x / 2);
            return yuvToRgb(im.row(y)[x], uv[0], uv[1]);
        }
        default: {  // grey: luminance only
            const int l = im.row(y)[x];
            return {l, l, l};
        }
    }
}

// Every bar, sampled at its centre on three rows, within `tol` of its colour (grey
// frames: of its luminance).
void expectColourBars(const ImageView& im, int tol) {
    for (int bar = 0; bar < 8; ++bar) {
        const int x = (2 * bar + 1) * im.width / 16;
        for (int y : {im.height / 4, im.height / 2, 3 * im.height / 4}) {
            const Rgb got = pixelAt(im, x, y);
            Rgb want = kBars[size_t(bar)];
            if (im.format == PixelFormat::kGrey) {  // vivid: Rec. 709 luma, full range
                const int l = (2126 * want.r + 7152 * want.g + 722 * want.b + 5000) / 10000;
                want = {l, l, l};
            }
            ASSERT_NEAR(got.r, want.r, tol) << "bar " << bar << " x " << x << " y " << y;
            ASSERT_NEAR(got.g, want.g, tol) << "bar " << bar << " x " << x << " y " << y;
            ASSERT_NEAR(got.b, want.b, tol) << "bar " << bar << " x " << x << " y " << y;
        }
    }
}

V4l2Config config(V4l2Format f, int w = 320, int h = 180, double fps = 60) {
    V4l2Config c;
    c.device = kVivid;
    c.format = f;
    c.width = w;
    c.height = h;
    c.fps = fps;
    return c;
}

TEST(V4l2Vivid, EnumeratesTheCaptureNodeAndItsFormats) {
    const auto devices = listV4l2Devices();
    const auto it = std::find_if(devices.begin(), devices.end(),
                                 [](const V4l2DeviceInfo& d) { return d.driver == "vivid"; });
    ASSERT_NE(it, devices.end());
    EXPECT_EQ(it->busInfo, "platform:vivid-000");
    EXPECT_EQ(stableV4l2Name(*it), kVivid);  // no udev links or serial in the guest
    std::set<uint32_t> fourccs;
    for (const auto& f : it->formats) fourccs.insert(f.fourcc);
    for (auto f : {V4l2Format::kYuyv, V4l2Format::kNv12, V4l2Format::kGrey, V4l2Format::kRgb24})
        EXPECT_TRUE(fourccs.count(v4l2FormatFourcc(f))) << fourccString(v4l2FormatFourcc(f));
    const auto& yuyv = *std::find_if(it->formats.begin(), it->formats.end(),
                                     [](const V4l2FormatInfo& f) { return f.fourcc == V4L2_PIX_FMT_YUYV; });
    const auto small = std::find_if(yuyv.sizes.begin(), yuyv.sizes.end(),
                                    [](const V4l2FrameSize& s) { return s.width == 320 && s.height == 180; });
    ASSERT_NE(small, yuyv.sizes.end());
    EXPECT_TRUE(std::any_of(small->intervals.begin(), small->intervals.end(),
                            [](const V4l2FrameInterval& i) { return std::abs(i.fps() - 60) < 0.01; }));
}

TEST(V4l2Vivid, NegotiatesEachFormatAndDeliversTheColourBars) {
    showColourBars();
    struct Case {
        V4l2Format format;
        PixelFormat pixels;
        int tolerance;  // chroma subsampling and YUV rounding blur bar colours a little
    };
    for (const Case c : {Case{V4l2Format::kYuyv, PixelFormat::kYuyv, 12},
                         Case{V4l2Format::kNv12, PixelFormat::kNv12, 12},
                         Case{V4l2Format::kGrey, PixelFormat::kGrey, 3},
                         Case{V4l2Format::kRgb24, PixelFormat::kRgb24, 3}}) {
        SCOPED_TRACE(fourccString(v4l2FormatFourcc(c.format)));
        V4l2Source src(config(c.format, 640, 360, 30));
        ASSERT_EQ(src.start(), 0) << src.lastError();
        EXPECT_EQ(src.negotiated().width, 640);
        EXPECT_EQ(src.negotiated().height, 360);
        EXPECT_NEAR(src.negotiated().fps, 30, 0.01);
        EXPECT_GE(src.negotiated().stride, 640 * bytesPerPixel(c.pixels));
        for (int i = 0; i < 5; ++i) {
            Frame f;
            ASSERT_EQ(src.next(f, 5000), 0);
            EXPECT_EQ(f.image.format, c.pixels);
            EXPECT_EQ(f.image.width, 640);
            EXPECT_EQ(f.image.height, 360);
            expectColourBars(f.image, c.tolerance);
            src.release(f);
        }
        src.stop();
    }
}

TEST(V4l2Vivid, RefusesWhatTheDriverCannotDo) {
    V4l2Config absent;
    absent.device = "bus:platform:no-such-camera";
    V4l2Source noDevice(absent);
    EXPECT_EQ(noDevice.start(), -ENODEV);
    EXPECT_NE(noDevice.lastError().find("no-such-camera"), std::string::npos);

    V4l2Source oddSize(config(V4l2Format::kYuyv, 333, 111, 0));  // webcam input: fixed sizes
    EXPECT_EQ(oddSize.start(), -EINVAL);
    EXPECT_NE(oddSize.lastError().find("333x111"), std::string::npos) << oddSize.lastError();

    V4l2Source tooFast(config(V4l2Format::kYuyv, 1920, 1080, 60));  // 1080p: at most 5 fps
    EXPECT_EQ(tooFast.start(), -EINVAL);
    EXPECT_NE(tooFast.lastError().find("fps"), std::string::npos) << tooFast.lastError();

    V4l2Config withExposure = config(V4l2Format::kYuyv);
    withExposure.controls.exposure100us = 100;  // vivid has no exposure control
    V4l2Source noExposure(withExposure);
    EXPECT_EQ(noExposure.start(), -ENOTSUP);
    EXPECT_NE(noExposure.lastError().find("exposure"), std::string::npos) << noExposure.lastError();
}

TEST(V4l2Vivid, StreamsMoreThanAHundredFramesInOrderWithoutCopies) {
    showColourBars();
    V4l2Source src(config(V4l2Format::kYuyv));
    ASSERT_EQ(src.start(), 0) << src.lastError();
    const int64_t t0 = monotonicNs();
    std::vector<int64_t> stamps;
    std::vector<uint64_t> sequences;
    std::set<const uint8_t*> buffers;
    constexpr int kFrames = 120;
    constexpr int64_t kPeriodNs = 1'000'000'000 / 60;
    for (int i = 0; i < kFrames; ++i) {
        Frame f;
        ASSERT_EQ(src.next(f, 5000), 0) << "frame " << i;
        stamps.push_back(f.timestampNs);
        sequences.push_back(f.sequence);
        buffers.insert(f.image.data);
        // vivid stamps a frame with its end (9/10 of a period after it starts filling it),
        // ahead of delivery; real drivers stamp on arrival
        EXPECT_GE(f.handoverNs, f.timestampNs - kPeriodNs);
        if (i % 10 == 0) expectColourBars(f.image, 12);
        src.release(f);
    }
    const int64_t t1 = monotonicNs();
    uint64_t gaps = 0;
    for (size_t i = 1; i < stamps.size(); ++i) {
        ASSERT_GT(stamps[i], stamps[i - 1]) << "timestamps not monotonic at " << i;
        // vivid's thread, running late on a loaded host, has stamped two buffers with
        // one sequence number (seen once); order must hold, repeats are the driver's
        ASSERT_GE(sequences[i], sequences[i - 1]) << "sequence going back at " << i;
        if (sequences[i] > sequences[i - 1]) gaps += sequences[i] - sequences[i - 1] - 1;
    }
    EXPECT_GE(stamps.front(), t0 - 100'000'000);  // CLOCK_MONOTONIC, not wall time
    EXPECT_LE(stamps.back(), t1 + kPeriodNs);
    // the frames' own clock agrees with the negotiated rate (60 fps, vivid's timer)
    const double interval = double(stamps.back() - stamps.front()) /
                            double(std::max<uint64_t>(1, sequences.back() - sequences.front()));
    EXPECT_NEAR(interval, kPeriodNs, kPeriodNs * 0.1);
    const auto c = src.counters();
    EXPECT_EQ(c.delivered, uint64_t(kFrames));
    EXPECT_EQ(c.dropped, gaps);
    EXPECT_EQ(c.errors, 0u);
    // zero copy: every frame was one of the driver's mmap buffers
    EXPECT_LE(int(buffers.size()), src.negotiated().buffers);
    EXPECT_GE(buffers.size(), 2u);
}

int64_t threadCpuNs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int64_t threadUserNs() {
    rusage u{};
    getrusage(RUSAGE_THREAD, &u);
    return int64_t(u.ru_utime.tv_sec) * 1'000'000'000 + u.ru_utime.tv_usec * 1000;
}

int64_t threadSystemNs() {
    rusage u{};
    getrusage(RUSAGE_THREAD, &u);
    return int64_t(u.ru_stime.tv_sec) * 1'000'000'000 + u.ru_stime.tv_usec * 1000;
}

// The capture path's cost per frame, on the thread that calls next()/release():
// CPU time including the ioctls' kernel side. Under TCG (instruction translation, kernel
// code included) this is many times the native cost, so it is printed for
// docs/PERFORMANCE.md and only guarded against gross regressions here; the issue's
// 50 us native floor needs a native V4L2 device to be measured (see PERFORMANCE.md).
TEST(V4l2Vivid, StreamingAllocatesNothingAndCostsLittleUserCpuPerFrame) {
    V4l2Source src(config(V4l2Format::kYuyv));
    ASSERT_EQ(src.start(), 0) << src.lastError();
    Frame f;
    for (int i = 0; i < 5; ++i) {  // past start-up
        ASSERT_EQ(src.next(f, 5000), 0);
        src.release(f);
    }
    // 3 s: rusage's user/system split is sampled at the tick, more frames steady it
    constexpr int kFrames = 180;
    const uint64_t allocations = st::test::threadAllocations;
    const int64_t user0 = threadUserNs(), sys0 = threadSystemNs(), cpu0 = threadCpuNs();
    for (int i = 0; i < kFrames; ++i) {
        ASSERT_EQ(src.next(f, 5000), 0);
        src.release(f);
    }
    const int64_t userPerFrame = (threadUserNs() - user0) / kFrames;
    const int64_t sysPerFrame = (threadSystemNs() - sys0) / kFrames;
    const int64_t cpuPerFrame = (threadCpuNs() - cpu0) / kFrames;
    EXPECT_EQ(st::test::threadAllocations, allocations) << "heap allocations while streaming";
    std::printf("v4l2 capture, YUYV 320x180, per frame under TCG over %d frames: thread CPU %.1f us "
                "(user %.1f us [ru_utime], system incl. the driver's ioctls %.1f us)\n",
                kFrames, cpuPerFrame / 1e3, userPerFrame / 1e3, sysPerFrame / 1e3);
    EXPECT_LT(cpuPerFrame, 5'000'000) << "5 ms of CPU per frame even under TCG: a regression";
}

TEST(V4l2Vivid, ControlsChangeThePictureAndTheLockFreezesAutoGain) {
    showColourBars();
    V4l2Config cfg = config(V4l2Format::kGrey);
    cfg.controls.brightness = 128;
    V4l2Source src(cfg);
    ASSERT_EQ(src.start(), 0) << src.lastError();
    // luminance of the bars green..blue, which brightness 200 does not saturate
    // (vivid's GREY wraps around above white instead of clipping)
    auto middleBars = [&] {
        Frame f;
        EXPECT_EQ(src.next(f, 5000), 0);
        std::array<int, 4> l{};
        for (int bar = 3; bar < 7; ++bar) l[size_t(bar - 3)] = f.image.row(f.image.height / 2)[(2 * bar + 1) * f.image.width / 16];
        src.release(f);
        return l;
    };
    for (int i = 0; i < 3; ++i) middleBars();
    const auto before = middleBars();
    ASSERT_EQ(setControl(src.fd(), CameraControl::kBrightness, 200), 0);
    std::array<int, 4> after{};
    for (int i = 0; i < 6; ++i) after = middleBars();  // past the frames queued before
    for (size_t i = 0; i < 4; ++i)
        EXPECT_NEAR(after[i] - before[i], 72, 4) << "bar " << i + 3 << ": brightness +72";
    EXPECT_EQ(setControl(src.fd(), CameraControl::kBrightness, 999), -ERANGE);
    EXPECT_EQ(setControl(src.fd(), CameraControl::kWhiteBalance, 5000), -ENOTSUP);

    // vivid's only automatic algorithm is gain: the lock keeps its current value
    int32_t autoGain = 0, gainBefore = 0, gainAfter = 0;
    ASSERT_EQ(getControl(src.fd(), CameraControl::kAutoGain, autoGain), 0);
    ASSERT_EQ(autoGain, 1);
    ASSERT_EQ(getControl(src.fd(), CameraControl::kGain, gainBefore), 0);
    ASSERT_EQ(lockExposureAndWhiteBalance(src.fd()), 0);
    ASSERT_EQ(getControl(src.fd(), CameraControl::kAutoGain, autoGain), 0);
    EXPECT_EQ(autoGain, 0);
    ASSERT_EQ(getControl(src.fd(), CameraControl::kGain, gainAfter), 0);
    EXPECT_EQ(gainAfter, gainBefore);
}

void writeSysfs(const std::string& file, const std::string& value) {
    std::ofstream out(file);
    out << value;
    out.close();
    ASSERT_TRUE(out.good()) << "writing " << value << " to " << file;
}

TEST(V4l2Vivid, SurvivesTheDeviceVanishingMidStreamAndReconnects) {
    showColourBars();
    V4l2Config cfg = config(V4l2Format::kRgb24);
    cfg.reconnectMinMs = 20;
    cfg.reconnectMaxMs = 200;
    V4l2Source src(cfg);
    ASSERT_EQ(src.start(), 0) << src.lastError();
    Frame held;
    for (int i = 0; i < 10; ++i) {
        Frame f;
        ASSERT_EQ(src.next(f, 5000), 0);
        if (i < 9) src.release(f);
        else held = f;  // still being read by the consumer when the device goes
    }
    const uint64_t lastSequence = held.sequence;

    writeSysfs("/sys/bus/platform/drivers/vivid/unbind", "vivid.0");
    int r = 0;
    for (int i = 0; i < 20 && r != -ENODEV; ++i) {
        Frame f;
        r = src.next(f, 200);
        if (r == 0) src.release(f);  // frames that were done before the unbind
    }
    ASSERT_EQ(r, -ENODEV);
    EXPECT_FALSE(src.connected());
    // the held frame's memory stays readable until it is released
    expectColourBars(held.image, 3);
    src.release(held);
    // while the device is away, next() keeps saying so, within its timeout
    for (int i = 0; i < 3; ++i) {
        Frame f;
        const int64_t t = monotonicNs();
        EXPECT_EQ(src.next(f, 100), -ENODEV);
        EXPECT_LT(monotonicNs() - t, 3'000'000'000);  // 100 ms asked; TCG on a busy host is slow
    }

    writeSysfs("/sys/bus/platform/drivers/vivid/bind", "vivid.0");
    showColourBars();  // a fresh device has its default controls back
    Frame f;
    r = -ENODEV;
    const int64_t deadline = monotonicNs() + 10'000'000'000;
    while (r != 0 && monotonicNs() < deadline) r = src.next(f, 500);
    ASSERT_EQ(r, 0) << src.lastError();
    EXPECT_TRUE(src.connected());
    EXPECT_EQ(src.counters().reconnects, 1u);
    EXPECT_GT(f.sequence, lastSequence);  // numbering continues across the gap
    src.release(f);
    // and it streams on normally, with the same format
    for (int i = 0; i < 10; ++i) {
        ASSERT_EQ(src.next(f, 5000), 0);
        EXPECT_EQ(f.image.format, PixelFormat::kRgb24);
        if (i == 9) expectColourBars(f.image, 3);
        src.release(f);
    }
}

}  // namespace
}  // namespace st
