#pragma once

#include <cstdint>

#include "gpio/gpio.h"

namespace st {

// What the box shows on its status LED.
enum class LedPattern {
    kOff,
    kOn,         // tracking
    kBlinkSlow,  // 1 Hz: waiting (no camera, not enabled)
    kBlinkFast,  // 4 Hz: fault (camera lost, link down)
};

// The level of `pattern` at time `nowNs` (CLOCK_MONOTONIC), 50 % duty.
constexpr bool ledLevel(LedPattern pattern, int64_t nowNs) {
    switch (pattern) {
        case LedPattern::kOff: return false;
        case LedPattern::kOn: return true;
        case LedPattern::kBlinkSlow: return (nowNs / 500'000'000) % 2 == 0;
        case LedPattern::kBlinkFast: return (nowNs / 125'000'000) % 2 == 0;
    }
    return false;
}

// Drives the LED from the caller's loop (no thread of its own): update() writes the
// line only when the level changes.
class StatusLed {
public:
    explicit StatusLed(GpioLine& line) : line_(line) {}
    void setPattern(LedPattern p) { pattern_ = p; }
    LedPattern pattern() const { return pattern_; }
    // 0 or the line's -errno.
    [[nodiscard]] int update(int64_t nowNs) {
        const bool want = ledLevel(pattern_, nowNs);
        if (known_ && want == lit_) return 0;
        const int r = line_.set(want);
        if (r == 0) {
            lit_ = want;
            known_ = true;
        }
        return r;
    }
    bool lit() const { return lit_; }

private:
    GpioLine& line_;
    LedPattern pattern_ = LedPattern::kOff;
    bool lit_ = false;
    bool known_ = false;
};

}  // namespace st
