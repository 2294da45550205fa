// Every file in tests/app/bad-configs is a malformed configuration whose first line
// says which message (file position, key, what was expected) stereotrackd must give.
// The daemon must refuse it: `stereotrackd --check` and a normal start both exit 78.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "daemon_process.h"

namespace st {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> badConfigs() {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(STEREOTRACK_APP_TEST_DIR "/bad-configs"))
        if (e.path().extension() == ".toml") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

class BadConfig : public ::testing::TestWithParam<std::string> {};

TEST_P(BadConfig, RefusedWithAClearMessage) {
    const std::string file = GetParam();
    std::string expect;
    std::getline(std::ifstream(file) >> std::ws, expect);
    ASSERT_EQ(expect.rfind("# expect: ", 0), 0u) << file << " has no '# expect:' line";
    expect = expect.substr(10);
    const std::string errPath = fs::temp_directory_path() / ("st-bad-config-" + std::to_string(getpid()));
    for (bool check : {true, false}) {
        std::vector<std::string> argv = {STEREOTRACKD_PATH, "--config", file};
        if (check) argv.push_back("--check");
        test::ChildProcess daemon(argv, {}, errPath);
        EXPECT_EQ(daemon.wait(20000), 78) << file;  // generous: a loaded CI machine
        const std::string err = daemon.stderrText();
        EXPECT_NE(err.find("<3>" + file + (expect[0] == ':' ? "" : ":")), std::string::npos)
            << "message does not start with the file name: " << err;
        EXPECT_NE(err.find(expect), std::string::npos) << "want: " << expect << "\ngot:  " << err;
    }
    fs::remove(errPath);
}

INSTANTIATE_TEST_SUITE_P(Files, BadConfig, ::testing::ValuesIn(badConfigs()),
                         [](const auto& info) {
                             std::string n = fs::path(info.param).stem().string();
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

TEST(BadConfigFiles, AtLeastTwentyCases) { EXPECT_GE(badConfigs().size(), 20u); }

}  // namespace
}  // namespace st
