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

// What every frame's heartbeat says: tracking while any target has a fix.
proto::Message heartbeat(uint8_t counter, const PoseBatch& batch, double fps) {
    proto::Message m{};
    m.type = proto::MessageType::kHeartbeat;
    bool tracking = false;
    for (int i = 0; i < batch.count; ++i) tracking |= batch.targets[size_t(i)].hasPosition;
    const double rawFps = std::clamp(fps * proto::kFpsRawPerHz, 0.0, double(proto::kUnsignedMax));
    m.heartbeat = proto::Heartbeat{counter, proto::Profile::kTrack, false, tracking,
                                   uint8_t(proto::kHealthCameraLeft | proto::kHealthCameraRight |
                                           proto::kHealthCalibrationLoaded | proto::kHealthPairingSynced),
                                   uint16_t(rawFps), 0};
    return m;
}

// Heartbeat pacing and the frame-rate estimate shared by both transports.
class HeartbeatClock {
public:
    // True when a heartbeat is due with this batch; `fps` is then the rate since the last.
    bool due(int64_t nowNs, uint64_t pair, double& fps) {
        if (lastNs_ != 0 && nowNs - lastNs_ < kHeartbeatPeriodNs) return false;
        fps = lastNs_ ? double(pair - lastPair_) * 1e9 / double(nowNs - lastNs_) : 0;
        lastNs_ = nowNs;
        lastPair_ = pair;
        return true;
    }
    uint8_t counter = 0;

private:
    int64_t lastNs_ = 0;
    uint64_t lastPair_ = 0;
};

// What both transports send per batch: a heartbeat when due, FrameInfo and the targets
// in the transport's layout, encoded into a fixed array (no allocation per batch).
template <link::Layout kLayout>
class ProtocolSink : public PoseSink {
public:
    int write(const PoseBatch& batch) override {
        const int64_t now = monotonicNs();
        size_t n = 0;
        double fps = 0;
        if (clock_.due(now, batch.pairSequence, fps)) messages_[n++] = heartbeat(clock_.counter++, batch, fps);
        const size_t targets = toLinkPoses(batch, poses_);
        const link::FramePoses frame{uint32_t(batch.leftSequence), batch.timestampNs, poses_.data(), targets, 0};
        n += link::encodeFrame(frame, kLayout, now, messages_.data() + n, messages_.size() - n);
        int result = 0;
        for (size_t i = 0; i < n; ++i) {
            const int r = send(messages_[i], now);
            if (r < 0) result = r;
        }
        return result;
    }
    std::string_view name() const override { return name_; }

protected:
    virtual int send(const proto::Message& message, int64_t nowNs) = 0;
    std::string name_;

private:
    HeartbeatClock clock_;
    std::array<link::TargetPose, kMaxTargets> poses_{};
    std::array<proto::Message, 1 + link::messagesFor(kLayout, kMaxTargets)> messages_{};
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
    link::SocketCanTransport transport_;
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
