// stereotrackd under a stand-in service manager: the test owns the NOTIFY_SOCKET and
// checks the daemon's side of the sd_notify protocol while frames flow, after they
// stop, across SIGHUP reloads (a good and a bad file) and at SIGTERM.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/socket.h>
#include <sys/un.h>
#include <vector>

#include "core/clock.h"
#include "daemon_process.h"

namespace st {
namespace {

namespace fs = std::filesystem;

struct Notification {
    int64_t atNs;
    std::string text;
};

class NotifySocket {
public:
    explicit NotifySocket(const std::string& path) : path_(path) {
        fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
        unlink(path.c_str());
        if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) ADD_FAILURE() << "bind " << path;
    }
    ~NotifySocket() {
        close(fd_);
        unlink(path_.c_str());
    }
    // Collects every datagram arriving within `ms`.
    void collect(int ms, std::vector<Notification>& into) {
        const int64_t end = monotonicNs() + int64_t(ms) * 1'000'000;
        for (;;) {
            const int64_t left = end - monotonicNs();
            if (left <= 0) return;
            timeval tv{time_t(left / 1'000'000'000), suseconds_t(left % 1'000'000'000 / 1000)};
            setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
            char buf[4096];
            const ssize_t n = recv(fd_, buf, sizeof buf, 0);
            if (n > 0) into.push_back({monotonicNs(), std::string(buf, size_t(n))});
        }
    }
    // Collects until a datagram containing `what` has arrived since the previous
    // waitFor's match (true) or `ms` pass (false).
    bool waitFor(const std::string& what, int ms, std::vector<Notification>& into) {
        const int64_t end = monotonicNs() + int64_t(ms) * 1'000'000;
        for (;;) {
            for (size_t i = searched_; i < into.size(); ++i)
                if (into[i].text.find(what) != std::string::npos) {
                    searched_ = i + 1;
                    matchedNs_ = into[i].atNs;
                    matched_ = into[i].text;
                    return true;
                }
            if (monotonicNs() >= end) return false;
            collect(20, into);
        }
    }
    int64_t matchedNs() const { return matchedNs_; }
    const std::string& matched() const { return matched_; }

private:
    std::string path_;
    int fd_ = -1;
    size_t searched_ = 0;
    int64_t matchedNs_ = 0;
    std::string matched_;
};

int count(const std::vector<Notification>& all, const std::string& what, int64_t fromNs = 0,
          int64_t toNs = INT64_MAX) {
    int n = 0;
    for (const auto& m : all)
        if (m.atNs >= fromNs && m.atNs < toNs && m.text.find(what) != std::string::npos) ++n;
    return n;
}

std::string config(const std::string& extraTarget, int frames, const std::string& output) {
    std::string c = "[daemon]\nstatus_interval_ms = 100\n";
    for (const char* side : {"left", "right"})
        c += std::string("[[camera]]\nname = \"") + side +
             "\"\nsource = \"test-pattern\"\nwidth = 160\nheight = 120\nfps = 50\nframes = " + std::to_string(frames) + "\n";
    c += "[calibration]\nfile = \"" STEREOTRACK_APP_TEST_DIR "/selftest/rig-160x120.yml\"\n";
    c += "[[target]]\nname = \"red\"\nrgb = [220, 30, 30]\n" + extraTarget;
    c += "[output.jsonl]\npath = \"" + output + "\"\n";
    return c;
}

TEST(DaemonNotify, ReadyWatchdogStatusReloadAndStop) {
    const fs::path dir = fs::temp_directory_path() / ("st-notify-" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string conf = (dir / "stereotrackd.toml").string();
    const std::string poses = (dir / "poses.jsonl").string();
    constexpr int kFrames = 150;  // 3 s at 50 fps
    std::ofstream(conf) << config("", kFrames, poses);

    NotifySocket sock((dir / "notify").string());
    std::vector<Notification> got;
    const int64_t t0 = monotonicNs();
    test::ChildProcess daemon({STEREOTRACKD_PATH, "--config", conf},
                              {"NOTIFY_SOCKET=" + (dir / "notify").string(), "WATCHDOG_USEC=200000"},
                              (dir / "stderr.txt").string());

    ASSERT_TRUE(sock.waitFor("READY=1", 5000, got)) << daemon.stderrText();
    const int64_t readyNs = sock.matchedNs();

    // Frames flow: a watchdog ping about every 100 ms (half of WATCHDOG_USEC).
    sock.collect(1000, got);
    const int pets = count(got, "WATCHDOG=1", readyNs, readyNs + 1000'000'000);
    // about 10 expected; a loaded machine stalling the pipeline for >100 ms skips some
    EXPECT_GE(pets, 3) << "watchdog pings while frames flow (about 10 expected)";
    EXPECT_LE(pets, 12);
    bool sawRunningStatus = false;
    for (const auto& m : got)
        if (m.text.rfind("STATUS=", 0) == 0 && m.text.find(" fps; latency p50 ") != std::string::npos &&
            m.text.find(" ms p99 ") != std::string::npos && m.text.find("drops ") != std::string::npos)
            sawRunningStatus = true;
    EXPECT_TRUE(sawRunningStatus) << "STATUS with fps, latency and drops";

    // Reload with a second target: RELOADING then READY, the output keeps going with
    // the new target and the pair numbering carries on (the output was never reopened).
    std::ofstream(conf) << config("[[target]]\nname = \"green\"\nrgb = [30, 200, 40]\n", kFrames, poses);
    daemon.signal(SIGHUP);
    EXPECT_TRUE(sock.waitFor("RELOADING=1", 2000, got));
    EXPECT_TRUE(sock.waitFor("READY=1", 2000, got));
    {
        // Poll rather than sleep a fixed time: on a loaded machine the first pair with the
        // new target may take a while.
        std::string line, last;
        int lines = 0, withGreen = 0;
        bool firstIsPairZero = false;
        for (const int64_t until = monotonicNs() + 5'000'000'000LL; withGreen == 0 && monotonicNs() < until;) {
            sock.collect(50, got);
            std::ifstream in(poses);
            lines = withGreen = 0;
            while (std::getline(in, line)) {
                if (lines == 0) firstIsPairZero = line.rfind("{\"pair\":0,", 0) == 0;
                if (!line.empty() && line.back() != '}') break;  // being written
                ++lines;
                if (line.find("\"name\":\"green\"") != std::string::npos) ++withGreen;
                last = line;
            }
        }
        EXPECT_TRUE(firstIsPairZero);
        EXPECT_GT(withGreen, 0) << "reloaded target not in the output";
        EXPECT_LT(withGreen, lines) << "output restarted rather than continued";
        EXPECT_EQ(last.rfind("{\"pair\":" + std::to_string(lines - 1) + ",", 0), 0u) << last;
    }

    // A broken file on reload is refused and the running configuration kept.
    std::ofstream(conf) << "[[camera]]\nname = 5\n";
    daemon.signal(SIGHUP);
    EXPECT_TRUE(sock.waitFor("RELOADING=1", 2000, got));
    EXPECT_TRUE(sock.waitFor("READY=1", 2000, got));
    EXPECT_EQ(daemon.wait(0), -1) << "daemon died on a bad reload";

    // Frames stop at the end of the finite test pattern: the status says so and the
    // watchdog goes quiet.
    const int64_t endOfFrames = t0 + int64_t(kFrames) * 20'000'000;
    const int64_t waitMs = std::max<int64_t>(0, (endOfFrames - monotonicNs()) / 1'000'000) + 5000;
    ASSERT_TRUE(sock.waitFor("end of stream", int(waitMs), got)) << daemon.stderrText();
    const int64_t stalledNs = sock.matchedNs();
    EXPECT_EQ(sock.matched().rfind("STATUS=no frames", 0), 0u) << sock.matched();
    sock.collect(800, got);
    EXPECT_EQ(count(got, "WATCHDOG=1", stalledNs + 50'000'000), 0) << "watchdog fed without frames";
    EXPECT_GE(count(got, "STATUS=no frames", stalledNs + 1), 2) << "status keeps being reported";

    daemon.signal(SIGTERM);
    EXPECT_TRUE(sock.waitFor("STOPPING=1", 2000, got));
    EXPECT_EQ(daemon.wait(3000), 0);
    const std::string log = daemon.stderrText();
    EXPECT_NE(log.find("<3>reload refused, keeping the running configuration: "), std::string::npos) << log;
    EXPECT_NE(log.find("stereotrackd.toml:1:1: camera: expected exactly two [[camera]] tables"), std::string::npos) << log;
    EXPECT_NE(log.find("<5>reloaded"), std::string::npos) << log;
    EXPECT_NE(log.find("<5>stopping (Terminated)"), std::string::npos) << log;
    fs::remove_all(dir);
}

}  // namespace
}  // namespace st
