// stereotrack: the command-line tool. Runs the same pipeline as stereotrackd on
// recorded, rendered or generated input and prints the poses (JSON Lines or CSV).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include <atomic>
#include <fcntl.h>
#include <filesystem>
#include <poll.h>

#include "app/config.h"
#include "app/link_sinks.h"
#ifdef STEREOTRACK_HAVE_RENDER
#include <cmath>
#include "app/rendered_sequence.h"
#endif
#include "capture/netpbm.h"
#include "app/log.h"
#include "app/stages.h"
#include "app/test_pattern_source.h"
#include "app/text_sinks.h"
#include "app/version.h"
#include "core/clock.h"
#ifdef STEREOTRACK_HAVE_CALIB
#include "calib/calibrate_command.h"
#endif
#ifdef STEREOTRACK_HAVE_TEACH
#include "app/teach_command.h"
#include "capture/image_file_decoder.h"
#endif

namespace {

constexpr int kExitUsage = 2;
constexpr int kExitUnavailable = 69;  // EX_UNAVAILABLE
constexpr int kExitConfig = 78;       // EX_CONFIG

const char kUsage[] =
    "usage: stereotrack COMMAND [OPTIONS]   (stereotrack COMMAND --help for its options)\n"
    "\n"
    "commands:\n"
    "  demo           the full pipeline on the built-in default sequence; prints poses\n"
    "  replay         a configured input (replay folders/videos, test pattern) through the\n"
    "                 pipeline as fast as possible, with a progress bar\n"
    "  check-config   validate a stereotrackd configuration file\n"
    "  bench          pipeline throughput and latency on generated frames\n"
    "  teach          colour models from an RGB sample or a click position\n"
    "  calibrate      stereo calibration from chessboard image pairs\n"
    "  record         record both cameras to a replayable folder\n"
    "  --version      print the version\n";

struct Args {
    std::map<std::string, std::string> options;  // --key value / --key=value
    std::vector<std::string> positional;
    bool help = false;
};

// Parses --key value pairs; `flags` are options without a value.
bool parseArgs(int argc, char** argv, int first, const std::vector<std::string>& flags, Args& out) {
    for (int i = first; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            out.help = true;
        } else if (a.rfind("--", 0) == 0) {
            const size_t eq = a.find('=');
            std::string key = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
            if (eq != std::string::npos) {
                out.options[key] = a.substr(eq + 1);
            } else if (std::find(flags.begin(), flags.end(), key) != flags.end()) {
                out.options[key] = "1";
            } else if (i + 1 < argc) {
                out.options[key] = argv[++i];
            } else {
                fprintf(stderr, "stereotrack: option --%s needs a value\n", key.c_str());
                return false;
            }
        } else {
            out.positional.push_back(a);
        }
    }
    return true;
}

long long intOption(const Args& a, const std::string& key, long long fallback) {
    const auto it = a.options.find(key);
    if (it == a.options.end()) return fallback;
    char* end = nullptr;
    const long long v = strtoll(it->second.c_str(), &end, 10);
    if (!end || *end || it->second.empty()) {
        fprintf(stderr, "stereotrack: --%s: expected an integer, got '%s'\n", key.c_str(), it->second.c_str());
        exit(kExitUsage);
    }
    return v;
}
std::string option(const Args& a, const std::string& key, const std::string& fallback) {
    const auto it = a.options.find(key);
    return it == a.options.end() ? fallback : it->second;
}

// The built-in default sequence: the test-pattern rig (five coloured discs circling at
// 1-1.5 m) with its calibration, unpaced so it runs as fast as the pipeline can.
st::Config demoConfig(long long frames, int targets, int fps = 0) {
    st::Config c;
    c.file = "(built-in demo)";
    for (int side = 0; side < 2; ++side) {
        st::CameraConfig& cam = c.cameras[size_t(side)];
        cam.name = side == 0 ? "left" : "right";
        cam.kind = st::CameraKind::kTestPattern;
        cam.fps = fps > 0 ? fps : 30;
        cam.paced = fps > 0;
        cam.frames = frames;
        cam.discs = std::clamp(targets, 1, 8);
    }
    static const char* const kNames[] = {"red", "green", "blue", "yellow", "magenta", "cyan", "orange", "brown"};
    for (int i = 0; i < targets; ++i) {
        st::TargetConfig t;
        t.name = kNames[i % 8];
        const auto rgb = st::TestPatternSource::discColour(i);
        t.colour.rgb = {rgb[0], rgb[1], rgb[2]};
        c.targets.push_back(t);
    }
    return c;
}

