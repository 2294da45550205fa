// Calibration on OpenCV's real stereo pairs (opencv-doc: left01..14 / right01..14, 9x6),
// side by side with OpenCV's own stereo_calib sample built from its source in this tree.
// Acceptance: our stereo RMS and mean epipolar error at most 2% above the sample's, and
// the files we write load back in OpenCV.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <zlib.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "calib/image_pairs.h"
#include "calib/live_capture.h"
#include "capture/image_folder_source.h"
#include "calib/progress_bar.h"
#include "calib/stereo_calibrator.h"
#include "stereo/calibration_file.h"
#include "stereo_test_util.h"

namespace st {
namespace {
namespace fs = std::filesystem;

const std::string kSamples = STEREOTRACK_OPENCV_SAMPLES;

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A scratch folder holding the sample's list and images (decompressed if shipped as .gz),
// so that the reference program can run in it as its README says: from the data folder.
class SampleData : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::path(test::scratchDir()) / "st_stereo_calib_sample";
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        const fs::path list = fs::path(kSamples) / "stereo_calib.xml";
        if (!fs::exists(list)) return;
        // Byte for byte: re-encoding the JPEGs would change the pixels.
        for (const ImagePair& p : imagePairsFromList(list.string()))
            for (const std::string& img : {p.left, p.right}) {
                const std::vector<uint8_t> bytes = readImageFile(img);
                std::ofstream(dir_ / fs::path(img).filename(), std::ios::binary)
                    .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
            }
        fs::copy_file(list, dir_ / "stereo_calib.xml");
    }
    void SetUp() override {
        if (!fs::exists(dir_ / "stereo_calib.xml")) GTEST_SKIP() << "opencv-doc sample data absent";
    }

    // Detects once; every test calibrates the same views with its own settings.
    static StereoCalibrator calibratorWith(const CalibrationSettings& s) {
        static std::vector<ImagePair> pairs = imagePairsFromList((dir_ / "stereo_calib.xml").string());
        static std::vector<std::array<std::vector<cv::Point2f>, 2>> corners;
        static cv::Size size;
        if (corners.empty()) {
            for (const ImagePair& p : pairs) {
                const cv::Mat l = loadGreyImage(p.left), r = loadGreyImage(p.right);
                std::array<std::vector<cv::Point2f>, 2> c;
                if (detectPattern(l, s.pattern, c[0]) && detectPattern(r, s.pattern, c[1])) corners.push_back(c);
                size = l.size();
            }
        }
        StereoCalibrator calibrator(s);
        for (size_t i = 0; i < corners.size(); ++i)
            calibrator.addDetectedView(corners[i][0], corners[i][1], size, fs::path(pairs[i].left).filename().string());
        return calibrator;
    }

    static fs::path dir_;
};
fs::path SampleData::dir_;

struct ReferenceRun {
    double rms = 0;
    double epipolar = 0;
    int pairs = 0;
};

ReferenceRun runReference(const fs::path& dir) {
    const std::string cmd = "cd '" + dir.string() + "' && '" STEREO_CALIB_REFERENCE "' -w=9 -h=6 -nr stereo_calib.xml > reference.txt 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string out = readText(dir / "reference.txt");
    ReferenceRun r;
    std::smatch m;
    EXPECT_TRUE(std::regex_search(out, m, std::regex("(\\d+) pairs have been successfully detected"))) << out;
    r.pairs = std::stoi(m[1]);
    EXPECT_TRUE(std::regex_search(out, m, std::regex("done with RMS error=([0-9.eE+-]+)"))) << out;
    r.rms = std::stod(m[1]);
    EXPECT_TRUE(std::regex_search(out, m, std::regex("average epipolar err = ([0-9.eE+-]+)"))) << out;
    r.epipolar = std::stod(m[1]);
    return r;
}

