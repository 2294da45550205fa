// Our FileStorage subset against cv::FileStorage, both ways, on random documents and on
// the real files shipped with opencv-doc.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <random>

#include "stereo/calibration_file.h"
#include "stereo/file_storage.h"
#include "stereo_test_util.h"

namespace st {
namespace {

const std::string kSamples = STEREOTRACK_OPENCV_SAMPLES;

cv::Mat randomMatrix(std::mt19937_64& rng, int depth) {
    const int rows = 1 + int(rng() % 6), cols = 1 + int(rng() % 6);
    cv::Mat m(rows, cols, depth);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const double v = u(rng) * std::pow(10.0, int(rng() % 24) - 12);
            switch (depth) {
                case CV_64F: m.at<double>(r, c) = (rng() % 5 == 0) ? std::round(v * 1e12) : v; break;
                case CV_32F: m.at<float>(r, c) = float(v); break;
                default: m.at<int>(r, c) = int(rng() % 2000001) - 1000000;
            }
        }
    return m;
}

void expectSameMatrix(const cv::Mat& cvm, const FsMatrix& ours) {
    ASSERT_EQ(ours.rows, cvm.rows);
    ASSERT_EQ(ours.cols, cvm.cols);
    cv::Mat d;
    cvm.convertTo(d, CV_64F);
    for (int r = 0; r < cvm.rows; ++r)
        for (int c = 0; c < cvm.cols; ++c) EXPECT_EQ(ours.data[r * cvm.cols + c], d.at<double>(r, c));
}

// cv::FileStorage writes; we read. Every number must come back bit for bit.
TEST(FileStorageDifferential, WeReadWhatOpenCvWrites) {
    std::mt19937_64 rng(99);
    for (const char* ext : {".yml", ".xml"}) {
        for (int trial = 0; trial < 20; ++trial) {
            const std::string path = test::scratchDir() + "/st_cvwrite_" + std::to_string(trial) + ext;
            std::vector<cv::Mat> mats;
            std::vector<double> reals;
            {
                cv::FileStorage fs(path, cv::FileStorage::WRITE);
                fs << "count" << int(trial * 1000 - 7);
                fs << "label" << std::string("pair ") + std::to_string(trial);
                fs << "list" << std::vector<std::string>{"left01.jpg", "right01.jpg"};
                for (int i = 0; i < 6; ++i) {
                    mats.push_back(randomMatrix(rng, i % 3 == 0 ? CV_64F : i % 3 == 1 ? CV_32F : CV_32S));
                    fs << "m" + std::to_string(i) << mats.back();
                    reals.push_back(std::ldexp(double(rng() % (1ull << 52)), int(rng() % 80) - 60));
                    fs << "r" + std::to_string(i) << reals.back();
                }
            }
            const FsDocument doc = readFileStorage(path);
            EXPECT_EQ(doc.root.find("count")->integer, trial * 1000 - 7);
            EXPECT_EQ(doc.root.find("label")->text, "pair " + std::to_string(trial));
            ASSERT_EQ(doc.root.find("list")->items.size(), 2u);
            EXPECT_EQ(doc.root.find("list")->items[1].text, "right01.jpg");
            for (int i = 0; i < 6; ++i) {
                const std::string key = "m" + std::to_string(i);
                SCOPED_TRACE(path + " " + key);
                expectSameMatrix(mats[i], toMatrix(doc, *doc.root.find(key), key));
                EXPECT_EQ(doc.root.find("r" + std::to_string(i))->real, reals[i]);
            }
        }
    }
}

// We write; cv::FileStorage reads. Again bit for bit, in both formats.
TEST(FileStorageDifferential, OpenCvReadsWhatWeWrite) {
    std::mt19937_64 rng(123);
    for (StorageFormat format : {StorageFormat::kYaml, StorageFormat::kXml}) {
        for (int trial = 0; trial < 20; ++trial) {
            FileStorageWriter w(format);
            w.comment("written by stereotrack");
            w.integer("count", trial - 10);
            w.string("label", "a <label> & \"quotes\"");
            std::vector<cv::Mat> mats;
            for (int i = 0; i < 5; ++i) {
                mats.push_back(randomMatrix(rng, CV_64F));
                w.matrix("m" + std::to_string(i), mats.back().rows, mats.back().cols,
                         std::vector<double>(mats.back().begin<double>(), mats.back().end<double>()));
            }
            w.real("pi", M_PI);
            const std::string path = test::scratchDir() + "/st_ourwrite_" + std::to_string(trial) +
                                     (format == StorageFormat::kXml ? ".xml" : ".yml");
            writeFileAtomically(path, w.finish());
            cv::FileStorage fs(path, cv::FileStorage::READ);
            ASSERT_TRUE(fs.isOpened());
            EXPECT_EQ(int(fs["count"]), trial - 10);
            EXPECT_EQ(std::string(fs["label"]), "a <label> & \"quotes\"");
            EXPECT_EQ(double(fs["pi"]), M_PI);
            for (int i = 0; i < 5; ++i) {
                cv::Mat back;
                fs["m" + std::to_string(i)] >> back;
                ASSERT_EQ(back.type(), CV_64F);
                EXPECT_EQ(cv::norm(back, mats[i], cv::NORM_INF), 0.0) << path;
            }
        }
    }
}

TEST(FileStorageDifferential, CalibrationFileLoadsInOpenCv) {
    const StereoCalibration c = test::makeCalibration();
    for (const char* ext : {".yml", ".xml"}) {
        const std::string path = test::scratchDir() + "/st_calib_cv" + ext;
        saveStereoCalibration(c, path);
        cv::FileStorage fs(path, cv::FileStorage::READ);
        ASSERT_TRUE(fs.isOpened());
        cv::Mat K1, D1, R, T, P2, Q;
        fs["K1"] >> K1;
        fs["D1"] >> D1;
        fs["R"] >> R;
        fs["T"] >> T;
        fs["P2"] >> P2;
        fs["Q"] >> Q;
        EXPECT_EQ(int(fs["image_width"]), 640);
        EXPECT_EQ(K1.at<double>(0, 0), c.rig.left.fx);
        EXPECT_EQ(K1.at<double>(1, 2), c.rig.left.cy);
        ASSERT_EQ(D1.total(), 5u);
        EXPECT_EQ(D1.at<double>(0, 4), c.rig.left.dist[4]);
        EXPECT_EQ(R.at<double>(2, 1), c.rig.leftToRight.R[7]);
        EXPECT_EQ(T.at<double>(0), c.rig.leftToRight.T[0]);
        EXPECT_EQ(P2.at<double>(0, 3), c.rectification->P2[3]);
        EXPECT_EQ(Q.at<double>(3, 2), c.rectification->Q[14]);
        EXPECT_EQ(double(fs["rms"]), c.rms);
    }
}

// The real files in opencv-doc: the same content through both readers.
TEST(FileStorageDifferential, RealOpenCvSampleFiles) {
    for (const char* name : {"intrinsics.yml", "calibration.yml", "stereo_calib.xml", "left_intrinsics.yml"}) {
        const std::string path = kSamples + "/" + name;
        if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent (install opencv-doc)";
        SCOPED_TRACE(path);
        const FsDocument doc = readFileStorage(path);
        cv::FileStorage fs(path, cv::FileStorage::READ);
        ASSERT_TRUE(fs.isOpened());
        size_t compared = 0;
        for (size_t i = 0; i < doc.root.keys.size(); ++i) {
            const std::string& key = doc.root.keys[i];
            const FsNode& node = doc.root.items[i];
            const cv::FileNode cvNode = fs[key];
            if (node.typeId == "opencv-matrix") {
                cv::Mat m;
                cvNode >> m;
                expectSameMatrix(m, toMatrix(doc, node, key));
            } else if (node.isNumber()) {
                EXPECT_EQ(node.real, double(cvNode)) << key;
            } else if (node.kind == FsNode::Kind::kString) {
                EXPECT_EQ(node.text, std::string(cvNode)) << key;
            } else if (node.kind == FsNode::Kind::kSeq) {
                ASSERT_EQ(node.items.size(), cvNode.size()) << key;
                for (size_t j = 0; j < node.items.size(); ++j)
                    EXPECT_EQ(node.items[j].text, std::string(cvNode[int(j)])) << key;
            }
            ++compared;
        }
        EXPECT_GT(compared, 0u);
    }
}

}  // namespace
}  // namespace st
