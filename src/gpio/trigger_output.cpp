#include "gpio/trigger_output.h"

#include <cerrno>
#include <cmath>
#include <ctime>

#include "core/clock.h"

namespace st {
namespace {

void sleepUntil(int64_t ns) {
    timespec ts{time_t(ns / 1'000'000'000), long(ns % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

}  // namespace

int TriggerOutput::start(double fps, int pulseUs) {
    if (running_) return -EALREADY;
    if (!(fps > 0) || pulseUs <= 0) return -EINVAL;
    const auto periodNs = int64_t(std::llround(1e9 / fps));
    const int64_t pulseNs = int64_t(pulseUs) * 1000;
    if (pulseNs >= periodNs) return -EINVAL;
    stopRequested_ = false;
    running_ = true;
    thread_ = std::thread([this, periodNs, pulseNs] { run(periodNs, pulseNs); });
    return 0;
}

void TriggerOutput::stop() {
    stopRequested_ = true;
    if (thread_.joinable()) thread_.join();
    running_ = false;
}

bool TriggerOutput::pulseTime(uint32_t n, int64_t& ns) const {
    const uint32_t c = count_.load();
    if (n == 0 || n > c || c - n >= kHistory) return false;
    ns = edges_[n % kHistory].load();
    return true;
}

void TriggerOutput::run(int64_t periodNs, int64_t pulseNs) {
    int64_t next = monotonicNs() + periodNs;
    while (!stopRequested_) {
        sleepUntil(next);
        if (stopRequested_) break;
        const int64_t rise = monotonicNs();
        if (line_.set(true) < 0) ++errors_;
        const uint32_t n = count_.load() + 1;
        edges_[n % kHistory].store(rise);
        count_.store(n);
        sleepUntil(rise + pulseNs);
        if (line_.set(false) < 0) ++errors_;
        next += periodNs;
        // woke too late for one or more periods (a loaded host): skip them, keep phase
        const int64_t now = monotonicNs();
        if (now >= next) {
            const int64_t missed = (now - next) / periodNs + 1;
            late_ += uint64_t(missed);
            next += missed * periodNs;
        }
    }
    if (line_.set(false) < 0) ++errors_;
}

}  // namespace st
