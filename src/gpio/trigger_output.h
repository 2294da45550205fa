#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>

#include "gpio/gpio.h"

namespace st {

// Strobes one GPIO output at the frame rate: wired to both cameras' trigger inputs, it
// makes them expose together, and its pulse count is the trigger count that stereo
// pairing matches frames by. A thread sleeps to absolute CLOCK_MONOTONIC deadlines
// (no drift); a period whose deadline has passed when the thread wakes is skipped and
// counted late rather than pulsed twice.
class TriggerOutput {
public:
    explicit TriggerOutput(GpioLine& line) : line_(line) {}
    ~TriggerOutput() { stop(); }
    TriggerOutput(const TriggerOutput&) = delete;
    TriggerOutput& operator=(const TriggerOutput&) = delete;

    // 0; -EINVAL fps <= 0 or a pulse not shorter than the period; -EALREADY running.
    [[nodiscard]] int start(double fps, int pulseUs);
    // Stops after the current pulse; the line is left inactive.
    void stop();
    bool running() const { return running_.load(); }

    uint32_t count() const { return count_.load(); }    // pulses emitted
    uint64_t late() const { return late_.load(); }      // periods skipped
    uint64_t errors() const { return errors_.load(); }  // failed line writes
    // CLOCK_MONOTONIC time of the rising edge of pulse `n` (1 = first), for the last
    // kHistory pulses. false if older or not yet emitted.
    bool pulseTime(uint32_t n, int64_t& ns) const;

    static constexpr uint32_t kHistory = 256;

private:
    void run(int64_t periodNs, int64_t pulseNs);

    GpioLine& line_;
    std::thread thread_;
    std::atomic<bool> running_{false};
    std::atomic<bool> stopRequested_{false};
    std::atomic<uint32_t> count_{0};
    std::atomic<uint64_t> late_{0};
    std::atomic<uint64_t> errors_{0};
    std::array<std::atomic<int64_t>, kHistory> edges_{};
};

}  // namespace st
