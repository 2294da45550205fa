// Board in the loop (issue 7, item 8). Runs inside the emulated Cortex-A72 board
// (tests/vm/st-vm --arch arm64: Debian's arm64 kernel under qemu-system-aarch64) with
// two vivid instances and vcan0. Each vivid instance loops its HDMI output into its HDMI
// capture, so the rendered frames this program queues on the two outputs are what the
// aarch64 stereotrackd, started with its real configuration file, captures from its two
// V4L2 cameras. The poses it sends on vcan0 are decoded here as the controller would
// decode them and compared with the renderer's ground truth: every position within 1 %
// of its distance, the floor the stereo issue sets and reaches (docs/ACCURACY.md).
//
// The scene advances in steps: both outputs show rendered pair k until a few pose sets
// captured after the switch have come back, then pair k+1. Which pair a pose set saw is
// told by time, on the guest's one CLOCK_MONOTONIC: the switch is vivid's timestamp of
// the output buffer it retired when it took up the new one; the capture is the CAN
// receive time of the set's FrameInfo minus the age the daemon reports in it.
//
// ST_BOARD_FRAMES (default 40) and ST_BOARD_SETS (pose sets per pair, default 2) set the
// length; ST_BOARD_SCENARIO (default depth_sweep) the scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/rendered_sequence.h"
#include "can_reader.h"
#include "capture/netpbm.h"
#include "core/clock.h"
#include "core/image.h"
#include "daemon_process.h"
#include "link/protocol/stereotrack_protocol.h"
#include "link/protocol/stereotrack_protocol_units.h"
#include "vivid_loop.h"

namespace st {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 640, kHeight = 480;
// A pose set counts for pair k only when its capture started this long after both
// outputs switched: vivid stamps a capture at the end of its frame (0.9 of a 16.7 ms
// period after the copy), the right frame may precede the left one by up to the pairing
// tolerance (8.4 ms), and the rest (six periods in all) is margin.
constexpr int64_t kGuardNs = 100'000'000;

int envInt(const char* name, int fallback) {
    const char* v = getenv(name);
    return v && *v ? atoi(v) : fallback;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The rendered sequence's own configuration (targets taught by a click in the first
// left frame, its calibration), with the replay cameras swapped for the two vivid
// captures and CAN as the output: what a user would write for this board.
std::string boardConfig(const std::string& rendered, const test::VividLoop& left, const test::VividLoop& right) {
    const size_t from = rendered.find("[calibration]");
    std::string rest = rendered.substr(from);
    const std::string jsonl = "[output.jsonl]\npath = \"-\"\n";
    rest.replace(rest.find(jsonl), jsonl.size(), "[output.can]\ninterface = \"vcan0\"\n");
    std::string c =
        "# Board in the loop: two free-running 59.94 fps HDMI captures (vivid). Unsynchronised\n"
        "# cameras: a left frame pairs with the nearest right one, up to half a period away.\n"
        "[daemon]\npair_tolerance_us = 8400\n\n";
    for (const auto* cam : {&left, &right})
        c += "[[camera]]\nname = \"" + std::string(cam == &left ? "left" : "right") +
             "\"\nsource = \"v4l2\"\ndevice = \"bus:" + cam->bus() + "\"\nwidth = " + std::to_string(kWidth) +
             "\nheight = " + std::to_string(kHeight) + "\nformat = \"rgb24\"\nfps = 60\n\n";
    return c + rest;
}

// inView[frame][target]: the target's centre projects into both images (truth.csv's
// left_in_image and right_in_image), so the daemon should triangulate it.
std::vector<std::vector<bool>> inBothViews(const RenderedSequence& seq) {
    std::vector<std::vector<bool>> inView(size_t(seq.frames), std::vector<bool>(seq.targets.size(), false));
    std::ifstream in(seq.dir + "/truth.csv");
    std::string line;
    std::vector<std::string> header;
    for (int row = 0; std::getline(in, line); ++row) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
        if (row == 0) {
            header = cells;
            continue;
        }
        auto at = [&](const char* name) -> std::string {
            const size_t i = size_t(std::find(header.begin(), header.end(), name) - header.begin());
            return i < cells.size() ? cells[i] : "";
        };
        const int frame = atoi(at("frame").c_str());
        const auto t = std::find(seq.targets.begin(), seq.targets.end(), at("object"));
        if (frame < 0 || frame >= seq.frames || t == seq.targets.end()) continue;
        inView[size_t(frame)][size_t(t - seq.targets.begin())] = at("left_in_image") == "1" && at("right_in_image") == "1";
    }
    return inView;
}

struct Comparison {
    int frame;
    int target;
    double errorM, distanceM;
    double afterSwitchMs;   // capture time after the outputs switched to the pair
    int set;                // pose sets of this pair before it
    int state;              // TargetStatus state (proto::TargetState)
    double previousErrorM;  // against the previous pair's truth (diagnostics)
};

// Gathers one pose set (FrameInfo, then Position/Velocity/Status per target with the
// same sequence) and compares its positions with the truth of the pair it saw once the
// set is complete.
class PoseSets {
public:
    explicit PoseSets(const RenderedSequence& seq) : setsOf(size_t(seq.frames), 0), seq_(seq) {}

