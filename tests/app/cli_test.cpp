// The stereotrack command-line tool as a user runs it.
#include <gtest/gtest.h>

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

CliRun run(const std::vector<std::string>& args) {
    const fs::path dir = fs::temp_directory_path() / ("st-cli-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::vector<std::string> argv = {STEREOTRACK_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    int code;
    {
        test::ChildProcess p(argv, {}, (dir / "err").string(), (dir / "out").string());
        code = p.wait(60000);
    }
    auto slurp = [](const fs::path& f) {
        std::ifstream in(f);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    CliRun r{code, slurp(dir / "out"), slurp(dir / "err")};
    fs::remove_all(dir);
    return r;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

TEST(Cli, VersionAndHelpEverywhere) {
    const CliRun v = run({"--version"});
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("stereotrack ", 0), 0u) << v.out;
    for (const char* cmd : {"demo", "replay", "check-config", "bench", "teach", "calibrate", "record"}) {
        const CliRun h = run({cmd, "--help"});
        EXPECT_EQ(h.code, 0) << cmd;
        EXPECT_NE(h.out.find(std::string("usage: stereotrack ") + cmd), std::string::npos) << cmd << ": " << h.out;
        const CliRun ver = run({cmd, "--version"});
        EXPECT_EQ(ver.code, 0) << cmd;
        EXPECT_EQ(ver.out, v.out) << cmd;
    }
    const CliRun h = run({"--help"});
    EXPECT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("demo"), std::string::npos);
    const CliRun bad = run({"frobnicate"});
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("unknown command 'frobnicate'"), std::string::npos) << bad.err;
}

TEST(Cli, DemoPrintsOneJsonObjectPerFramePair) {
    const CliRun r = run({"demo", "--frames", "12", "--targets", "3"});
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

TEST(Cli, DemoCsvHasHeaderAndARowPerTargetPerPair) {
    const CliRun r = run({"demo", "--frames", "4", "--targets", "2", "--format", "csv"});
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

}  // namespace
}  // namespace st
