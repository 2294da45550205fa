// stereotrackd's resident set under load: two VGA replay cameras looping a recording as
// fast as processing takes them (every frame processed), eight targets, every output
// the machine has (JSON Lines, serial into a pty, CAN when a vcan0 interface exists, as
// in the VM). RSS comes from the daemon's own status file (/proc/self/statm) and must
// stay within the budget and stop growing once warmed up.
// ST_SOAK_SECONDS (default 8) sets the length: docs/PERFORMANCE.md has a 600 s run.
// In the VM (app_memory_vm_test, vcan0 up) the cameras are the unpaced test pattern
// instead (no recording step, which would load OpenCV's libraries under emulation), and
// the poses the daemon puts on vcan0 are decoded from the bus and checked against the
// pattern's ground truth.
#include <gtest/gtest.h>

#include <atomic>
#include <array>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <net/if.h>
#include <poll.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <vector>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <sys/mount.h>
#include <sys/socket.h>

#include "app/test_pattern_source.h"
#include "can_reader.h"
#include "core/clock.h"
#include "daemon_process.h"
#include "link/protocol/stereotrack_protocol.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kBudgetKib = 48 * 1024;

int64_t field(const std::string& json, const std::string& key) {
    const size_t at = json.find("\"" + key + "\":");
    return at == std::string::npos ? -1 : std::stoll(json.substr(at + key.size() + 3));
}

// Whether disc i at frame n is cut in either image of the test pattern's rig (640x480,
// the pattern's focal length): overlapped by another disc (within 2 px; the pattern draws
// them in order, so one of the two is hidden in part) or by the image's border. Such a
// disc's blob is partial and its centroid, hence its depth, is wrong by design.
bool discCut(int i, int64_t n, int discs) {
    const double fx = 640 * TestPatternSource::kFocalFactor, cx = 320, cy = 240;
    for (const double shift : {0.0, TestPatternSource::kBaselineM}) {
        auto image = [&](int k) {
            std::array<double, 3> p = TestPatternSource::discPosition(k, n);
            p[0] -= shift;
            return std::array<double, 3>{fx * p[0] / p[2] + cx, fx * p[1] / p[2] + cy, fx * 0.02 / p[2]};
        };
        const auto a = image(i);
        if (a[0] - a[2] < 2 || a[1] - a[2] < 2 || a[0] + a[2] > 638 || a[1] + a[2] > 478) return true;
        for (int k = 0; k < discs; ++k) {
            if (k == i) continue;
            const auto b = image(k);
            if (std::hypot(a[0] - b[0], a[1] - b[1]) < a[2] + b[2] + 2) return true;
        }
    }
    return false;
}

// Listens on vcan0 as the controller would and checks every TargetPosition against the
// test pattern's disc positions for its frame (FrameInfo carries the full sequence).
struct CanListener {
    test::CanReader bus;
    uint64_t positions = 0, accurate = 0, frameInfos = 0;
    uint64_t clear = 0, clearAccurate = 0;  // measured alone, whole in both images
    double worstMm = 0, worstClearMm = 0;
    explicit CanListener(const char* iface) : bus(iface) {}
    void drain() {
        proto::Message m{};
        int64_t receivedNs;
        while (bus.next(m, receivedNs, 0)) {
            if (m.type == proto::MessageType::kFrameInfo) {
                sequence_ = m.frameInfo.sequence;
                ++frameInfos;
            } else if (m.type == proto::MessageType::kTargetPosition && m.targetPosition.seq == uint8_t(sequence_) &&
                       m.targetPosition.position.x != proto::kNotAvailable) {
                ++positions;
                const auto truth = TestPatternSource::discPosition(m.targetPosition.targetId, int64_t(sequence_));
                const double dx = proto::positionMetres(m.targetPosition.position.x) - truth[0];
                const double dy = proto::positionMetres(m.targetPosition.position.y) - truth[1];
                const double dz = proto::positionMetres(m.targetPosition.position.z) - truth[2];
                const double mm = 1000 * std::sqrt(dx * dx + dy * dy + dz * dz);
                worstMm = std::max(worstMm, mm);
                if (mm < 10) ++accurate;
                // judged when its status (sent next) says whether it was measured
                Pending& p = pending_[m.targetPosition.targetId & 31];
                p = {true, m.targetPosition.seq, mm, discCut(m.targetPosition.targetId, int64_t(sequence_), 8)};
            } else if (m.type == proto::MessageType::kTargetStatus) {
                Pending& p = pending_[m.targetStatus.targetId & 31];
                if (!p.valid || p.seq != m.targetStatus.seq) continue;
                p.valid = false;
                // measured in both images, alone, and whole there
                if (m.targetStatus.state != proto::TargetState::kTracked || p.cut) continue;
                ++clear;
                clearAccurate += p.mm < 10;
                worstClearMm = std::max(worstClearMm, p.mm);
            }
        }
    }

private:
    struct Pending {
        bool valid = false;
        uint8_t seq = 0;
        double mm = 0;
        bool cut = false;
    };
    uint32_t sequence_ = 0;
    std::array<Pending, 32> pending_{};
};