TEST_F(SampleData, MatchesOrBeatsOpenCvsStereoCalibSample) {
    if (std::string(STEREO_CALIB_REFERENCE).empty()) GTEST_SKIP() << "stereo_calib.cpp not found in opencv-doc";
    const auto t0 = std::chrono::steady_clock::now();
    const ReferenceRun ref = runReference(dir_);
    const auto t1 = std::chrono::steady_clock::now();

    // The sample's camera model, no rejection: the same computation, the same numbers.
    CalibrationSettings same;
    same.pattern = {PatternKind::kChessboard, 9, 6, 0.025};
    same.model = CameraModel::kOpenCvSample;
    same.rejectOutliers = false;
    const CalibrationReport a = calibratorWith(same).calibrate();
    // Our defaults: each camera its own model, outlier views rejected.
    CalibrationSettings defaults;
    defaults.pattern = same.pattern;
    defaults.model = CameraModel::kIndependent;
    const CalibrationReport b = calibratorWith(defaults).calibrate();
    const auto t2 = std::chrono::steady_clock::now();

    std::printf("stereo_calib sample: %d pairs, RMS %.4f px, epipolar %.4f px (%.1f s)\n", ref.pairs, ref.rms,
                ref.epipolar, std::chrono::duration<double>(t1 - t0).count());
    std::printf("ours, sample model:  %d views, RMS %.4f px, epipolar %.4f px, rectified rows RMS %.4f px\n",
                a.usedViews, a.stereoRmsPx, a.epipolarErrorPx, a.rectifiedRowRmsPx);
    std::printf("ours, defaults:      %d views (%d rejected), RMS %.4f px, epipolar %.4f px, rows RMS %.4f px"
                " (both %.1f s)\n%s",
                b.usedViews, b.rejectedViews, b.stereoRmsPx, b.epipolarErrorPx, b.rectifiedRowRmsPx,
                std::chrono::duration<double>(t2 - t1).count(), b.summary().c_str());
    EXPECT_EQ(ref.pairs, 13);
    EXPECT_EQ(a.usedViews, 13);
    for (const CalibrationReport* r : {&a, &b}) {
        EXPECT_LE(r->stereoRmsPx, 1.02 * ref.rms);
        EXPECT_LE(r->epipolarErrorPx, 1.02 * ref.epipolar);
    }
    EXPECT_NEAR(a.stereoRmsPx, ref.rms, 1e-5);  // printed with 6 digits
    EXPECT_NEAR(a.epipolarErrorPx, ref.epipolar, 1e-5);
    // left02 is the known bad view of this set (OpenCV's own calibration.yml shows it).
    ASSERT_EQ(b.rejectedViews, 1);
    for (const ViewReport& v : b.views) {
        if (!v.used) {
            EXPECT_EQ(v.label, "left02.jpg") << v.note;
        }
    }

    // The sample's own output files load through our pair reader and agree with ours.
    const StereoCalibration sample =
        loadStereoCalibrationPair((dir_ / "intrinsics.yml").string(), (dir_ / "extrinsics.yml").string(), {640, 480, 0.025});
    EXPECT_NEAR(sample.rig.left.fx, a.calibration.rig.left.fx, 1e-6 * sample.rig.left.fx);
    EXPECT_NEAR(sample.rig.right.cx, a.calibration.rig.right.cx, 1e-6 * sample.rig.right.cx);
    EXPECT_NEAR(sample.rig.leftToRight.T[0], a.calibration.rig.leftToRight.T[0], 1e-6);
    EXPECT_EQ(sample.rig.left.dist[7] != 0, true);  // the rational k6 the sample fits
}

