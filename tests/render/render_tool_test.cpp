// stereotrack-render end to end: a short sequence on disk that OpenCV can read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

std::string gTool, gOut;

int run(const std::string& args) { return std::system((gTool + " " + args + " >/dev/null 2>&1").c_str()); }

TEST(RenderTool, WritesImagesCalibrationAndTruth) {
    namespace fs = std::filesystem;
    fs::remove_all(gOut);
    ASSERT_EQ(run("--scenario hands_clap_cross --frames 4 --width 160 --height 120 --threads 2 --labels --out " + gOut), 0);
    for (const char* sub : {"left", "right", "left_labels", "right_labels"}) {
        int files = 0;
        for (const auto& entry : fs::directory_iterator(fs::path(gOut) / sub)) {
            const cv::Mat img = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
            ASSERT_FALSE(img.empty()) << entry.path();
            EXPECT_EQ(img.size(), cv::Size(160, 120));
            ++files;
        }
        EXPECT_EQ(files, 4) << sub;
    }
    cv::FileStorage calib(gOut + "/calibration.yml", cv::FileStorage::READ);
    ASSERT_TRUE(calib.isOpened());
    cv::Mat K1;
    calib["K1"] >> K1;
    EXPECT_NEAR(K1.at<double>(0, 0), 700.0 * 160 / 640, 1e-9);
    auto countLines = [](const std::string& path) {
        std::ifstream in(path);
        int lines = 0;
        for (std::string line; std::getline(in, line);) ++lines;
        return lines;
    };
    // hands_clap_cross: 5 targets, torso, 2 legs, 2 arms.
    EXPECT_EQ(countLines(gOut + "/objects.csv"), 1 + 10);
    EXPECT_EQ(countLines(gOut + "/truth.csv"), 1 + 4 * 10);
    // Every row as wide as the header; a visible pixel is also an own-region pixel, and
    // an own-region pixel a silhouette pixel.
    std::ifstream truth(gOut + "/truth.csv");
    auto cells = [](const std::string& line) {
        std::vector<std::string> out(1);
        for (char ch : line)
            if (ch == ',')
                out.emplace_back();
            else
                out.back().push_back(ch);
        return out;
    };
    std::string line;
    ASSERT_TRUE(std::getline(truth, line));
    const std::vector<std::string> header = cells(line);
    auto column = [&](const std::string& name) {
        return size_t(std::find(header.begin(), header.end(), name) - header.begin());
    };
    int rows = 0;
    while (std::getline(truth, line)) {
        const std::vector<std::string> row = cells(line);
        ASSERT_EQ(row.size(), header.size()) << line;
        for (const char* cam : {"left", "right"}) {
            const std::string c(cam);
            const int silhouette = std::stoi(row.at(column(c + "_silhouette_px")));
            const int visible = std::stoi(row.at(column(c + "_visible_px")));
            const int own = std::stoi(row.at(column(c + "_own_px")));
            EXPECT_LE(visible, own) << line;
            EXPECT_LE(own, silhouette) << line;
        }
        ++rows;
    }
    EXPECT_EQ(rows, 4 * 10);
}

TEST(RenderTool, RefusesBadArgumentsWithAMessage) {
    EXPECT_NE(run("--scenario nope --out " + gOut + "/x"), 0);
    EXPECT_NE(run("--scenario three_merge"), 0);
    EXPECT_NE(run("--scenario three_merge --frames ten --out " + gOut), 0);
    EXPECT_NE(run("--bogus"), 0);
    EXPECT_EQ(run("--list"), 0);
}

}  // namespace

int main(int argc, char** argv) {
    testing::InitGoogleTest(&argc, argv);
    if (argc < 3) {
        std::fprintf(stderr, "usage: render_tool_test TOOL OUTDIR\n");
        return 2;
    }
    gTool = argv[1];
    gOut = argv[2];
    return RUN_ALL_TESTS();
}