std::string testPatternConfig() {
    std::string c;
    for (const char* side : {"left", "right"})
        c += std::string("[[camera]]\nname = \"") + side +
             "\"\nsource = \"test-pattern\"\nwidth = 640\nheight = 480\nformat = \"rgb24\"\nrealtime = false\n"
             "discs = 8\n\n";
    c += "[calibration]\nfile = \"" STEREOTRACK_APP_TEST_DIR "/selftest/rig.yml\"\n\n";
    for (int i = 0; i < 8; ++i) {
        const auto rgb = TestPatternSource::discColour(i);
        c += "[[target]]\nname = \"t" + std::to_string(i) + "\"\nrgb = [" + std::to_string(rgb[0]) + ", " +
             std::to_string(rgb[1]) + ", " + std::to_string(rgb[2]) + "]\n\n";
    }
    c += "[output.jsonl]\npath = \"-\"\n";
    return c;
}

TEST(MemorySoak, ResidentSetWithinBudgetAndFlat) {
    const char* env = getenv("ST_SOAK_SECONDS");
    const int seconds = env ? std::max(4, atoi(env)) : 6;
    const fs::path dir = fs::temp_directory_path() / ("st-soak-" + std::to_string(getpid()));
    fs::create_directories(dir);

    const bool haveCan = if_nametoindex("vcan0") != 0;
    std::string config;
    if (haveCan) {
        config = testPatternConfig();
    } else {
        // A short VGA recording of the built-in rig with eight coloured targets.
        test::ChildProcess rec({STEREOTRACK_CLI_PATH, "record", "--output", dir.string(), "--frames", "12",
                                "--targets", "8"},
                               {}, (dir / "record.err").string());
        ASSERT_EQ(rec.wait(60000), 0) << rec.stderrText();
        std::ifstream in(dir / "stereotrackd.toml");
        std::stringstream s;
        s << in.rdbuf();
        config = s.str();
        // the recording's config, looped, unpaced
        size_t at = 0;
        while ((at = config.find("fps = 30\n", at)) != std::string::npos) {
            config.replace(at, 9, "fps = 30\nloop = true\nrealtime = false\n");
            at += 9;
        }
    }
    // The far end of the serial output: drained like a controller's UART would be.
    int master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0) {
        // the VM guest's /dev has no devpts mounted: give it one (we are root there)
        mount("devpts", "/dev/pts", "devpts", 0, "newinstance,ptmxmode=0666,mode=0620");
        master = open("/dev/pts/ptmx", O_RDWR | O_NOCTTY);
    }
    ASSERT_GE(master, 0) << strerror(errno);
    ASSERT_EQ(grantpt(master), 0);
    ASSERT_EQ(unlockpt(master), 0);
    const std::string tty = ptsname(master);
    std::atomic<bool> stop{false};
    std::atomic<uint64_t> serialBytes{0};
    std::thread drain([&] {
        char buf[4096];
        while (!stop) {
            pollfd p{master, POLLIN, 0};
            if (poll(&p, 1, 50) > 0) {
                const ssize_t n = read(master, buf, sizeof buf);
                if (n > 0) serialBytes += uint64_t(n);
            }
        }
    });

    // every output on
    config.replace(config.find("[output.jsonl]\npath = \"-\""), 25, "[output.jsonl]\npath = \"/dev/null\"");
    config = "[daemon]\nstatus_file = \"status.json\"\nstatus_interval_ms = 250\n\n" + config;
    config += "\n[output.serial]\ndevice = \"" + tty + "\"\nbaud = 921600\n";
    if (haveCan) config += "\n[output.can]\ninterface = \"vcan0\"\n";
    std::ofstream(dir / "soak.toml") << config;

    CanListener can(haveCan ? "vcan0" : "");
    if (haveCan) {
        ASSERT_TRUE(can.bus.ok()) << strerror(errno);
    }
    test::ChildProcess daemon({STEREOTRACKD_PATH, "--config", (dir / "soak.toml").string()}, {},
                              (dir / "daemon.err").string());
    // Start-up (loading libraries, the calibration, the first frames) is not what is
    // measured, and under emulation on a loaded host it takes seconds: the clock starts
    // with the daemon's first status file.
    for (const int64_t until = monotonicNs() + 90'000'000'000LL;
         !fs::exists(dir / "status.json") && monotonicNs() < until;) {
        ASSERT_EQ(daemon.wait(0), -1) << "stereotrackd exited: " << daemon.stderrText();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (haveCan) can.drain();
    }
    const int64_t start = monotonicNs();
    const int64_t warm = start + 2'000'000'000LL;
    const int64_t end = start + int64_t(seconds) * 1'000'000'000LL;
    int64_t warmRss = -1, lastRss = -1, maxRss = -1, pairsAtWarm = 0, pairs = 0;
    std::string last;
    while (monotonicNs() < end) {
        for (int i = 0; i < 25; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
            if (haveCan) can.drain();
        }
        ASSERT_EQ(daemon.wait(0), -1) << "stereotrackd exited: " << daemon.stderrText();
        std::ifstream in(dir / "status.json");
        std::string json;
        if (!std::getline(in, json) || json.empty()) continue;
        last = json;
        const int64_t rss = field(json, "rss_kib");
        pairs = field(json, "pairs");
        maxRss = std::max(maxRss, rss);
        if (warmRss < 0 && monotonicNs() >= warm) {
            warmRss = rss;
            pairsAtWarm = pairs;
        }
        lastRss = rss;
    }
    daemon.signal(SIGTERM);
    EXPECT_EQ(daemon.wait(10000), 0) << daemon.stderrText();
    if (haveCan) can.drain();
    stop = true;
    drain.join();
    close(master);

    ASSERT_GT(warmRss, 0) << "no status file: " << daemon.stderrText();
    RecordProperty("rss_max_kib", std::to_string(maxRss));
    printf("soak %d s: %lld pairs (%lld after warm-up), RSS warm %lld KiB, end %lld KiB, max %lld KiB; "
           "serial %llu bytes; CAN %s\nlast status: %s\n",
           seconds, (long long)pairs, (long long)(pairs - pairsAtWarm), (long long)warmRss, (long long)lastRss,
           (long long)maxRss, (unsigned long long)serialBytes.load(), haveCan ? "vcan0" : "not on this machine",
           last.c_str());
