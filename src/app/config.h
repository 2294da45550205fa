#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/pixel_format.h"

namespace st {

// The daemon's configuration (/etc/stereotrack/stereotrackd.toml), validated as a whole
// at start and at every SIGHUP. The TOML file documents every key: see
// board/*/stereotrackd.toml (board/common has every key).

enum class CameraKind : uint8_t { kV4l2, kLibcamera, kAravis, kReplay, kTestPattern };
enum class Profile : uint8_t { kTrack, kServo, kMocap };
enum class LogLevel : uint8_t { kError = 3, kWarning = 4, kNotice = 5, kInfo = 6, kDebug = 7 };

struct CameraConfig {
    std::string name;
    CameraKind kind = CameraKind::kV4l2;
    std::string device;  // /dev/video*, libcamera id, GigE address; or replay path
    int width = 640;
    int height = 480;
    PixelFormat format = PixelFormat::kYuyv;
    int fps = 30;
    int buffers = 4;    // driver buffers (V4L2 mmap / Aravis stream buffers)
    int cpu = -1;       // CPU the capture thread is pinned to; -1: any
    int64_t frames = 0; // test-pattern and replay: frames to deliver, 0 = endless
    bool loop = false;  // replay: start over at the end
    std::string pattern;  // replay folders: file name wildcard, e.g. "left_*.png"
    bool preload = false; // replay: decode every frame at start (no file I/O per frame)
    // realtime: replay and test pattern hand frames over at their frame rate; false: as
    // fast as processing takes them, every frame (the CLI's replay, soak tests).
    bool paced = true;
    int discs = 5;        // test pattern: coloured discs rendered
};

// How a target's colour model is taught: from an RGB sample, from the pixel at a click
// position in the first left frame, or given directly as an HSI window.
struct ColourTeach {
    enum class Kind : uint8_t { kRgb, kClick, kHsi } kind = Kind::kRgb;
    std::array<int, 3> rgb{};        // kRgb
    std::array<int, 2> click{};      // kClick: x, y in the left image
    std::array<double, 2> hue{};     // kHsi: degrees [from, to], may wrap through 0
    std::array<double, 2> saturation{0.0, 1.0};
    std::array<double, 2> intensity{0.0, 1.0};
    int tolerance = 24;              // kRgb/kClick: radius of the taught class
};

struct TargetConfig {
    std::string name;
    ColourTeach colour;
    int minArea = 12;  // pixels; smaller blobs are noise
    // Targets naming the same class share one colour model (the first one's): the
    // tracker then keeps them apart by motion, e.g. two hands of the same skin colour.
    std::string colourClass;
};

struct CanOutputConfig {
    bool enabled = false;
    std::string interface = "can0";
    int node = 1;          // node id carried in every message (0..15)
    int queueDepth = 64;   // frames held when the bus is busy; the oldest are dropped
};

struct SerialOutputConfig {
    bool enabled = false;
    std::string device;
    int baud = 115200;
};

struct JsonlOutputConfig {
    bool enabled = false;
    std::string path = "-";  // "-": standard output
};

struct Config {
    std::string file;  // where it was read from (for messages)
    Profile profile = Profile::kTrack;
    LogLevel logLevel = LogLevel::kInfo;
    int realtimePriority = 0;     // SCHED_FIFO priority of the pipeline threads; 0: off
    int processingCpu = -1;
    int outputCpu = -1;
    int queueDepth = 2;           // frames between capture and processing, per camera
    int statusIntervalMs = 1000;  // STATUS= updates and status file
    std::string statusFile;       // JSON status dump, rewritten every interval; "" = none
    int64_t pairToleranceNs = 5'000'000;
    std::array<CameraConfig, 2> cameras;  // [0] left, [1] right
    std::string calibrationFile;
    std::vector<TargetConfig> targets;
    CanOutputConfig can;
    SerialOutputConfig serial;
    JsonlOutputConfig jsonl;
};

inline constexpr int kMaxTargets = 32;

// A configuration error: what() is "FILE:LINE:COLUMN: KEY: what was expected, what was
// found", ready to print.
class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Reads and validates a configuration file. Relative paths inside it (calibration,
// replay folders) are resolved against the file's folder. Throws ConfigError.
Config loadConfig(const std::string& path);
// The same from text already in memory; `name` is used in messages and to resolve
// relative paths.
Config parseConfig(std::string_view text, const std::string& name);

// Which settings differ in a way that needs a restart rather than a reload (cameras,
// outputs, calibration). Empty when `next` can be applied to a running daemon.
std::vector<std::string> restartNeeded(const Config& running, const Config& next);

const char* toString(CameraKind kind);
const char* toString(Profile profile);

}  // namespace st