TEST_F(SampleData, WrittenFilesLoadBackInOpenCv) {
    CalibrationSettings s;
    s.pattern = {PatternKind::kChessboard, 9, 6, 0.025};
    const CalibrationReport r = calibratorWith(s).calibrate();
    const StereoCalibration& c = r.calibration;
    for (const char* name : {"written.yml", "written.xml"}) {
        const std::string path = (dir_ / name).string();
        saveStereoCalibration(c, path);
        cv::FileStorage fs(path, cv::FileStorage::READ);
        ASSERT_TRUE(fs.isOpened()) << path;
        cv::Mat K1, D1, K2, D2, R, T, R1, P2;
        fs["K1"] >> K1;
        fs["D1"] >> D1;
        fs["K2"] >> K2;
        fs["D2"] >> D2;
        fs["R"] >> R;
        fs["T"] >> T;
        fs["R1"] >> R1;
        fs["P2"] >> P2;
        EXPECT_EQ(int(fs["image_width"]), 640);
        EXPECT_EQ(int(fs["image_height"]), 480);
        EXPECT_EQ(K1.at<double>(0, 0), c.rig.left.fx);
        EXPECT_EQ(K2.at<double>(1, 2), c.rig.right.cy);
        EXPECT_EQ(D2.at<double>(0, 0), c.rig.right.dist[0]);
        EXPECT_EQ(T.at<double>(0), c.rig.leftToRight.T[0]);
        EXPECT_EQ(double(fs["rms"]), r.stereoRmsPx);
        // OpenCV, given the matrices it read, rectifies exactly as stored.
        cv::Mat R1b, R2b, P1b, P2b, Qb;
        cv::stereoRectify(K1, D1, K2, D2, cv::Size(640, 480), R, T, R1b, R2b, P1b, P2b, Qb, cv::CALIB_ZERO_DISPARITY, -1);
        EXPECT_LT(cv::norm(R1b, R1, cv::NORM_INF), 1e-12);
        EXPECT_LT(cv::norm(P2b, P2, cv::NORM_INF), 1e-9);
        // And our loader takes it back exactly.
        const StereoCalibration back = loadStereoCalibration(path, {640, 480});
        EXPECT_EQ(back.rig.leftToRight.R, c.rig.leftToRight.R);
    }
}

TEST_F(SampleData, InputsFromFoldersListsAndGzip) {
    // left/ and right/ sub-folders with equal names, one image gzip-compressed.
    const fs::path tree = dir_ / "tree";
    fs::create_directories(tree / "left");
    fs::create_directories(tree / "right");
    for (int i : {1, 3, 4}) {
        char n[32];
        std::snprintf(n, sizeof n, "%02d.png", i);
        char l[32], r[32];
        std::snprintf(l, sizeof l, "left%02d.jpg", i);
        std::snprintf(r, sizeof r, "right%02d.jpg", i);
        cv::imwrite((tree / "left" / n).string(), cv::imread((dir_ / l).string(), cv::IMREAD_GRAYSCALE));
        cv::imwrite((tree / "right" / n).string(), cv::imread((dir_ / r).string(), cv::IMREAD_GRAYSCALE));
    }
    const auto nested = imagePairsFromFolder(tree.string());
    ASSERT_EQ(nested.size(), 3u);
    EXPECT_EQ(fs::path(nested[1].right).filename(), "03.png");
    // The flat sample folder itself: leftNN/rightNN.
    EXPECT_EQ(imagePairsFromFolder(dir_.string()).size(), 13u);

    const std::string original = (dir_ / "left05.jpg").string();
    const std::string gz = (dir_ / "tree" / "left05.jpg.gz").string();
    {
        std::ifstream in(original, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), {});
        gzFile f = gzopen(gz.c_str(), "wb");
        ASSERT_TRUE(f);
        ASSERT_EQ(gzwrite(f, bytes.data(), unsigned(bytes.size())), int(bytes.size()));
        gzclose(f);
    }
    const cv::Mat a = loadGreyImage(original);
    const cv::Mat b = loadGreyImage((dir_ / "tree" / "left05.jpg").string());  // falls back to .gz
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
    EXPECT_THROW(loadGreyImage((dir_ / "nothing.png").string()), std::runtime_error);

    // A list with an odd number of names is refused with its line.
    const std::string odd = (dir_ / "odd.xml").string();
    std::ofstream(odd) << "<?xml version=\"1.0\"?>\n<opencv_storage>\n<imagelist>\n\"left01.jpg\"\n\"right01.jpg\"\n"
                          "\"left02.jpg\"\n</imagelist>\n</opencv_storage>\n";
    try {
        imagePairsFromList(odd);
        ADD_FAILURE() << "odd list accepted";
    } catch (const FileFormatError& e) {
        EXPECT_NE(std::string(e.what()).find("odd.xml:3: key 'imagelist'"), std::string::npos) << e.what();
    }
}