    // A FrameInfo whose capture was seen to show pair `frame` (-1: an unknown pair, skip it).
    void begin(int frame, uint32_t sequence, double afterSwitchMs) {
        finish();
        frame_ = frame;
        sequence_ = sequence;
        afterMs_ = afterSwitchMs;
        have_.fill(false);
        state_.fill(-1);
        if (frame >= 0) ++setsOf[size_t(frame)];
    }
    void add(const proto::Message& m) {
        if (frame_ < 0) return;
        if (m.type == proto::MessageType::kTargetPosition && m.targetPosition.seq == uint8_t(sequence_) &&
            m.targetPosition.targetId < seq_.targets.size() && m.targetPosition.position.x != proto::kNotAvailable) {
            const auto& p = m.targetPosition.position;
            position_[m.targetPosition.targetId] = {proto::positionMetres(p.x), proto::positionMetres(p.y),
                                                    proto::positionMetres(p.z)};
            have_[m.targetPosition.targetId] = true;
        } else if (m.type == proto::MessageType::kTargetStatus && m.targetStatus.seq == uint8_t(sequence_) &&
                   m.targetStatus.targetId < seq_.targets.size()) {
            state_[m.targetStatus.targetId] = int(m.targetStatus.state);
        }
    }
    void finish() {
        if (frame_ < 0) return;
        for (size_t i = 0; i < seq_.targets.size(); ++i) {
            expected += inView_[size_t(frame_)][i];
            if (!have_[i]) {
                positionsMissing += inView_[size_t(frame_)][i];
                continue;
            }
            const auto& t = seq_.truth[size_t(frame_)][i];
            const auto& tp = seq_.truth[size_t(std::max(0, frame_ - 1))][i];
            const auto& p = position_[i];
            compared.push_back({frame_, int(i), std::hypot(p[0] - t[0], p[1] - t[1], p[2] - t[2]),
                                std::hypot(t[0], t[1], t[2]), afterMs_, setsOf[size_t(frame_)] - 1, state_[i],
                                std::hypot(p[0] - tp[0], p[1] - tp[1], p[2] - tp[2])});
        }
        frame_ = -1;
    }

