// Property tests of the pairer on simulated rigs: two cameras exposing at a common
// period, with per-frame timestamp jitter, a constant rig skew, random drops on each
// side, frames handed over out of order within a side and one camera lagging the
// other. Whatever the seed, the pairer must find exactly the true pairs, give every
// other frame back exactly once, count them, report the skew of the pairs it made,
// and never hold more frames than its queue depth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "capture/stereo_pairer.h"

namespace st {
namespace {

constexpr int64_t kUs = 1000;
constexpr int64_t kMs = 1'000'000;

struct Rig {
    int frames = 300;
    int64_t periodNs = 33 * kMs;
    int64_t jitterNs = 0;          // |timestamp noise| per camera and frame
    int64_t bigJitterFrom = -1;    // frame index from which timestamps jitter by bigJitterNs
    int64_t bigJitterNs = 0;
    int64_t rigSkewNs = 0;         // right exposes this much after left
    double dropLeft = 0, dropRight = 0;
    int64_t handoverSpreadNs = 0;  // per-frame hand-over delay 0..spread (reorders a side)
    int64_t rightLagNs = 0;        // extra hand-over delay of the right camera (<0: left lags)
    bool triggered = false;
    uint32_t triggerStartLeft = 0, triggerStartRight = 0;
    int restartRightAt = -1;       // right trigger counter restarts here (camera reconnect)
    uint32_t restartValue = 0;
    PairingConfig config;
};

struct Event {
    StereoSide side;
    int64_t handoverNs;
    Frame frame;
};

// PAIRER_TRIALS=n runs n random rigs per property instead of the default (for soaking).
int trials(int byDefault) {
    const char* env = std::getenv("PAIRER_TRIALS");
    return env ? std::atoi(env) : byDefault;
}

Rig randomRig(std::mt19937_64& rng, bool triggered) {
    auto uniform = [&](int64_t lo, int64_t hi) {
        return std::uniform_int_distribution<int64_t>(lo, hi)(rng);
    };
    Rig rig;
    rig.frames = int(uniform(50, 400));
    rig.periodNs = uniform(5 * kMs, 100 * kMs);
    rig.jitterNs = uniform(0, rig.periodNs / 20);
    rig.rigSkewNs = uniform(-rig.periodNs / 20, rig.periodNs / 20);
    rig.dropLeft = double(uniform(0, 30)) / 100;
    rig.dropRight = double(uniform(0, 30)) / 100;
    rig.handoverSpreadNs = uniform(0, 2 * rig.periodNs);
    rig.rightLagNs = uniform(-3 * rig.periodNs, 3 * rig.periodNs);
    // True partners differ by at most |rigSkew| + 2 jitter; the nearest wrong frame is
    // a period minus that away. The tolerance sits between the two.
    const int64_t trueSpread = std::llabs(rig.rigSkewNs) + 2 * rig.jitterNs;
    rig.config.toleranceNs = trueSpread + uniform(0, rig.periodNs / 4);
    rig.config.reorderNs = rig.handoverSpreadNs;
    rig.config.reorderTriggers = uint32_t(rig.handoverSpreadNs / rig.periodNs + 1);
    rig.config.triggerSkewLimitNs = rig.periodNs / 2;
    // A frame waits for its partner at most the lag between the cameras, plus the
    // hand-over spread of both, plus the tolerance (runs of drops on the other side
    // make it wait longer, but then the oldest waiting frame has no partner anyway).
    const int64_t waitPeriods =
        (std::llabs(rig.rightLagNs) + 2 * rig.handoverSpreadNs + rig.config.toleranceNs) /
        rig.periodNs;
    rig.config.queueDepth = int(std::min<int64_t>(waitPeriods + 4, StereoPairer::kMaxQueueDepth));
    if (triggered) {
        rig.triggered = true;
        rig.triggerStartLeft = uint32_t(rng());
        // Some rigs run across the 2^32 wrap of the counters.
        rig.triggerStartRight = uniform(0, 1) ? uint32_t(-uniform(1, 300)) : uint32_t(rng());
        if (uniform(0, 1)) {
            rig.restartRightAt = int(uniform(10, rig.frames - 10));
            rig.restartValue = uint32_t(uniform(0, 5));
        }
    }
    return rig;
}

std::vector<Event> simulate(const Rig& rig, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> coin(0, 1);
    auto noise = [&](int k) {
        const int64_t j = (rig.bigJitterFrom >= 0 && k >= rig.bigJitterFrom) ? rig.bigJitterNs
                                                                            : rig.jitterNs;
        return std::uniform_int_distribution<int64_t>(-j, j)(rng);
    };
    std::vector<Event> events;
    const int64_t t0 = 1'000'000 * kMs;
    uint32_t rightTrigger = rig.triggerStartRight;
    for (int k = 0; k < rig.frames; ++k) {
        if (k == rig.restartRightAt) rightTrigger = rig.restartValue;
        const int64_t exposure = t0 + k * rig.periodNs;
        for (StereoSide side : {StereoSide::kLeft, StereoSide::kRight}) {
            const bool left = side == StereoSide::kLeft;
            const uint32_t trigger = left ? rig.triggerStartLeft + uint32_t(k) : rightTrigger;
            if (coin(rng) < (left ? rig.dropLeft : rig.dropRight)) continue;
            Event e;
            e.side = side;
            e.frame.timestampNs = exposure + (left ? 0 : rig.rigSkewNs) + noise(k);
            e.frame.sequence = uint64_t(k);  // ground truth: equal sequence = true pair
            e.frame.bufferId = k % 8;
            e.frame.hasTriggerCount = rig.triggered;
            e.frame.triggerCount = trigger;
            e.handoverNs = e.frame.timestampNs + (left ? 0 : rig.rightLagNs) +
                           std::uniform_int_distribution<int64_t>(0, rig.handoverSpreadNs)(rng);
            events.push_back(e);
        }
        ++rightTrigger;
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const Event& a, const Event& b) { return a.handoverNs < b.handoverNs; });
    return events;
}

struct Outcome {
    std::vector<StereoPair> pairs;
    std::multiset<std::pair<int, uint64_t>> givenBack;  // (side, sequence)
    PairingCounters counters;
    SkewStats skew;
    int maxQueued = 0;
};

Outcome run(const Rig& rig, const std::vector<Event>& events) {
    Outcome out;
    StereoPairer pairer(rig.config, [&](StereoSide s, const Frame& f) {
        out.givenBack.insert({int(s), f.sequence});
    });
    StereoPair pair;
    for (const Event& e : events) {
        pairer.push(e.side, e.frame);
        out.maxQueued = std::max({out.maxQueued, pairer.queued(StereoSide::kLeft),
                                  pairer.queued(StereoSide::kRight)});
        while (pairer.popPair(pair)) out.pairs.push_back(pair);
    }
    pairer.flush();
    out.counters = pairer.counters();
    out.skew = pairer.skew();
    return out;
}

// The checks shared by every scenario. `pairsAfter` relaxes completeness to frames
// from that index on (a restarted counter may cost the pairs around the restart).
void checkOutcome(const Rig& rig, const std::vector<Event>& events, const Outcome& out,
                  int exemptFrom = -1, int exemptTo = -1) {
    std::set<uint64_t> left, right;
    for (const Event& e : events) (e.side == StereoSide::kLeft ? left : right).insert(e.frame.sequence);

    // No false pairs, and the skew reported is the pair's.
    std::set<uint64_t> paired;
    SkewStats expectedSkew;
    for (const StereoPair& p : out.pairs) {
        ASSERT_EQ(p.left.sequence, p.right.sequence) << "false pair";
        ASSERT_EQ(p.skewNs, p.right.timestampNs - p.left.timestampNs);
        ASSERT_TRUE(paired.insert(p.left.sequence).second) << "frame paired twice";
        expectedSkew.record(p.skewNs);
    }
    // Every true pair found.
    for (uint64_t k : left) {
        if (int(k) >= exemptFrom && int(k) < exemptTo) continue;
        if (right.count(k)) {
            EXPECT_TRUE(paired.count(k)) << "true pair " << k << " missed";
        }
    }
    // Every other frame given back exactly once, and counted.
    std::array<uint64_t, 2> unpaired{};
    for (const Event& e : events) {
        const bool isPaired = paired.count(e.frame.sequence) > 0;
        const size_t n = out.givenBack.count({int(e.side), e.frame.sequence});
        ASSERT_EQ(n, isPaired ? 0u : 1u) << "frame " << e.frame.sequence << " side "
                                          << int(e.side) << " given back " << n << " times";
        if (!isPaired) ++unpaired[int(e.side)];
    }
    EXPECT_EQ(out.counters.unpaired[0], unpaired[0]);
    EXPECT_EQ(out.counters.unpaired[1], unpaired[1]);
    EXPECT_EQ(out.counters.pushed[0], left.size());
    EXPECT_EQ(out.counters.pushed[1], right.size());
    EXPECT_EQ(out.counters.pairs, out.pairs.size());
    EXPECT_EQ(out.counters.pairsDropped, 0u);
    EXPECT_EQ(out.skew.count(), expectedSkew.count());
    EXPECT_EQ(out.skew.minNs(), expectedSkew.minNs());
    EXPECT_EQ(out.skew.maxNs(), expectedSkew.maxNs());
    EXPECT_LE(out.maxQueued, rig.config.queueDepth);
    if (out.skew.count() > 0) {
        EXPECT_LE(std::llabs(out.skew.maxNs()), rig.config.toleranceNs);
    }
}

TEST(PairerProperty, TimestampPairingWithJitterDropsAndReordering) {
    std::mt19937_64 rng(20240601);
    for (int trial = 0; trial < trials(300); ++trial) {
        Rig rig = randomRig(rng, false);
        rig.config.mode = PairingMode::kTimestamp;
        const auto events = simulate(rig, rng);
        const Outcome out = run(rig, events);
        SCOPED_TRACE(::testing::Message() << "trial " << trial << " period " << rig.periodNs
                                          << " tol " << rig.config.toleranceNs << " lag "
                                          << rig.rightLagNs << " depth "
                                          << rig.config.queueDepth);
        checkOutcome(rig, events, out);
        if (HasFailure()) return;
    }
}

TEST(PairerProperty, SkewStatisticsFollowTheRig) {
    std::mt19937_64 rng(99);
    Rig rig;
    rig.frames = 2000;
    rig.periodNs = 20 * kMs;
    rig.rigSkewNs = 700 * kUs;
    rig.jitterNs = 100 * kUs;
    rig.config.toleranceNs = 2 * kMs;
    rig.config.mode = PairingMode::kTimestamp;
    const auto events = simulate(rig, rng);
    const Outcome out = run(rig, events);
    checkOutcome(rig, events, out);
    ASSERT_EQ(out.skew.count(), 2000u);
    EXPECT_NEAR(out.skew.meanNs(), 700 * kUs, 10 * kUs);
    // Difference of two uniform(-100, 100) us: standard deviation 100/sqrt(3) * sqrt(2).
    EXPECT_NEAR(out.skew.stddevNs(), 81.6 * kUs, 5 * kUs);
    EXPECT_GE(out.skew.minNs(), 500 * kUs);
    EXPECT_LE(out.skew.maxNs(), 900 * kUs);
    EXPECT_GE(out.skew.absPercentileNs(0.5), 650 * kUs);
    EXPECT_LE(out.skew.absPercentileNs(0.5), 1.25 * 750 * kUs);
}

TEST(PairerProperty, TriggerPairingWithDropsReorderingWrapAndRestart) {
    std::mt19937_64 rng(4242);
    for (int trial = 0; trial < trials(300); ++trial) {
        Rig rig = randomRig(rng, true);
        const auto events = simulate(rig, rng);
        const Outcome out = run(rig, events);
        SCOPED_TRACE(::testing::Message() << "trial " << trial << " restart at "
                                          << rig.restartRightAt);
        // Right frames that were handed over before the restart was seen, but belong
        // after it, or frames held across it, may miss their partner: exempt a window
        // of hand-over spread around the restart.
        // A restart close to the old count is only noticed after triggerResyncAfter
        // frames went unpaired.
        const int spread = int(rig.handoverSpreadNs / rig.periodNs + 2 +
                               std::llabs(rig.rightLagNs) / rig.periodNs) +
                           rig.config.triggerResyncAfter + rig.config.queueDepth;
        checkOutcome(rig, events, out, rig.restartRightAt >= 0 ? rig.restartRightAt - spread : -1,
                     rig.restartRightAt >= 0 ? rig.restartRightAt + spread : -1);
        EXPECT_GE(out.counters.triggerOffsetLearned, 1u);
        EXPECT_GT(out.counters.pairsByTrigger, out.counters.pairs / 2);
        if (HasFailure()) return;
    }
}

TEST(PairerProperty, TriggerCountsSurviveTimestampJitterBeyondTheTolerance) {
    std::mt19937_64 rng(5150);
    for (int trial = 0; trial < trials(100); ++trial) {
        Rig rig = randomRig(rng, true);
        rig.restartRightAt = -1;
        // Timestamps become almost useless after the offset is learned (host-side
        // stamping of a congested link): jitter up to 0.7 periods.
        rig.bigJitterFrom = 20;
        rig.bigJitterNs = rig.periodNs * 7 / 10;
        rig.config.triggerSkewLimitNs = 0;
        rig.config.reorderTriggers += 2;
        // Timestamps this bad cannot relearn an offset: never give up the counts.
        rig.config.triggerResyncAfter = 1 << 20;
        const auto events = simulate(rig, rng);
        const Outcome out = run(rig, events);
        SCOPED_TRACE(::testing::Message() << "trial " << trial);
        std::set<uint64_t> left, right, paired;
        for (const Event& e : events)
            (e.side == StereoSide::kLeft ? left : right).insert(e.frame.sequence);
        for (const StereoPair& p : out.pairs) {
            ASSERT_EQ(p.left.sequence, p.right.sequence) << "false pair";
            paired.insert(p.left.sequence);
        }
        for (uint64_t k : left) {
            if (k >= 20 && right.count(k)) {
                EXPECT_TRUE(paired.count(k)) << "missed " << k;
            }
        }
        if (HasFailure()) return;
    }
}

}  // namespace
}  // namespace st
