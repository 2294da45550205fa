#pragma once

#include <cstdint>
#include <ctime>

namespace st {

// Nanoseconds on CLOCK_MONOTONIC, the clock V4L2 and Aravis timestamps are mapped to.
inline int64_t monotonicNs() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace st
