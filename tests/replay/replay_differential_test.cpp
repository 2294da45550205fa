// Replay against OpenCV as the oracle: what the replay sources hand over must be, byte
// for byte, what cv::imread / cv::VideoCapture decode from the same files.
#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "capture/stereo_replay.h"
#include "capture/video_file_source.h"
#include "temp_folder.h"

#ifndef STEREOTRACK_OPENCV_SAMPLES
#define STEREOTRACK_OPENCV_SAMPLES "/usr/share/doc/opencv-doc/examples/data"
#endif

namespace st {
namespace {

using testing::TempFolder;
const std::string kSamples = STEREOTRACK_OPENCV_SAMPLES;

cv::Mat asMat(const ImageView& v) {
    const int type = bytesPerPixel(v.format) == 3 ? CV_8UC3 : CV_8UC1;
    return cv::Mat(v.height, v.width, type, const_cast<uint8_t*>(v.data), size_t(v.stride));
}

bool identical(const ImageView& v, const cv::Mat& oracle) {
    const cv::Mat m = asMat(v);
    return m.size() == oracle.size() && m.type() == oracle.type() && cv::norm(m, oracle, cv::NORM_INF) == 0;
}

TEST(ReplayDifferential, RealStereoPairsFromOpenCvSamples) {
    if (!std::filesystem::exists(kSamples + "/left01.jpg")) GTEST_SKIP() << "opencv-doc absent";
    StereoReplayConfig c;
    c.left = c.right = kSamples;
    c.leftPattern = "left[0-9]*.jpg";
    c.rightPattern = "right[0-9]*.jpg";
    c.replay.realTime = false;
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    const int numbers[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14};  // there is no 10
    StereoPair p;
    for (int n : numbers) {
        ASSERT_EQ(src->next(p, 5000), 0) << "pair " << n;
        char l[32], r[32];
        std::snprintf(l, sizeof l, "/left%02d.jpg", n);
        std::snprintf(r, sizeof r, "/right%02d.jpg", n);
        // The sample chessboards are grey JPEGs: they replay as grey, as imread reads them
        // unchanged.
        EXPECT_EQ(p.left.image.format, PixelFormat::kGrey);
        EXPECT_TRUE(identical(p.left.image, cv::imread(kSamples + l, cv::IMREAD_GRAYSCALE))) << l;
        EXPECT_TRUE(identical(p.right.image, cv::imread(kSamples + r, cv::IMREAD_GRAYSCALE))) << r;
        src->release(p);
    }
    EXPECT_EQ(src->next(p, 5000), -EPIPE);
    EXPECT_EQ(src->counters().pairing.pairs, 13u);
    src->stop();
}

TEST(ReplayDifferential, PngFoldersReplayLosslessly) {
    TempFolder dir;
    const std::string folder = dir.subfolder("png");
    std::vector<cv::Mat> written;
    cv::RNG rng(3);
    for (int i = 0; i < 5; ++i) {
        cv::Mat img(47, 61, CV_8UC3);  // odd sizes: padded destination rows
        rng.fill(img, cv::RNG::UNIFORM, 0, 256);
        cv::imwrite(folder + "/f" + std::to_string(i) + ".png", img);
        written.push_back(img);
    }
    ReplayOptions o;
    o.realTime = false;
    for (bool preload : {false, true}) {
        o.preload = preload;
        auto src = openImageFolder(folder, "", o);
        ASSERT_EQ(src->start(), 0) << src->error();
        Frame f;
        for (int i = 0; i < 5; ++i) {
            ASSERT_EQ(src->next(f, 100), 0) << src->error();
            EXPECT_EQ(f.image.format, PixelFormat::kBgr24);
            EXPECT_TRUE(identical(f.image, written[size_t(i)])) << "frame " << i;
            src->release(f);
        }
        EXPECT_EQ(src->next(f, 100), -EPIPE);
    }
}

TEST(ReplayDifferential, VideoFramesAndTimestampsMatchVideoCapture) {
    const std::string path = kSamples + "/vtest.avi";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "opencv-doc absent";
    cv::VideoCapture oracle(path);
    ASSERT_TRUE(oracle.isOpened());
    const double fps = oracle.get(cv::CAP_PROP_FPS);
    ReplayOptions o;
    o.realTime = false;
    VideoFileSource src(path, o);
    ASSERT_EQ(src.start(), 0) << src.error();
    Frame f;
    int64_t t0 = 0;
    cv::Mat expected;
    for (int i = 0; i < 40; ++i) {
        ASSERT_TRUE(oracle.read(expected));
        ASSERT_EQ(src.next(f, 1000), 0) << src.error();
        EXPECT_TRUE(identical(f.image, expected)) << "frame " << i;
        if (i == 0) t0 = f.timestampNs;
        EXPECT_NEAR(double(f.timestampNs - t0), i * 1e9 / fps, 1e6) << "frame " << i;
        src.release(f);
    }
}

TEST(ReplayDifferential, SideBySideVideoSplitsIntoTheTwoHalves) {
    const std::string path = kSamples + "/vtest.avi";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "opencv-doc absent";
    StereoReplayConfig c;
    c.kind = StereoReplayKind::kSideBySideVideo;
    c.left = path;
    c.replay.realTime = false;
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    cv::VideoCapture oracle(path);
    cv::Mat whole;
    StereoPair p;
    for (int i = 0; i < 20; ++i) {
        ASSERT_TRUE(oracle.read(whole));
        ASSERT_EQ(src->next(p, 1000), 0);
        const int half = whole.cols / 2;
        EXPECT_TRUE(identical(p.left.image, whole(cv::Rect(0, 0, half, whole.rows))));
        EXPECT_TRUE(identical(p.right.image, whole(cv::Rect(half, 0, half, whole.rows))));
        src->release(p);
    }
    src->stop();
}

TEST(ReplayDifferential, TwoVideoFilesPairFrameByFrame) {
    TempFolder dir;
    const cv::Size size(64, 48);
    for (const char* side : {"left", "right"}) {
        cv::VideoWriter w(dir / (std::string(side) + ".avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                          20, size);
        ASSERT_TRUE(w.isOpened());
        for (int i = 0; i < 15; ++i) {
            cv::Mat img(size, CV_8UC3, cv::Scalar(i * 15, side[0] == 'l' ? 40 : 200, 90));
            w.write(img);
        }
    }
    StereoReplayConfig c;
    c.kind = StereoReplayKind::kVideoFiles;
    c.left = dir / "left.avi";
    c.right = dir / "right.avi";
    c.replay.realTime = false;
    auto src = openStereoReplay(c);
    ASSERT_EQ(src->start(), 0);
    cv::VideoCapture left(c.left), right(c.right);
    cv::Mat l, r;
    StereoPair p;
    int n = 0;
    while (src->next(p, 2000) == 0) {
        ASSERT_TRUE(left.read(l) && right.read(r));
        EXPECT_TRUE(identical(p.left.image, l)) << "pair " << n;
        EXPECT_TRUE(identical(p.right.image, r)) << "pair " << n;
        EXPECT_NEAR(double(p.left.timestampNs - p.right.timestampNs), 0, 1e3);
        src->release(p);
        ++n;
    }
    EXPECT_EQ(n, 15);
}

}  // namespace
}  // namespace st
