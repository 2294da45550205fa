#pragma once
// SocketCAN transport for the wire protocol (Linux raw CAN sockets, classic CAN and CAN FD).
//
// Sending never blocks tracking: frames go into a bounded queue (sized at open) that is
// written non-blocking as far as the kernel takes them. A full queue drops its oldest
// frame and counts it. Frames the kernel refuses for lack of room (EAGAIN from a full
// socket send buffer, ENOBUFS from a full device queue) stay queued for the next flush.
// An optional token bucket limits the frame rate on the bus.
//
// Bus state: error frames (CAN_ERR_FLAG) are received and classified; on bus-off, or
// when the interface goes down (ENETDOWN), the transport stops writing, keeps only the
// newest frames, and probes again every busOffRetryMs until a write succeeds or the
// controller reports a restart (CAN_ERR_RESTARTED); the kernel's own restart-ms does the
// controller restart. Commands addressed to this box are received, decoded and handed
// to a callback.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "link/protocol/stereotrack_protocol.h"

namespace st::link {

struct CanConfig {
    std::string interface = "can0";
    bool fd = false;                      // send the CAN FD layouts (interface MTU must be 72)
    proto::CanAddress address{proto::kDefaultBaseId, 0};
    size_t queueFrames = 256;             // send queue bound
    uint32_t maxFramesPerSecond = 0;      // 0: unlimited
    uint32_t burstFrames = 32;            // token bucket depth when rate limited
    int sendBufferBytes = 0;              // SO_SNDBUF, 0: kernel default
    uint32_t busOffRetryMs = 100;
};

enum class BusState : uint8_t { kActive, kWarning, kPassive, kBusOff, kDown };
const char* busStateName(BusState s);

struct CanCounters {
    uint64_t sent = 0;            // frames written
    uint64_t dropped = 0;         // dropped from the full queue, oldest first
    uint64_t kernelFull = 0;      // writes refused with EAGAIN/ENOBUFS (frame kept, retried)
    uint64_t rateDeferred = 0;    // flushes that stopped at the rate limit
    uint64_t writeErrors = 0;     // other write errors
    uint64_t errorFrames = 0;
    uint64_t busOffEvents = 0;
    uint64_t recoveries = 0;      // back to active after bus-off or interface down
    uint64_t received = 0;        // commands delivered
    uint64_t rejected = 0;        // frames in the command id that failed to decode
};

class SocketCanTransport {
public:
    using CommandHandler = std::function<void(const proto::Command&)>;

    SocketCanTransport() = default;
    ~SocketCanTransport();
    SocketCanTransport(const SocketCanTransport&) = delete;
    SocketCanTransport& operator=(const SocketCanTransport&) = delete;

    // Opens a raw CAN socket on config.interface. Returns 0 or: -EINVAL (bad address or
    // zero queue), -ENODEV (no such interface), -EPROTONOSUPPORT (fd requested but the
    // interface is classic CAN only), -EAFNOSUPPORT (kernel without CAN), or the -errno
    // of socket/bind/setsockopt.
    [[nodiscard]] int open(const CanConfig& config);
    void close();
    bool isOpen() const { return fd_ >= 0; }
    int fd() const { return fd_; }

    // Queues one message (its frame id from the configured address) and flushes.
    // Returns 0, -ENOTCONN when closed, -EINVAL for an unknown type or an FD-only message
    // on a classic configuration.
    [[nodiscard]] int send(const proto::Message& message, int64_t nowNs);
    [[nodiscard]] int sendFrame(const proto::CanFrame& frame, int64_t nowNs);
    // Writes queued frames within the rate limit and bus state. Returns frames still
    // queued (>= 0) or -errno of an unexpected write error.
    int flush(int64_t nowNs);

    // Reads what has arrived: error frames update the bus state, commands for this box
    // go to the handler. Returns the number of commands delivered or -errno.
    int poll(const CommandHandler& handler, int64_t nowNs);

    BusState state() const { return state_; }
    size_t queued() const { return count_; }
    const CanCounters& counters() const { return counters_; }

private:
    void push(const proto::CanFrame& f);
    void onErrorFrame(uint32_t canId, const uint8_t* data, int64_t nowNs);
    void enterBusOff(BusState s, int64_t nowNs);
    void recovered();
    bool takeToken(int64_t nowNs);

    int fd_ = -1;
    CanConfig config_;
    std::vector<proto::CanFrame> queue_;  // ring
    size_t head_ = 0, count_ = 0;
    BusState state_ = BusState::kActive;
    int64_t nextProbeNs_ = 0;
    double tokens_ = 0;
    int64_t lastRefillNs_ = 0;
    CanCounters counters_;
};

}  // namespace st::link