// Runs the pipeline to the end of its finite input. Returns the exit code.
int runToEnd(const st::Config& config, std::vector<std::unique_ptr<st::PoseSink>> sinks,
             long long expectedPairs, bool progress, bool summary, bool lossless = true) {
    std::string error;
    auto sources = st::makeSources(config, error);
    if (!sources[0]) {
        fprintf(stderr, "stereotrack: %s\n", error.c_str());
        return 1;
    }
    auto processor = st::makeProcessor(config, error);
    if (!processor) {
        fprintf(stderr, "stereotrack: %s\n", error.c_str());
        return 1;
    }
    st::PipelineOptions options = st::pipelineOptions(config);
    options.lossless = lossless;
    st::Pipeline pipeline(options, std::move(sources), std::move(processor), std::move(sinks));
    if (const int r = pipeline.start(); r < 0) {
        for (int side = 0; side < 2; ++side)
            if (const std::string why = st::startError(pipeline.source(side)); !why.empty())
                fprintf(stderr, "stereotrack: camera[%d]: %s\n", side, why.c_str());
        fprintf(stderr, "stereotrack: cannot start the cameras: %s\n", strerror(-r));
        return 1;
    }
    const int64_t t0 = st::monotonicNs();
    const bool tty = isatty(STDERR_FILENO);
    while (!pipeline.finished()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (progress && tty && expectedPairs > 0) {
            const auto s = pipeline.stats();
            const int done = int(40 * std::min<long long>(expectedPairs, (long long)s.batchesOut) / expectedPairs);
            fprintf(stderr, "\r[%.*s%*s] %llu/%lld pairs", done, "========================================",
                    40 - done, "", (unsigned long long)s.batchesOut, expectedPairs);
        }
    }
    pipeline.stop();
    const double seconds = double(st::monotonicNs() - t0) / 1e9;
    const auto s = pipeline.stats();
    if (getenv("ST_DEBUG_STATS")) fprintf(stderr, "%s\n", st::statusJson(s, 0).c_str());
    if (progress && tty) fputc('\n', stderr);
    if (summary)
        fprintf(stderr, "%llu pairs in %.2f s (%.1f pairs/s); latency p50 %.3f ms p99 %.3f ms; unpaired %llu\n",
                (unsigned long long)s.batchesOut, seconds, double(s.batchesOut) / seconds,
                double(s.latencyP50Ns) / 1e6, double(s.latencyP99Ns) / 1e6, (unsigned long long)s.unpaired);
    return 0;
}

std::unique_ptr<st::PoseSink> outputSink(const Args& a) {
    const std::string format = option(a, "format", "jsonl");
    if (format != "jsonl" && format != "csv") {
        fprintf(stderr, "stereotrack: --format: expected jsonl or csv, got '%s'\n", format.c_str());
        exit(kExitUsage);
    }
    std::string error;
    auto sink = st::openTextSink(format == "csv" ? st::TextFormat::kCsv : st::TextFormat::kJsonl,
                                 option(a, "output", "-"), error);
    if (!sink) {
        fprintf(stderr, "stereotrack: --output: %s\n", error.c_str());
        exit(1);
    }
    return sink;
}

