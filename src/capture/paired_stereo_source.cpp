#include "capture/paired_stereo_source.h"

#include <cerrno>
#include <chrono>
#include <utility>

namespace st {
namespace {

// Frames a source may have out at once (driver buffers); the give-back queues are
// reserved for this many so that swapping them never allocates.
constexpr size_t kReturnCapacity = 256;

}  // namespace

PairedStereoSource::PairedStereoSource(std::unique_ptr<FrameSource> left,
                                       std::unique_ptr<FrameSource> right,
                                       const PairedStereoOptions& options)
    : sources_{std::move(left), std::move(right)},
      options_(options),
      pairer_(options.pairing, [this](StereoSide s, const Frame& f) { giveBack(s, f); }) {
    if (!sources_[0] || !sources_[1])
        throw std::invalid_argument("stereo source: two cameras are required");
    name_ = std::string(sources_[0]->name()) + " + " + std::string(sources_[1]->name());
    for (auto& r : returned_) r.reserve(kReturnCapacity);
}

PairedStereoSource::~PairedStereoSource() { stop(); }

void PairedStereoSource::giveBack(StereoSide side, const Frame& frame) {
    returned_[int(side)].push_back(frame);
}

int PairedStereoSource::start() {
    {
        std::lock_guard lock(mutex_);
        if (running_) return 0;
    }
    int rc = sources_[0]->start();
    if (rc < 0) return rc;
    rc = sources_[1]->start();
    if (rc < 0) {
        sources_[0]->stop();
        return rc;
    }
    {
        std::lock_guard lock(mutex_);
        running_ = true;
        ended_ = {false, false};
        lastResult_ = {0, 0};
    }
    threads_[0] = std::thread([this] { cameraLoop(StereoSide::kLeft); });
    threads_[1] = std::thread([this] { cameraLoop(StereoSide::kRight); });
    return 0;
}

void PairedStereoSource::stop() {
    {
        std::lock_guard lock(mutex_);
        if (!running_) return;
        running_ = false;
    }
    changed_.notify_all();
    for (auto& t : threads_)
        if (t.joinable()) t.join();
    {
        std::lock_guard lock(mutex_);
        pairer_.flush();
    }
    // The camera threads are gone: this thread is now the only caller of the sources.
    for (int s = 0; s < 2; ++s) {
        for (const Frame& f : returned_[s]) sources_[s]->release(f);
        returned_[s].clear();
        sources_[s]->stop();
    }
}

bool PairedStereoSource::mustWait(StereoSide side) const {
    if (ended_[int(side)]) return true;
    if (!options_.lossless) return false;
    const int depth = pairer_.config().queueDepth;
    if (pairer_.pendingPairs() >= depth) return true;
    // Both queues full cannot resolve by waiting: let them push (and overflow).
    return pairer_.queued(side) >= depth && pairer_.queued(otherSide(side)) < depth;
}

void PairedStereoSource::releaseReturned(StereoSide side, std::vector<Frame>& scratch) {
    for (const Frame& f : scratch) sources_[int(side)]->release(f);
    scratch.clear();
}

void PairedStereoSource::cameraLoop(StereoSide side) {
    const int i = int(side);
    FrameSource& source = *sources_[i];
    std::vector<Frame> scratch;
    scratch.reserve(kReturnCapacity);
    uint64_t reconnects = source.counters().reconnects;
    const auto slice = std::chrono::milliseconds(options_.pollSliceMs);

    for (;;) {
        bool wait = false;
        {
            std::unique_lock lock(mutex_);
            std::swap(scratch, returned_[i]);  // both reserved: no allocation
            if (!running_) break;
            wait = mustWait(side);
            if (wait && scratch.empty()) {
                changed_.wait_for(lock, slice, [&] {
                    return !running_ || !returned_[i].empty() || !mustWait(side);
                });
            }
        }
        releaseReturned(side, scratch);
        if (wait) continue;

        Frame frame;
        const int rc = source.next(frame, options_.pollSliceMs);
        const SourceCounters snapshot = source.counters();
        {
            std::lock_guard lock(mutex_);
            sourceCounters_[i] = snapshot;
            if (rc != -ETIMEDOUT) lastResult_[i] = rc;
            if (snapshot.reconnects != reconnects) {
                reconnects = snapshot.reconnects;
                pairer_.resyncTrigger();  // its counter started again
            }
            if (rc == 0) {
                pairer_.push(side, frame);
            } else if (rc == -EPIPE) {
                ended_[i] = true;
                pairer_.endOfStream(side);
            }
        }
        changed_.notify_all();
        if (rc < 0 && rc != -ETIMEDOUT && rc != -EPIPE) {
            // -ENODEV and friends: the source reopens with its own backoff on later
            // calls; do not spin if it answers at once.
            std::unique_lock lock(mutex_);
            changed_.wait_for(lock, slice, [&] { return !running_; });
        }
    }
    releaseReturned(side, scratch);
}

int PairedStereoSource::next(StereoPair& pair, int timeoutMs) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::milliseconds(timeoutMs), [&] {
        return !running_ || pairer_.pendingPairs() > 0 || pairer_.finished();
    });
    if (pairer_.popPair(pair)) {
        lock.unlock();
        changed_.notify_all();  // a lossless camera may be waiting for room
        return 0;
    }
    if (!running_ || pairer_.finished()) return -EPIPE;
    return -ETIMEDOUT;
}

void PairedStereoSource::release(const StereoPair& pair) {
    {
        std::lock_guard lock(mutex_);
        giveBack(StereoSide::kLeft, pair.left);
        giveBack(StereoSide::kRight, pair.right);
    }
    changed_.notify_all();
}

StereoCounters PairedStereoSource::counters() const {
    std::lock_guard lock(mutex_);
    StereoCounters c;
    c.left = sourceCounters_[0];
    c.right = sourceCounters_[1];
    c.lastResult = lastResult_;
    c.pairing = pairer_.counters();
    c.skew = pairer_.skew();
    return c;
}

}  // namespace st
