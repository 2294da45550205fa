#include "capture/stereo_pairer.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace st {
namespace {

// Signed distance a - b of two wrapping 32-bit counters.
int64_t counterDiff(uint32_t a, uint32_t b) { return int64_t(int32_t(a - b)); }

int64_t absDiff(int64_t a, int64_t b) { return a > b ? a - b : b - a; }

}  // namespace

StereoPairer::StereoPairer(const PairingConfig& config, GiveBack giveBack)
    : config_(config), giveBack_(std::move(giveBack)) {
    if (config.queueDepth < 1 || config.queueDepth > kMaxQueueDepth)
        throw std::invalid_argument("pairing queue_depth: expected 1.." +
                                    std::to_string(kMaxQueueDepth) + ", got " +
                                    std::to_string(config.queueDepth));
    if (config.toleranceNs < 0 || config.reorderNs < 0 || config.triggerSkewLimitNs < 0)
        throw std::invalid_argument("pairing tolerance/reorder/trigger_skew_limit: expected >= 0 ns");
    if (config.triggerResyncAfter < 1)
        throw std::invalid_argument("pairing trigger_resync_after: expected >= 1 frames");
    if (!giveBack_) throw std::invalid_argument("pairing: a give-back function is required");
}

void StereoPairer::setOffsetKnown(bool known) {
    if (offsetKnown_ == known) return;
    offsetKnown_ = known;
    ruleChanged_ = true;
    unpairedSinceTriggerPair_ = 0;
}

bool StereoPairer::wantsTrigger(const Frame& f) const {
    return config_.mode == PairingMode::kAuto && f.hasTriggerCount;
}

uint32_t StereoPairer::expectedPartnerTrigger(StereoSide side, const Frame& f) const {
    return side == StereoSide::kLeft ? f.triggerCount - offset_ : f.triggerCount + offset_;
}

void StereoPairer::updateWatermark(StereoSide side, const Frame& f) {
    Watermark& w = watermarks_[index(side)];
    if (!w.any || f.timestampNs > w.timestampNs) {
        w.timestampNs = f.timestampNs;
    } else if (f.timestampNs < w.timestampNs - config_.reorderNs) {
        // Older than any reordering allows: that camera's clock restarted (or it broke
        // the reordering promise). Holding on to the old watermark would declare every
        // partner of its new frames impossible.
        // The other side's watermark belongs to a clock this one no longer shares.
        ++counters_.clockResets[index(side)];
        w.timestampNs = f.timestampNs;
        watermarks_[index(otherSide(side))].any = false;
    }
    w.any = true;

    if (!wantsTrigger(f)) return;
    if (!w.anyTrigger) {
        w.anyTrigger = true;
        w.trigger = f.triggerCount;
        return;
    }
    const int64_t step = counterDiff(f.triggerCount, w.trigger);
    if (step > int64_t(config_.maxTriggerJump) || -step > int64_t(config_.reorderTriggers)) {
        setOffsetKnown(false);  // this camera's counter restarted
        w.trigger = f.triggerCount;
    } else if (step > 0) {
        w.trigger = f.triggerCount;
    }
}

bool StereoPairer::partnerImpossible(StereoSide side, const Frame& f) const {
    const Watermark& w = watermarks_[index(otherSide(side))];
    if (offsetUsable(f) && w.anyTrigger) {
        if (counterDiff(w.trigger, expectedPartnerTrigger(side, f)) >
            int64_t(config_.reorderTriggers))
            return true;
        // A count match would still be refused for its skew.
        return config_.triggerSkewLimitNs > 0 && w.any &&
               w.timestampNs > f.timestampNs + config_.triggerSkewLimitNs + config_.reorderNs;
    }
    return w.any && w.timestampNs > f.timestampNs + config_.toleranceNs + config_.reorderNs;
}

int StereoPairer::findPartner(StereoSide side, const Frame& f) {
    const Queue& q = queues_[index(otherSide(side))];
    if (offsetUsable(f)) {
        const uint32_t expected = expectedPartnerTrigger(side, f);
        for (int i = 0; i < q.size; ++i) {
            const Frame& g = q.frames[i];
            if (!g.hasTriggerCount || g.triggerCount != expected) continue;
            if (config_.triggerSkewLimitNs > 0 &&
                absDiff(g.timestampNs, f.timestampNs) > config_.triggerSkewLimitNs) {
                ++counters_.triggerSkewRejects;  // e.g. a frame from before a restart
                continue;
            }
            return i;
        }
        return -1;
    }
    int best = -1;
    int64_t bestDiff = config_.toleranceNs;
    for (int i = 0; i < q.size; ++i) {
        const int64_t d = absDiff(q.frames[i].timestampNs, f.timestampNs);
        if (d <= bestDiff && (best < 0 || d < bestDiff)) {
            best = i;
            bestDiff = d;
        }
    }
    return best;
}

void StereoPairer::commit(StereoSide side, const Frame& f, const Frame& partner, bool byTrigger) {
    const Frame& left = side == StereoSide::kLeft ? f : partner;
    const Frame& right = side == StereoSide::kLeft ? partner : f;
    if (!byTrigger && !offsetKnown_ && wantsTrigger(left) && wantsTrigger(right)) {
        offset_ = left.triggerCount - right.triggerCount;
        setOffsetKnown(true);
        ++counters_.triggerOffsetLearned;
        counters_.triggerOffset = int64_t(int32_t(offset_));
    }
    if (pairCount_ == config_.queueDepth) {
        const StereoPair& oldest = pairs_[pairHead_];
        giveBack_(StereoSide::kLeft, oldest.left);
        giveBack_(StereoSide::kRight, oldest.right);
        ++counters_.pairsDropped;
        pairHead_ = (pairHead_ + 1) % kMaxQueueDepth;
        --pairCount_;
    }
    StereoPair& p = pairs_[(pairHead_ + pairCount_) % kMaxQueueDepth];
    ++pairCount_;
    p.left = left;
    p.right = right;
    p.skewNs = right.timestampNs - left.timestampNs;
    p.byTrigger = byTrigger;
    ++counters_.pairs;
    if (byTrigger) {
        ++counters_.pairsByTrigger;
        unpairedSinceTriggerPair_ = 0;
    }
    skew_.record(p.skewNs);
}