#ifdef STEREOTRACK_HAVE_RENDER
// Compares the poses with the rendered sequence's ground truth as they go out, for the
// demo's closing summary: how many pairs had a 3-D fix per target and how far off.
class TruthSink : public st::PoseSink {
public:
    struct Tally {
        std::vector<std::string> names;
        std::vector<int> fixes;
        std::vector<double> sumError, maxError;
    };
    TruthSink(const st::RenderedSequence& seq, std::shared_ptr<Tally> tally) : seq_(seq), tally_(std::move(tally)) {
        tally_->names = seq.targets;
        tally_->fixes.assign(seq.targets.size(), 0);
        tally_->sumError.assign(seq.targets.size(), 0);
        tally_->maxError.assign(seq.targets.size(), 0);
    }
    int write(const st::PoseBatch& b) override {
        const size_t frame = size_t(b.leftSequence);
        if (frame >= seq_.truth.size()) return 0;
        for (int i = 0; i < b.count && size_t(i) < seq_.targets.size(); ++i) {
            const st::TargetPose& p = b.targets[size_t(i)];
            if (!p.hasPosition) continue;
            const auto& t = seq_.truth[frame][size_t(i)];
            const double e = std::hypot(p.position[0] - t[0], p.position[1] - t[1], p.position[2] - t[2]);
            ++tally_->fixes[size_t(i)];
            tally_->sumError[size_t(i)] += e;
            tally_->maxError[size_t(i)] = std::max(tally_->maxError[size_t(i)], e);
        }
        return 0;
    }
    std::string_view name() const override { return "ground-truth"; }

private:
    const st::RenderedSequence& seq_;
    std::shared_ptr<Tally> tally_;
};
#endif

int cmdDemo(const Args& a) {
    if (a.help) {
        puts("usage: stereotrack demo [--sequence rendered|test-pattern] [--scenario NAME]\n"
             "                        [--frames N] [--targets N] [--format jsonl|csv] [--output FILE]\n"
             "Runs the whole pipeline (capture replay -> pairing -> colour segmentation in search\n"
             "windows -> stereo triangulation -> outputs) on the default sequence and prints one\n"
             "JSON object (or CSV rows) per frame pair: each target's name, 3-D position in\n"
             "metres in the left camera frame, centroids in both images, state and confidence.\n"
             "  rendered (default): src/render's scenario NAME (default depth_sweep: red, green\n"
             "    and blue balls from 0.5 m to 4 m, a distorted 12 cm rig), rendered once into\n"
             "    the cache folder (~/.cache/stereotrack) and replayed from there with its\n"
             "    calibration; the closing summary compares the poses with the ground truth.\n"
             "  test-pattern: --targets N coloured discs circling 1-1.5 m in front of an ideal rig.\n"
             "Defaults: 60 frames (90 for the test pattern), jsonl to stdout.");
        return 0;
    }
#ifdef STEREOTRACK_HAVE_RENDER
    const std::string sequence = option(a, "sequence", "rendered");
#else
    const std::string sequence = option(a, "sequence", "test-pattern");
#endif
    if (sequence != "rendered" && sequence != "test-pattern") {
        fprintf(stderr, "stereotrack demo: --sequence: expected rendered or test-pattern, got '%s'\n", sequence.c_str());
        return kExitUsage;
    }
    const long long frames = intOption(a, "frames", sequence == "rendered" ? 60 : 90);
    const long long targets = intOption(a, "targets", 5);
    if (frames < 1 || targets < 1 || targets > st::kMaxTargets) {
        fprintf(stderr, "stereotrack demo: --frames must be >= 1 and --targets 1..%d\n", st::kMaxTargets);
        return kExitUsage;
    }
    std::vector<std::unique_ptr<st::PoseSink>> sinks;
    sinks.push_back(outputSink(a));
    if (sequence == "test-pattern") return runToEnd(demoConfig(frames, int(targets)), std::move(sinks), frames, true, true);
#ifdef STEREOTRACK_HAVE_RENDER
    const std::string scenario = option(a, "scenario", "depth_sweep");
    const std::string dir = st::renderCacheDir() + "/" + scenario + "-" + std::to_string(frames);
    st::RenderedSequence seq;
    std::string error;
    const int64_t t0 = st::monotonicNs();
    if (!st::renderSequence(scenario, int(frames), 640, 480, dir, seq, error)) {
        fprintf(stderr, "stereotrack demo: --scenario: %s\n", error.c_str());
        return kExitUsage;
    }
    if (st::monotonicNs() - t0 > 100'000'000)
        fprintf(stderr, "rendered %s (%d frame pairs) into %s in %.1f s\n", scenario.c_str(), seq.frames, dir.c_str(),
                double(st::monotonicNs() - t0) / 1e9);
    st::Config config;
    try {
        config = st::loadConfig(seq.config);
    } catch (const st::ConfigError& e) {
        fprintf(stderr, "stereotrack: %s\n", e.what());
        return kExitConfig;
    }
    for (auto& cam : config.cameras) cam.paced = false;
    auto tally = std::make_shared<TruthSink::Tally>();
    sinks.push_back(std::make_unique<TruthSink>(seq, tally));
    const int rc = runToEnd(config, std::move(sinks), seq.frames, true, true);
    if (rc == 0)
        for (size_t i = 0; i < tally->names.size(); ++i)
            fprintf(stderr, "%s: 3-D fix in %d of %d pairs; error vs ground truth mean %.1f mm, max %.1f mm\n",
                    tally->names[i].c_str(), tally->fixes[i], seq.frames,
                    tally->fixes[i] ? 1000 * tally->sumError[i] / tally->fixes[i] : 0.0, 1000 * tally->maxError[i]);
    return rc;
#else
    return kExitUsage;
#endif
}

