// AravisSource against Aravis's in-process fake camera ("Fake_1"): the same library code
// paths as a GigE camera above the transport (GenICam features, stream buffers, frame
// ids), without network or root. The GigE transport itself is exercised in
// gige_netns_test.cpp.
#include <gtest/gtest.h>

#include <cerrno>
#include <set>

#include "capture/aravis_source.h"

namespace st {
namespace {

AravisConfig fake() {
    AravisConfig c;
    c.camera = "Fake_1";
    c.frameRate = 500;
    return c;
}

// The fake fills Mono8 frames with a diagonal ramp: value (x + y + frame id) mod 255.
bool isFakeRamp(const ImageView& img) {
    const int origin = img.row(0)[0];
    for (int y = 0; y < img.height; y += 7)
        for (int x = 0; x < img.width; x += 5)
            if (img.row(y)[x] != (origin + x + y) % 255) return false;
    return true;
}

// Colour and Bayer frames of the fake are a mosaic/ramp of varying values; at least
// the last row must be written (a short or misplaced buffer would leave it blank).
bool lastRowVaries(const ImageView& img) {
    const uint8_t* row = img.row(img.height - 1);
    const int n = img.width * bytesPerPixel(img.format);
    for (int i = 1; i < n; ++i)
        if (row[i] != row[0]) return true;
    return false;
}

TEST(AravisFake, HundredFramesZeroCopyWithMonotonicTimestampsAndSequences) {
    AravisSource src(fake());
    ASSERT_EQ(src.start(), 0) << src.error();
    Frame f;
    std::set<const uint8_t*> buffers;
    int64_t lastTs = 0;
    uint64_t lastSeq = 0;
    for (int i = 0; i < 150; ++i) {  // the fake's ids start at 65400: this crosses the wrap
        ASSERT_EQ(src.next(f, 2000), 0) << "frame " << i << ": " << src.error();
        EXPECT_EQ(f.image.format, PixelFormat::kGrey);
        EXPECT_EQ(f.image.width, 512);
        EXPECT_EQ(f.image.stride, 512);
        EXPECT_TRUE(isFakeRamp(f.image)) << "frame " << i;
        if (i > 0) {
            EXPECT_GT(f.timestampNs, lastTs);
            EXPECT_GT(f.sequence, lastSeq);
        }
        EXPECT_LE(f.timestampNs, f.handoverNs);
        EXPECT_FALSE(f.hasTriggerCount);
        lastTs = f.timestampNs;
        lastSeq = f.sequence;
        buffers.insert(f.image.data);
        src.release(f);
    }
    // Pixels are the stream buffers themselves: a handful of addresses, recycled.
    EXPECT_LE(buffers.size(), 8u);
    const SourceCounters c = src.counters();
    EXPECT_EQ(c.delivered, 150u);
    EXPECT_EQ(c.errors, 0u);
    EXPECT_EQ(lastSeq - c.dropped, 149u);  // every sequence step accounted for
    src.stop();
}

TEST(AravisFake, NegotiatesEveryEightBitFormatTheCameraOffers) {
    for (PixelFormat format : {PixelFormat::kGrey, PixelFormat::kBayerRggb, PixelFormat::kBayerBggr,
                               PixelFormat::kBayerGrbg, PixelFormat::kBayerGbrg, PixelFormat::kRgb24}) {
        AravisConfig c = fake();
        c.format = format;
        c.width = 320;
        c.height = 240;
        AravisSource src(c);
        ASSERT_EQ(src.start(), 0) << name(format) << ": " << src.error();
        Frame f;
        ASSERT_EQ(src.next(f, 2000), 0) << name(format);
        EXPECT_EQ(f.image.format, format);
        EXPECT_EQ(f.image.width, 320);
        EXPECT_EQ(f.image.height, 240);
        EXPECT_EQ(f.image.stride, 320 * bytesPerPixel(format));
        if (format == PixelFormat::kGrey) {
            EXPECT_TRUE(isFakeRamp(f.image));
        } else {
            EXPECT_TRUE(lastRowVaries(f.image)) << name(format);
        }
        src.release(f);
        src.stop();
    }
}

TEST(AravisFake, RefusesAFormatWithTheOnesOffered) {
    AravisConfig c = fake();
    c.format = PixelFormat::kYuyv;
    AravisSource src(c);
    EXPECT_EQ(src.start(), -EINVAL);
    EXPECT_NE(src.error().find("yuyv"), std::string::npos) << src.error();
    EXPECT_NE(src.error().find("Mono8"), std::string::npos) << src.error();
}

TEST(AravisFake, SoftwareTriggerNeedsTheTriggerMode) {
    // (The in-process fake streams regardless of triggers; triggered acquisition is
    // tested on the GigE fake camera, which honours them, in gige_netns_test.)
    AravisSource freeRunning(fake());
    EXPECT_EQ(freeRunning.softwareTrigger(), -EINVAL);
    AravisConfig c = fake();
    c.trigger = AravisTrigger::kSoftware;
    AravisSource triggered(c);
    EXPECT_EQ(triggered.softwareTrigger(), -ENODEV);  // not started: no camera yet
    ASSERT_EQ(triggered.start(), 0) << triggered.error();
    EXPECT_EQ(triggered.softwareTrigger(), 0);
    Frame f;
    ASSERT_EQ(triggered.next(f, 2000), 0);
    EXPECT_TRUE(f.hasTriggerCount);
    EXPECT_EQ(f.triggerCount, uint32_t(f.sequence));
    triggered.release(f);
}

TEST(AravisFake, ConsumerHoldingEveryBufferIsTold) {
    AravisConfig c = fake();
    c.buffers = 3;
    AravisSource src(c);
    ASSERT_EQ(src.start(), 0);
    Frame held[3];
    for (Frame& f : held) ASSERT_EQ(src.next(f, 2000), 0);
    Frame extra;
    EXPECT_EQ(src.next(extra, 200), -ETIMEDOUT);  // no buffer left to fill
    src.release(held[0]);
    ASSERT_EQ(src.next(extra, 2000), 0);
    src.release(extra);
    src.release(held[1]);
    src.release(held[2]);
    EXPECT_GE(src.transportStats().underruns, 1u);
}

TEST(AravisFake, MissingCameraIsNoSuchDevice) {
    AravisConfig c;
    c.camera = "serial:NO-SUCH-CAMERA";
    AravisSource src(c);
    EXPECT_EQ(src.start(), -ENODEV);
    EXPECT_NE(src.error().find("NO-SUCH-CAMERA"), std::string::npos) << src.error();
    Frame f;
    EXPECT_EQ(src.next(f, 0), -EINVAL);
}

}  // namespace
}  // namespace st
