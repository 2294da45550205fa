#include "app/config.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace st {
namespace {

namespace fs = std::filesystem;

const char kValid[] = R"(# a complete configuration
[daemon]
profile = "servo"
log_level = "debug"
realtime_priority = 20
queue_depth = 3

[[camera]]
name = "left"
source = "v4l2"
device = "/dev/stereotrack-left"
width = 640
height = 480
format = "yuyv"
fps = 60
cpu = 1

[[camera]]
name = "right"
source = "v4l2"
device = "/dev/stereotrack-right"
format = "yuyv"
fps = 60

[calibration]
file = "stereo.yml"

[[target]]
name = "red"
rgb = [220, 30, 30]
tolerance = 30

[[target]]
name = "green"
click = [320, 240]

[[target]]
name = "blue"
hsi = { hue = [200, 250], saturation = [0.4, 1.0] }

[output.can]
interface = "can0"
node = 2

[output.jsonl]
path = "poses.jsonl"
)";

class ConfigTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("st-config-test-" + std::to_string(getpid()));
        fs::create_directories(dir_);
        std::ofstream(dir_ / "stereo.yml") << "%YAML:1.0\n";
        name_ = (dir_ / "stereotrackd.toml").string();
    }
    void TearDown() override { fs::remove_all(dir_); }

    // Replaces the first occurrence of `from` in the valid file by `to`.
    std::string edited(const std::string& from, const std::string& to) const {
        std::string text = kValid;
        const size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return text.replace(at, from.size(), to);
    }
    // Parses `text`, expecting a ConfigError whose message contains every piece.
    void expectError(const std::string& text, std::initializer_list<std::string> pieces) const {
        try {
            parseConfig(text, name_);
            ADD_FAILURE() << "accepted:\n" << text;
        } catch (const ConfigError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.rfind(name_, 0), 0u) << "message does not start with the file: " << what;
            for (const auto& p : pieces) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
        }
    }

    fs::path dir_;
    std::string name_;
};

TEST_F(ConfigTest, ValidFileReadsEveryKey) {
    const Config c = parseConfig(kValid, name_);
    EXPECT_EQ(c.profile, Profile::kServo);
    EXPECT_EQ(c.logLevel, LogLevel::kDebug);
    EXPECT_EQ(c.realtimePriority, 20);
    EXPECT_EQ(c.queueDepth, 3);
    EXPECT_EQ(c.cameras[0].name, "left");
    EXPECT_EQ(c.cameras[0].kind, CameraKind::kV4l2);
    EXPECT_EQ(c.cameras[0].device, "/dev/stereotrack-left");
    EXPECT_EQ(c.cameras[0].fps, 60);
    EXPECT_EQ(c.cameras[0].cpu, 1);
    EXPECT_EQ(c.cameras[1].cpu, -1);
    EXPECT_EQ(c.cameras[1].width, 640);  // default
    EXPECT_EQ(c.calibrationFile, (dir_ / "stereo.yml").string());  // relative to the file
    ASSERT_EQ(c.targets.size(), 3u);
    EXPECT_EQ(c.targets[0].colour.kind, ColourTeach::Kind::kRgb);
    EXPECT_EQ(c.targets[0].colour.rgb, (std::array<int, 3>{220, 30, 30}));
    EXPECT_EQ(c.targets[0].colour.tolerance, 30);
    EXPECT_EQ(c.targets[1].colour.kind, ColourTeach::Kind::kClick);
    EXPECT_EQ(c.targets[1].colour.click, (std::array<int, 2>{320, 240}));
    EXPECT_EQ(c.targets[2].colour.kind, ColourTeach::Kind::kHsi);
    EXPECT_DOUBLE_EQ(c.targets[2].colour.hue[1], 250);
    EXPECT_DOUBLE_EQ(c.targets[2].colour.intensity[1], 1.0);  // default
    EXPECT_TRUE(c.can.enabled);
    EXPECT_EQ(c.can.node, 2);
    EXPECT_FALSE(c.serial.enabled);
    EXPECT_TRUE(c.jsonl.enabled);
    EXPECT_EQ(c.jsonl.path, (dir_ / "poses.jsonl").string());
}

TEST_F(ConfigTest, MissingFile) {
    try {
        loadConfig((dir_ / "nope.toml").string());
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("nope.toml: cannot open"), std::string::npos) << e.what();
    }
}

TEST_F(ConfigTest, SyntaxErrorNamesLineAndColumn) {
    expectError(edited("fps = 60\ncpu = 1", "fps = 60\ncpu = = 1"), {":16:7:", "TOML syntax"});
}

TEST_F(ConfigTest, UnknownKeyIsATypo) {
    expectError(edited("fps = 60\ncpu", "fsp = 60\ncpu"), {":15:1:", "camera[0].fsp", "unknown key", "fps"});
}

