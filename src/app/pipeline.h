#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "app/drop_oldest_queue.h"
#include "app/latency_histogram.h"
#include "app/pose.h"
#include "capture/frame_source.h"
#include "capture/stereo_pairer.h"

namespace st {

// Turns one stereo frame pair into target poses. Runs on the processing thread; must
// not allocate per call (buffers are sized when it is made, at start or reload).
class PairProcessor {
public:
    virtual ~PairProcessor() = default;
    virtual void process(const Frame& left, const Frame& right, PoseBatch& out) = 0;
};

// The box's state as the link's heartbeat reports it to the controller.
struct LinkHealth {
    std::array<bool, 2> cameraStreaming{};  // a frame came in the last kStreamingNs
    std::array<bool, 2> cameraLost{};       // the device went away (being reopened)
    bool pairing = false;                   // a pair was processed in the last kStreamingNs
    uint64_t framesDropped = 0;             // so far, by the camera, pairing and output queues
    static constexpr int64_t kStreamingNs = 500'000'000;
};

// Somewhere poses go (CAN, serial, JSON Lines). Runs on the output thread; a sink must
// never block tracking: a busy transport drops its oldest data and counts it.
class PoseSink {
public:
    virtual ~PoseSink() = default;
    // 0, or a negative errno (counted as an output error; the pipeline carries on).
    [[nodiscard]] virtual int write(const PoseBatch& batch) = 0;
    // Called by the output thread before each batch and at least every
    // Pipeline::kTickNs without one, so that a keep-alive (the link's heartbeat) goes out
    // on time whether or not frames come: the controller tells a blind box from a dead
    // one. 0, or a negative errno (counted as a sink error).
    [[nodiscard]] virtual int tick(const LinkHealth& /*health*/, int64_t /*nowNs*/) { return 0; }
    virtual std::string_view name() const = 0;
    virtual uint64_t dropped() const { return 0; }
};

struct PipelineOptions {
    int queueDepth = 2;                  // frames per camera between capture and processing
    // Frames per camera the pairer holds while they wait for a partner. Together with
    // queueDepth and the frame being processed they must leave the camera a buffer to
    // fill, or the driver starves (pipelineOptions() derives it from the buffer count).
    int pairerDepth = 1;
    int outputQueueDepth = 8;            // pose batches between processing and output
    int realtimePriority = 0;            // SCHED_FIFO priority for all pipeline threads; 0 off
    std::array<int, 2> captureCpu{-1, -1};
    int processingCpu = -1;
    int outputCpu = -1;
    int64_t pairToleranceNs = 5'000'000;
    int nextTimeoutMs = 100;
    // Replay at full speed: a full queue makes its producer wait instead of dropping,
    // so every frame is processed. Live cameras never wait (false).
    bool lossless = false;
};

struct CameraStats {
    std::string name;
    SourceCounters source;
    uint64_t queueDrops = 0;   // frames dropped because processing lagged
    bool running = false;      // capture thread still delivering (not at end of stream)
    bool deviceLost = false;   // the last next() said -ENODEV
};

struct PipelineStats {
    std::array<CameraStats, 2> cameras;
    uint64_t pairs = 0;            // pairs processed
    uint64_t unpaired = 0;         // frames given back without a partner
    uint64_t pairsSkipped = 0;     // live: older pairs skipped for a newer one
    uint64_t outputQueueDrops = 0; // batches dropped because the output thread lagged
    uint64_t batchesOut = 0;       // batches written to every sink
    uint64_t outputErrors = 0;
    struct Sink {
        std::string name;
        uint64_t written = 0, errors = 0, dropped = 0;
    };
    std::vector<Sink> sinks;
    int64_t lastOutputNs = 0;      // CLOCK_MONOTONIC of the last batch written, 0 if none
    // capture handover -> written to every sink, and processing time per pair
    int64_t latencyP50Ns = 0, latencyP99Ns = 0, latencyMaxNs = 0;
    int64_t processP50Ns = 0, processP99Ns = 0;
    uint64_t latencySamples = 0;
    int64_t residentKib = -1;      // the process's resident set (/proc/self/statm)
    PoseBatch::Epipolar epipolar;  // the calibration check of the last batch written
    bool finished = false;         // finite inputs ended and every pair was written out
};

// The process's resident set in KiB, -1 if /proc is not there.
int64_t residentKib();

// The daemon's threads: one capture thread per camera, one processing thread (pairing
// and the PairProcessor) and one output thread (all sinks), joined by DropOldestQueues
// so a slow stage loses old data instead of delaying new data. Frames go back to their
// camera's thread to be released, so each FrameSource is used by one thread only.
class Pipeline {
public:
    static constexpr int64_t kTickNs = 10'000'000;  // PoseSink::tick() at least this often

