#include "link/socketcan_transport.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace st::link {

const char* busStateName(BusState s) {
    switch (s) {
        case BusState::kActive: return "active";
        case BusState::kWarning: return "warning";
        case BusState::kPassive: return "passive";
        case BusState::kBusOff: return "bus-off";
        case BusState::kDown: return "down";
    }
    return "?";
}

SocketCanTransport::~SocketCanTransport() { close(); }

void SocketCanTransport::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

int SocketCanTransport::open(const CanConfig& config) {
    close();
    if (!proto::isValid(config.address) || config.queueFrames == 0) return -EINVAL;
    if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) return -ENODEV;
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return -errno;
    auto fail = [&](int err) {
        ::close(fd);
        return -err;
    };
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, config.interface.c_str(), IFNAMSIZ - 1);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) return fail(errno);
    const int ifindex = ifr.ifr_ifindex;
    if (config.fd) {
        if (ioctl(fd, SIOCGIFMTU, &ifr) < 0) return fail(errno);
        if (ifr.ifr_mtu != CANFD_MTU) return fail(EPROTONOSUPPORT);
        const int on = 1;
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) return fail(errno);
    }
    // Receive only the commands addressed to this box, and the error frames.
    can_filter filter{};
    filter.can_id = proto::canId(config.address, proto::MessageType::kCommand);
    filter.can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) < 0) return fail(errno);
    const can_err_mask_t errMask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                   CAN_ERR_RESTARTED | CAN_ERR_ACK;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errMask, sizeof errMask) < 0) return fail(errno);
    if (config.sendBufferBytes > 0 &&
        setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &config.sendBufferBytes, sizeof config.sendBufferBytes) < 0)
        return fail(errno);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail(errno);

    fd_ = fd;
    config_ = config;
    queue_.assign(config.queueFrames, proto::CanFrame{});
    head_ = count_ = 0;
    state_ = BusState::kActive;
    tokens_ = config.burstFrames;
    lastRefillNs_ = 0;
    return 0;
}

void SocketCanTransport::push(const proto::CanFrame& f) {
    if (count_ == queue_.size()) {
        head_ = (head_ + 1) % queue_.size();
        --count_;
        ++counters_.dropped;
    }
    queue_[(head_ + count_) % queue_.size()] = f;
    ++count_;
}

int SocketCanTransport::send(const proto::Message& message, int64_t nowNs) {
    proto::CanFrame f{};
    const size_t len = proto::encodePayload(message, f.data);
    if (len == 0) return -EINVAL;
    f.id = proto::canId(config_.address, message.type);
    f.len = uint8_t(len);
    f.fd = len > 8;
    return sendFrame(f, nowNs);
}

int SocketCanTransport::sendFrame(const proto::CanFrame& frame, int64_t nowNs) {
    if (fd_ < 0) return -ENOTCONN;
    if ((frame.fd || frame.len > 8) && !config_.fd) return -EINVAL;
    if (frame.len > 64) return -EINVAL;
    push(frame);
    const int r = flush(nowNs);
    return r < 0 ? r : 0;
}

bool SocketCanTransport::takeToken(int64_t nowNs) {
    if (config_.maxFramesPerSecond == 0) return true;
    if (lastRefillNs_ == 0) lastRefillNs_ = nowNs;
    tokens_ += double(nowNs - lastRefillNs_) * 1e-9 * config_.maxFramesPerSecond;
    lastRefillNs_ = nowNs;
    if (tokens_ > config_.burstFrames) tokens_ = config_.burstFrames;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
}

void SocketCanTransport::enterBusOff(BusState s, int64_t nowNs) {
    if (state_ != BusState::kBusOff && state_ != BusState::kDown) ++counters_.busOffEvents;
    state_ = s;
    nextProbeNs_ = nowNs + int64_t(config_.busOffRetryMs) * 1'000'000;
}

void SocketCanTransport::recovered() {
    if (state_ == BusState::kBusOff || state_ == BusState::kDown) ++counters_.recoveries;
    state_ = BusState::kActive;
}

