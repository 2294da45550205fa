#include "capture/libcamera_source.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "capture/libcamera_protocol.h"
#include "core/clock.h"

namespace st {
namespace {

namespace ipc = libcamera_ipc;
static_assert(LibcameraSource::kMaxBuffers == ipc::kMaxBuffers);

constexpr int kIdShift = 4;  // bufferId = generation << kIdShift | index
static_assert((1 << kIdShift) == LibcameraSource::kMaxBuffers);

void sleepUntil(int64_t deadlineNs) {
    const int64_t ns = deadlineNs - monotonicNs();
    if (ns <= 0) return;
    timespec ts{time_t(ns / 1'000'000'000), long(ns % 1'000'000'000)};
    while (nanosleep(&ts, &ts) < 0 && errno == EINTR) {
    }
}

// Starts the helper with its end of a fresh socket pair as descriptor 3. 0 and `pid`,
// `socketFd` set, or -errno.
int spawnHelper(const std::string& helper, const std::vector<std::string>& args, pid_t& pid, int& socketFd) {
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, sv) < 0) return -errno;
    std::vector<char*> argv;  // built before fork: the child may only exec
    argv.push_back(const_cast<char*>(helper.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid = fork();
    if (pid < 0) {
        const int err = errno;
        close(sv[0]);
        close(sv[1]);
        return -err;
    }
    if (pid == 0) {  // async-signal-safe calls only until exec (the parent has threads)
        if (sv[1] == ipc::kHelperSocketFd) fcntl(sv[1], F_SETFD, 0);
        else dup2(sv[1], ipc::kHelperSocketFd);
        execv(argv[0], argv.data());
        _exit(127);
    }
    close(sv[1]);
    socketFd = sv[0];
    return 0;
}

// Waits up to graceMs for the child to exit, then kills it; its wait status.
int reap(pid_t pid, int graceMs) {
    int status = 0;
    const int64_t deadline = monotonicNs() + int64_t(graceMs) * 1'000'000;
    while (true) {
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid || (r < 0 && errno != EINTR)) return status;
        if (r == 0 && monotonicNs() >= deadline) break;
        sleepUntil(monotonicNs() + 5'000'000);
    }
    kill(pid, SIGKILL);
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
}

std::string describeExit(int status) {
    if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        return "killed by signal " + std::to_string(sig) +
               (sig == SIGABRT ? " (SIGABRT: libcamera aborted)" : sig == SIGKILL ? " (SIGKILL)" : "");
    }
    return "ended";
}

// One datagram, up to `size` bytes, with up to kMaxBuffers descriptors. Bytes read, 0
// at end of stream (the child closed its end or died), or -errno.
ssize_t receive(int fd, void* buffer, size_t size, int* fds, int& fdCount) {
    iovec iov{buffer, size};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * ipc::kMaxBuffers)];
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    fdCount = 0;
    ssize_t n;
    do {
        n = recvmsg(fd, &msg, MSG_DONTWAIT | MSG_CMSG_CLOEXEC);
    } while (n < 0 && errno == EINTR);
    if (n < 0) return -errno;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
        const int count = int((c->cmsg_len - CMSG_LEN(0)) / sizeof(int));
        for (int i = 0; i < count; ++i) {
            int d;
            std::memcpy(&d, CMSG_DATA(c) + sizeof(int) * size_t(i), sizeof d);
            if (fdCount < ipc::kMaxBuffers) fds[fdCount++] = d;
            else close(d);
        }
    }
    return n;
}

ipc::Type typeOf(const char* buffer, ssize_t n) {
    ipc::Type t{};
    if (n >= ssize_t(sizeof t)) std::memcpy(&t, buffer, sizeof t);
    return t;
}