    Pipeline(const PipelineOptions& options, std::array<std::unique_ptr<FrameSource>, 2> sources,
             std::unique_ptr<PairProcessor> processor, std::vector<std::unique_ptr<PoseSink>> sinks);
    ~Pipeline();

    // Starts both cameras and the threads. 0, or the negative errno of the camera that
    // failed to start (nothing is left running then).
    [[nodiscard]] int start();
    // Stops the threads, releases every frame and stops the cameras. Idempotent.
    void stop();

    // Hands a new processor to the processing thread (config reload). It takes over
    // from the next pair on; the old one is destroyed by a later call or by stop().
    void replaceProcessor(std::unique_ptr<PairProcessor> processor);

    // Both sources reached their end (-EPIPE) and every pair was written out.
    bool finished() const { return finished_.load(std::memory_order_acquire); }

    PipelineStats stats() const;
    const LatencyHistogram& latency() const { return latency_; }
    const FrameSource& source(int side) const { return *cameras_[size_t(side)]->source; }

private:
    struct Camera {
        std::unique_ptr<FrameSource> source;
        DropOldestQueue<Frame> toProcessing;
        DropOldestQueue<Frame> returned;  // processed frames going back for release
        std::thread thread;
        std::atomic<bool> running{false};
        std::atomic<bool> deviceLost{false};
        std::atomic<int64_t> lastFrameNs{0};
        explicit Camera(std::unique_ptr<FrameSource> s, int depth)
            : source(std::move(s)), toProcessing(size_t(depth)), returned(64) {}
    };

    void captureLoop(int side);
    void processingLoop();
    void outputLoop();
    void applyThreadSettings(const char* name, int cpu);
    void giveBack(int side, const Frame& frame);
    void wake(std::atomic<uint32_t>& counter);
    // Up to `timeoutNs` (< 0: until woken).
    void sleepUntilWoken(std::atomic<uint32_t>& counter, uint32_t seen, int64_t timeoutNs = -1);
    LinkHealth linkHealth(int64_t nowNs) const;
    void tickSinks(int64_t nowNs);

    PipelineOptions options_;
    std::array<std::unique_ptr<Camera>, 2> cameras_;
    std::unique_ptr<PairProcessor> processor_;
    std::atomic<PairProcessor*> pendingProcessor_{nullptr};
    std::atomic<PairProcessor*> retiredProcessor_{nullptr};
    std::vector<std::unique_ptr<PoseSink>> sinks_;
    DropOldestQueue<PoseBatch> toOutput_;
    StereoPairer pairer_;  // processing thread only

    std::thread processingThread_;
    std::thread outputThread_;
    std::atomic<bool> stopRequested_{false};
    std::atomic<uint32_t> processingWake_{0};
    std::atomic<uint32_t> outputWake_{0};
    std::atomic<bool> processingDone_{false};
    std::atomic<bool> finished_{false};
    bool started_ = false;

    std::atomic<uint64_t> pairs_{0}, unpaired_{0}, pairsSkipped_{0}, pairsDropped_{0}, batchesOut_{0}, outputErrors_{0};
    std::atomic<int64_t> lastOutputNs_{0}, lastPairNs_{0};
    // The last batch's calibration check, for stats(): checked and drift bits, and the
    // median and spread in 1/1000 px.
    std::atomic<uint32_t> epipolarFlags_{0};
    std::atomic<int32_t> epipolarMedianMpx_{0}, epipolarSigmaMpx_{0};
    std::unique_ptr<std::atomic<uint64_t>[]> sinkWritten_, sinkErrors_;
    LatencyHistogram latency_;
    LatencyHistogram processTime_;
};

// Status text for systemd's STATUS= line: fps, latency and drops at a glance.
std::string statusLine(const PipelineStats& now, const PipelineStats& before, double seconds);
// The full status dump (per-stage counters and latency percentiles) as one JSON object.
std::string statusJson(const PipelineStats& stats, double fps);

}  // namespace st
