// Trigger, LED and enable-input logic over a fake line (no chip needed).
#include <cerrno>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "fake_gpio_line.h"
#include "gpio/enable_input.h"
#include "gpio/status_led.h"
#include "gpio/trigger_output.h"

namespace st {
namespace {

TEST(LedPattern, LevelsFollowThePatternsPeriods) {
    EXPECT_FALSE(ledLevel(LedPattern::kOff, 0));
    EXPECT_TRUE(ledLevel(LedPattern::kOn, 123'456'789));
    EXPECT_TRUE(ledLevel(LedPattern::kBlinkSlow, 0));
    EXPECT_TRUE(ledLevel(LedPattern::kBlinkSlow, 499'999'999));
    EXPECT_FALSE(ledLevel(LedPattern::kBlinkSlow, 500'000'000));
    EXPECT_TRUE(ledLevel(LedPattern::kBlinkSlow, 1'000'000'000));
    EXPECT_TRUE(ledLevel(LedPattern::kBlinkFast, 124'999'999));
    EXPECT_FALSE(ledLevel(LedPattern::kBlinkFast, 125'000'000));
    int changes = 0;  // 4 Hz: 8 level changes a second
    for (int64_t t = 1'000'000; t < 1'000'000'000; t += 1'000'000)
        changes += ledLevel(LedPattern::kBlinkFast, t) != ledLevel(LedPattern::kBlinkFast, t - 1'000'000);
    EXPECT_EQ(changes, 7);
}

TEST(StatusLed, WritesTheLineOnlyWhenTheLevelChanges) {
    FakeGpioLine line;
    StatusLed led(line);
    led.setPattern(LedPattern::kBlinkSlow);
    for (int64_t t = 0; t < 2'000'000'000; t += 10'000'000) ASSERT_EQ(led.update(t), 0);
    const auto w = line.writes();
    ASSERT_EQ(w.size(), 4u);  // on, off, on, off over two seconds
    EXPECT_TRUE(w[0].second);
    EXPECT_FALSE(w[1].second);
    led.setPattern(LedPattern::kOn);
    ASSERT_EQ(led.update(2'000'000'000), 0);
    EXPECT_TRUE(led.lit());
}

TEST(EnableInput, DisablesAtOnceAndEnablesOnlyAfterTheDebounce) {
    FakeGpioLine line;
    EnableInput en(line, 20);
    const int64_t ms = 1'000'000;
    EXPECT_FALSE(en.sample(0));
    line.drive(true);
    EXPECT_FALSE(en.sample(1 * ms));
    EXPECT_FALSE(en.sample(15 * ms));
    line.drive(false);  // a bounce restarts the wait
    EXPECT_FALSE(en.sample(16 * ms));
    line.drive(true);
    EXPECT_FALSE(en.sample(17 * ms));
    EXPECT_FALSE(en.sample(36 * ms));
    EXPECT_TRUE(en.sample(37 * ms));
    line.drive(false);  // e-stop: the first sample disables
    EXPECT_FALSE(en.sample(38 * ms));
    line.drive(true);
    EXPECT_FALSE(en.sample(39 * ms));
    line.failReads(true);  // a read error is a stop, too
    EXPECT_FALSE(en.sample(100 * ms));
    EXPECT_EQ(en.errors(), 1u);
}

TEST(TriggerOutput, RefusesImpossibleTimings) {
    FakeGpioLine line;
    TriggerOutput trig(line);
    EXPECT_EQ(trig.start(0, 100), -EINVAL);
    EXPECT_EQ(trig.start(100, 10'000), -EINVAL);  // 10 ms pulse at a 10 ms period
    EXPECT_EQ(trig.start(100, 0), -EINVAL);
    EXPECT_FALSE(trig.running());
}

TEST(TriggerOutput, PulsesHighThenLowAndCountsEachPulse) {
    FakeGpioLine line;
    TriggerOutput trig(line);
    const int64_t t0 = monotonicNs();
    ASSERT_EQ(trig.start(200, 1000), 0);
    EXPECT_EQ(trig.start(200, 1000), -EALREADY);
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    trig.stop();
    const int64_t elapsed = monotonicNs() - t0;
    const auto w = line.writes();
    ASSERT_FALSE(w.empty());
    EXPECT_FALSE(w.back().second);  // left inactive
    uint32_t rises = 0;
    for (size_t i = 0; i + 1 < w.size(); ++i) {
        if (!w[i].second) continue;
        ++rises;
        ASSERT_FALSE(w[i + 1].second) << "two rising writes in a row at " << i;
        EXPECT_GE(w[i + 1].first - w[i].first, 1'000'000);  // at least the pulse width
    }
    EXPECT_EQ(rises, trig.count());
    // one pulse per 5 ms period that passed; the skipped ones are counted as late
    EXPECT_GE(trig.count(), 5u);
    EXPECT_LE(trig.count() + trig.late(), uint64_t(elapsed / 5'000'000) + 1);
    int64_t t1 = 0, t2 = 0;
    ASSERT_TRUE(trig.pulseTime(1, t1));
    ASSERT_TRUE(trig.pulseTime(trig.count(), t2));
    EXPECT_GT(t2, t1);
    EXPECT_FALSE(trig.pulseTime(trig.count() + 1, t2));
    EXPECT_FALSE(trig.pulseTime(0, t2));
}

}  // namespace
}  // namespace st
