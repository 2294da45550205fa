// The output thread keeps the link's heartbeat going while no frames come: a camera that
// vanishes stops the pairs, not the reports. Real pipeline threads, test-pattern
// cameras (one of which is unplugged on demand), a sink that records what it is told.
// And the status dump's calibration check.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <mutex>
#include <thread>
#include <vector>

#include "app/pipeline.h"
#include "app/test_pattern_source.h"
#include "core/clock.h"

namespace st {
namespace {

// A test-pattern camera whose device is gone (-ENODEV, as V4L2 says) while `unplugged`.
class UnpluggableSource : public FrameSource {
public:
    UnpluggableSource(const TestPatternSource::Options& o, std::atomic<bool>& unplugged)
        : pattern_(o), unplugged_(unplugged) {}
    int start() override { return pattern_.start(); }
    void stop() override { pattern_.stop(); }
    int next(Frame& frame, int timeoutMs) override {
        if (unplugged_.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeoutMs, 20)));
            return -ENODEV;
        }
        return pattern_.next(frame, timeoutMs);
    }
    void release(const Frame& frame) override { pattern_.release(frame); }
    SourceCounters counters() const override { return pattern_.counters(); }
    std::string_view name() const override { return pattern_.name(); }

private:
    TestPatternSource pattern_;
    std::atomic<bool>& unplugged_;
};

class OneTarget : public PairProcessor {
public:
    void process(const Frame&, const Frame&, PoseBatch& out) override {
        out.count = 1;
        out.targets[0].hasPosition = true;
    }
};

struct Tick {
    int64_t ns;
    LinkHealth health;
    uint64_t batchesBefore;
};

class RecordingSink : public PoseSink {
public:
    int write(const PoseBatch&) override {
        std::lock_guard lock(mutex);
        ++batches;
        return 0;
    }
    int tick(const LinkHealth& health, int64_t nowNs) override {
        std::lock_guard lock(mutex);
        ticks.push_back({nowNs, health, batches});
        return 0;
    }
    std::string_view name() const override { return "recording"; }
    std::mutex mutex;
    uint64_t batches = 0;
    std::vector<Tick> ticks;
};

TEST(PipelineHeartbeat, SinksAreTickedWithTheCameraStateWhetherOrNotFramesCome) {
    std::atomic<bool> unplugged{false};
    TestPatternSource::Options o;
    o.width = 160;
    o.height = 120;
    o.fps = 30;
    std::array<std::unique_ptr<FrameSource>, 2> sources;
    sources[0] = std::make_unique<UnpluggableSource>(o, unplugged);
    o.right = true;
    o.name = "test-pattern-right";
    sources[1] = std::make_unique<TestPatternSource>(o);
    auto sink = std::make_unique<RecordingSink>();
    RecordingSink& rec = *sink;
    std::vector<std::unique_ptr<PoseSink>> sinks;
    sinks.push_back(std::move(sink));
    PipelineOptions options;
    Pipeline pipeline(options, std::move(sources), std::make_unique<OneTarget>(), std::move(sinks));
    ASSERT_EQ(pipeline.start(), 0);

    // Runs for `ms`; the index of the phase's first tick and the batches written in it.
    auto phase = [&](int ms) {
        auto snapshot = [&] {
            std::lock_guard lock(rec.mutex);
            return std::make_pair(rec.ticks.size(), rec.batches);
        };
        const auto [first, batches] = snapshot();
        std::this_thread::sleep_for(std::chrono::milliseconds(ms));
        return std::make_pair(first, snapshot().second - batches);
    };
    // Streaming: batches, and ticks saying both cameras stream and pairs are made.
    const size_t streamingBatches = phase(700).second;
    // Unplugged: no batch, ticks still every 10 ms, saying the left camera is lost; after
    // 500 ms without its frames, not streaming. The gap asserted is what tells ticking
    // from ticks that stop with the frames (a gap of the whole 900 ms): under qemu-user on
    // a loaded 2-core host a 10 ms wait has been seen to take 150 ms.
    unplugged = true;
    const auto [lostFrom, lostBatches] = phase(900);
    // Plugged in again: streaming again.
    unplugged = false;
    const auto [backFrom, backBatches] = phase(700);
    pipeline.stop();

    std::lock_guard lock(rec.mutex);
    EXPECT_GE(streamingBatches, 5u);
    EXPECT_LE(lostBatches, 3u) << "pairs in flight when the camera went";
    EXPECT_GE(backBatches, 5u);
    const Tick& streaming = rec.ticks[lostFrom - 1];
    EXPECT_TRUE(streaming.health.cameraStreaming[0] && streaming.health.cameraStreaming[1]);
    EXPECT_TRUE(streaming.health.pairing);
    EXPECT_FALSE(streaming.health.cameraLost[0]);
    int64_t worstGap = 0;
    for (size_t i = lostFrom + 1; i < backFrom; ++i) worstGap = std::max(worstGap, rec.ticks[i].ns - rec.ticks[i - 1].ns);
    EXPECT_LE(worstGap, 300'000'000) << "ticks stopped with the frames";
    EXPECT_GT(backFrom - lostFrom, 15u);
    const Tick& lost = rec.ticks[backFrom - 1];
    EXPECT_TRUE(lost.health.cameraLost[0]);
    EXPECT_FALSE(lost.health.cameraLost[1]);
    EXPECT_FALSE(lost.health.cameraStreaming[0]);
    EXPECT_TRUE(lost.health.cameraStreaming[1]);
    EXPECT_FALSE(lost.health.pairing);
    const Tick& back = rec.ticks.back();
    EXPECT_FALSE(back.health.cameraLost[0]);
    EXPECT_TRUE(back.health.cameraStreaming[0]);
    EXPECT_TRUE(back.health.pairing);
}

}  // namespace
}  // namespace st

namespace st {
namespace {

TEST(PipelineStatus, JsonCarriesTheCalibrationCheck) {
    PipelineStats s;
    s.cameras[0].name = "left";
    s.cameras[1].name = "right";
    s.epipolar = {true, true, 1.5f, 0.25f};
    const std::string json = statusJson(s, 30);
    EXPECT_NE(json.find("\"calibration\":{\"checked\":true,\"drift\":true,\"row_median_px\":1.500,\"row_sigma_px\":0.250}"),
              std::string::npos)
        << json;
    EXPECT_EQ(json.front(), '{');
    EXPECT_EQ(json.back(), '}');
}

}  // namespace
}  // namespace st
