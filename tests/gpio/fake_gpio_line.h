#pragma once

#include <mutex>
#include <utility>
#include <vector>

#include "core/clock.h"
#include "gpio/gpio.h"

namespace st {

// A GpioLine below the thinnest interface, recording writes; the real chip is tested
// in the arm64 guest (gpio_vm_test).
class FakeGpioLine final : public GpioLine {
public:
    int set(bool active) override {
        std::lock_guard lock(mutex_);
        level_ = active;
        writes_.emplace_back(monotonicNs(), active);
        return failWrites_ ? -EIO : 0;
    }
    int get(bool& active) override {
        std::lock_guard lock(mutex_);
        active = level_;
        return failReads_ ? -EIO : 0;
    }
    int waitEdge(int, bool&) override { return 0; }

    void drive(bool level) {
        std::lock_guard lock(mutex_);
        level_ = level;
    }
    void failReads(bool f) {
        std::lock_guard lock(mutex_);
        failReads_ = f;
    }
    std::vector<std::pair<int64_t, bool>> writes() {
        std::lock_guard lock(mutex_);
        return writes_;
    }

private:
    std::mutex mutex_;
    bool level_ = false;
    bool failReads_ = false;
    bool failWrites_ = false;
    std::vector<std::pair<int64_t, bool>> writes_;
};

}  // namespace st