    std::vector<Comparison> compared;
    std::vector<int> setsOf;  // pose sets counted for each pair
    uint64_t positionsMissing = 0;  // of targets in both views
    uint64_t expected = 0;          // positions of targets in both views

private:
    const RenderedSequence& seq_;
    const std::vector<std::vector<bool>> inView_ = inBothViews(seq_);
    int frame_ = -1;
    uint32_t sequence_ = 0;
    double afterMs_ = 0;
    std::array<bool, 32> have_{};
    std::array<int, 32> state_{};
    std::array<std::array<double, 3>, 32> position_{};
};

TEST(BoardInTheLoop, PosesOnVcanMatchTheRenderedTruth) {
    const int frames = std::max(2, envInt("ST_BOARD_FRAMES", 40));
    const int setsPerPair = std::max(1, envInt("ST_BOARD_SETS", 2));
    const char* scenarioEnv = getenv("ST_BOARD_SCENARIO");
    const std::string scenario = scenarioEnv && *scenarioEnv ? scenarioEnv : "depth_sweep";
    const std::string dir = fs::temp_directory_path() / "board-loop";

    // --- the rendered sequence, in memory as the outputs' RGB24 images
    const int64_t t0 = monotonicNs();
    RenderedSequence seq;
    std::string error;
    ASSERT_TRUE(renderSequence(scenario, frames, kWidth, kHeight, dir, seq, error)) << error;
    std::vector<std::array<Image, 2>> images(size_t(seq.frames));
    for (int f = 0; f < seq.frames; ++f)
        for (int side = 0; side < 2; ++side) {
            char name[64];
            snprintf(name, sizeof name, "/%s/%06d.ppm", side ? "right" : "left", f);
            NetpbmInfo info;
            Image& img = images[size_t(f)][size_t(side)];
            img = Image(kWidth, kHeight, PixelFormat::kRgb24);
            ASSERT_EQ(readNetpbmHeader(dir + name, info, error), 0) << error;
            ASSERT_EQ(readNetpbmPixels(dir + name, info, img.mutableData(), img.view().stride, error), 0) << error;
        }
    const double renderS = double(monotonicNs() - t0) / 1e9;

    // --- the two cameras: vivid-000 is the left one, vivid-001 the right one
    std::array<test::VividLoop, 2> cams;
    for (int side = 0; side < 2; ++side) {
        const std::string e = cams[size_t(side)].open(side, kWidth, kHeight);
        ASSERT_EQ(e, "");
    }
    int64_t switched[2];
    for (int side = 0; side < 2; ++side) {
        const ImageView v = images[0][size_t(side)].view();
        ASSERT_EQ(cams[size_t(side)].show(v.data, v.stride, switched[side]), "");
    }

    const std::string configPath = dir + "/board.toml";
    std::string config = boardConfig(readFile(seq.config), cams[0], cams[1]);
    if (const char* jsonl = getenv("ST_BOARD_JSONL")) config += "\n[output.jsonl]\npath = \"" + std::string(jsonl) + "\"\n";
    std::ofstream(configPath) << config;
    test::CanReader can("vcan0");
    ASSERT_TRUE(can.ok()) << "vcan0: " << strerror(errno);
    const int64_t daemonStart = monotonicNs();
    test::ChildProcess daemon({STEREOTRACKD_PATH, "--config", configPath}, {}, dir + "/daemon.err");

    // --- step through the pairs
    PoseSets sets(seq);
    int64_t firstPoseNs = 0, stepStart = 0;
    uint64_t setsBeforeSwitch = 0;
    int current = 0;                     // the pair both outputs show
    int64_t currentSince = daemonStart;  // captures after this show `current`
    // Heartbeats once poses flow: the gaps between them, and what they say.
    struct {
        int count = 0, healthy = 0, calibrationConsistent = 0;
        int64_t lastNs = 0, worstGapNs = 0;
        uint16_t errors = 0;  // OR of every one
    } beats;
    auto handle = [&](const proto::Message& m, int64_t rx) {
        if (m.type == proto::MessageType::kHeartbeat && firstPoseNs) {
            ++beats.count;
            if (beats.lastNs) beats.worstGapNs = std::max(beats.worstGapNs, rx - beats.lastNs);
            beats.lastNs = rx;
            constexpr uint8_t kStreaming =
                proto::kHealthCameraLeft | proto::kHealthCameraRight | proto::kHealthPairingSynced;
            beats.healthy += (m.heartbeat.health & kStreaming) == kStreaming;
            beats.calibrationConsistent += (m.heartbeat.health & proto::kHealthCalibrationConsistent) != 0;
            beats.errors |= m.heartbeat.errors;
            return;
        }
        if (m.type != proto::MessageType::kFrameInfo) {
            sets.add(m);
            return;
        }
        if (!firstPoseNs) firstPoseNs = rx;
        const int64_t captured = rx - int64_t(proto::ageSeconds(m.frameInfo.age) * 1e9);
        const bool after = m.frameInfo.age != 0xFFFF && captured >= currentSince + kGuardNs;
        setsBeforeSwitch += !after;
        sets.begin(after ? current : -1, m.frameInfo.sequence, double(captured - currentSince) / 1e6);
    };
    while (current < seq.frames) {
        const int64_t deadline = monotonicNs() + (current == 0 ? 60'000'000'000LL : 5'000'000'000LL);
        while (sets.setsOf[size_t(current)] < setsPerPair && monotonicNs() < deadline) {
            proto::Message m{};
            int64_t rx = 0;
            if (can.next(m, rx, 50)) {
                handle(m, rx);
                continue;
            }
            ASSERT_EQ(daemon.wait(0), -1) << "stereotrackd exited: " << daemon.stderrText();
        }
        if (current == 0) stepStart = monotonicNs();
        if (current + 1 == seq.frames) break;
        ++current;
        int64_t both = 0;
        for (int side = 0; side < 2; ++side) {
            const ImageView v = images[size_t(current)][size_t(side)].view();
            ASSERT_EQ(cams[size_t(side)].show(v.data, v.stride, switched[side]), "");
            both = std::max(both, switched[side]);
        }
        currentSince = both;
    }
    // the rest of the last set
    int64_t rx = 0;
    for (proto::Message m{}; can.next(m, rx, 300);) {
        if (m.type == proto::MessageType::kFrameInfo) break;
        sets.add(m);
    }
    sets.finish();
    const double stepS = double(monotonicNs() - stepStart) / 1e9;
    daemon.signal(SIGTERM);
    EXPECT_EQ(daemon.wait(20000), 0) << daemon.stderrText();
    const std::vector<Comparison>& compared = sets.compared;

    // --- the figures
    int pairsWithSets = 0;
    for (int n : sets.setsOf) pairsWithSets += n > 0;
    double sumSq = 0, worst = 0, worstRel = 0, sumSqRel = 0;
    int within = 0;
    for (const auto& c : compared) {
        sumSq += c.errorM * c.errorM;
        sumSqRel += (c.errorM / c.distanceM) * (c.errorM / c.distanceM);
        worst = std::max(worst, c.errorM);
        worstRel = std::max(worstRel, c.errorM / c.distanceM);
        within += c.errorM <= 0.01 * c.distanceM;
    }
    const double n = std::max<double>(1, double(compared.size()));
    double minDist = 1e9, maxDist = 0;
    for (const auto& c : compared) {
        minDist = std::min(minDist, c.distanceM);
        maxDist = std::max(maxDist, c.distanceM);
    }
    printf("board in the loop: %s, %d rendered VGA pairs (rendered and loaded in %.1f s), first pose set %.1f s after "
           "the daemon started, stepping %.1f s\n",
           scenario.c_str(), seq.frames, renderS, firstPoseNs ? double(firstPoseNs - daemonStart) / 1e9 : -1.0, stepS);
    printf("CAN: %llu frames, %llu undecodable; pose sets skipped as captured before a switch: %llu; pairs with a "
           "pose set: %d of %d; positions missing for targets in both views: %llu of %llu\n",
           (unsigned long long)can.frames, (unsigned long long)can.undecodable, (unsigned long long)setsBeforeSwitch,
           pairsWithSets, seq.frames, (unsigned long long)sets.positionsMissing, (unsigned long long)sets.expected);
    printf("positions compared with the truth: %zu (%.2f-%.2f m); within 1 %% of the distance: %d; error RMS %.1f mm "
           "(%.3f %% of distance), max %.1f mm (max %.3f %% of distance)\n",
           compared.size(), minDist, maxDist, within, 1000 * std::sqrt(sumSq / n), 100 * std::sqrt(sumSqRel / n),
           1000 * worst, 100 * worstRel);
    if (getenv("ST_BOARD_VERBOSE"))
        for (const auto& c : compared)
            printf("  pair %d set %d (+%.0f ms) target %d state %d: %.1f mm at %.2f m (%.1f mm from the previous pair's)\n",
                   c.frame, c.set, c.afterSwitchMs, c.target, c.state, 1000 * c.errorM, c.distanceM,
                   1000 * c.previousErrorM);
    printf("heartbeats after the first pose set: %d, worst gap %.1f ms, %d with both cameras streaming and pairing, "
           "%d with the calibration consistent, errors seen 0x%04x\n",
           beats.count, double(beats.worstGapNs) / 1e6, beats.healthy, beats.calibrationConsistent, beats.errors);
    RecordProperty("positions_compared", int(compared.size()));

    EXPECT_EQ(can.undecodable, 0u);
    EXPECT_EQ(pairsWithSets, seq.frames) << "pairs the daemon sent no pose set for";
    // targets in both views have a position in (almost) every set
    EXPECT_GT(sets.expected, size_t(seq.frames) * size_t(setsPerPair));
    EXPECT_LE(sets.positionsMissing, sets.expected / 10);
    EXPECT_EQ(within, int(compared.size())) << "positions off by more than 1 % of their distance";
    // The controller holds after 250 ms without one; cameras, pairing and the stereo
    // check all well while the sequence plays, and no camera lost or calibration error.
    EXPECT_GT(double(beats.count), 5 * stepS);
    EXPECT_LT(beats.worstGapNs, 250'000'000);
    EXPECT_GE(beats.healthy, beats.count * 9 / 10);
    EXPECT_GT(beats.calibrationConsistent, 0);
    EXPECT_EQ(beats.errors & (proto::kErrorCameraLeftLost | proto::kErrorCameraRightLost | proto::kErrorCalibration), 0);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace st