int cmdReplay(const Args& a) {
    if (a.help || a.positional.empty()) {
        puts("usage: stereotrack replay CONFIG [--format jsonl|csv] [--output FILE]\n"
             "Runs the cameras, calibration and targets of CONFIG (a stereotrackd.toml whose\n"
             "cameras are replay folders/videos or the test pattern with a frame count) through\n"
             "the pipeline as fast as possible, every frame, and prints the poses.");
        return a.help ? 0 : kExitUsage;
    }
    st::Config config;
    try {
        config = st::loadConfig(a.positional[0]);
    } catch (const st::ConfigError& e) {
        fprintf(stderr, "stereotrack: %s\n", e.what());
        return kExitConfig;
    }
    for (auto& cam : config.cameras) {
        if (cam.kind != st::CameraKind::kReplay && !(cam.kind == st::CameraKind::kTestPattern && cam.frames > 0)) {
            fprintf(stderr, "stereotrack replay: %s: camera %s is live (%s); replay needs finite inputs\n",
                    config.file.c_str(), cam.name.c_str(), st::toString(cam.kind));
            return kExitUsage;
        }
        cam.paced = false;
    }
    std::vector<std::unique_ptr<st::PoseSink>> sinks;
    sinks.push_back(outputSink(a));
    return runToEnd(config, std::move(sinks), config.cameras[0].frames, true, true);
}

int cmdCheckConfig(const Args& a) {
    if (a.help || a.positional.empty()) {
        puts("usage: stereotrack check-config FILE...\n"
             "Validates stereotrackd configuration files; prints FILE:LINE:COLUMN: KEY: what\n"
             "was expected for the first problem of each. Exit 0 if all are valid, 78 if not.");
        return a.help ? 0 : kExitUsage;
    }
    int rc = 0;
    for (const auto& file : a.positional) {
        try {
            const st::Config c = st::loadConfig(file);
            printf("%s: valid (%s profile, %zu targets)\n", file.c_str(), st::toString(c.profile), c.targets.size());
        } catch (const st::ConfigError& e) {
            fprintf(stderr, "%s\n", e.what());
            rc = kExitConfig;
        }
    }
    return rc;
}

// A pty pair whose far end is drained by a thread: the serial sink writes real bytes
// into a tty, as it would into a UART, without a device.
class DrainedPty {
public:
    int open() {
        master_ = posix_openpt(O_RDWR | O_NOCTTY);
        if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) return -errno;
        const int slave = ::open(ptsname(master_), O_RDWR | O_NOCTTY);
        if (slave < 0) return -errno;
        drain_ = std::thread([this] {
            char buf[4096];
            while (!stop_.load()) {
                pollfd p{master_, POLLIN, 0};
                if (poll(&p, 1, 50) > 0 && read(master_, buf, sizeof buf) > 0) continue;
            }
        });
        return slave;
    }
    ~DrainedPty() {
        stop_ = true;
        if (drain_.joinable()) drain_.join();
        if (master_ >= 0) close(master_);
    }

private:
    int master_ = -1;
    std::atomic<bool> stop_{false};
    std::thread drain_;
};

