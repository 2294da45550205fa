#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <fstream>
#include <vector>

#include "capture/image_folder_source.h"
#include "core/clock.h"
#include "temp_folder.h"

namespace st {
namespace {

using testing::TempFolder;
constexpr int kW = 40, kH = 6;

void writeFrames(const std::string& folder, int count, const char* nameFormat = "frame%d.pgm") {
    for (int i = 0; i < count; ++i) {
        char name[64];
        std::snprintf(name, sizeof name, nameFormat, i);
        testing::writePatternFile(folder + "/" + name, i, kW, kH, PixelFormat::kGrey);
    }
}

ReplayOptions fast() {
    ReplayOptions o;
    o.realTime = false;
    o.fps = 25;
    return o;
}

TEST(NaturalOrder, DigitRunsCompareByValue) {
    std::vector<std::string> names = {"f10.png", "f2.png", "f1.png", "f02.png", "g.png", "f.png"};
    std::sort(names.begin(), names.end(), naturalLess);
    EXPECT_EQ(names, (std::vector<std::string>{"f.png", "f1.png", "f2.png", "f02.png", "f10.png",
                                               "g.png"}));
}

TEST(ImageFolderSource, ReplaysInNaturalOrderWithRecordedTimelineThenEnds) {
    TempFolder dir;
    writeFrames(dir.path(), 12);  // frame0 .. frame11: "frame10" sorts after "frame9"
    std::ofstream(dir / "notes.txt") << "not an image";
    ImageFolderSource src(dir.path(), "", fast());
    ASSERT_EQ(src.start(), 0) << src.error();
    ASSERT_EQ(src.files().size(), 12u);
    Frame f;
    int64_t first = 0;
    for (int i = 0; i < 12; ++i) {
        ASSERT_EQ(src.next(f, 100), 0) << "frame " << i << ": " << src.error();
        EXPECT_EQ(f.sequence, uint64_t(i));
        EXPECT_TRUE(f.hasTriggerCount);
        EXPECT_EQ(f.triggerCount, uint32_t(i));
        EXPECT_EQ(f.image.width, kW);
        EXPECT_EQ(f.image.format, PixelFormat::kGrey);
        EXPECT_TRUE(testing::holdsPattern(f.image, i)) << "frame " << i;
        if (i == 0) first = f.timestampNs;
        EXPECT_EQ(f.timestampNs - first, int64_t(i) * 40'000'000);  // 25 fps
        EXPECT_GE(f.handoverNs, first - 1'000'000'000);
        src.release(f);
    }
    EXPECT_EQ(src.next(f, 100), -EPIPE);
    EXPECT_EQ(src.next(f, 100), -EPIPE);
    EXPECT_EQ(src.counters().delivered, 12u);
    EXPECT_EQ(src.counters().errors, 0u);
    src.stop();
}

TEST(ImageFolderSource, RealTimeHandsFramesOverAtTheRecordedRate) {
    TempFolder dir;
    writeFrames(dir.path(), 6);
    ReplayOptions o;
    o.fps = 50;  // 20 ms apart
    ImageFolderSource src(dir.path(), "*.pgm", o);
    ASSERT_EQ(src.start(), 0) << src.error();
    Frame f;
    ASSERT_EQ(src.next(f, 100), 0);
    const int64_t t0 = f.timestampNs;
    src.release(f);
    // The next frame is due in 20 ms: a 5 ms wait ends in a timeout, keeping the frame.
    EXPECT_EQ(src.next(f, 5), -ETIMEDOUT);
    for (int i = 1; i < 6; ++i) {
        ASSERT_EQ(src.next(f, 100), 0);
        EXPECT_EQ(f.sequence, uint64_t(i));
        EXPECT_EQ(f.timestampNs, t0 + i * 20'000'000);
        EXPECT_GE(f.handoverNs, f.timestampNs);  // never before it is due
        EXPECT_LT(f.handoverNs, f.timestampNs + 200'000'000);  // loose: shared CI cores
        src.release(f);
    }
    EXPECT_GE(monotonicNs() - t0, 100'000'000);
}

TEST(ImageFolderSource, LoopingContinuesSequenceAndTimeline) {
    TempFolder dir;
    writeFrames(dir.path(), 3);
    for (bool preload : {false, true}) {
        ReplayOptions o = fast();
        o.loop = true;
        o.preload = preload;
        ImageFolderSource src(dir.path(), "", o);
        ASSERT_EQ(src.start(), 0) << src.error();
        Frame f;
        int64_t first = 0;
        for (int i = 0; i < 9; ++i) {
            ASSERT_EQ(src.next(f, 100), 0);
            if (i == 0) first = f.timestampNs;
            EXPECT_EQ(f.sequence, uint64_t(i));
            EXPECT_EQ(f.timestampNs - first, int64_t(i) * 40'000'000) << "preload " << preload;
            EXPECT_TRUE(testing::holdsPattern(f.image, i % 3));
            src.release(f);
        }
    }
}

TEST(ImageFolderSource, ConsumerHoldingEveryBufferGetsEnobufs) {
    TempFolder dir;
    writeFrames(dir.path(), 5);
    ReplayOptions o = fast();
    o.buffers = 2;
    ImageFolderSource src(dir.path(), "", o);
    ASSERT_EQ(src.start(), 0);
    Frame a, b, c;
    ASSERT_EQ(src.next(a, 10), 0);
    ASSERT_EQ(src.next(b, 10), 0);
    EXPECT_NE(a.image.data, b.image.data);
    EXPECT_EQ(src.next(c, 10), -ENOBUFS);
    src.release(a);
    ASSERT_EQ(src.next(c, 10), 0);
    EXPECT_EQ(c.image.data, a.image.data);  // the buffer came back and is reused
    EXPECT_TRUE(testing::holdsPattern(c.image, 2));
    EXPECT_TRUE(testing::holdsPattern(b.image, 1));  // a held frame is never overwritten
}

TEST(ImageFolderSource, BadImageIsSkippedCountedAndNamed) {
    TempFolder dir;
    writeFrames(dir.path(), 4);
    testing::writePatternFile(dir / "frame2.pgm", 2, kW + 2, kH, PixelFormat::kGrey);
    ImageFolderSource src(dir.path(), "", fast());
    ASSERT_EQ(src.start(), 0);
    Frame f;
    std::vector<uint64_t> seqs;
    while (src.next(f, 10) == 0) {
        seqs.push_back(f.sequence);
        src.release(f);
    }
    EXPECT_EQ(seqs, (std::vector<uint64_t>{0, 1, 3}));  // the gap shows the lost frame
    EXPECT_EQ(src.counters().errors, 1u);
    EXPECT_NE(src.error().find("frame2.pgm"), std::string::npos) << src.error();
    EXPECT_NE(src.error().find("42x6"), std::string::npos) << src.error();
}

TEST(ImageFolderSource, PreloadRespectsItsMemoryLimit) {
    TempFolder dir;
    writeFrames(dir.path(), 4);
    ReplayOptions o = fast();
    o.preload = true;
    o.maxPreloadBytes = 3 * 64 * kH;  // room for three padded frames only
    ImageFolderSource src(dir.path(), "", o);
    EXPECT_EQ(src.start(), -ENOMEM);
    EXPECT_NE(src.error().find("preload"), std::string::npos) << src.error();
    o.maxPreloadBytes = 4 * 64 * kH;
    ImageFolderSource enough(dir.path(), "", o);
    ASSERT_EQ(enough.start(), 0) << enough.error();
    Frame f;
    int n = 0;
    while (enough.next(f, 10) == 0) {
        EXPECT_TRUE(testing::holdsPattern(f.image, n++));
        enough.release(f);
    }
    EXPECT_EQ(n, 4);
}

TEST(ImageFolderSource, MissingOrEmptyFolderIsRefusedWithItsName) {
    TempFolder dir;
    ImageFolderSource missing(dir / "nope", "", fast());
    EXPECT_EQ(missing.start(), -ENOENT);
    EXPECT_NE(missing.error().find("nope"), std::string::npos);
    ImageFolderSource empty(dir.path(), "", fast());
    EXPECT_EQ(empty.start(), -ENOENT);
    EXPECT_NE(empty.error().find("no image files"), std::string::npos);
    writeFrames(dir.path(), 2);
    ImageFolderSource unmatched(dir.path(), "left*.pgm", fast());
    EXPECT_EQ(unmatched.start(), -ENOENT);
    EXPECT_NE(unmatched.error().find("left*.pgm"), std::string::npos);
    Frame f;
    EXPECT_EQ(unmatched.next(f, 0), -EINVAL);  // never started
}

}  // namespace
}  // namespace st