TEST_F(ConfigTest, WrongType) {
    expectError(edited("width = 640", "width = \"640\""), {":12:9:", "camera[0].width", "expected an integer from 16 to 8192", "got a string \"640\""});
}

TEST_F(ConfigTest, OutOfRange) {
    expectError(edited("fps = 60", "fps = 0"), {":15:7:", "camera[0].fps", "from 1 to 1000", "got an integer 0"});
    expectError(edited("realtime_priority = 20", "realtime_priority = 120"), {":5:", "daemon.realtime_priority", "0 to 99"});
}

TEST_F(ConfigTest, MissingRequiredKey) {
    expectError(edited("device = \"/dev/stereotrack-right\"\n", ""), {"camera[1]", "missing key 'device'", "a string"});
}

TEST_F(ConfigTest, UnknownEnumValue) {
    expectError(edited("source = \"v4l2\"", "source = \"usb\""), {":10:10:", "camera[0].source", "one of \"v4l2\", \"libcamera\"", "got a string \"usb\""});
    expectError(edited("format = \"yuyv\"", "format = \"mjpeg\""), {"camera[0].format", "expected a pixel format", "\"mjpeg\""});
}

TEST_F(ConfigTest, WrongNumberOfCameras) {
    const std::string text = edited("[[camera]]\nname = \"right\"", "[[cameraX]]\nname = \"right\"");
    expectError(text, {"camera", "expected exactly two [[camera]] tables", "got 1 entries"});
}

TEST_F(ConfigTest, DuplicateNames) {
    expectError(edited("name = \"right\"", "name = \"left\""), {"camera[1].name", "different from camera[0]"});
    expectError(edited("name = \"green\"", "name = \"red\""), {"target[1].name", "unique", "target[0]"});
}

TEST_F(ConfigTest, TargetNeedsExactlyOneColour) {
    expectError(edited("click = [320, 240]", "min_area = 5"), {"target[1]", "no colour", "rgb = [r, g, b]"});
    expectError(edited("click = [320, 240]", "click = [320, 240]\nrgb = [1, 2, 3]"), {"target[1]", "more than one colour"});
}

TEST_F(ConfigTest, ArrayShapeAndElementRange) {
    expectError(edited("rgb = [220, 30, 30]", "rgb = [220, 30]"), {"target[0].rgb", "an array of 3 integers from 0 to 255", "of 2"});
    expectError(edited("rgb = [220, 30, 30]", "rgb = [220, 300, 30]"), {"target[0].rgb[1]", "got an integer 300"});
    expectError(edited("hue = [200, 250]", "hue = [200, 450]"), {"target[2].hsi.hue[1]", "from 0 to 360"});
}

TEST_F(ConfigTest, CalibrationFileMustBeReadable) {
    expectError(edited("file = \"stereo.yml\"", "file = \"missing.yml\""), {":26:8:", "calibration.file", "cannot read", "missing.yml"});
}

TEST_F(ConfigTest, FormatAlignment) {
    expectError(edited("width = 640", "width = 641"), {"camera[0]", "multiples of 2", "yuyv", "641x480"});
}

TEST_F(ConfigTest, OutputSettings) {
    expectError(edited("interface = \"can0\"", "interface = \"a-very-long-interface-name\""), {"output.can.interface", "at most 15 characters"});
    expectError(edited("node = 2", "node = 16"), {"output.can.node", "from 0 to 15"});
    std::string text = edited("[output.can]\ninterface = \"can0\"\nnode = 2\n", "[output.serial]\ndevice = \"/dev/ttyAMA0\"\nbaud = 12345\n");
    expectError(text, {"output.serial.baud", "standard baud rate", "12345"});
}

TEST_F(ConfigTest, NoOutputOrNoTarget) {
    std::string text = edited("[output.can]\ninterface = \"can0\"\nnode = 2\n", "");
    text = text.substr(0, text.find("[output.jsonl]"));
    expectError(text, {"no output enabled"});
    std::string noTargets = kValid;
    noTargets = noTargets.substr(0, noTargets.find("[[target]]")) + noTargets.substr(noTargets.find("[output.can]"));
    expectError(noTargets, {"no [[target]]"});
}

TEST_F(ConfigTest, ReloadTellsWhatNeedsARestart) {
    const Config a = parseConfig(kValid, name_);
    const Config sameButTargets = parseConfig(edited("tolerance = 30", "tolerance = 40"), name_);
    EXPECT_TRUE(restartNeeded(a, sameButTargets).empty());
    const Config otherFps = parseConfig(edited("fps = 60", "fps = 30"), name_);
    ASSERT_EQ(restartNeeded(a, otherFps).size(), 1u);
    EXPECT_EQ(restartNeeded(a, otherFps)[0], "camera[0]");
}

}  // namespace
}  // namespace st