#if defined(__SANITIZE_ADDRESS__)
    // ASan's shadow memory and quarantine make the resident set meaningless; the run still
    // checks the daemon for memory errors and leaks at exit.
    constexpr bool kMeasured = false;
#else
    constexpr bool kMeasured = true;
#endif
    if (kMeasured) {
        EXPECT_LE(maxRss, kBudgetKib);
        // Flat: nothing grows per frame. Allocator and page-cache noise stays well below this.
        EXPECT_LE(lastRss - warmRss, 512) << "resident set grew after warm-up";
    }
    // under emulation (the VM) or ASan a VGA pair takes ~30-60 ms instead of ~0.3 ms
    EXPECT_GT(pairs - pairsAtWarm, haveCan || !kMeasured ? 8 : 10 * (seconds - 2)) << "the pipeline hardly ran";
    EXPECT_GT(serialBytes.load(), 0u);
    EXPECT_EQ(field(last, "unpaired"), 0);
    if (haveCan) {
        printf("CAN: %llu frames read from vcan0, %llu FrameInfo, %llu positions, %llu within 10 mm of the truth "
               "(worst %.1f mm), %llu undecodable; measured alone and whole in both images %llu of %llu (worst %.1f mm)\n",
               (unsigned long long)can.bus.frames, (unsigned long long)can.frameInfos, (unsigned long long)can.positions,
               (unsigned long long)can.accurate, can.worstMm, (unsigned long long)can.bus.undecodable,
               (unsigned long long)can.clearAccurate, (unsigned long long)can.clear, can.worstClearMm);
        EXPECT_GT(can.frameInfos, 10u);
        EXPECT_EQ(can.bus.undecodable, 0u);
        // The eight discs cross each other now and then: a disc cut by another or by the
        // border has a partial blob, and one predicted through a crossing an extrapolated
        // position. Every disc measured alone and whole must be right; the rest may be
        // off but must not dominate.
        EXPECT_GE(double(can.clearAccurate), 0.98 * double(can.clear));
        EXPECT_GE(double(can.accurate), 0.8 * double(can.positions));
        EXPECT_GT(can.positions, 8 * can.frameInfos / 2);
    }
    fs::remove_all(dir);
}

}  // namespace
}  // namespace st