int SocketCanTransport::flush(int64_t nowNs) {
    if (fd_ < 0) return -ENOTCONN;
    const bool off = state_ == BusState::kBusOff || state_ == BusState::kDown;
    if (off && nowNs < nextProbeNs_) return int(count_);
    while (count_ > 0) {
        if (!takeToken(nowNs)) {
            ++counters_.rateDeferred;
            break;
        }
        const proto::CanFrame& f = queue_[head_];
        ssize_t n;
        size_t size;
        if (config_.fd) {
            canfd_frame out{};
            out.can_id = f.id;
            out.len = f.len;
            out.flags = f.fd ? CANFD_BRS : 0;
            std::memcpy(out.data, f.data, f.len);
            // Classic-length frames go out as classic frames even on an FD socket.
            size = f.fd ? CANFD_MTU : CAN_MTU;
            n = ::write(fd_, &out, size);
        } else {
            can_frame out{};
            out.can_id = f.id;
            out.len = f.len;
            std::memcpy(out.data, f.data, f.len);
            size = CAN_MTU;
            n = ::write(fd_, &out, size);
        }
        if (n < 0) {
            const int err = errno;
            if (config_.maxFramesPerSecond) tokens_ += 1.0;  // nothing went out
            if (err == EAGAIN || err == ENOBUFS) {
                ++counters_.kernelFull;
                return int(count_);
            }
            if (err == ENETDOWN || err == ENXIO) {
                enterBusOff(BusState::kDown, nowNs);
                return int(count_);
            }
            if (err == EINTR) continue;
            ++counters_.writeErrors;
            return -err;
        }
        if (off) {
            recovered();  // the probe went through
        }
        head_ = (head_ + 1) % queue_.size();
        --count_;
        ++counters_.sent;
    }
    return int(count_);
}

void SocketCanTransport::onErrorFrame(uint32_t canId, const uint8_t* data, int64_t nowNs) {
    ++counters_.errorFrames;
    if (canId & CAN_ERR_BUSOFF) {
        enterBusOff(BusState::kBusOff, nowNs);
        return;
    }
    if (canId & CAN_ERR_RESTARTED) {
        recovered();
        return;
    }
    if (canId & CAN_ERR_CRTL) {
        const uint8_t c = data[1];
        if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) state_ = BusState::kPassive;
        else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) state_ = BusState::kWarning;
#ifdef CAN_ERR_CRTL_ACTIVE
        else if (c & CAN_ERR_CRTL_ACTIVE) state_ = BusState::kActive;
#endif
    }
}

int SocketCanTransport::poll(const CommandHandler& handler, int64_t nowNs) {
    if (fd_ < 0) return -ENOTCONN;
    int delivered = 0;
    for (;;) {
        canfd_frame in{};
        const ssize_t n = ::read(fd_, &in, sizeof in);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) break;
            if (errno == ENETDOWN) {
                enterBusOff(BusState::kDown, nowNs);
                break;
            }
            return -errno;
        }
        if (n != ssize_t(CAN_MTU) && n != ssize_t(CANFD_MTU)) continue;
        if (in.can_id & CAN_ERR_FLAG) {
            onErrorFrame(in.can_id & CAN_ERR_MASK, in.data, nowNs);
            continue;
        }
        proto::CanFrame f{};
        f.id = in.can_id & CAN_EFF_MASK;
        if (in.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) f.id = 0xFFFFFFFFu;  // not protocol frames
        f.len = in.len > 64 ? 64 : in.len;
        f.fd = n == ssize_t(CANFD_MTU);
        std::memcpy(f.data, in.data, f.len);
        proto::Message m{};
        if (proto::decodeCanFrame(config_.address.baseId, proto::Receiver::kBox, f, m) != proto::DecodeStatus::kOk ||
            m.node != config_.address.nodeId) {
            ++counters_.rejected;
            continue;
        }
        ++counters_.received;
        ++delivered;
        handler(m.command);
    }
    return delivered;
}

}  // namespace st::link
