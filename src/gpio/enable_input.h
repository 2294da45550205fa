#pragma once

#include <cstdint>

#include "gpio/gpio.h"

namespace st {

// The enable / emergency-stop input: the box sends motion only while it is enabled.
// Fails safe: disabling takes effect on the first sample that says so (or on any read
// error); enabling needs the input to hold its active level for `debounceMs` first,
// so contact bounce or a glitch cannot enable the arm.
class EnableInput {
public:
    EnableInput(GpioLine& line, int debounceMs) : line_(line), debounceNs_(int64_t(debounceMs) * 1'000'000) {}

    // Samples the line (call from the loop, or after waitEdge). Returns enabled().
    bool sample(int64_t nowNs) {
        bool active = false;
        if (line_.get(active) < 0) {
            ++errors_;
            active = false;
        }
        if (!active) {
            enabled_ = false;
            activeSinceNs_ = -1;
        } else if (activeSinceNs_ < 0) {
            activeSinceNs_ = nowNs;
        }
        if (active && !enabled_ && nowNs - activeSinceNs_ >= debounceNs_) enabled_ = true;
        return enabled_;
    }
    bool enabled() const { return enabled_; }
    uint64_t errors() const { return errors_; }

private:
    GpioLine& line_;
    int64_t debounceNs_;
    int64_t activeSinceNs_ = -1;
    bool enabled_ = false;
    uint64_t errors_ = 0;
};

}  // namespace st