// Waits for a readable socket until the deadline: 1 readable, 0 timed out, -errno.
int waitReadable(int fd, int64_t deadlineNs) {
    while (true) {
        const int64_t left = deadlineNs - monotonicNs();
        pollfd p{fd, POLLIN, 0};
        const int n = poll(&p, 1, left <= 0 ? 0 : int((left + 999'999) / 1'000'000));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return -errno;
        return n > 0 ? 1 : 0;
    }
}

}  // namespace

std::string libcameraHelperPath(const std::string& configured) {
    if (!configured.empty()) return configured;
    if (const char* env = std::getenv("STEREOTRACK_LIBCAMERA_HELPER"); env && *env) return env;
    // installed beside the program (the package's prefix is chosen at packaging time,
    // so /usr/sbin/stereotrackd finds /usr/libexec/stereotrack/...), else at the prefix
    // this build was configured with
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto beside = exe.parent_path().parent_path() / "libexec/stereotrack/st-libcamera-helper";
        if (access(beside.c_str(), X_OK) == 0) return beside.string();
    }
    if (access(ST_LIBCAMERA_HELPER_INSTALLED, X_OK) == 0) return ST_LIBCAMERA_HELPER_INSTALLED;
    return ST_LIBCAMERA_HELPER_BUILT;
}

std::vector<LibcameraCameraInfo> listLibcameraCameras(const std::string& helper) {
    std::vector<LibcameraCameraInfo> out;
    pid_t pid = -1;
    int fd = -1;
    if (spawnHelper(libcameraHelperPath(helper), {"list"}, pid, fd) < 0) return out;
    const int64_t deadline = monotonicNs() + 30'000'000'000;
    alignas(8) char buffer[ipc::kMaxMessage];
    int fds[ipc::kMaxBuffers];
    int fdCount = 0;
    while (waitReadable(fd, deadline) > 0) {
        const ssize_t n = receive(fd, buffer, sizeof buffer, fds, fdCount);
        if (n == -EAGAIN) continue;
        if (n <= 0 || typeOf(buffer, n) != ipc::Type::kCamera || n != ssize_t(sizeof(ipc::Camera))) break;
        ipc::Camera c;
        std::memcpy(&c, buffer, sizeof c);
        LibcameraCameraInfo info;
        info.id = std::string(c.id, strnlen(c.id, sizeof c.id));
        info.model = std::string(c.model, strnlen(c.model, sizeof c.model));
        for (int i = 0; i < std::clamp(c.formatCount, 0, 16); ++i) info.formats.push_back(PixelFormat(c.formats[i]));
        out.push_back(std::move(info));
    }
    close(fd);
    reap(pid, 3000);
    return out;
}

LibcameraSource::LibcameraSource(LibcameraConfig config) : config_(std::move(config)) {
    config_.buffers = std::clamp(config_.buffers, 2, kMaxBuffers);
    cameraId_ = config_.cameraId.empty() ? "libcamera:first" : config_.cameraId;
}

LibcameraSource::~LibcameraSource() {
    stop();
    for (auto& o : orphans_)
        if (o.base) munmap(o.base, o.length);
}

int LibcameraSource::start() {
    if (started_) return 0;
    lastError_.clear();
    helper_ = libcameraHelperPath(config_.helper);
    if (access(helper_.c_str(), X_OK) != 0) {
        lastError_ = "libcamera: helper program " + helper_ +
                     " is missing or not executable (STEREOTRACK_LIBCAMERA_HELPER names another)";
        return -ENOENT;
    }
    if (const int r = spawn(); r < 0) return r;
    const int r = awaitConfigured(monotonicNs() + int64_t(config_.startTimeoutMs) * 1'000'000);
    if (r < 0) {
        if (r == -ETIMEDOUT)
            lastError_ = "libcamera: camera " + cameraId_ + " not configured within " +
                         std::to_string(config_.startTimeoutMs) + " ms";
        endChild(0);
        state_ = State::kIdle;
        return r;
    }
    started_ = true;
    backoffMs_ = config_.reconnectMinMs;
    return 0;
}

void LibcameraSource::stop() {
    if (child_ >= 0) endChild(3000);  // closing the socket asks the helper to stop the camera
    unmapAll();
    state_ = State::kIdle;
    started_ = false;
}

int LibcameraSource::spawn() {
    const std::vector<std::string> args{"stream",
                                        config_.cameraId,
                                        std::to_string(int(config_.format)),
                                        config_.allowOtherFormat ? "1" : "0",
                                        std::to_string(config_.width),
                                        std::to_string(config_.height),
                                        std::to_string(config_.fps),
                                        std::to_string(config_.buffers),
                                        std::to_string(config_.stallMs)};
    if (const int r = spawnHelper(helper_, args, child_, socket_); r < 0) {
        lastError_ = "libcamera: cannot start " + helper_ + ": " + std::strerror(-r);
        child_ = -1;
        return r;
    }
    state_ = State::kStarting;
    return 0;
}

int LibcameraSource::awaitConfigured(int64_t deadlineNs) {
    alignas(8) char buffer[ipc::kMaxMessage];
    int fds[ipc::kMaxBuffers];
    int fdCount = 0;
    while (true) {
        const int w = waitReadable(socket_, deadlineNs);
        if (w < 0) return w;
        if (w == 0) return -ETIMEDOUT;
        const ssize_t n = receive(socket_, buffer, sizeof buffer, fds, fdCount);
        if (n == -EAGAIN) continue;
        const ipc::Type type = typeOf(buffer, n);
        if (n > 0 && type == ipc::Type::kConfigured) {
            const int r = onConfigured(buffer, size_t(n), fds, fdCount);
            if (r < 0) endChild(0);
            return r;
        }
        for (int i = 0; i < fdCount; ++i) close(fds[i]);
        if (n > 0 && (type == ipc::Type::kError || type == ipc::Type::kRemoved) && n == ssize_t(sizeof(ipc::Error))) {
            ipc::Error e;
            std::memcpy(&e, buffer, sizeof e);
            lastError_.assign(e.text, strnlen(e.text, sizeof e.text));
            endChild(1000);
            return e.error < 0 ? e.error : -EIO;
        }
        if (n <= 0) {
            const int status = reap(child_, 1000);
            child_ = -1;
            close(socket_);
            socket_ = -1;
            lastError_ = "libcamera: helper " + helper_ + " " + describeExit(status) + " before configuring " + cameraId_;
            return -EIO;
        }
    }
}

int LibcameraSource::onConfigured(const void* message, size_t size, const int* fds, int fdCount) {
    ipc::Configured c;
    auto closeAll = [&] {
        for (int i = 0; i < fdCount; ++i) close(fds[i]);
    };
    if (size != sizeof c) {
        closeAll();
        lastError_ = "libcamera: malformed message from " + helper_;
        return -EPROTO;
    }
    std::memcpy(&c, message, sizeof c);
    if (c.buffers < 2 || c.buffers > kMaxBuffers || fdCount != c.buffers || c.format < 0 ||
        c.format >= kPixelFormatCount) {
        closeAll();
        lastError_ = "libcamera: helper sent " + std::to_string(fdCount) + " buffers for " + std::to_string(c.buffers);
        return -EPROTO;
    }
    format_ = PixelFormat(c.format);
    width_ = c.width;
    height_ = c.height;
    stride_ = c.stride;
    cameraId_.assign(c.cameraId, strnlen(c.cameraId, sizeof c.cameraId));
    ++generation_;
    int error = 0;
    for (int i = 0; i < c.buffers; ++i) {
        // mapped once per helper; the mapping keeps the dmabuf alive, so the descriptor
        // is not needed after this (and a held frame outlives the helper)
        void* base = error ? MAP_FAILED : mmap(nullptr, size_t(c.length[i]), PROT_READ, MAP_SHARED, fds[i], 0);
        if (base == MAP_FAILED && !error) error = -errno;
        close(fds[i]);
        if (base == MAP_FAILED) continue;
        Mapped& m = mapped_[size_t(i)];
        m = Mapped{};
        m.base = base;
        m.length = size_t(c.length[i]);
        m.plane[0] = static_cast<const uint8_t*>(base);
        m.plane[1] = c.plane1Offset[i] ? m.plane[0] + c.plane1Offset[i] : nullptr;
        bufferCount_ = i + 1;
    }
    if (error) {
        lastError_ = "libcamera: mapping the buffers of " + cameraId_ + " failed: " + std::strerror(-error);
        unmapAll();
        return error;
    }
    haveSequence_ = false;
    state_ = State::kStreaming;
    return 0;
}

void LibcameraSource::endChild(int graceMs) {
    if (socket_ >= 0) close(socket_);
    socket_ = -1;
    if (child_ >= 0) reap(child_, graceMs);
    child_ = -1;
}

void LibcameraSource::unmapAll() {
    for (int i = 0; i < bufferCount_; ++i) {
        Mapped& m = mapped_[size_t(i)];
        if (!m.base) continue;
        if (m.held) {  // the consumer still reads it: unmapped on release
            auto slot = std::find_if(orphans_.begin(), orphans_.end(), [](const Mapped& o) { return !o.base; });
            if (slot != orphans_.end()) {
                *slot = m;
                slot->generation = generation_;
                slot->index = i;
            } else {
                munmap(m.base, m.length);
            }
        } else {
            munmap(m.base, m.length);
        }
        m = Mapped{};
    }
    bufferCount_ = 0;
}

void LibcameraSource::childGone(const std::string& why) {
    ++counters_.errors;
    const pid_t pid = child_;
    child_ = -1;
    close(socket_);
    socket_ = -1;
    const int status = reap(pid, 1000);
    lastError_ = why + " (helper " + describeExit(status) + "); reconnecting";
    unmapAll();
    state_ = State::kIdle;
    nextAttemptNs_ = monotonicNs() + int64_t(backoffMs_) * 1'000'000;
}

int LibcameraSource::reconnect(int64_t deadlineNs) {
    while (true) {
        if (state_ == State::kIdle) {
            const int64_t now = monotonicNs();
            if (now < nextAttemptNs_) {
                if (now >= deadlineNs) return -ENODEV;
                sleepUntil(std::min(nextAttemptNs_, deadlineNs));
                continue;
            }
            if (spawn() < 0) {
                nextAttemptNs_ = monotonicNs() + int64_t(backoffMs_) * 1'000'000;
                backoffMs_ = std::min(backoffMs_ * 2, config_.reconnectMaxMs);
                continue;
            }
        }
        const int r = awaitConfigured(deadlineNs);
        if (r == 0) {
            if (counters_.delivered) sequenceOffset_ = lastSequence_ + 1;
            ++counters_.reconnects;
            backoffMs_ = config_.reconnectMinMs;
            return 0;
        }
        if (r == -ETIMEDOUT) return -ENODEV;  // the helper is still starting: next call
        // refused (the camera is not back yet) or died: try again later
        endChild(0);
        state_ = State::kIdle;
        nextAttemptNs_ = monotonicNs() + int64_t(backoffMs_) * 1'000'000;
        backoffMs_ = std::min(backoffMs_ * 2, config_.reconnectMaxMs);
    }
}

void LibcameraSource::sendRelease(int index) {
    const ipc::Release r{ipc::Type::kRelease, index};
    // fails only when the helper is gone, which next() sees and handles
    (void)send(socket_, &r, sizeof r, MSG_NOSIGNAL | MSG_DONTWAIT);
}

int LibcameraSource::next(Frame& frame, int timeoutMs) {
    if (!started_) return -EINVAL;
    const int64_t deadline = monotonicNs() + int64_t(std::max(timeoutMs, 0)) * 1'000'000;
    alignas(8) char buffer[ipc::kMaxMessage];
    int fds[ipc::kMaxBuffers];
    int fdCount = 0;
    while (true) {
        if (state_ != State::kStreaming) {
            if (const int r = reconnect(deadline); r < 0) return r;
        }
        const int w = waitReadable(socket_, deadline);
        if (w < 0) return w;
        if (w == 0) return -ETIMEDOUT;
        const ssize_t n = receive(socket_, buffer, sizeof buffer, fds, fdCount);
        for (int i = 0; i < fdCount; ++i) close(fds[i]);
        if (n == -EAGAIN) continue;
        const ipc::Type type = typeOf(buffer, n);
        if (n <= 0 || type == ipc::Type::kRemoved || type == ipc::Type::kError) {
            std::string why = "libcamera: lost the helper of camera " + cameraId_;
            if (n == ssize_t(sizeof(ipc::Error))) {
                ipc::Error e;
                std::memcpy(&e, buffer, sizeof e);
                why = "libcamera: camera " + cameraId_ + " gone: " + std::string(e.text, strnlen(e.text, sizeof e.text));
            }
            childGone(why);
            return -ENODEV;
        }
        if (type != ipc::Type::kFrame || n != ssize_t(sizeof(ipc::FrameDone))) continue;
        ipc::FrameDone d;
        std::memcpy(&d, buffer, sizeof d);
        if (d.index < 0 || d.index >= bufferCount_) {
            ++counters_.errors;
            continue;
        }
        if (haveSequence_ && d.sequence > lastDriverSequence_ + 1) counters_.dropped += d.sequence - lastDriverSequence_ - 1;
        haveSequence_ = true;
        lastDriverSequence_ = d.sequence;
        if (!d.ok) {
            ++counters_.errors;
            sendRelease(d.index);
            continue;
        }
        Mapped& m = mapped_[size_t(d.index)];
        frame = Frame{};
        frame.image = ImageView{m.plane[0], width_, height_, stride_, format_};
        if (format_ == PixelFormat::kNv12) {
            frame.image.plane1 = m.plane[1];
            frame.image.stride1 = stride_;
        }
        frame.timestampNs = d.timestampNs;
        frame.sequence = sequenceOffset_ + d.sequence;
        lastSequence_ = frame.sequence;
        frame.handoverNs = monotonicNs();
        frame.bufferId = int(((generation_ & 0xffffff) << kIdShift) | uint32_t(d.index));
        m.held = true;
        ++counters_.delivered;
        return 0;
    }
}

void LibcameraSource::release(const Frame& frame) {
    if (frame.bufferId < 0) return;
    const int index = frame.bufferId & (kMaxBuffers - 1);
    const uint32_t gen = uint32_t(frame.bufferId) >> kIdShift;
    if (gen != (generation_ & 0xffffff) || state_ != State::kStreaming) {
        // from a helper that is gone: only its mapping is left to drop
        for (Mapped& o : orphans_) {
            if (o.base && o.index == index && (o.generation & 0xffffff) == gen) {
                munmap(o.base, o.length);
                o = Mapped{};
            }
        }
        return;
    }
    Mapped& m = mapped_[size_t(index)];
    if (!m.held) return;
    m.held = false;
    sendRelease(index);
}

SourceCounters LibcameraSource::counters() const { return counters_; }

}  // namespace st
