// GPIO through libgpiod on a real GPIO controller: the PL061 of the emulated arm64
// board (st-vm --arch arm64, /dev/gpiochip0, 8 lines). What the kernel's gpiolib sees
// on each line is read independently from debugfs (/sys/kernel/debug/gpio).
#include <sys/mount.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "gpio/enable_input.h"
#include "gpio/gpio.h"
#include "gpio/status_led.h"
#include "gpio/trigger_output.h"

namespace st {
namespace {

// The kernel's own line "consumer: out hi|lo" state from debugfs (physical level).
std::string kernelState(const std::string& consumer) {
    mount("debugfs", "/sys/kernel/debug", "debugfs", 0, nullptr);  // EBUSY if mounted
    std::ifstream in("/sys/kernel/debug/gpio");
    std::string line;
    while (std::getline(in, line)) {
        if (line.find("|" + consumer) == std::string::npos) continue;
        if (line.find(" out hi") != std::string::npos) return "out hi";
        if (line.find(" out lo") != std::string::npos) return "out lo";
        if (line.find(" in ") != std::string::npos) return "in";
        return "?: " + line;
    }
    return "not requested";
}

class Pl061 : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(openGpioChip("gpiochip0", chip_), 0) << "no /dev/gpiochip0"; }
    std::unique_ptr<GpioChip> chip_;
};

TEST_F(Pl061, IsTheBoardsEightLineController) {
    EXPECT_EQ(chip_->lineCount(), 8u);
    EXPECT_NE(std::string(chip_->label()).find("pl061"), std::string::npos) << chip_->label();
    std::unique_ptr<GpioChip> none;
    EXPECT_EQ(openGpioChip("gpiochip7", none), -ENOENT);
    std::unique_ptr<GpioLine> line;
    GpioLineConfig c;
    c.offset = 8;
    EXPECT_EQ(chip_->requestOutput(c, line), -EINVAL);
    // the virt board wires line 3 to its power button; gpio_keys (loaded) holds it
    c.offset = 3;
    EXPECT_EQ(chip_->requestOutput(c, line), -EBUSY);
}

TEST_F(Pl061, StatusLedDrivesTheLineAndTheKernelSeesIt) {
    std::unique_ptr<GpioLine> line;
    GpioLineConfig c;
    c.offset = 1;
    c.consumer = "st-led";
    ASSERT_EQ(chip_->requestOutput(c, line), 0);
    StatusLed led(*line);
    led.setPattern(LedPattern::kOn);
    ASSERT_EQ(led.update(0), 0);
    EXPECT_EQ(kernelState("st-led"), "out hi");
    bool v = false;
    ASSERT_EQ(line->get(v), 0);
    EXPECT_TRUE(v);
    led.setPattern(LedPattern::kOff);
    ASSERT_EQ(led.update(0), 0);
    EXPECT_EQ(kernelState("st-led"), "out lo");
    ASSERT_EQ(line->get(v), 0);
    EXPECT_FALSE(v);
    line.reset();
    EXPECT_EQ(kernelState("st-led"), "not requested");
}

TEST_F(Pl061, ActiveLowOutputDrivesThePinLowWhenActive) {
    std::unique_ptr<GpioLine> line;
    GpioLineConfig c;
    c.offset = 2;
    c.activeLow = true;
    c.consumer = "st-enable-led";
    ASSERT_EQ(chip_->requestOutput(c, line), 0);
    ASSERT_EQ(line->set(true), 0);
    EXPECT_EQ(kernelState("st-enable-led"), "out lo");
    ASSERT_EQ(line->set(false), 0);
    EXPECT_EQ(kernelState("st-enable-led"), "out hi");
}

TEST_F(Pl061, TriggerStrobesAtTheFrameRateAndEndsLow) {
    std::unique_ptr<GpioLine> line;
    GpioLineConfig c;
    c.offset = 0;
    c.consumer = "st-trigger";
    ASSERT_EQ(chip_->requestOutput(c, line), 0);
    TriggerOutput trig(*line);
    const auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(trig.start(100, 2000), 0);  // 100 Hz, 2 ms pulses
    // sample the pin through the kernel while it runs: it must be seen high and low.
    // 400 ms, or longer until ten pulses went out: the emulated board on a loaded host
    // (load 12 on 2 cores) made only 3 in 400 ms, the others counted late
    bool sawHigh = false, sawLow = false;
    const auto minEnd = std::chrono::steady_clock::now() + std::chrono::milliseconds(400);
    const auto maxEnd = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (std::chrono::steady_clock::now() < maxEnd &&
           (std::chrono::steady_clock::now() < minEnd || trig.count() < 10)) {
        bool v = false;
        ASSERT_EQ(line->get(v), 0);
        (v ? sawHigh : sawLow) = true;
        std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
    trig.stop();
    const auto periods = (std::chrono::steady_clock::now() - t0) / std::chrono::milliseconds(10);
    EXPECT_TRUE(sawHigh);
    EXPECT_TRUE(sawLow);
    EXPECT_EQ(trig.errors(), 0u);
    EXPECT_GE(trig.count(), 10u);  // ~40 periods; emulation may skip some (counted late)
    EXPECT_LE(trig.count() + trig.late(), uint64_t(periods) + 1);
    EXPECT_EQ(kernelState("st-trigger"), "out lo");
    int64_t first = 0, last = 0;
    ASSERT_TRUE(trig.pulseTime(1, first));
    ASSERT_TRUE(trig.pulseTime(trig.count(), last));
    EXPECT_GE(last - first, int64_t(trig.count() - 1) * 9'000'000);  // at least ~a period apart
}

TEST_F(Pl061, EnableInputReadsARealInputLine) {
    std::unique_ptr<GpioLine> line;
    GpioLineConfig c;
    c.offset = 4;
    c.edges = true;
    c.consumer = "st-estop";
    ASSERT_EQ(chip_->requestInput(c, line), 0);
    EXPECT_EQ(kernelState("st-estop"), "in");
    bool level = false;
    ASSERT_EQ(line->get(level), 0);
    // nothing drives the board's pin: no edge arrives, and the wait times out
    bool after = false;
    EXPECT_EQ(line->waitEdge(50, after), 0);
    EnableInput en(*line, 0);
    EXPECT_EQ(en.sample(0), level);  // debounce 0: follows the pin at once
    EXPECT_EQ(en.errors(), 0u);
}

}  // namespace
}  // namespace st
