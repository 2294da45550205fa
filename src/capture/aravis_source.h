#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "capture/frame_source.h"

namespace st {

enum class AravisTrigger : uint8_t {
    kFreeRun,   // the camera runs at its frame rate
    kSoftware,  // a frame per AravisSource::softwareTrigger()
    kHardware,  // a frame per edge on triggerSource (e.g. the rig's GPIO strobe)
};

enum class AravisTimestamps : uint8_t {
    kCameraClock,  // the camera's exposure timestamp, mapped onto the host clock
    kHostArrival,  // when the frame's first packet reached the host
};

struct AravisConfig {
    // Which camera: an IPv4 address ("192.168.10.20"), an Aravis device id or name
    // ("Basler-21234567", "Aravis-Fake-GV01", "Fake_1" for Aravis's in-process fake), or
    // "serial:<serial number>".
    std::string camera;
    // Local IPv4 address to reach a camera that discovery does not find (another
    // subnet, broadcast filtered); then `camera` must be its address.
    std::string localAddress;
    std::optional<PixelFormat> format;  // grey (Mono8), bayer_* (Bayer*8), rgb24, bgr24, yuyv, uyvy
    int width = 0;                      // 0: keep the camera's
    int height = 0;
    double frameRate = 0;   // 0: keep; ignored by triggered cameras
    double exposureUs = 0;  // 0: keep
    double gainDb = -1;     // < 0: keep
    AravisTrigger trigger = AravisTrigger::kFreeRun;
    std::string triggerSource = "Line0";  // input line for kHardware
    // GigE transport. packetSize 0 keeps the camera's (usually 1500-byte frames);
    // jumbo frames (e.g. 8000) cut packets, interrupts and loss exposure ~6x.
    int packetSize = 0;
    int socketBufferBytes = 0;  // 0: Aravis sizes the receive buffer to one frame
    bool packetResend = true;
    int buffers = 8;  // stream buffers; the consumer may hold all but one or two
    AravisTimestamps timestamps = AravisTimestamps::kCameraClock;
    // A camera silent for this long is probed; if it does not answer (or Aravis's
    // heartbeat reports control lost) it is treated as gone and reopened in the
    // background with exponential backoff between attempts.
    int silenceProbeMs = 1000;
    int reconnectMinMs = 100;
    int reconnectMaxMs = 4000;
};

// GigE Vision transport counters, summed over reconnects.
struct AravisTransportStats {
    uint64_t completedBuffers = 0;  // frames assembled whole
    uint64_t failedBuffers = 0;     // frames given up (missing packets, timeouts)
    uint64_t underruns = 0;         // frames lost for want of a free stream buffer
    uint64_t receivedPackets = 0;
    uint64_t missingPackets = 0;    // packets that never arrived, resends included
    uint64_t resendRequests = 0;
    uint64_t resentPackets = 0;
    double missingPacketRatio() const {
        const uint64_t all = receivedPackets + missingPackets;
        return all ? double(missingPackets) / double(all) : 0.0;
    }
};

// GenICam PFNC pixel format codes <-> ours (only the 8-bit formats the vision stage reads).
std::optional<PixelFormat> fromPfnc(uint32_t pfnc);
uint32_t toPfnc(PixelFormat format);  // 0: no 8-bit PFNC equivalent

// A GigE Vision (or USB3 Vision, or Aravis fake) camera through Aravis 0.8.
// Zero copy: a frame's pixels are the Aravis stream buffer itself; release() pushes the
// buffer back to the stream. Incomplete frames are counted as errors and never handed
// out; frames the camera numbered but that never arrived count as dropped.
// Timestamps: CLOCK_MONOTONIC; by default the camera's own timestamp mapped onto the
// host clock (see AravisTimestamps), else when the frame's first packet arrived. Frames carry the camera's frame counter (GVSP block id,
// unwrapped) as sequence and, when triggered, as trigger count.
// next()/release() belong to one thread; softwareTrigger(), transportStats(),
// counters() and error() may be called from any thread.
class AravisSource : public FrameSource {
public:
    explicit AravisSource(const AravisConfig& config);
    ~AravisSource() override;

    // 0; -ENODEV: no such camera (or it does not answer); -EINVAL: it refused the
    // configuration; error() says which setting and what the camera offers.
    [[nodiscard]] int start() override;
    void stop() override;
    // 0, -ETIMEDOUT, -ENODEV (camera lost: reopening in the background; later calls
    // return frames again once it is back), -ENOBUFS (the consumer holds every buffer),
    // -EINVAL (not started).
    [[nodiscard]] int next(Frame& frame, int timeoutMs) override;
    void release(const Frame& frame) override;
    SourceCounters counters() const override;
    std::string_view name() const override { return name_; }

    // 0; -EINVAL: not configured for software triggering; -ENODEV: camera not connected.
    [[nodiscard]] int softwareTrigger();
    AravisTransportStats transportStats() const;
    std::string error() const;
    bool connected() const { return connected_.load(); }

private:
    struct Generation;
    struct OutSlot {
        void* buffer = nullptr;  // ArvBuffer*
        uint32_t generation = 0;
        int nextFree = -1;
    };
    static constexpr int kMaxOut = 64;

    int open(std::unique_ptr<Generation>& out, std::string& error);
    void setError(std::string text);
    void worker();
    void adoptPending();
    void retireCurrent();
    uint64_t unwrapFrameId(uint64_t raw);
    static uint64_t neverSeen(const Generation& g);
    int64_t mapCameraTime(Generation& g, uint64_t cameraNs, int64_t arrivalNs) const;
    void updateStats(bool failed);
    void accumulate(const Generation& g);
    AravisTransportStats liveStats(const Generation& g) const;

    AravisConfig config_;
    std::string name_;
    bool started_ = false;

    // Owned by the next()/release() thread; swapped under genMutex_.
    std::unique_ptr<Generation> current_;
    uint32_t generationCounter_ = 0;
    std::array<OutSlot, kMaxOut> out_{};
    int freeSlot_ = -1;
    uint64_t sequenceBase_ = 0;   // sequence of the current connection's first frame
    uint64_t droppedClosed_ = 0;  // frames never seen on earlier connections
    int64_t lastActivityNs_ = 0;  // last buffer of any status, or (re)connection
    int64_t lastProbeNs_ = 0;

    // Shared with the worker thread and other callers.
    mutable std::mutex genMutex_;
    std::condition_variable workerWake_;
    std::unique_ptr<Generation> pending_;                // opened by the worker
    std::vector<std::unique_ptr<Generation>> retired_;  // for the worker to close
    Generation* probeTarget_ = nullptr;
    bool reconnectWanted_ = false;
    bool quit_ = false;
    std::thread worker_;
    std::atomic<bool> connected_{false};
    std::atomic<uint32_t> triggerFailedGeneration_{0};

    mutable std::mutex statsMutex_;
    SourceCounters counters_;
    AravisTransportStats closedStats_;  // of generations already closed
    AravisTransportStats stats_;        // closedStats_ + the current generation's
    std::string error_;
};

}  // namespace st