TEST_F(SampleData, ToolCalibratesAndChecksFiles) {
    const std::string out = (dir_ / "tool.yml").string();
    const std::string cmd = "'" ST_CALIBRATE_TOOL "' --list '" + (dir_ / "stereo_calib.xml").string() +
                            "' --square 0.025 --output '" + out + "' > '" + (dir_ / "tool.txt").string() + "' 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(dir_ / "tool.txt");
    const std::string text = readText(dir_ / "tool.txt");
    EXPECT_NE(text.find("detect    [##############################]  13/13"), std::string::npos) << text;
    EXPECT_NE(text.find("rejected in round 1"), std::string::npos) << text;
    const StereoCalibration c = loadStereoCalibration(out, {640, 480});
    EXPECT_NEAR(std::hypot(c.rig.leftToRight.T[0], c.rig.leftToRight.T[1]), 0.0834, 0.001);

    // A damaged file: exit status 1 and the line of the fault.
    std::string bad = readText(out);
    bad.replace(bad.find("image_width: 640"), 16, "image_width: -640");
    std::ofstream(dir_ / "bad.yml") << bad;
    const std::string check = "'" ST_CALIBRATE_TOOL "' --check '" + (dir_ / "bad.yml").string() + "' > '" +
                              (dir_ / "check.txt").string() + "' 2>&1";
    const int status = std::system(check.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_NE(readText(dir_ / "check.txt").find("bad.yml:5: key 'image_width'"), std::string::npos)
        << readText(dir_ / "check.txt");
    EXPECT_EQ(WEXITSTATUS(std::system(("'" ST_CALIBRATE_TOOL "' --bogus 1 > /dev/null 2>&1")) ), 2);
}

// Live capture through two real replay cameras (capture's ImageFolderSource over the
// sample folder): the same views, and so the same calibration, as from the list.
TEST_F(SampleData, LiveCaptureFromTwoReplayCameras) {
    ReplayOptions o;
    o.realTime = false;
    o.epoch = std::make_shared<ReplayEpoch>();
    ImageFolderSource left(dir_.string(), "left*.jpg", o), right(dir_.string(), "right*.jpg", o);
    CalibrationSettings s;
    s.pattern = {PatternKind::kChessboard, 9, 6, 0.025};
    StereoCalibrator calibrator(s);
    LiveCaptureOptions live;
    live.views = 20;
    live.minBoardMotionPx = 5;
    const LiveCaptureResult res = captureCalibrationViews(left, right, calibrator, live);
    EXPECT_EQ(res.error, 0);
    EXPECT_EQ(res.pairs, 13u);
    EXPECT_EQ(res.views, 13);
    const CalibrationReport fromLive = calibrator.calibrate();
    const CalibrationReport fromList = calibratorWith(s).calibrate();
    EXPECT_NEAR(fromLive.stereoRmsPx, fromList.stereoRmsPx, 1e-9);
    EXPECT_NEAR(fromLive.calibration.rig.leftToRight.T[0], fromList.calibration.rig.leftToRight.T[0], 1e-12);
}

TEST(ProgressBar, RendersCountsAndBars) {
    EXPECT_EQ(ProgressBar::render({"detect", 13, 26}, 10), "detect    [#####-----]  13/26");
    EXPECT_EQ(ProgressBar::render({"calibrate", 0, 0}, 4), "calibrate [----]   0/0");
    EXPECT_EQ(ProgressBar::render({"capture", 30, 20}, 4), "capture   [####]  30/20");
}

}  // namespace
}  // namespace st
