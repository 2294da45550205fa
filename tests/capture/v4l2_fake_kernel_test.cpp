// The V4L2 source's own per-frame work against a model of the driver below the
// V4l2Kernel seam (fake_v4l2_kernel.h): no heap allocation per frame, the frame is the
// driver's buffer, sequence gaps counted, stamps moved to mid-exposure, an unplug seen
// and reopened. The same behaviour against the real vivid driver: v4l2_vm_test.
#include <array>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <set>

#include <gtest/gtest.h>

#include "capture/v4l2_source.h"
#include "fake_v4l2_kernel.h"
#include "support/allocation_counter.h"


namespace st {
namespace {

V4l2Config fakeConfig(test::FakeV4l2Kernel& kernel, V4l2Format format) {
    V4l2Config c;
    c.device = "/dev/null";  // any existing path resolves; the model answers open()
    c.format = format;
    c.width = 640;
    c.height = 480;
    c.fps = 60;
    c.kernel = &kernel;
    c.reconnectMinMs = 1;
    c.reconnectMaxMs = 4;
    return c;
}

TEST(V4l2SourceOnADriverModel, StreamsWithoutAllocatingCopyingOrLosingCount) {
    for (const V4l2Format format : {V4l2Format::kYuyv, V4l2Format::kNv12, V4l2Format::kGrey, V4l2Format::kRgb24}) {
        SCOPED_TRACE(fourccString(v4l2FormatFourcc(format)));
        test::FakeV4l2Kernel kernel;
        kernel.dropEvery = 7;
        kernel.notReadyEvery = 3;
        V4l2Source src(fakeConfig(kernel, format));
        const uint64_t beforeStart = st::test::threadAllocations;
        ASSERT_EQ(src.start(), 0) << src.lastError();
        EXPECT_GT(st::test::threadAllocations, beforeStart) << "the counting hook sees start()'s allocations";
        Frame f;
        ASSERT_EQ(src.next(f, 100), 0);
        src.release(f);
        constexpr int kFrames = 2000;
        std::set<const uint8_t*> buffers;  // filled after the loop's allocation count
        std::array<const uint8_t*, kFrames> seen{};
        uint64_t previous = f.sequence, gaps = 0;
        const int readsBefore = kernel.exposureReads;
        const uint64_t allocations = st::test::threadAllocations;
        for (int i = 0; i < kFrames; ++i) {
            ASSERT_EQ(src.next(f, 100), 0) << i;
            ASSERT_GT(f.sequence, previous);
            gaps += f.sequence - previous - 1;
            previous = f.sequence;
            // start-of-exposure stamp + half the 10 ms exposure
            ASSERT_EQ(f.timestampNs, kernel.lastStampNs() + test::FakeV4l2Kernel::kExposure100us * 50'000);
            ASSERT_GE(f.handoverNs, kernel.lastStampNs());
            seen[size_t(i)] = f.image.data;
            src.release(f);
        }
        EXPECT_EQ(st::test::threadAllocations - allocations, 0u) << "heap allocations while streaming";
        buffers.insert(seen.begin(), seen.end());
        EXPECT_LE(int(buffers.size()), src.negotiated().buffers);  // the driver's own buffers
        EXPECT_GT(gaps, uint64_t(kFrames / 8));
        EXPECT_GT(kernel.polls, kFrames / 4);  // the not-ready path was taken
        const int reads = kernel.exposureReads - readsBefore;
        EXPECT_NEAR(reads, kFrames / 32, 2);  // exposure re-read every 32 frames, not per frame
        const auto c = src.counters();
        EXPECT_EQ(c.delivered, uint64_t(kFrames + 1));
        EXPECT_EQ(c.dropped, gaps);
        EXPECT_EQ(c.errors, 0u);
    }
}

TEST(V4l2SourceOnADriverModel, AnUnplugIsNoDeviceThenReopenedWithNumberingContinued) {
    test::FakeV4l2Kernel kernel;
    kernel.vanishAfterFrames = 10;
    V4l2Source src(fakeConfig(kernel, V4l2Format::kYuyv));
    ASSERT_EQ(src.start(), 0) << src.lastError();
    Frame f;
    uint64_t last = 0;
    for (int i = 0; i < 10; ++i) {
        ASSERT_EQ(src.next(f, 100), 0);
        last = f.sequence;
        src.release(f);
    }
    EXPECT_EQ(src.next(f, 100), -ENODEV);
    EXPECT_FALSE(src.connected());
    kernel.vanishAfterFrames = -1;  // plugged back
    ASSERT_EQ(src.next(f, 1000), 0) << src.lastError();
    EXPECT_EQ(kernel.opens, 2);
    EXPECT_EQ(src.counters().reconnects, 1u);
    EXPECT_GT(f.sequence, last);
    src.release(f);
}

}  // namespace
}  // namespace st
