// The libcamera source against a real libcamera camera: vimc (virtual sensor ->
// debayer -> scaler -> capture, a media-controller pipeline libcamera drives like a
// MIPI CSI board's) in the x86-64 guest, with udev running (tests/vm/with-udev).
#include <sys/types.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "capture/libcamera_source.h"
#include "core/clock.h"
#include "support/allocation_counter.h"


namespace st {
namespace {

constexpr const char* kVimcSensorB = "platform/vimc.0 Sensor B";
// vimc sizes: widths multiples of 6 (libcamera vimc pipeline); small, because the
// guest's one TCG vCPU draws, debayers and scales every frame in the kernel
constexpr int kWidth = 192, kHeight = 120;

struct Rgb {
    int r, g, b;
};

Rgb pixelAt(const ImageView& im, int x, int y) {
    const uint8_t* p = im.row(y) + 3 * x;
    return im.format == PixelFormat::kRgb24 ? Rgb{p[0], p[1], p[2]} : Rgb{p[2], p[1], p[0]};
}

TEST(LibcameraVimc, ListsTheVimcCamera) {
    const auto cams = listLibcameraCameras();
    const auto it = std::find_if(cams.begin(), cams.end(),
                                 [](const LibcameraCameraInfo& c) { return c.id == kVimcSensorB; });
    ASSERT_NE(it, cams.end()) << "cameras: " << cams.size();
    EXPECT_FALSE(it->formats.empty());
}

TEST(LibcameraVimc, RefusesNv12WhichVimcCannotGiveAndNamesTheProposal) {
    LibcameraConfig cfg;
    cfg.cameraId = kVimcSensorB;
    cfg.format = PixelFormat::kNv12;
    cfg.width = 640;
    cfg.height = 480;
    LibcameraSource src(cfg);
    EXPECT_EQ(src.start(), -EINVAL);
    EXPECT_NE(src.lastError().find("proposes"), std::string::npos) << src.lastError();
}

TEST(LibcameraVimc, UnknownCameraListsTheOnesThere) {
    LibcameraConfig cfg;
    cfg.cameraId = "platform/vimc.0 Sensor Z";
    LibcameraSource src(cfg);
    EXPECT_EQ(src.start(), -ENODEV);
    EXPECT_NE(src.lastError().find(kVimcSensorB), std::string::npos) << src.lastError();
}

// A hundred frames from a started source: in order, the picture checked, the
// pipeline's buffers recycled.
void expectAHundredFramesRecyclingTheBuffers(LibcameraSource& src) {
    ASSERT_TRUE(src.format() == PixelFormat::kRgb24 || src.format() == PixelFormat::kBgr24);
    EXPECT_EQ(src.width(), kWidth);
    EXPECT_EQ(src.height(), kHeight);
    EXPECT_GE(src.stride(), kWidth * 3);
    std::vector<int64_t> stamps;
    std::vector<uint64_t> sequences;
    std::set<const uint8_t*> buffers;
    std::vector<uint8_t> firstRow;
    const int64_t t0 = monotonicNs();
    constexpr int kFrames = 100;
    for (int i = 0; i < kFrames; ++i) {
        Frame f;
        ASSERT_EQ(src.next(f, 10000), 0) << "frame " << i << ": " << src.lastError();
        ASSERT_EQ(f.image.width, kWidth);
        stamps.push_back(f.timestampNs);
        sequences.push_back(f.sequence);
        buffers.insert(f.image.data);
        // vimc's sensor draws colour bars that reach the capture node through its
        // debayer and scaler: a still picture (the same in every frame), white on the
        // left, several distinct colours along a row
        const uint8_t* mid = f.image.row(f.image.height / 2);
        if (i == 10) firstRow.assign(mid, mid + 3 * f.image.width);
        if (i == kFrames - 1) {
            EXPECT_TRUE(std::equal(firstRow.begin(), firstRow.end(), mid)) << "the picture changed";
            const Rgb left = pixelAt(f.image, 4, f.image.height / 2);
            EXPECT_GT(std::min({left.r, left.g, left.b}), 150) << "white bar";
            EXPECT_LT(std::max({left.r, left.g, left.b}) - std::min({left.r, left.g, left.b}), 12);
            std::vector<Rgb> colours;
            for (int x = 0; x < f.image.width; ++x) {
                const Rgb c = pixelAt(f.image, x, f.image.height / 2);
                const bool seen = std::any_of(colours.begin(), colours.end(), [&](const Rgb& o) {
                    return std::abs(o.r - c.r) + std::abs(o.g - c.g) + std::abs(o.b - c.b) < 40;
                });
                if (!seen) colours.push_back(c);
            }
            EXPECT_GE(colours.size(), 6u) << "distinct colours along a row";
        }
        src.release(f);
    }
    uint64_t gaps = 0;
    for (size_t i = 1; i < stamps.size(); ++i) {
        ASSERT_GT(stamps[i], stamps[i - 1]) << i;
        ASSERT_GT(sequences[i], sequences[i - 1]) << i;
        gaps += sequences[i] - sequences[i - 1] - 1;
    }
    EXPECT_GE(stamps.front(), t0 - 1'000'000'000);  // CLOCK_MONOTONIC
    EXPECT_LE(stamps.back(), monotonicNs());
    const auto c = src.counters();
    EXPECT_EQ(c.delivered, uint64_t(kFrames));
    EXPECT_EQ(c.dropped, gaps);
    EXPECT_EQ(c.errors, 0u);
    // the pipeline's own buffers, recycled: no more distinct ones than were allocated
    EXPECT_LE(buffers.size(), size_t(LibcameraSource::kMaxBuffers));
    EXPECT_GE(buffers.size(), 2u);
    EXPECT_LT(buffers.size(), size_t(kFrames));
}

void writeSysfs(const std::string& file, const std::string& value) {
    std::ofstream out(file);
    out << value;
    out.close();
    ASSERT_TRUE(out.good()) << "writing " << value << " to " << file;
}

void expectVimcBars(const ImageView& im) {
    const Rgb left = pixelAt(im, 4, im.height / 2);
    EXPECT_GT(std::min({left.r, left.g, left.b}), 150) << "white bar";
}

// The capture test of v4l2_vm_test, through libcamera: a hundred frames, then vimc
// unbound mid-stream and bound again. libcamera 0.0.3 aborts in Camera::stop() after the
// unbind: only the helper child may die of it; the source reports, and reconnects once
// vimc is back. (One test, one camera start: each start costs seconds under TCG.)
TEST(LibcameraVimc, StreamsAHundredFramesThenSurvivesAnUnplugAndReconnects) {
    LibcameraConfig cfg;
    cfg.cameraId = kVimcSensorB;
    cfg.format = PixelFormat::kNv12;
    cfg.allowOtherFormat = true;  // vimc: RGB only
    cfg.width = kWidth;
    cfg.height = kHeight;
    cfg.buffers = 4;
    cfg.reconnectMinMs = 100;
    cfg.reconnectMaxMs = 400;
    cfg.stallMs = 1500;  // ~15 frame periods of vimc under TCG
    LibcameraSource src(cfg);
    ASSERT_EQ(src.start(), 0) << src.lastError();
    expectAHundredFramesRecyclingTheBuffers(src);
    if (HasFatalFailure()) return;
    // this process's part of a frame: a datagram in, a view out, a datagram back
    const uint64_t allocations = st::test::threadAllocations;
    for (int i = 0; i < 20; ++i) {
        Frame f;
        ASSERT_EQ(src.next(f, 10000), 0) << src.lastError();
        src.release(f);
    }
    EXPECT_EQ(st::test::threadAllocations, allocations) << "heap allocations while streaming";
    const pid_t firstHelper = src.helperPid();
    Frame held;
    for (int i = 0; i < 3; ++i) {
        Frame f;
        ASSERT_EQ(src.next(f, 10000), 0) << src.lastError();
        if (i < 2) src.release(f);
        else held = f;  // still being read by the consumer when the camera goes
    }
    const uint64_t lastSequence = held.sequence;

    writeSysfs("/sys/bus/platform/drivers/vimc/unbind", "vimc.0");
    int r = 0, framesAfterUnbind = 0;
    const int64_t goneBy = monotonicNs() + 20'000'000'000;
    while (r != -ENODEV && monotonicNs() < goneBy) {
        Frame f;
        r = src.next(f, 500);
        if (r == 0) {
            src.release(f);  // frames done before the unbind
            ++framesAfterUnbind;
        }
    }
    ASSERT_EQ(r, -ENODEV) << src.lastError();
    EXPECT_FALSE(src.connected());
    EXPECT_GE(src.counters().errors, 1u);
    EXPECT_NE(src.lastError().find("gone"), std::string::npos) << src.lastError();
    std::printf("after the unbind: %s\n", src.lastError().c_str());
    // the held frame's memory stays readable until it is released
    expectVimcBars(held.image);
    src.release(held);
    // while the camera is away, next() keeps saying so, within its timeout
    for (int i = 0; i < 3; ++i) {
        Frame f;
        const int64_t t = monotonicNs();
        EXPECT_EQ(src.next(f, 200), -ENODEV);
        EXPECT_LT(monotonicNs() - t, 5'000'000'000);  // 200 ms asked; TCG on a busy host is slow
    }

    writeSysfs("/sys/bus/platform/drivers/vimc/bind", "vimc.0");
    Frame f;
    r = -ENODEV;
    const int64_t backBy = monotonicNs() + 30'000'000'000;
    while (r != 0 && monotonicNs() < backBy) r = src.next(f, 1000);
    ASSERT_EQ(r, 0) << src.lastError();
    EXPECT_TRUE(src.connected());
    const auto c = src.counters();
    EXPECT_EQ(c.reconnects, 1u);
    EXPECT_GE(c.errors, 1u);  // the helper's end, reported
    EXPECT_EQ(c.delivered, 100u + 20u + 3u + uint64_t(framesAfterUnbind) + 1u);
    EXPECT_NE(src.helperPid(), firstHelper);
    EXPECT_GT(f.sequence, lastSequence);  // numbering continues across the gap
    src.release(f);
    for (int i = 0; i < 10; ++i) {
        ASSERT_EQ(src.next(f, 10000), 0) << src.lastError();
        EXPECT_EQ(f.image.width, kWidth);
        if (i == 9) expectVimcBars(f.image);
        src.release(f);
    }
    src.stop();
}

}  // namespace
}  // namespace st
