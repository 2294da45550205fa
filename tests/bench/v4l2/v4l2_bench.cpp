// Per-frame CPU of the V4L2 source beyond the driver: next() + release() (DQBUF
// handling, timestamp conversion to mid-exposure, the Frame view, counters, QBUF) on a
// model of the driver (FakeV4l2Kernel), next to the model's own cost for the same
// DQBUF/QBUF pair; the difference is the source's. Heap allocations are counted over
// the timed loop (counter allocs/frame; a non-zero count fails the run).
#include <linux/videodev2.h>

#include <cstdlib>
#include <new>

#include <benchmark/benchmark.h>

#include "capture/v4l2_source.h"
#include "fake_v4l2_kernel.h"
#include "support/allocation_counter.h"


namespace st {
namespace {

constexpr V4l2Format kFormats[] = {V4l2Format::kYuyv, V4l2Format::kNv12, V4l2Format::kGrey, V4l2Format::kRgb24};

void reportAllocations(benchmark::State& state, uint64_t allocations) {
    state.counters["allocs/frame"] =
        benchmark::Counter(double(allocations), benchmark::Counter::kAvgIterations);
    if (allocations) state.SkipWithError("the source allocated on the heap while streaming");
}

// args: format index, width, height, notReadyEvery (0: a frame is always ready; 2:
// every other DQBUF finds none and the source waits in poll)
void BM_V4l2SourceNextRelease(benchmark::State& state) {
    test::FakeV4l2Kernel kernel;
    kernel.notReadyEvery = int(state.range(3));
    V4l2Config c;
    c.device = "/dev/null";  // resolves; the model answers open()
    c.format = kFormats[state.range(0)];
    c.width = int(state.range(1));
    c.height = int(state.range(2));
    c.fps = 60;
    c.kernel = &kernel;
    V4l2Source src(c);
    if (src.start() != 0) {
        state.SkipWithError(src.lastError().c_str());
        return;
    }
    Frame f;
    for (int i = 0; i < 64; ++i) {
        if (src.next(f, 100) == 0) src.release(f);
    }
    const uint64_t allocations = st::test::threadAllocations;
    for (auto _ : state) {
        if (src.next(f, 100) != 0) {
            state.SkipWithError("next() failed");
            break;
        }
        benchmark::DoNotOptimize(f.image.data);
        src.release(f);
    }
    reportAllocations(state, st::test::threadAllocations - allocations);
    state.SetLabel(fourccString(v4l2FormatFourcc(c.format)));
}
BENCHMARK(BM_V4l2SourceNextRelease)
    ->ArgNames({"fmt", "w", "h", "notReady"})
    ->Args({0, 640, 480, 0})->Args({1, 640, 480, 0})->Args({2, 640, 480, 0})->Args({3, 640, 480, 0})
    ->Args({0, 1920, 1080, 0})->Args({0, 640, 480, 2})
    ->Unit(benchmark::kMicrosecond);

// The model alone: the DQBUF + QBUF the source makes per frame, made directly.
void BM_DriverModelDqbufQbuf(benchmark::State& state) {
    test::FakeV4l2Kernel kernel;
    const int fd = kernel.open("/dev/null", 0);
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = 640;
    fmt.fmt.pix.height = 480;
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    kernel.ioctl(fd, VIDIOC_S_FMT, &fmt);
    v4l2_requestbuffers req{};
    req.count = 4;
    kernel.ioctl(fd, VIDIOC_REQBUFS, &req);
    for (uint32_t i = 0; i < 4; ++i) {
        v4l2_buffer b{};
        b.index = i;
        kernel.ioctl(fd, VIDIOC_QBUF, &b);
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    kernel.ioctl(fd, VIDIOC_STREAMON, &type);
    for (auto _ : state) {
        v4l2_buffer b{};
        b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
        b.memory = V4L2_MEMORY_MMAP;
        if (kernel.ioctl(fd, VIDIOC_DQBUF, &b) != 0) {
            state.SkipWithError("DQBUF failed");
            break;
        }
        benchmark::DoNotOptimize(b.timestamp);
        kernel.ioctl(fd, VIDIOC_QBUF, &b);
    }
    kernel.close(fd);
}
BENCHMARK(BM_DriverModelDqbufQbuf)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace st

BENCHMARK_MAIN();
