#pragma once

// The controller's end of a CAN bus in the daemon tests: a raw CAN socket on an
// interface (vcan0 in the VM guests), each frame decoded with the protocol's own
// decoder, with the kernel's receive time (SO_TIMESTAMPNS) on CLOCK_MONOTONIC.
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <ctime>

#include "core/clock.h"
#include "link/protocol/stereotrack_protocol.h"

namespace st::test {

class CanReader {
public:
    explicit CanReader(const char* iface) {
        fd_ = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK, CAN_RAW);
        if (fd_ < 0) return;
        // the daemon may send faster than a test reads while it checks: a deep buffer
        const int big = 8 << 20, on = 1;
        setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &big, sizeof big);
        setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
        sockaddr_can a{};
        a.can_family = AF_CAN;
        a.can_ifindex = int(if_nametoindex(iface));
        if (a.can_ifindex == 0 || bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
            ::close(fd_);
            fd_ = -1;
        }
        // SO_TIMESTAMPNS gives CLOCK_REALTIME; nothing steps the clock in a test run
        timespec r{}, m{};
        clock_gettime(CLOCK_REALTIME, &r);
        clock_gettime(CLOCK_MONOTONIC, &m);
        realtimeMinusMonotonic_ = (int64_t(r.tv_sec) - int64_t(m.tv_sec)) * 1'000'000'000 + (r.tv_nsec - m.tv_nsec);
    }
    ~CanReader() {
        if (fd_ >= 0) ::close(fd_);
    }
    CanReader(const CanReader&) = delete;
    CanReader& operator=(const CanReader&) = delete;

    bool ok() const { return fd_ >= 0; }

    // The next frame that decodes (frames that do not are counted in undecodable), or
    // false when none arrives within timeoutMs (0: only what is waiting).
    bool next(proto::Message& m, int64_t& receivedNs, int timeoutMs) {
        for (;;) {
            can_frame f{};
            iovec io{&f, sizeof f};
            alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
            msghdr h{};
            h.msg_iov = &io;
            h.msg_iovlen = 1;
            h.msg_control = control;
            h.msg_controllen = sizeof control;
            if (recvmsg(fd_, &h, 0) != ssize_t(sizeof f)) {
                pollfd p{fd_, POLLIN, 0};
                if (timeoutMs <= 0 || poll(&p, 1, timeoutMs) <= 0) return false;
                continue;
            }
            ++frames;
            receivedNs = monotonicNs();
            for (cmsghdr* c = CMSG_FIRSTHDR(&h); c; c = CMSG_NXTHDR(&h, c))
                if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
                    timespec t;
                    std::memcpy(&t, CMSG_DATA(c), sizeof t);
                    receivedNs = int64_t(t.tv_sec) * 1'000'000'000 + t.tv_nsec - realtimeMinusMonotonic_;
                }
            proto::CanFrame c{f.can_id & CAN_SFF_MASK, f.len, false, {}};
            std::memcpy(c.data, f.data, f.len);
            if (proto::decodeCanFrame(proto::kDefaultBaseId, proto::Receiver::kController, c, m) ==
                proto::DecodeStatus::kOk)
                return true;
            ++undecodable;
        }
    }

    uint64_t frames = 0, undecodable = 0;

private:
    int fd_ = -1;
    int64_t realtimeMinusMonotonic_ = 0;
};

}  // namespace st::test