int cmdBench(const Args& a) {
    if (a.help) {
        puts("usage: stereotrack bench [--frames N] [--targets N] [--fps F] [--width W --height H]\n"
             "                         [--can IFACE] [--serial-pty] [--realtime PRIO]\n"
             "Runs the pipeline on two generated cameras (VGA YUYV by default) paced at F\n"
             "frames/s (default 60) and prints the latency percentiles from the frame's\n"
             "handover by the camera to the moment every output has written it: JSON Lines to\n"
             "/dev/null, plus classic CAN frames on IFACE (--can) and COBS packets into a pty\n"
             "(--serial-pty) when given; --realtime runs the pipeline threads SCHED_FIFO at\n"
             "PRIO (as the daemon's realtime_priority). --fps 0 runs unpaced, every frame processed, to\n"
             "measure throughput (latency then includes queueing).");
        return 0;
    }
    const long long fps = intOption(a, "fps", 60);
    const long long frames = intOption(a, "frames", 600);
    const long long targets = intOption(a, "targets", 5);
    if (frames < 1 || targets < 1 || targets > st::kMaxTargets) {
        fprintf(stderr, "stereotrack bench: --frames must be >= 1 and --targets 1..%d\n", st::kMaxTargets);
        return kExitUsage;
    }
    st::Config config = demoConfig(frames, int(targets), int(fps));
    config.realtimePriority = int(intOption(a, "realtime", 0));
    for (auto& cam : config.cameras) {
        cam.width = int(intOption(a, "width", 640));
        cam.height = int(intOption(a, "height", 480));
    }
    std::string error;
    std::vector<std::unique_ptr<st::PoseSink>> sinks;
    if (a.options.count("can")) {
        config.can.enabled = true;
        config.can.interface = option(a, "can", "can0");
        sinks = st::makeSinks(config, error);
        if (sinks.empty()) {
            fprintf(stderr, "stereotrack bench: %s\n", error.c_str());
            return kExitUnavailable;
        }
    }
    DrainedPty pty;
    if (a.options.count("serial-pty")) {
        const int fd = pty.open();
        auto sink = fd >= 0 ? st::adoptSerialSink(fd, config.serial, error) : nullptr;
        if (!sink) {
            fprintf(stderr, "stereotrack bench: pty: %s\n", fd < 0 ? strerror(-fd) : error.c_str());
            return kExitUnavailable;
        }
        sinks.push_back(std::move(sink));
    }
    sinks.push_back(st::openTextSink(st::TextFormat::kJsonl, "/dev/null", error));
    return runToEnd(config, std::move(sinks), frames, false, true, fps == 0);
}

