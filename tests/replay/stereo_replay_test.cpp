#include <gtest/gtest.h>

#include <cerrno>
#include <set>

#include "capture/stereo_replay.h"
#include "temp_folder.h"

namespace st {
namespace {

using testing::TempFolder;
constexpr int kW = 32, kH = 4;

void writeSide(const std::string& folder, int count, int skip = -1, int width = kW) {
    for (int i = 0; i < count; ++i) {
        if (i == skip) continue;
        testing::writePatternFile(folder + "/img" + std::to_string(i) + ".pgm", i, width, kH,
                                  PixelFormat::kGrey);
    }
}

// Drains a stereo source; checks each pair with `check` and releases it.
template <typename Check>
int drain(StereoSource& s, Check check) {
    StereoPair p;
    int n = 0, rc;
    while ((rc = s.next(p, 2000)) == 0) {
        check(p);
        s.release(p);
        ++n;
    }
    EXPECT_EQ(rc, -EPIPE);
    return n;
}

StereoReplayConfig folders(const std::string& left, const std::string& right) {
    StereoReplayConfig c;
    c.kind = StereoReplayKind::kImageFolders;
    c.left = left;
    c.right = right;
    c.replay.realTime = false;
    return c;
}

TEST(StereoReplay, TwoFoldersPairByFrameIndexAndEnd) {
    TempFolder dir;
    writeSide(dir.subfolder("left"), 30);
    writeSide(dir.subfolder("right"), 30, /*skip=*/17);
    auto src = openStereoReplay(folders(dir / "left", dir / "right"));
    ASSERT_EQ(src->start(), 0);
    std::set<int> seen;
    const int n = drain(*src, [&](const StereoPair& p) {
        // Right file 17 is missing, so right frames from there on are one index behind
        // in sequence; pairing is by the frame's own position: contents must agree.
        int frame = -1;
        for (int k = 0; k < 30 && frame < 0; ++k)
            if (testing::holdsPattern(p.left.image, k)) frame = k;
        ASSERT_GE(frame, 0);
        EXPECT_TRUE(testing::holdsPattern(p.right.image, frame >= 17 ? frame + 1 : frame))
            << "left frame " << frame;
        EXPECT_EQ(p.skewNs, p.right.timestampNs - p.left.timestampNs);
        seen.insert(frame);
    });
    src->stop();
    // Files are matched by their rank in each folder: 29 right files pair with the
    // first 29 left files (the renderer writes complete pairs; a lost file shifts).
    EXPECT_EQ(n, 29);
    const StereoCounters c = src->counters();
    EXPECT_EQ(c.pairing.pairs, 29u);
    // Once the right side has ended, left frame 29 can have no partner: whether its
    // thread read it before the end was seen is a race, but it is never paired.
    EXPECT_GE(c.left.delivered, 29u);
    EXPECT_LE(c.left.delivered, 30u);
    EXPECT_EQ(c.pairing.unpaired[0], c.left.delivered - 29);
    EXPECT_EQ(c.pairing.unpaired[1], 0u);
    EXPECT_EQ(c.right.delivered, 29u);
    EXPECT_EQ(c.skew.maxNs(), 0);  // one shared epoch: identical timelines
}

TEST(StereoReplay, LosslessEvenWithTinyQueuesAndBuffers) {
    TempFolder dir;
    writeSide(dir.subfolder("l"), 200);
    writeSide(dir.subfolder("r"), 200);
    StereoReplayConfig c = folders(dir / "l", dir / "r");
    c.replay.buffers = 2;
    c.pairing.queueDepth = 1;
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    uint64_t expected = 0;
    const int n = drain(*src, [&](const StereoPair& p) {
        EXPECT_EQ(p.left.sequence, expected);
        EXPECT_EQ(p.right.sequence, expected);
        ++expected;
    });
    EXPECT_EQ(n, 200);
    EXPECT_EQ(src->counters().pairing.pairsByTrigger, 199u);  // the first teaches the offset
    src->stop();
}

TEST(StereoReplay, OneFolderTwoPatterns) {
    TempFolder dir;
    for (int i = 0; i < 5; ++i) {
        testing::writePatternFile(dir / ("left0" + std::to_string(i) + ".pgm"), i, kW, kH,
                                  PixelFormat::kGrey);
        testing::writePatternFile(dir / ("right0" + std::to_string(i) + ".pgm"), 100 + i, kW, kH,
                                  PixelFormat::kGrey);
    }
    StereoReplayConfig c = folders(dir.path(), dir.path());
    c.leftPattern = "left*";
    c.rightPattern = "right*";
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    int k = 0;
    EXPECT_EQ(drain(*src,
                    [&](const StereoPair& p) {
                        EXPECT_TRUE(testing::holdsPattern(p.left.image, k));
                        EXPECT_TRUE(testing::holdsPattern(p.right.image, 100 + k));
                        ++k;
                    }),
              5);
}

TEST(StereoReplay, SideBySideHalvesAreViewsIntoOneBuffer) {
    TempFolder dir;
    writeSide(dir.path(), 4, -1, 2 * kW + 1);  // odd width: the last column is ignored
    StereoReplayConfig c;
    c.kind = StereoReplayKind::kSideBySideImages;
    c.left = dir.path();
    c.replay.realTime = false;
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    int k = 0;
    const int n = drain(*src, [&](const StereoPair& p) {
        EXPECT_EQ(p.left.image.width, kW);
        EXPECT_EQ(p.right.image.width, kW);
        EXPECT_EQ(p.left.image.stride, p.right.image.stride);
        EXPECT_EQ(p.right.image.data, p.left.image.data + kW);  // same buffer, no copy
        EXPECT_TRUE(testing::holdsPattern(p.left.image, k));
        EXPECT_TRUE(testing::holdsPattern(p.right.image, k, kW));
        EXPECT_EQ(p.left.sequence, p.right.sequence);
        EXPECT_EQ(p.skewNs, 0);
        ++k;
    });
    EXPECT_EQ(n, 4);
    EXPECT_EQ(src->counters().pairing.pairs, 4u);
    src->stop();
}

TEST(StereoReplay, FailingSideIsReportedByName) {
    TempFolder dir;
    writeSide(dir.subfolder("left"), 3);
    auto src = openStereoReplay(folders(dir / "left", dir / "missing"));
    EXPECT_EQ(src->start(), -ENOENT);
    ReplaySource* right = replaySide(*src, StereoSide::kRight);
    ASSERT_NE(right, nullptr);
    EXPECT_NE(right->error().find("missing"), std::string::npos) << right->error();
    StereoPair p;
    EXPECT_EQ(src->next(p, 0), -EPIPE);
}

TEST(StereoReplay, VideoNeedsOpenCvOrSaysSo) {
    StereoReplayConfig c;
    c.kind = StereoReplayKind::kVideoFiles;
    c.left = "/nonexistent/left.avi";
    c.right = "/nonexistent/right.avi";
    auto src = openStereoReplay(c);
    const int rc = src->start();
    ReplaySource* left = replaySide(*src, StereoSide::kLeft);
    ASSERT_NE(left, nullptr);
    if (replayHasVideo()) {
        EXPECT_EQ(rc, -ENOENT);
        EXPECT_NE(left->error().find("left.avi"), std::string::npos);
    } else {
        EXPECT_EQ(rc, -ENOTSUP);
        EXPECT_NE(left->error().find("OpenCV"), std::string::npos);
    }
}

}  // namespace
}  // namespace st
