#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "capture/frame_source.h"
#include "capture/skew_stats.h"

namespace st {

enum class StereoSide : uint8_t { kLeft = 0, kRight = 1 };

constexpr StereoSide otherSide(StereoSide s) {
    return s == StereoSide::kLeft ? StereoSide::kRight : StereoSide::kLeft;
}

enum class PairingMode : uint8_t {
    // By trigger count when both frames carry one (hardware-triggered rig), else by
    // timestamp. The left/right counter offset is learned from the first pair matched
    // by timestamp, and again whenever a counter restarts.
    kAuto,
    // Nearest timestamps within the tolerance only (free-running cameras, or trigger
    // counters that are not trustworthy).
    kTimestamp,
};

struct PairingConfig {
    PairingMode mode = PairingMode::kAuto;
    // Largest |right - left| timestamp difference of a pair. Keep it below half the
    // frame period: then at most one partner candidate exists and pairs are committed
    // as soon as both frames are present, without waiting for the next frame.
    int64_t toleranceNs = 5'000'000;
    // How much older than the newest frame of its own side a frame may still arrive
    // (frames from one camera handed over out of order). Frames are declared unpaired
    // only once no partner can arrive any more, so larger values hold frames longer.
    int64_t reorderNs = 0;
    uint32_t reorderTriggers = 0;  // the same in trigger counts
    // A trigger counter stepping backwards (beyond reorderTriggers) or forwards by more
    // than this means that camera restarted: the left/right offset is learned anew.
    uint32_t maxTriggerJump = 1u << 16;
    // A counter that restarted close to where it was cannot be told from drops by the
    // counts alone; this many frames in a row given back unpaired while no pair was
    // matched by count also make the offset suspect and relearned.
    int triggerResyncAfter = 12;
    // Frames matched by count must still agree in time within this much (0: no check).
    // Keep it below one frame period: a wrong offset is then caught by its skew.
    int64_t triggerSkewLimitNs = 15'000'000;
    // Frames held per side while waiting for a partner, and pairs held until popped.
    int queueDepth = 4;
};

struct StereoPair {
    Frame left;
    Frame right;
    int64_t skewNs = 0;      // right.timestampNs - left.timestampNs
    bool byTrigger = false;  // matched by trigger count (else by timestamp)
};

struct PairingCounters {
    uint64_t pairs = 0;
    uint64_t pairsByTrigger = 0;
    uint64_t pairsDropped = 0;              // formed but pushed out before being popped
    std::array<uint64_t, 2> pushed{};       // frames given to push(), per side
    std::array<uint64_t, 2> unpaired{};     // given back without a partner, per side
    std::array<uint64_t, 2> late{};         // of those: no partner possible on arrival
    std::array<uint64_t, 2> overflow{};     // of those: pushed out of a full queue
    std::array<uint64_t, 2> clockResets{};  // timestamps stepped back beyond reorderNs
    uint64_t triggerSkewRejects = 0;        // count matches refused for their skew
    uint64_t triggerOffsetLearned = 0;      // times the counter offset was (re)learned
    int64_t triggerOffset = 0;              // left count - right count, once learned
};

// Pairs the frames of a left and a right camera. Single-threaded: the caller feeds
// frames as they arrive with push() and takes pairs with popPair(). Frames that can
// no longer get a partner are handed to the `giveBack` function given at construction
// (normally FrameSource::release of their camera) from inside push()/flush().
//
// Bounded memory: queueDepth frames per side and queueDepth pairs, in fixed arrays;
// push() and popPair() never allocate.
class StereoPairer {
public:
    static constexpr int kMaxQueueDepth = 16;
    using GiveBack = std::function<void(StereoSide, const Frame&)>;

    // Throws std::invalid_argument for a queueDepth outside 1..kMaxQueueDepth or a
    // negative tolerance (configuration time only).
    StereoPairer(const PairingConfig& config, GiveBack giveBack);

    void push(StereoSide side, const Frame& frame);
    [[nodiscard]] bool popPair(StereoPair& pair);

    // Gives back every queued frame (counted as unpaired) and every pair not yet
    // popped (counted as dropped); used at stop and at the end of a replay.
    void flush();
    // The side's source has ended (end of a replay): frames of the other side that find
    // no partner among this side's queued frames are given back at once from now on.
    void endOfStream(StereoSide side);
    // True once no further pair can form: a side ended and holds no frame any more, or
    // both sides ended. Pairs not yet popped may remain.
    bool finished() const;
    int pendingPairs() const { return pairCount_; }

    // Forgets the trigger counter offset (e.g. after a camera reconnected); it is
    // learned again from the next pair matched by timestamp.
    void resyncTrigger();

    const PairingCounters& counters() const { return counters_; }
    const SkewStats& skew() const { return skew_; }
    void resetStats();
    const PairingConfig& config() const { return config_; }
    int queued(StereoSide side) const { return queues_[index(side)].size; }

private:
    struct Queue {
        std::array<Frame, kMaxQueueDepth> frames;
        int size = 0;
    };
    struct Watermark {
        bool any = false;
        int64_t timestampNs = 0;
        bool anyTrigger = false;
        uint32_t trigger = 0;
    };

    static int index(StereoSide s) { return int(s); }
    bool wantsTrigger(const Frame& f) const;
    bool offsetUsable(const Frame& f) const { return offsetKnown_ && wantsTrigger(f); }
    uint32_t expectedPartnerTrigger(StereoSide side, const Frame& f) const;
    void updateWatermark(StereoSide side, const Frame& f);
    bool partnerImpossible(StereoSide side, const Frame& f) const;
    int findPartner(StereoSide side, const Frame& f);
    void commit(StereoSide side, const Frame& f, const Frame& partner, bool byTrigger);
    void enqueue(StereoSide side, const Frame& f);
    void removeAt(StereoSide side, int i);
    void giveBackUnpaired(StereoSide side, const Frame& f);
    void evictImpossible(StereoSide side);
    void matchQueued();
    void setOffsetKnown(bool known);
    void settle();

    PairingConfig config_;
    GiveBack giveBack_;
    std::array<Queue, 2> queues_;
    std::array<Watermark, 2> watermarks_;
    std::array<StereoPair, kMaxQueueDepth> pairs_;
    int pairHead_ = 0;
    int pairCount_ = 0;
    bool offsetKnown_ = false;
    uint32_t offset_ = 0;  // left trigger - right trigger, modulo 2^32
    std::array<bool, 2> ended_{};
    bool ruleChanged_ = false;  // offset learned or forgotten: queues need a new look
    int unpairedSinceTriggerPair_ = 0;
    PairingCounters counters_;
    SkewStats skew_;
};

}  // namespace st
