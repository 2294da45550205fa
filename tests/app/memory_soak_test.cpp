// stereotrackd's resident set under load: two VGA replay cameras looping a recording as
// fast as processing takes them (every frame processed), eight targets, every output
// the machine has (JSON Lines, serial into a pty, CAN when a vcan0 interface exists, as
// in the VM). RSS comes from the daemon's own status file (/proc/self/statm) and must
// stay within the budget and stop growing once warmed up.
// ST_SOAK_SECONDS (default 8) sets the length: docs/PERFORMANCE.md has a 600 s run.
#include <gtest/gtest.h>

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

#include "core/clock.h"
#include "daemon_process.h"

namespace st {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kBudgetKib = 48 * 1024;

int64_t field(const std::string& json, const std::string& key) {
    const size_t at = json.find("\"" + key + "\":");
    return at == std::string::npos ? -1 : std::stoll(json.substr(at + key.size() + 3));
}

TEST(MemorySoak, ResidentSetWithinBudgetAndFlat) {
    const char* env = getenv("ST_SOAK_SECONDS");
    const int seconds = env ? std::max(4, atoi(env)) : 8;
    const fs::path dir = fs::temp_directory_path() / ("st-soak-" + std::to_string(getpid()));
    fs::create_directories(dir);

    // A short VGA recording of the built-in rig with eight coloured targets.
    {
        test::ChildProcess rec({STEREOTRACK_CLI_PATH, "record", "--output", dir.string(), "--frames", "12",
                                "--targets", "8"},
                               {}, (dir / "record.err").string());
        ASSERT_EQ(rec.wait(60000), 0) << rec.stderrText();
    }

    // The far end of the serial output: drained like a controller's UART would be.
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    ASSERT_GE(master, 0);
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
    const bool haveCan = if_nametoindex("vcan0") != 0;

    std::string config;
    {
        std::ifstream in(dir / "stereotrackd.toml");
        std::stringstream s;
        s << in.rdbuf();
        config = s.str();
    }
    // the recording's config, looped, unpaced, with every output on
    size_t at = 0;
    while ((at = config.find("fps = 30\n", at)) != std::string::npos) {
        config.replace(at, 9, "fps = 30\nloop = true\nrealtime = false\n");
        at += 9;
    }
    config.replace(config.find("[output.jsonl]\npath = \"-\""), 25, "[output.jsonl]\npath = \"/dev/null\"");
    config = "[daemon]\nstatus_file = \"status.json\"\nstatus_interval_ms = 250\n\n" + config;
    config += "\n[output.serial]\ndevice = \"" + tty + "\"\nbaud = 921600\n";
    if (haveCan) config += "\n[output.can]\ninterface = \"vcan0\"\n";
    std::ofstream(dir / "soak.toml") << config;

    test::ChildProcess daemon({STEREOTRACKD_PATH, "--config", (dir / "soak.toml").string()}, {},
                              (dir / "daemon.err").string());
    const int64_t start = monotonicNs();
    const int64_t warm = start + 2'000'000'000LL;
    const int64_t end = start + int64_t(seconds) * 1'000'000'000LL;
    int64_t warmRss = -1, lastRss = -1, maxRss = -1, pairsAtWarm = 0, pairs = 0;
    std::string last;
    while (monotonicNs() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(250));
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
    EXPECT_LE(maxRss, kBudgetKib);
    // Flat: nothing grows per frame. Allocator and page-cache noise stays well below this.
    EXPECT_LE(lastRss - warmRss, 512) << "resident set grew after warm-up";
    EXPECT_GT(pairs - pairsAtWarm, 10 * (seconds - 2)) << "the pipeline hardly ran";
    EXPECT_GT(serialBytes.load(), 0u);
    EXPECT_EQ(field(last, "unpaired"), 0);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace st
