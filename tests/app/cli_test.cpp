// The stereotrack command-line tool as a user runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "daemon_process.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct CliRun {
    int code;
    std::string out, err;
};

// Runs several invocations at once (each program start costs ~0.3 s of dynamic linking
// of OpenCV's libraries; in parallel the test stays short on a loaded machine).
std::vector<CliRun> runAll(const std::vector<std::vector<std::string>>& invocations) {
    const fs::path dir = fs::temp_directory_path() / ("st-cli-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::vector<std::unique_ptr<test::ChildProcess>> children;
    for (size_t i = 0; i < invocations.size(); ++i) {
        std::vector<std::string> argv = {STEREOTRACK_CLI_PATH};
        argv.insert(argv.end(), invocations[i].begin(), invocations[i].end());
        children.push_back(std::make_unique<test::ChildProcess>(
            argv, std::vector<std::string>{"XDG_CACHE_HOME=" + (fs::temp_directory_path() / "st-cli-cache").string()},
            (dir / ("err" + std::to_string(i))).string(), (dir / ("out" + std::to_string(i))).string()));
    }
    auto slurp = [](const fs::path& f) {
        std::ifstream in(f);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    std::vector<CliRun> runs;
    for (size_t i = 0; i < children.size(); ++i) {
        const int code = children[i]->wait(60000);
        runs.push_back({code, slurp(dir / ("out" + std::to_string(i))), slurp(dir / ("err" + std::to_string(i)))});
    }
    children.clear();
    fs::remove_all(dir);
    return runs;
}

CliRun run(const std::vector<std::string>& args) { return runAll({args})[0]; }

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

TEST(Cli, VersionAndHelpEverywhere) {
    const std::vector<const char*> commands = {"demo", "replay", "check-config", "bench", "teach", "calibrate", "record"};
    std::vector<std::vector<std::string>> calls = {{"--version"}, {"--help"}, {"frobnicate"}};
    for (const char* cmd : commands) {
        calls.push_back({cmd, "--help"});
        calls.push_back({cmd, "--version"});
    }
    const auto runs = runAll(calls);
    const CliRun& v = runs[0];
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("stereotrack ", 0), 0u) << v.out;
    for (size_t i = 0; i < commands.size(); ++i) {
        const std::string cmd = commands[i];
        const CliRun& h = runs[3 + 2 * i];
        EXPECT_EQ(h.code, 0) << cmd;
        EXPECT_NE(h.out.find("usage: stereotrack " + cmd), std::string::npos) << cmd << ": " << h.out;
        const CliRun& ver = runs[4 + 2 * i];
        EXPECT_EQ(ver.code, 0) << cmd;
        EXPECT_EQ(ver.out, v.out) << cmd;
    }
    const CliRun& h = runs[1];
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("demo"), std::string::npos);
    const CliRun& bad = runs[2];
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("unknown command 'frobnicate'"), std::string::npos) << bad.err;
}

