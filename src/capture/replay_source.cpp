#include "capture/replay_source.h"

#include <cerrno>
#include <ctime>

#include "core/clock.h"

namespace st {
namespace {

void sleepUntil(int64_t monotonicDeadlineNs) {
    timespec ts{time_t(monotonicDeadlineNs / 1'000'000'000), long(monotonicDeadlineNs % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace

int64_t ReplayEpoch::get() {
    std::lock_guard lock(mutex_);
    if (ns_ == 0) ns_ = monotonicNs();
    return ns_;
}

void ReplayEpoch::reset() {
    std::lock_guard lock(mutex_);
    ns_ = 0;
}

ReplaySource::ReplaySource(std::string name, const ReplayOptions& options)
    : name_(std::move(name)), options_(options) {
    if (!(options_.fps > 0)) options_.fps = 30.0;
    if (options_.buffers < 1) options_.buffers = 1;
}

ReplaySource::~ReplaySource() = default;

int ReplaySource::start() {
    if (started_) return 0;
    error_.clear();
    int rc = openMedia(format_, error_);
    if (rc < 0) return rc;
    counters_ = SourceCounters{};
    ended_ = false;
    pending_ = false;
    passFirstSequence_ = 0;
    lastSequence_ = 0;
    firstRecordedNs_ = -1;
    loopOffsetNs_ = 0;
    lastRelativeNs_ = 0;
    framesInPass_ = 0;
    slots_.clear();
    preloaded_ = false;
    if (options_.preload) {
        rc = preloadAll();
        if (rc < 0) {
            slots_.clear();
            closeMedia();
            return rc;
        }
        preloaded_ = true;
        preloadIndex_ = 0;
    } else {
        slots_.resize(size_t(options_.buffers));
        for (Slot& s : slots_) s.image = Image(format_.width, format_.height, format_.format);
    }
    // The time origin is taken last, so that preloading does not eat into it.
    epochNs_ = options_.epoch ? options_.epoch->get() : monotonicNs();
    started_ = true;
    return 0;
}

void ReplaySource::stop() {
    if (!started_) return;
    pending_ = false;
    slots_.clear();
    closeMedia();
    started_ = false;
}

int ReplaySource::preloadAll() {
    const size_t frameBytes =
        size_t(Image(format_.width, 1, format_.format).stride()) * size_t(format_.height);
    const int hint = frameCountHint();
    if (hint > 0) slots_.reserve(size_t(hint));
    Slot spare;
    for (;;) {
        if (spare.image.empty()) spare.image = Image(format_.width, format_.height, format_.format);
        const int rc = readInto(spare);
        if (rc == -EPIPE) break;
        if (rc < 0) return rc;
        if ((slots_.size() + 1) * frameBytes > options_.maxPreloadBytes) {
            error_ = name_ + ": preloading needs more than " +
                     std::to_string(options_.maxPreloadBytes >> 20) + " MiB (" +
                     std::to_string(slots_.size() + 1) + "+ frames of " +
                     std::to_string(frameBytes >> 10) + " KiB); replay without preload";
            return -ENOMEM;
        }
        slots_.push_back(std::move(spare));
        spare = Slot{};
    }
    if (slots_.empty()) {
        error_ = name_ + ": no frame could be read";
        return -ENOENT;
    }
    return 0;
}

int ReplaySource::readInto(Slot& slot) {
    std::string why;
    for (int attempt = 0;; ++attempt) {
        MediaPosition position;
        const int rc = readNext(slot.image, position, why);
        if (rc == 0) {
            slot.position = position;
            return 0;
        }
        if (rc == -EPIPE) return rc;
        ++counters_.errors;  // a bad frame is skipped, like a corrupt frame from a camera
        error_ = why;
        if (attempt > 100'000) return rc;
    }
}

void ReplaySource::startNewPass() {
    const int64_t period = int64_t(1e9 / options_.fps);
    loopOffsetNs_ += lastRelativeNs_ + period;
    passFirstSequence_ = lastSequence_ + 1;
    lastRelativeNs_ = 0;
    framesInPass_ = 0;
    firstRecordedNs_ = -1;
}

int ReplaySource::produce(Frame& frame) {
    int index = -1;
    if (preloaded_) {
        if (preloadIndex_ == slots_.size()) {
            if (!options_.loop) {
                ended_ = true;
                return -EPIPE;
            }
            startNewPass();
            preloadIndex_ = 0;
        }
        index = int(preloadIndex_++);
    } else {
        for (size_t i = 0; i < slots_.size() && index < 0; ++i)
            if (slots_[i].out == 0) index = int(i);
        if (index < 0) return -ENOBUFS;
        int rc = readInto(slots_[size_t(index)]);
        if (rc == -EPIPE && options_.loop && framesInPass_ > 0) {
            rc = rewind(error_);
            if (rc == 0) {
                startNewPass();
                rc = readInto(slots_[size_t(index)]);
            }
        }
        if (rc < 0) {
            ended_ = true;
            return -EPIPE;
        }
    }

    Slot& slot = slots_[size_t(index)];
    const int64_t period = int64_t(1e9 / options_.fps);
    int64_t rel = slot.position.index * period;
    if (slot.position.recordedNs >= 0) {
        if (firstRecordedNs_ < 0) firstRecordedNs_ = slot.position.recordedNs;
        rel = slot.position.recordedNs - firstRecordedNs_;
    }
    if (framesInPass_ > 0 && rel <= lastRelativeNs_) rel = lastRelativeNs_ + 1;
    lastRelativeNs_ = rel;
    ++framesInPass_;
    lastSequence_ = passFirstSequence_ + uint64_t(slot.position.index);

    frame = Frame{};
    frame.image = slot.image.view();
    frame.timestampNs = epochNs_ + loopOffsetNs_ + rel;
    frame.sequence = lastSequence_;
    frame.triggerCount = uint32_t(frame.sequence);
    frame.hasTriggerCount = true;
    frame.bufferId = index;
    ++slot.out;
    return 0;
}

int ReplaySource::next(Frame& frame, int timeoutMs) {
    if (!started_) return -EINVAL;
    if (!pending_) {
        if (ended_) return -EPIPE;
        const int rc = produce(pendingFrame_);
        if (rc < 0) return rc;
        pending_ = true;
    }
    if (options_.realTime) {
        const int64_t now = monotonicNs();
        const int64_t due = pendingFrame_.timestampNs;
        if (due > now) {
            const int64_t limit = now + int64_t(timeoutMs) * 1'000'000;
            if (due > limit) {
                sleepUntil(limit);
                return -ETIMEDOUT;
            }
            sleepUntil(due);
        }
    }
    frame = pendingFrame_;
    frame.handoverNs = monotonicNs();
    pending_ = false;
    ++counters_.delivered;
    return 0;
}

void ReplaySource::release(const Frame& frame) {
    if (frame.bufferId < 0 || size_t(frame.bufferId) >= slots_.size()) return;
    Slot& slot = slots_[size_t(frame.bufferId)];
    if (slot.out > 0) --slot.out;
}

}  // namespace st