void StereoPairer::removeAt(StereoSide side, int i) {
    Queue& q = queues_[index(side)];
    for (int k = i + 1; k < q.size; ++k) q.frames[k - 1] = q.frames[k];
    --q.size;
}

void StereoPairer::giveBackUnpaired(StereoSide side, const Frame& f) {
    ++counters_.unpaired[index(side)];
    giveBack_(side, f);
    if (offsetKnown_ && ++unpairedSinceTriggerPair_ >= config_.triggerResyncAfter)
        setOffsetKnown(false);
}

void StereoPairer::enqueue(StereoSide side, const Frame& f) {
    Queue& q = queues_[index(side)];
    if (q.size == config_.queueDepth) {
        int oldest = 0;
        for (int i = 1; i < q.size; ++i)
            if (q.frames[i].timestampNs < q.frames[oldest].timestampNs) oldest = i;
        const Frame victim = q.frames[oldest];
        removeAt(side, oldest);
        ++counters_.overflow[index(side)];
        giveBackUnpaired(side, victim);
    }
    q.frames[q.size++] = f;
}

void StereoPairer::evictImpossible(StereoSide side) {
    Queue& q = queues_[index(side)];
    for (int i = 0; i < q.size;) {
        if (partnerImpossible(side, q.frames[i])) {
            const Frame victim = q.frames[i];
            removeAt(side, i);
            giveBackUnpaired(side, victim);
        } else {
            ++i;
        }
    }
}

// After the trigger offset was learned or forgotten, frames waiting on both sides may
// match under the new rule.
void StereoPairer::matchQueued() {
    Queue& left = queues_[index(StereoSide::kLeft)];
    Queue& right = queues_[index(StereoSide::kRight)];
    for (int i = 0; i < left.size;) {
        const int j = findPartner(StereoSide::kLeft, left.frames[i]);
        if (j < 0) {
            ++i;
            continue;
        }
        const Frame l = left.frames[i];
        const Frame r = right.frames[j];
        const bool byTrigger = offsetUsable(l);
        removeAt(StereoSide::kLeft, i);
        removeAt(StereoSide::kRight, j);
        commit(StereoSide::kLeft, l, r, byTrigger);
    }
}

void StereoPairer::push(StereoSide side, const Frame& frame) {
    ++counters_.pushed[index(side)];
    updateWatermark(side, frame);

    // Queued frames never have a partner waiting on the other side, so only the new
    // frame can complete a pair; look among the waiting frames before judging lateness.
    const int j = findPartner(side, frame);
    if (j >= 0) {
        const Frame partner = queues_[index(otherSide(side))].frames[j];
        removeAt(otherSide(side), j);
        commit(side, frame, partner, offsetUsable(frame));
    } else if (partnerImpossible(side, frame) || ended_[index(otherSide(side))]) {
        ++counters_.late[index(side)];
        giveBackUnpaired(side, frame);
    } else {
        enqueue(side, frame);
    }

    evictImpossible(otherSide(side));
    settle();
}

// Terminates: each round either pairs or gives back queued frames, or learns the
// offset (which needs a pair), and forgetting it again needs frames given back.
void StereoPairer::settle() {
    while (ruleChanged_) {
        ruleChanged_ = false;
        matchQueued();
        evictImpossible(StereoSide::kLeft);
        evictImpossible(StereoSide::kRight);
    }
}

bool StereoPairer::popPair(StereoPair& pair) {
    if (pairCount_ == 0) return false;
    pair = pairs_[pairHead_];
    pairHead_ = (pairHead_ + 1) % kMaxQueueDepth;
    --pairCount_;
    return true;
}

void StereoPairer::flush() {
    for (StereoSide side : {StereoSide::kLeft, StereoSide::kRight}) {
        Queue& q = queues_[index(side)];
        for (int i = 0; i < q.size; ++i) giveBackUnpaired(side, q.frames[i]);
        q.size = 0;
    }
    StereoPair p;
    while (popPair(p)) {
        giveBack_(StereoSide::kLeft, p.left);
        giveBack_(StereoSide::kRight, p.right);
        ++counters_.pairsDropped;
    }
}

void StereoPairer::endOfStream(StereoSide side) {
    ended_[index(side)] = true;
    Queue& q = queues_[index(otherSide(side))];
    for (int i = 0; i < q.size; ++i) giveBackUnpaired(otherSide(side), q.frames[i]);
    q.size = 0;
}

bool StereoPairer::finished() const {
    if (ended_[0] && ended_[1]) return true;
    for (int s = 0; s < 2; ++s)
        if (ended_[s] && queues_[s].size == 0) return true;
    return false;
}

void StereoPairer::resyncTrigger() {
    setOffsetKnown(false);
    for (Watermark& w : watermarks_) w.anyTrigger = false;
    settle();
}

void StereoPairer::resetStats() {
    const int64_t offset = counters_.triggerOffset;
    counters_ = PairingCounters{};
    counters_.triggerOffset = offset;
    skew_.reset();
}

}  // namespace st