TEST(Cli, DemoPrintsOneJsonObjectPerFramePair) {
    const CliRun r = run({"demo", "--sequence", "test-pattern", "--frames", "12", "--targets", "3"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto l = lines(r.out);
    ASSERT_EQ(l.size(), 12u) << r.out;
    for (size_t i = 0; i < l.size(); ++i) {
        EXPECT_EQ(l[i].rfind("{\"pair\":" + std::to_string(i) + ",", 0), 0u) << l[i];
        EXPECT_EQ(l[i].back(), '}');
        for (const char* name : {"\"name\":\"red\"", "\"name\":\"green\"", "\"name\":\"blue\""})
            EXPECT_NE(l[i].find(name), std::string::npos) << l[i];
        for (const char* key : {"\"state\":", "\"confidence\":", "\"position\":", "\"left\":", "\"right\":"})
            EXPECT_NE(l[i].find(key), std::string::npos) << l[i];
    }
    EXPECT_NE(r.err.find("12 pairs in"), std::string::npos) << r.err;
}

// The default demo: src/render's depth sweep (three balls from 0.5 m to 4 m, a distorted
// rig) rendered into the cache, replayed with its calibration, poses against the truth.
TEST(Cli, DefaultDemoTracksTheRenderedSequenceInThreeD) {
    const CliRun r = run({"demo", "--frames", "24"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto l = lines(r.out);
    ASSERT_EQ(l.size(), 24u) << r.err;
    for (const char* name : {"red_ball", "green_ball", "blue_ball"}) {
        if (std::string(name) != "red_ball") {  // red starts out of the right image
            EXPECT_NE(l[10].find(std::string("\"name\":\"") + name + "\",\"state\":\"tracked\""), std::string::npos)
                << l[10];
        }
        const size_t at = r.err.find(std::string(name) + ": 3-D fix in ");
        ASSERT_NE(at, std::string::npos) << r.err;
        int fixes = 0, of = 0;
        double mean = 0, max = 0;
        ASSERT_EQ(sscanf(r.err.c_str() + at + strlen(name), ": 3-D fix in %d of %d pairs; error vs ground truth mean %lf mm, max %lf mm",
                         &fixes, &of, &mean, &max), 4) << r.err;
        EXPECT_EQ(of, 24);
        // the red ball starts at 0.5 m, half out of the right image: no fix until in view
        EXPECT_GE(fixes, std::string(name) == "red_ball" ? 1 : 24) << name;
        // a few mm at 0.5-4 m with a 12 cm baseline (docs/ACCURACY.md has the stereo figures)
        EXPECT_LT(mean, 25.0) << name << ": " << r.err;
        EXPECT_LT(max, 60.0) << name << ": " << r.err;
    }
}

TEST(Cli, DemoCsvHasHeaderAndARowPerTargetPerPair) {
    const CliRun r = run({"demo", "--sequence", "test-pattern", "--frames", "4", "--targets", "2", "--format", "csv"});
    ASSERT_EQ(r.code, 0) << r.err;
    const auto l = lines(r.out);
    ASSERT_EQ(l.size(), 1u + 4u * 2u);
    EXPECT_EQ(l[0].rfind("pair,time_s,left_seq,right_seq,target,state,confidence,x_m,y_m,z_m", 0), 0u);
    EXPECT_EQ(l[8].rfind("3,", 0), 0u) << l[8];
    const CliRun bad = run({"demo", "--format", "xml"});
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--format: expected jsonl or csv"), std::string::npos);
}

TEST(Cli, CheckConfigOnEveryBoardProfileAndABrokenFile) {
    // Board profiles name /etc paths for the calibration; point them at the self-test one.
    const fs::path dir = fs::temp_directory_path() / ("st-cli-boards-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(STEREOTRACK_SOURCE_DIR "/board")) {
        const fs::path profile = e.path() / "stereotrackd.toml";
        if (!fs::exists(profile)) continue;
        std::ifstream in(profile);
        std::stringstream text;
        text << in.rdbuf();
        std::string t = text.str();
        const size_t at = t.find("[calibration]\nfile = \"");
        ASSERT_NE(at, std::string::npos) << profile;
        const size_t end = t.find('"', at + 22);
        t.replace(at + 22, end - at - 22, STEREOTRACK_SOURCE_DIR "/tests/app/selftest/rig.yml");
        const fs::path copy = dir / (e.path().filename().string() + ".toml");
        std::ofstream(copy) << t;
        files.push_back(copy.string());
    }
    EXPECT_GE(files.size(), 5u);
    std::vector<std::string> args = {"check-config"};
    args.insert(args.end(), files.begin(), files.end());
    const CliRun ok = run(args);
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_EQ(lines(ok.out).size(), files.size()) << ok.out;
    const CliRun bad = run({"check-config", STEREOTRACK_SOURCE_DIR "/tests/app/bad-configs/wrong-type.toml"});
    EXPECT_EQ(bad.code, 78);
    EXPECT_NE(bad.err.find("wrong-type.toml:5:9: camera[0].width: expected an integer"), std::string::npos) << bad.err;
    fs::remove_all(dir);
}

TEST(Cli, ReplayRunsAFiniteConfigToTheEnd) {
    const fs::path dir = fs::temp_directory_path() / ("st-cli-replay-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "r.toml") << "[[camera]]\nname = \"l\"\nsource = \"test-pattern\"\nframes = 25\n"
                                     "[[camera]]\nname = \"r\"\nsource = \"test-pattern\"\nframes = 25\n"
                                     "[calibration]\nfile = \"" STEREOTRACK_SOURCE_DIR "/tests/app/selftest/rig.yml\"\n"
                                     "[[target]]\nname = \"red\"\nrgb = [220, 30, 30]\n[output.jsonl]\n";
    const CliRun r = run({"replay", (dir / "r.toml").string()});
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lines(r.out).size(), 25u);  // every frame, none dropped
    std::ofstream(dir / "live.toml") << "[[camera]]\nname = \"l\"\nsource = \"v4l2\"\ndevice = \"/dev/video0\"\n"
                                        "[[camera]]\nname = \"r\"\nsource = \"test-pattern\"\n"
                                        "[calibration]\nfile = \"" STEREOTRACK_SOURCE_DIR "/tests/app/selftest/rig.yml\"\n"
                                        "[[target]]\nname = \"red\"\nrgb = [220, 30, 30]\n[output.jsonl]\n";
    const CliRun live = run({"replay", (dir / "live.toml").string()});
    EXPECT_EQ(live.code, 2);
    EXPECT_NE(live.err.find("replay needs finite inputs"), std::string::npos) << live.err;
    fs::remove_all(dir);
}

// The calibrate command is st-calibrate's (tested against OpenCV's stereo_calib in
// calibration_test) inside the CLI: checking a file and refusing bad options here.
TEST(Cli, CalibrateChecksFilesAndNamesItselfInErrors) {
    const std::string rig = STEREOTRACK_SOURCE_DIR "/tests/app/selftest/rig.yml";
    const auto runs = runAll({{"calibrate", "--check", rig, "--size", "640x480"},
                              {"calibrate", "--check", rig, "--size", "320x240"},
                              {"calibrate", "--folder", "/nonexistent", "--output", "x.yml"}});
    EXPECT_EQ(runs[0].code, 0) << runs[0].err;
    EXPECT_NE(runs[0].out.find("valid; 640x480, baseline 0.1000 m"), std::string::npos) << runs[0].out;
    EXPECT_EQ(runs[1].code, 1);
    EXPECT_NE(runs[1].err.find("rig.yml"), std::string::npos) << runs[1].err;
    EXPECT_EQ(runs[2].code, 2);
    EXPECT_NE(runs[2].err.find("stereotrack calibrate: --square"), std::string::npos) << runs[2].err;
}

// Teach as a user does it: click each candy colour on a real photograph (OpenCV's
// smarties.png), paste the printed tables into a configuration and replay the photo
// through the pipeline: every target is found, on a candy of its colour.
TEST(Cli, TeachPrintsTargetsThatThePipelineFinds) {
    const fs::path photo = fs::path(STEREOTRACK_OPENCV_SAMPLES) / "smarties.png";
    if (!fs::exists(photo)) GTEST_SKIP() << photo << " not installed (opencv-doc)";
    struct Candy {
        const char* name;
        int x, y;
        std::vector<std::pair<double, double>> centres;  // every candy of the colour
    };
    const std::vector<Candy> candies = {
        {"red", 33, 228, {{33, 228}, {98, 259}, {287, 213}, {219, 306}}},
        {"green", 268, 117, {{268, 117}, {386, 170}, {13, 344}}},
        {"blue", 377, 81, {{377, 80}, {347, 237}, {294, 320}}},
        {"orange", 205, 211, {{205, 211}, {134, 327}}},
        {"brown", 152, 272, {{152, 272}, {77, 348}}},
    };
    std::vector<std::string> args = {"teach", photo.string()};
    for (const Candy& c : candies) args.push_back(std::string(c.name) + "=" + std::to_string(c.x) + "," + std::to_string(c.y));
    const std::vector<CliRun> runs = runAll({args, {"teach", photo.string(), "red=500,10"}, {"teach", photo.string(), "red"}});
    const CliRun& taught = runs[0];
    ASSERT_EQ(taught.code, 0) << taught.err;
    for (const Candy& c : candies)
        EXPECT_NE(taught.out.find("name = \"" + std::string(c.name) + "\""), std::string::npos) << taught.out;
    EXPECT_EQ(taught.out.find("WARNING"), std::string::npos) << taught.out;
    EXPECT_EQ(runs[1].code, 2);
    EXPECT_NE(runs[1].err.find("red: click (500, 10) is outside the 413x356 image"), std::string::npos) << runs[1].err;
    EXPECT_EQ(runs[2].code, 2);
    EXPECT_NE(runs[2].err.find("expected NAME=X,Y"), std::string::npos) << runs[2].err;

    const fs::path dir = fs::temp_directory_path() / ("st-cli-teach-" + std::to_string(getpid()));
    for (const char* side : {"left", "right"}) {
        fs::create_directories(dir / side);
        for (int i = 0; i < 3; ++i) fs::copy_file(photo, dir / side / ("00000" + std::to_string(i) + ".png"));
    }
    std::string camera;
    for (const char* side : {"left", "right"})
        camera += "[[camera]]\nname = \"" + std::string(side) + "\"\nsource = \"replay\"\ndevice = \"" +
                  (dir / side).string() + "\"\nwidth = 413\nheight = 356\nformat = \"bgr24\"\n";
    // the built-in rig's calibration at the photo's size (the same photo on both sides
    // has no disparity: 2-D only)
    std::ifstream rigIn(STEREOTRACK_SOURCE_DIR "/tests/app/selftest/rig.yml");
    std::stringstream rig;
    rig << rigIn.rdbuf();
    std::string rigText = rig.str();
    const size_t size = rigText.find("image_width: 640\nimage_height: 480");
    ASSERT_NE(size, std::string::npos);
    rigText.replace(size, 34, "image_width: 413\nimage_height: 356");
    std::ofstream(dir / "rig.yml") << rigText;
    std::ofstream(dir / "teach.toml") << camera << "[calibration]\nfile = \"rig.yml\"\n" << taught.out
                                      << "[output.jsonl]\n";
    const CliRun replay = run({"replay", (dir / "teach.toml").string()});
    fs::remove_all(dir);
    ASSERT_EQ(replay.code, 0) << replay.err;
    const auto pairs = lines(replay.out);
    ASSERT_EQ(pairs.size(), 3u) << replay.out;
    for (const Candy& c : candies) {
        SCOPED_TRACE(c.name);
        const std::string& line = pairs.back();
        const size_t at = line.find("\"name\":\"" + std::string(c.name) + "\"");
        ASSERT_NE(at, std::string::npos) << line;
        const size_t left = line.find("\"left\":[", at);
        ASSERT_NE(left, std::string::npos) << line;
        double x = 0, y = 0;
        ASSERT_EQ(sscanf(line.c_str() + left + 8, "%lf,%lf", &x, &y), 2) << line.substr(at, 120);
        double nearest = 1e9;
        for (auto [cx, cy] : c.centres) nearest = std::min(nearest, std::hypot(x - cx, y - cy));
        EXPECT_LT(nearest, 12.0) << "found at " << x << "," << y;
    }
}

}  // namespace
}  // namespace st
