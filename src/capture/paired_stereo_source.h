#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "capture/stereo_source.h"

namespace st {

struct PairedStereoOptions {
    PairingConfig pairing;
    // Replay: lose no frame. A camera whose frames are all waiting for the other one, or
    // whose pairs are not being taken, is not asked for more. Live cameras are always
    // drained instead: their drivers drop what nobody takes, and a stale pair is
    // dropped for a fresh one (latency beats completeness there).
    bool lossless = false;
    // Longest a camera thread blocks in FrameSource::next() before giving back the
    // frames released meanwhile (sources are only ever called from their own thread).
    int pollSliceMs = 20;
};

// Two cameras, one thread each, paired by a StereoPairer. Frames are handed back to
// their source from that source's own thread, so a FrameSource needs no locking.
// Reconnects of a camera (its counters().reconnects moving) make the pairer relearn
// the trigger counter offset. No allocation per frame: the give-back queues are sized
// at construction.
class PairedStereoSource : public StereoSource {
public:
    // Throws std::invalid_argument for a bad pairing configuration.
    PairedStereoSource(std::unique_ptr<FrameSource> left, std::unique_ptr<FrameSource> right,
                       const PairedStereoOptions& options);
    ~PairedStereoSource() override;

    [[nodiscard]] int start() override;
    void stop() override;
    [[nodiscard]] int next(StereoPair& pair, int timeoutMs) override;
    void release(const StereoPair& pair) override;
    StereoCounters counters() const override;
    std::string_view name() const override { return name_; }

    FrameSource& source(StereoSide side) { return *sources_[int(side)]; }

private:
    void cameraLoop(StereoSide side);
    void giveBack(StereoSide side, const Frame& frame);  // with mutex_ held
    bool mustWait(StereoSide side) const;                 // with mutex_ held
    void releaseReturned(StereoSide side, std::vector<Frame>& scratch);

    std::array<std::unique_ptr<FrameSource>, 2> sources_;
    PairedStereoOptions options_;
    std::string name_;

    mutable std::mutex mutex_;
    std::condition_variable changed_;
    StereoPairer pairer_;
    std::array<std::vector<Frame>, 2> returned_;  // to be released by the camera thread
    std::array<SourceCounters, 2> sourceCounters_{};
    std::array<int, 2> lastResult_{};
    std::array<bool, 2> ended_{};
    bool running_ = false;
    std::array<std::thread, 2> threads_;
};

}  // namespace st