// Records both cameras of CONFIG (default: the built-in demo rig, in RGB) into
// DIR/left and DIR/right as PPM/PGM files that `source = "replay"` plays back; for the
// built-in rig also its calibration and a stereotrackd.toml replaying the recording.
int cmdRecord(const Args& a) {
    if (a.help || !a.options.count("output")) {
        puts("usage: stereotrack record [CONFIG] --output DIR [--frames N] [--targets N]\n"
             "Records N frame pairs (default 90) of the cameras of CONFIG, or of the built-in\n"
             "demo rig when no CONFIG is given, into DIR/left/NNNNNN.ppm and DIR/right/...\n"
             "(grey cameras as .pgm). For the built-in rig DIR also gets rig.yml (its\n"
             "calibration) and stereotrackd.toml, a configuration that replays the recording.");
        return a.help ? 0 : kExitUsage;
    }
    long long frames = intOption(a, "frames", 90);
    const long long targets = std::clamp<long long>(intOption(a, "targets", 5), 1, 8);
    st::Config config;
    const bool builtIn = a.positional.empty();
    if (builtIn) {
        config = demoConfig(frames, int(targets));
        for (auto& cam : config.cameras) cam.format = st::PixelFormat::kRgb24;
    } else {
        try {
            config = st::loadConfig(a.positional[0]);
        } catch (const st::ConfigError& e) {
            fprintf(stderr, "stereotrack: %s\n", e.what());
            return kExitConfig;
        }
    }
    const std::string dir = option(a, "output", "");
    std::error_code ec;
    for (const char* side : {"left", "right"}) std::filesystem::create_directories(dir + "/" + side, ec);
    if (ec) {
        fprintf(stderr, "stereotrack record: --output: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
        return 1;
    }
    std::string error;
    auto sources = st::makeSources(config, error);
    if (!sources[0]) {
        fprintf(stderr, "stereotrack: %s\n", error.c_str());
        return 1;
    }
    for (int side = 0; side < 2; ++side) {
        if (const int r = sources[size_t(side)]->start(); r < 0) {
            fprintf(stderr, "stereotrack record: camera[%d]: cannot start: %s %s\n", side, strerror(-r),
                    st::startError(*sources[size_t(side)]).c_str());
            return 1;
        }
    }
    for (long long n = 0; n < frames; ++n) {
        for (int side = 0; side < 2; ++side) {
            st::Frame f;
            int r;
            while ((r = sources[size_t(side)]->next(f, 1000)) == -ETIMEDOUT) {}
            if (r == -EPIPE) {
                frames = n;
                break;
            }
            if (r < 0) {
                fprintf(stderr, "stereotrack record: camera[%d]: %s\n", side, strerror(-r));
                return 1;
            }
            char path[64];
            snprintf(path, sizeof path, "/%s/%06lld.%s", side ? "right" : "left", n,
                     f.image.format == st::PixelFormat::kGrey ? "pgm" : "ppm");
            const int w = st::writeNetpbm(dir + path, f.image, error);
            sources[size_t(side)]->release(f);
            if (w < 0) {
                fprintf(stderr, "stereotrack record: %s\n", error.c_str());
                return 1;
            }
        }
    }
    for (auto& s : sources) s->stop();
    if (builtIn) {
        const int w = config.cameras[0].width, h = config.cameras[0].height;
        const double f = w * st::TestPatternSource::kFocalFactor;
        FILE* rig = fopen((dir + "/rig.yml").c_str(), "w");
        FILE* toml = fopen((dir + "/stereotrackd.toml").c_str(), "w");
        if (!rig || !toml) {
            fprintf(stderr, "stereotrack record: cannot write into %s\n", dir.c_str());
            return 1;
        }
        fprintf(rig, "%%YAML:1.0\n---\n# the built-in demo rig: ideal, rectified, 0.1 m baseline\n"
                     "image_width: %d\nimage_height: %d\n", w, h);
        for (const char* k : {"K1", "K2"})
            fprintf(rig, "%s: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ %.6f, 0., %.6f, 0., %.6f, %.6f, 0., 0., 1. ]\n",
                    k, f, w / 2.0, f, h / 2.0);
        for (const char* k : {"D1", "D2"})
            fprintf(rig, "%s: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n", k);
        fprintf(rig, "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]\n"
                     "T: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [ %.6f, 0., 0. ]\n",
                -st::TestPatternSource::kBaselineM);
        fclose(rig);
        fprintf(toml, "# Replays the recording next to this file (stereotrack record).\n");
        for (const char* side : {"left", "right"})
            fprintf(toml, "[[camera]]\nname = \"%s\"\nsource = \"replay\"\ndevice = \"%s\"\nwidth = %d\nheight = %d\n"
                          "format = \"rgb24\"\nfps = 30\n\n", side, side, w, h);
        fprintf(toml, "[calibration]\nfile = \"rig.yml\"\n\n");
        for (const auto& t : config.targets)
            fprintf(toml, "[[target]]\nname = \"%s\"\nrgb = [%d, %d, %d]\n\n", t.name.c_str(), t.colour.rgb[0],
                    t.colour.rgb[1], t.colour.rgb[2]);
        fprintf(toml, "[output.jsonl]\npath = \"-\"\n");
        fclose(toml);
    }
    fprintf(stderr, "recorded %lld frame pairs into %s\n", frames, dir.c_str());
    return 0;
}

#ifdef STEREOTRACK_HAVE_TEACH
// Teaches colour models from clicks on an image (e.g. the first left frame of a
// recording) and prints them as [[target]] tables for the configuration.
int cmdTeach(const Args& a) {
    if (a.help || a.positional.size() < 2) {
        puts("usage: stereotrack teach IMAGE NAME=X,Y [NAME=X,Y ...]\n"
             "Teaches one colour model per target from the pixels around its click position in\n"
             "IMAGE (any format the replay source reads: PNG, JPEG, PPM, ...), each against the\n"
             "other targets' colours, checks that the model finds a blob at the click, and prints\n"
             "[[target]] tables to paste into stereotrackd.toml. Exit status 1 when a model finds\n"
             "nothing at its click.");
        return a.help ? 0 : kExitUsage;
    }
    std::vector<st::TeachClick> clicks;
    for (size_t i = 1; i < a.positional.size(); ++i) {
        const std::string& arg = a.positional[i];
        const size_t eq = arg.find('=');
        st::TeachClick c;
        char tail = 0;
        if (eq == std::string::npos || eq == 0 ||
            sscanf(arg.c_str() + eq + 1, "%d,%d%c", &c.x, &c.y, &tail) != 2) {
            fprintf(stderr, "stereotrack teach: '%s': expected NAME=X,Y (pixels in IMAGE)\n", arg.c_str());
            return kExitUsage;
        }
        c.name = arg.substr(0, eq);
        clicks.push_back(c);
    }
    const std::string& path = a.positional[0];
    auto decoder = st::makeImageFileDecoder();
    st::ImageFileInfo info;
    std::string error;
    st::Image image;
    int rc = decoder->probe(path, info, error);
    if (rc == 0) {
        image = st::Image(info.width, info.height, info.format);
        rc = decoder->decode(path, info, image, error);
    }
    if (rc != 0) {
        fprintf(stderr, "stereotrack teach: %s\n", error.c_str());
        return 1;
    }
    try {
        const auto taught = st::teachTargets(image.view(), clicks);
        fputs(st::targetsToml(taught, path).c_str(), stdout);
        int missing = 0;
        for (const auto& t : taught)
            if (!t.found) {
                fprintf(stderr, "stereotrack teach: %s: the taught colour finds no blob at (%d, %d)\n",
                        t.click.name.c_str(), t.click.x, t.click.y);
                ++missing;
            }
        return missing ? 1 : 0;
    } catch (const std::exception& e) {
        fprintf(stderr, "stereotrack teach: %s\n", e.what());
        return kExitUsage;
    }
}
#endif

[[maybe_unused]] int cmdNotYet(const char* name, const Args& a, const char* what) {
    if (a.help) {
        printf("usage: stereotrack %s ...\n%s\n", name, what);
        return 0;
    }
    fprintf(stderr, "stereotrack %s: not available in this build yet (%s)\n", name, what);
    return kExitUnavailable;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? kExitUsage : 0;
    }
    const std::string command = argv[1];
    if (command == "calibrate") {
        // its own options (flags and values mixed): parsed by the calibrate command
        for (int i = 2; i < argc; ++i)
            if (!strcmp(argv[i], "--version")) {
                printf("stereotrack %s\n", st::kVersion);
                return 0;
            }
#ifdef STEREOTRACK_HAVE_CALIB
        return st::runCalibrateCommand("stereotrack calibrate", argc - 2, argv + 2);
#else
        Args none;
        none.help = argc > 2 && (!strcmp(argv[2], "--help") || !strcmp(argv[2], "-h"));
        return cmdNotYet("calibrate", none, "calibration needs OpenCV; this build has none (calibrate on the host "
                                            "and copy the file to the board)");
#endif
    }
    Args args;
    if (!parseArgs(argc, argv, 2, {"help", "version", "serial-pty"}, args)) return kExitUsage;
    if (command == "--version" || args.options.count("version")) {
        printf("stereotrack %s\n", st::kVersion);
        return 0;
    }
    st::setLogLevel(st::LogLevel::kWarning);
    if (command == "demo") return cmdDemo(args);
    if (command == "replay") return cmdReplay(args);
    if (command == "check-config") return cmdCheckConfig(args);
    if (command == "bench") return cmdBench(args);
#ifdef STEREOTRACK_HAVE_TEACH
    if (command == "teach") return cmdTeach(args);
#else
    if (command == "teach") return cmdNotYet("teach", args, "this build has no vision stage or image reader");
#endif
    if (command == "record") return cmdRecord(args);
    fprintf(stderr, "stereotrack: unknown command '%s'\n%s", command.c_str(), kUsage);
    return kExitUsage;
}
