#include "app/link_sinks.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <unistd.h>

#include "core/clock.h"
#include "link/pose_frames.h"
#include "link/serial_port.h"
#include "link/socketcan_transport.h"

namespace st {
namespace {

constexpr int64_t kHeartbeatPeriodNs = 100'000'000;  // the protocol's "at least every 100 ms"

// The pipeline's poses in the link's terms: a position the stereo stage could not fix
// goes out as "not available" (NaN), never as zero.
size_t toLinkPoses(const PoseBatch& batch, std::array<link::TargetPose, kMaxTargets>& out) {
    const size_t n = size_t(std::clamp(batch.count, 0, kMaxTargets));
    for (size_t i = 0; i < n; ++i) {
        const TargetPose& p = batch.targets[i];
        link::TargetPose& t = out[i];
        t.id = p.id;
        t.state = proto::TargetState(uint8_t(p.state));
        t.flags = uint8_t((p.seenLeft ? proto::kTargetSeenLeft : 0) | (p.seenRight ? proto::kTargetSeenRight : 0) |
                          (p.state == PoseState::kMerged ? proto::kTargetCrossing : 0));
        t.confidence = p.confidence;
        for (int k = 0; k < 3; ++k) {
            t.position[k] = p.hasPosition ? double(p.position[size_t(k)]) : NAN;
            t.velocity[k] = p.hasPosition ? double(p.velocity[size_t(k)]) : NAN;
        }
        t.uncertainty = p.hasPosition ? double(p.uncertainty) : NAN;
    }
    return n;
}

// Sent when at least this long has passed since the last: with ticks every
// Pipeline::kTickNs, late by up to another tick on a busy (or emulated) board, the gap
// stays within the protocol's 100 ms (measured on the emulated arm64 board: 103 ms with
// one tick of margin, board_loop_test).
constexpr int64_t kHeartbeatDueNs = kHeartbeatPeriodNs - 2 * Pipeline::kTickNs;
// "Tracking": the last batch had a target with a fix and is at most this old.
constexpr int64_t kTrackingFreshNs = kHeartbeatPeriodNs;

// The heartbeat, on its own clock: what the box is doing and what is wrong with it, so
// that the controller holds for a known reason (a camera lost, no poses) and can tell a
// blind box from a dead link.
class HeartbeatState {
public:
    // A batch went out: what "tracking" and the frame rate are made of.
    void onBatch(const PoseBatch& batch, int64_t nowNs) {
        tracking_ = false;
        for (int i = 0; i < batch.count; ++i) tracking_ |= batch.targets[size_t(i)].hasPosition;
        lastBatchNs_ = nowNs;
        ++batches_;
        epipolar_ = batch.epipolar;
    }
    bool due(int64_t nowNs) const { return lastNs_ == 0 || nowNs - lastNs_ >= kHeartbeatDueNs; }
    // The next heartbeat; `transportErrors`: the transport's own error bits since the last.
    proto::Message next(const LinkHealth& h, int64_t nowNs, uint16_t transportErrors) {
        const double seconds = lastNs_ ? double(nowNs - lastNs_) * 1e-9 : 0;
        const double fps = seconds > 0 ? double(batches_ - batchesAtLast_) / seconds : 0;
        uint8_t health = proto::kHealthCalibrationLoaded;  // the daemon does not run without one
        if (epipolar_.checked && !epipolar_.drift) health |= proto::kHealthCalibrationConsistent;
        if (h.cameraStreaming[0]) health |= proto::kHealthCameraLeft;
        if (h.cameraStreaming[1]) health |= proto::kHealthCameraRight;
        if (h.pairing) health |= proto::kHealthPairingSynced;
        uint16_t errors = transportErrors;
        if (h.cameraLost[0]) errors |= proto::kErrorCameraLeftLost;
        if (h.cameraLost[1]) errors |= proto::kErrorCameraRightLost;
        // The rows of matched targets no longer agree: a camera has moved, the 3-D
        // positions are off (the controller holds, docs/PROTOCOL.md).
        if (epipolar_.drift) errors |= proto::kErrorCalibration;
        if (h.framesDropped > droppedAtLast_) errors |= proto::kErrorFramesDropped;
        proto::Message m{};
        m.type = proto::MessageType::kHeartbeat;
        const bool tracking = tracking_ && lastBatchNs_ != 0 && nowNs - lastBatchNs_ < kTrackingFreshNs;
        const double rawFps = std::clamp(fps * proto::kFpsRawPerHz, 0.0, double(proto::kUnsignedMax));
        m.heartbeat = proto::Heartbeat{counter_++, proto::Profile::kTrack, false, tracking, health,
                                       uint16_t(rawFps), errors};
        lastNs_ = nowNs;
        batchesAtLast_ = batches_;
        droppedAtLast_ = h.framesDropped;
        return m;
    }

private:
    int64_t lastNs_ = 0, lastBatchNs_ = 0;
    uint64_t batches_ = 0, batchesAtLast_ = 0, droppedAtLast_ = 0;
    bool tracking_ = false;
    uint8_t counter_ = 0;
    PoseBatch::Epipolar epipolar_;
};

// What both transports send: the heartbeat on its own clock (tick()), and per batch
// FrameInfo and the targets in the transport's layout, encoded into a fixed array (no
// allocation per batch).
template <link::Layout kLayout>
class ProtocolSink : public PoseSink {
public:
    int write(const PoseBatch& batch) override {
        const int64_t now = monotonicNs();
        heartbeat_.onBatch(batch, now);
        const size_t targets = toLinkPoses(batch, poses_);
        const link::FramePoses frame{uint32_t(batch.leftSequence), batch.timestampNs, poses_.data(), targets, 0};
        const size_t n = link::encodeFrame(frame, kLayout, now, messages_.data(), messages_.size());
        int result = 0;
        for (size_t i = 0; i < n; ++i) {
            const int r = send(messages_[i], now);
            if (r < 0) result = r;
        }
        return result;
    }
    int tick(const LinkHealth& health, int64_t nowNs) override {
        if (!heartbeat_.due(nowNs)) return 0;
        return send(heartbeat_.next(health, nowNs, transportErrors()), nowNs);
    }
    std::string_view name() const override { return name_; }

protected:
    virtual int send(const proto::Message& message, int64_t nowNs) = 0;
    // The transport's error bits for the heartbeat being made (none on serial).
    virtual uint16_t transportErrors() { return 0; }
    std::string name_;

private:
    HeartbeatState heartbeat_;
    std::array<link::TargetPose, kMaxTargets> poses_{};
    std::array<proto::Message, link::messagesFor(kLayout, kMaxTargets)> messages_{};
};

class CanSink : public ProtocolSink<link::Layout::kClassic> {
public:
    int open(const CanOutputConfig& c) {
        link::CanConfig cc;
        cc.interface = c.interface;
        cc.address = proto::CanAddress{proto::kDefaultBaseId, uint8_t(c.node)};
        // queue_depth counts frame pairs; each is 1 + 3 per target CAN frames
        cc.queueFrames = size_t(c.queueDepth) * link::messagesFor(link::Layout::kClassic, kMaxTargets);
        name_ = "can:" + c.interface;
        return transport_.open(cc);
    }
    uint64_t dropped() const override { return transport_.counters().dropped; }

private:
    int send(const proto::Message& m, int64_t nowNs) override { return transport_.send(m, nowNs); }
    // The queue dropping frames since the last heartbeat, and the bus being off.
    uint16_t transportErrors() override {
        const link::CanCounters& c = transport_.counters();
        uint16_t errors = 0;
        if (c.dropped > droppedAtLastHeartbeat_) errors |= proto::kErrorCanQueueOverflow;
        if (c.busOffEvents > c.recoveries) errors |= proto::kErrorCanBusOff;
        droppedAtLastHeartbeat_ = c.dropped;
        return errors;
    }
    link::SocketCanTransport transport_;
    uint64_t droppedAtLastHeartbeat_ = 0;
};

class SerialSink : public ProtocolSink<link::Layout::kFd> {
public:
    int open(const SerialOutputConfig& c, int adoptFd) {
        link::SerialConfig sc;
        sc.device = c.device;
        sc.baud = c.baud;
        // room for a few frames of 1 + 32 packets; the oldest packets go first
        sc.queuePackets = 4 * link::messagesFor(link::Layout::kFd, kMaxTargets);
        name_ = "serial:" + (c.device.empty() ? std::string("fd") : c.device);
        return adoptFd >= 0 ? port_.adopt(adoptFd, sc) : port_.open(sc);
    }
    uint64_t dropped() const override { return port_.counters().dropped; }

private:
    int send(const proto::Message& m, int64_t) override { return port_.send(m); }
    link::SerialPort port_;
};

}  // namespace

std::unique_ptr<PoseSink> openCanSink(const CanOutputConfig& config, std::string& error) {
    auto sink = std::make_unique<CanSink>();
    if (const int r = sink->open(config); r < 0) {
        error = "output.can.interface: cannot open \"" + config.interface + "\": " + strerror(-r) +
                (r == -ENODEV ? " (no such CAN interface; is it up?)"
                 : r == -EAFNOSUPPORT ? " (this kernel has no SocketCAN)" : "");
        return nullptr;
    }
    return sink;
}

std::unique_ptr<PoseSink> openSerialSink(const SerialOutputConfig& config, std::string& error) {
    auto sink = std::make_unique<SerialSink>();
    if (const int r = sink->open(config, -1); r < 0) {
        error = "output.serial.device: cannot open \"" + config.device + "\" at " + std::to_string(config.baud) +
                " baud: " + strerror(-r);
        return nullptr;
    }
    return sink;
}

std::unique_ptr<PoseSink> adoptSerialSink(int fd, const SerialOutputConfig& config, std::string& error) {
    auto sink = std::make_unique<SerialSink>();
    if (const int r = sink->open(config, fd); r < 0) {
        error = std::string("serial: cannot configure the tty: ") + strerror(-r);
        return nullptr;
    }
    return sink;
}

}  // namespace st
