#pragma once
// Conversions between SI values (double) and the protocol's raw fixed-point fields.
// For the daemon and the tests; the firmware works on raw integers and never includes
// this. Freestanding (no <cmath>): rounding is to nearest, ties away from zero.
//
// Saturation rules:
// - signed fields: NaN -> kNotAvailable, beyond range -> +-32767 (never -32768);
// - unsigned fields: NaN or negative -> 0, beyond range -> the maximum;
// - angles wrap modulo 2 pi into [-pi, pi) and never saturate; NaN -> 0.

#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::proto {

namespace detail {
constexpr bool isNan(double v) { return v != v; }

// Rounds v to the nearest integer and clamps it to [lo, hi]; v must not be NaN.
constexpr int64_t roundClamp(double v, int64_t lo, int64_t hi) {
    if (v >= double(hi)) return hi;
    if (v <= double(lo)) return lo;
    return v >= 0 ? int64_t(v + 0.5) : -int64_t(-v + 0.5);
}

constexpr int16_t signedRaw(double value, double rawPerUnit) {
    if (isNan(value)) return kNotAvailable;
    return int16_t(roundClamp(value * rawPerUnit, -kSignedMax, kSignedMax));
}
constexpr uint16_t unsignedRaw(double value, double rawPerUnit) {
    if (isNan(value)) return 0;
    return uint16_t(roundClamp(value * rawPerUnit, 0, kUnsignedMax));
}
constexpr double signedValue(int16_t raw, double rawPerUnit) {
    return raw == kNotAvailable ? __builtin_nan("") : double(raw) / rawPerUnit;
}
}  // namespace detail

inline constexpr double kPi = 3.14159265358979323846;

constexpr int16_t positionRaw(double metres) {
    return detail::signedRaw(metres, kPositionRawPerMetre);
}
constexpr double positionMetres(int16_t raw) {
    return detail::signedValue(raw, kPositionRawPerMetre);
}
constexpr int16_t velocityRaw(double metresPerSecond) {
    return detail::signedRaw(metresPerSecond, kVelocityRawPerMetrePerS);
}
constexpr double velocityMetresPerSecond(int16_t raw) {
    return detail::signedValue(raw, kVelocityRawPerMetrePerS);
}
constexpr uint16_t uncertaintyRaw(double metres) {
    return detail::unsignedRaw(metres, kUncertaintyRawPerMetre);
}
constexpr double uncertaintyMetres(uint16_t raw) { return double(raw) / kUncertaintyRawPerMetre; }
constexpr uint16_t widthRaw(double metres) { return detail::unsignedRaw(metres, kWidthRawPerMetre); }
constexpr double widthMetres(uint16_t raw) { return double(raw) / kWidthRawPerMetre; }
constexpr uint16_t ageRaw(double seconds) { return detail::unsignedRaw(seconds, kAgeRawPerSecond); }
constexpr uint16_t ageRawFromNs(int64_t ns) {
    if (ns <= 0) return 0;
    const int64_t raw = (ns + 5'000) / 10'000;
    return raw > kUnsignedMax ? kUnsignedMax : uint16_t(raw);
}
constexpr double ageSeconds(uint16_t raw) { return double(raw) / kAgeRawPerSecond; }
constexpr uint16_t fpsRaw(double hertz) { return detail::unsignedRaw(hertz, kFpsRawPerHz); }
constexpr double fpsHertz(uint16_t raw) { return double(raw) / kFpsRawPerHz; }

constexpr uint8_t confidenceRaw(double fraction) {
    if (detail::isNan(fraction)) return 0;
    return uint8_t(detail::roundClamp(fraction * kConfidenceMax, 0, kConfidenceMax));
}
constexpr double confidenceFraction(uint8_t raw) { return double(raw) / kConfidenceMax; }

// Binary angle: the raw value is the angle modulo a full turn, so wrapping is exact
// integer overflow of the 16-bit field.
constexpr int16_t angleRaw(double radians) {
    if (detail::isNan(radians)) return 0;
    const double turns = radians / (2 * kPi);
    // Reduce to a fraction of a turn first so the int64 conversion cannot overflow.
    const double whole = double(detail::roundClamp(turns, -(int64_t(1) << 52), int64_t(1) << 52));
    const int64_t raw = detail::roundClamp((turns - whole) * 65536.0, -65536, 65536);
    return int16_t(uint16_t(uint64_t(raw) & 0xFFFFu));
}
constexpr double angleRadians(int16_t raw) { return double(raw) * kPi / kAngleRawPerHalfTurn; }

constexpr Vec3 positionRaw(double x, double y, double z) {
    return Vec3{positionRaw(x), positionRaw(y), positionRaw(z)};
}
constexpr Vec3 velocityRaw(double x, double y, double z) {
    return Vec3{velocityRaw(x), velocityRaw(y), velocityRaw(z)};
}

}  // namespace st::proto
