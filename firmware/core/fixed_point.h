#pragma once
// Integer helpers for the controller: the Cortex-M4 target has no FPU, so every quantity
// is an integer in protocol units (positions 0.125 mm, jaw width 0.01 mm, time 1 us) and
// gains are Q16.16. 64-bit intermediates are cheap on the M4 (SMULL/SMLAL).

#include <cstdint>

namespace st::fw {

inline constexpr int32_t kQ16One = 1 << 16;

constexpr int32_t clamp(int64_t v, int32_t lo, int32_t hi) {
    return v < lo ? lo : v > hi ? hi : int32_t(v);
}
constexpr int32_t absolute(int32_t v) { return v < 0 ? -v : v; }

// Signed (a * q) >> 16, rounded to nearest.
constexpr int64_t mulQ16(int64_t a, int32_t q) {
    const int64_t p = a * q;
    return p >= 0 ? (p + (1 << 15)) >> 16 : -((-p + (1 << 15)) >> 16);
}

// floor(sqrt(v)), bit by bit: no division, constant 32 iterations.
constexpr uint32_t isqrt(uint64_t v) {
    uint64_t root = 0, bit = uint64_t(1) << 62;
    while (bit > v) bit >>= 2;
    while (bit != 0) {
        if (v >= root + bit) {
            v -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    return uint32_t(root);
}

// A 3-vector of int32 in protocol position units (0.125 mm) or their rates.
struct Vec3i {
    int32_t x, y, z;
    constexpr int32_t& operator[](int i) { return i == 0 ? x : i == 1 ? y : z; }
    constexpr int32_t operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
    friend constexpr bool operator==(const Vec3i&, const Vec3i&) = default;
};

constexpr uint32_t norm(const Vec3i& v) {
    return isqrt(uint64_t(int64_t(v.x) * v.x) + uint64_t(int64_t(v.y) * v.y) +
                 uint64_t(int64_t(v.z) * v.z));
}

// Scales v so its length is at most limit (direction kept).
constexpr Vec3i limitLength(const Vec3i& v, uint32_t limit) {
    const uint32_t n = norm(v);
    if (n <= limit || n == 0) return v;
    return Vec3i{int32_t(int64_t(v.x) * limit / n), int32_t(int64_t(v.y) * limit / n),
                 int32_t(int64_t(v.z) * limit / n)};
}

}  // namespace st::fw
