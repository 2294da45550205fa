#include "fake_gige_rig.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace st::testing {
namespace {

constexpr const char* kFakeCamera = "arv-fake-gv-camera-0.8";

// Runs argv (inside the network namespace of `nsPid`, if > 0) and waits for it. Only
// async-signal-safe calls between fork and exec: Aravis threads may hold locks.
int run(const std::vector<std::string>& argv, pid_t nsPid = 0) {
    const std::string nsPath = "/proc/" + std::to_string(nsPid) + "/ns/net";
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t pid = fork();
    if (pid < 0) return -errno;
    if (pid == 0) {
        if (nsPid > 0) {
            const int fd = open(nsPath.c_str(), O_RDONLY);
            if (fd < 0 || setns(fd, CLONE_NEWNET) != 0) _exit(126);
        }
        execvp(args[0], args.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void mustRun(const std::vector<std::string>& argv, pid_t nsPid = 0) {
    if (run(argv, nsPid) != 0) {
        std::string cmd;
        for (const std::string& a : argv) cmd += a + " ";
        throw std::runtime_error("fake GigE rig: command failed: " + cmd);
    }
}

// A process whose only job is to own a fresh network namespace until the test ends.
pid_t startHolder() {
    int ready[2];
    if (pipe(ready) != 0) throw std::runtime_error("pipe");
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(0);  // the test died before prctl took effect
        close(ready[0]);
        const char ok = unshare(CLONE_NEWNET) == 0 ? 'y' : 'n';
        (void)!write(ready[1], &ok, 1);
        for (;;) pause();
    }
    close(ready[1]);
    char ok = 'n';
    (void)!read(ready[0], &ok, 1);
    close(ready[0]);
    if (pid < 0 || ok != 'y') throw std::runtime_error("fake GigE rig: cannot create a namespace");
    return pid;
}

void stopProcess(pid_t& pid) {
    if (pid <= 0) return;
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    pid = -1;
}

// Whether something in `pid`'s network namespace listens on GVCP's UDP port 3956.
bool gvcpBound(pid_t pid) {
    std::ifstream udp("/proc/" + std::to_string(pid) + "/net/udp");
    std::string line;
    while (std::getline(udp, line))
        if (line.find(":0F74 ") != std::string::npos) return true;
    return false;
}

}  // namespace

bool FakeGigeRig::enterPrivateNetwork(std::string& why) {
    if (run({"sh", "-c", std::string("command -v ") + kFakeCamera + " >/dev/null && command -v ip >/dev/null"}) != 0) {
        why = std::string(kFakeCamera) + " or ip not installed (scripts/deps/gige.txt)";
        return false;
    }
    if (unshare(CLONE_NEWNET) != 0) {
        why = std::string("cannot create a network namespace (") + std::strerror(errno) +
              "): run as root";
        return false;
    }
    if (run({"ip", "link", "set", "lo", "up"}) != 0) {
        why = "cannot bring up loopback in the private namespace";
        return false;
    }
    return true;
}

FakeGigeRig::~FakeGigeRig() {
    for (Camera& c : cameras_) {
        stopProcess(c.fake);
        // Deleting one end removes the pair now; the holder's namespace alone would take
        // it down later, from a kernel work queue, and the next rig's "ip link add" of
        // the same name then fails with "File exists" (seen in CI).
        run({"ip", "link", "del", "st-gv" + std::to_string(c.index)});
        stopProcess(c.holder);
    }
}

std::string FakeGigeRig::localAddress(int index) const {
    return "10.77." + std::to_string(index) + ".1";
}

FakeGigeRig::Camera& FakeGigeRig::find(int index) {
    for (Camera& c : cameras_)
        if (c.index == index) return c;
    throw std::runtime_error("fake GigE rig: no camera " + std::to_string(index));
}

std::string FakeGigeRig::addCamera(int index, const std::string& serial, int lostPerThousand,
                                   int mtu) {
    Camera c;
    c.index = index;
    c.serial = serial;
    c.lostPerThousand = lostPerThousand;
    c.holder = startHolder();
    const std::string near = "st-gv" + std::to_string(index);
    const std::string far = "st-cam" + std::to_string(index);
    const std::string prefix = "10.77." + std::to_string(index) + ".";
    mustRun({"ip", "link", "add", near, "mtu", std::to_string(mtu), "type", "veth", "peer", "name",
             far, "mtu", std::to_string(mtu), "netns", std::to_string(c.holder)});
    mustRun({"ip", "addr", "add", prefix + "1/24", "dev", near});
    mustRun({"ip", "link", "set", near, "up"});
    mustRun({"ip", "link", "set", "lo", "up"}, c.holder);
    mustRun({"ip", "addr", "add", prefix + "2/24", "dev", far}, c.holder);
    mustRun({"ip", "link", "set", far, "up"}, c.holder);
    startFake(c);
    cameras_.push_back(c);
    return prefix + "2";
}

void FakeGigeRig::startFake(Camera& c) {
    const std::string nsPath = "/proc/" + std::to_string(c.holder) + "/ns/net";
    const std::string iface = "st-cam" + std::to_string(c.index);
    const std::string ratio = std::to_string(c.lostPerThousand);
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(0);
        const int fd = open(nsPath.c_str(), O_RDONLY);
        if (fd < 0 || setns(fd, CLONE_NEWNET) != 0) _exit(126);
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, STDOUT_FILENO);
        dup2(null, STDERR_FILENO);
        execlp(kFakeCamera, kFakeCamera, "-i", iface.c_str(), "-s", c.serial.c_str(), "-r",
               ratio.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    if (pid < 0) throw std::runtime_error("fake GigE rig: fork failed");
    c.fake = pid;
    for (int i = 0; i < 300 && !gvcpBound(pid); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!gvcpBound(pid)) throw std::runtime_error("fake GigE rig: camera " + c.serial + " did not start");
}

void FakeGigeRig::killCamera(int index) { stopProcess(find(index).fake); }

void FakeGigeRig::restartCamera(int index) {
    Camera& c = find(index);
    stopProcess(c.fake);
    startFake(c);
}

}  // namespace st::testing
