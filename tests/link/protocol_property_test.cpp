// Property tests: random messages over the full field ranges survive encode/decode
// unchanged, and the SI conversions quantize within half an LSB and saturate as documented.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "link/protocol/stereotrack_protocol.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st::proto {
namespace {

class Random {
public:
    explicit Random(uint64_t seed) : rng_(seed) {}
    template <class T>
    T any() {
        return T(std::uniform_int_distribution<uint64_t>(0, ~uint64_t(0))(rng_));
    }
    uint8_t below(uint8_t n) { return uint8_t(std::uniform_int_distribution<int>(0, n - 1)(rng_)); }
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    Vec3 vec() { return Vec3{any<int16_t>(), any<int16_t>(), any<int16_t>()}; }

private:
    std::mt19937_64 rng_;
};

constexpr int kIterations = 20000;

template <class T, class Make>
void roundTrips(Make make) {
    Random r(uint64_t(T::kType) * 7919 + 1);
    for (int i = 0; i < kIterations; ++i) {
        const T m = make(r);
        uint8_t buf[64] = {};
        ASSERT_EQ(encode(m, buf), T::kLength);
        T back{};
        ASSERT_EQ(decode(buf, T::kLength, back), DecodeStatus::kOk);
        ASSERT_TRUE(back == m) << "iteration " << i;
        // Through the message union and the CAN frame path as well.
        const CanFrame f = toCanFrame(CanAddress{0x100, uint8_t(i % kMaxNodes)}, m);
        Message any{};
        const Receiver who = T::kType == MessageType::kCommand ? Receiver::kBox : Receiver::kController;
        ASSERT_EQ(decodeCanFrame(0x100, who, f, any), DecodeStatus::kOk);
        ASSERT_EQ(any.type, T::kType);
        ASSERT_EQ(any.node, i % kMaxNodes);
        uint8_t again[64] = {};
        ASSERT_EQ(encodePayload(any, again), T::kLength);
        ASSERT_EQ(0, memcmp(buf, again, T::kLength));
    }
}

TEST(ProtocolProperty, EveryMessageRoundTripsOverFullRanges) {
    roundTrips<Heartbeat>([](Random& r) {
        return Heartbeat{r.any<uint8_t>(), Profile(r.below(kProfileMax + 1)), bool(r.below(2)),
                         bool(r.below(2)), r.any<uint8_t>(), r.any<uint16_t>(), r.any<uint16_t>()};
    });
    roundTrips<FrameInfo>([](Random& r) {
        return FrameInfo{r.any<uint32_t>(), r.any<uint16_t>(), r.any<uint8_t>(), r.any<uint8_t>()};
    });
    roundTrips<TargetPosition>(
        [](Random& r) { return TargetPosition{r.any<uint8_t>(), r.any<uint8_t>(), r.vec()}; });
    roundTrips<TargetVelocity>(
        [](Random& r) { return TargetVelocity{r.any<uint8_t>(), r.any<uint8_t>(), r.vec()}; });
    roundTrips<TargetStatus>([](Random& r) {
        return TargetStatus{r.any<uint8_t>(), r.any<uint8_t>(), TargetState(r.below(kTargetStateMax + 1)),
                            uint8_t(r.below(16)), r.below(kConfidenceMax + 1), r.any<uint16_t>(),
                            r.any<uint16_t>()};
    });
    roundTrips<ObjectPosition>(
        [](Random& r) { return ObjectPosition{r.any<uint8_t>(), r.any<uint8_t>(), r.vec()}; });
    roundTrips<ObjectOrientation>([](Random& r) {
        return ObjectOrientation{r.any<uint8_t>(), r.any<uint8_t>(), r.any<int16_t>(),
                                 r.any<int16_t>(), r.any<int16_t>()};
    });
    roundTrips<Setpoint>([](Random& r) {
        return Setpoint{SetpointKind(r.below(kSetpointKindMax + 1)), r.any<uint8_t>(), r.vec()};
    });
    roundTrips<SetpointGrip>([](Random& r) {
        return SetpointGrip{SetpointKind(r.below(kSetpointKindMax + 1)), r.any<uint8_t>(),
                            r.any<int16_t>(), r.any<uint16_t>(), GripAction(r.below(kGripActionMax + 1)),
                            r.any<uint8_t>()};
    });
    roundTrips<Command>([](Random& r) {
        const auto code = CommandCode(kCommandCodeMin + r.below(kCommandCodeMax));
        const uint8_t arg = code == CommandCode::kSelectProfile ? r.below(kProfileMax + 1) : r.any<uint8_t>();
        return Command{code, arg, r.vec()};
    });
    roundTrips<TargetFd>([](Random& r) {
        return TargetFd{r.any<uint8_t>(), TargetState(r.below(kTargetStateMax + 1)), uint8_t(r.below(16)),
                        r.below(kConfidenceMax + 1), r.any<uint32_t>(), r.any<uint16_t>(),
                        r.any<uint16_t>(), r.vec(), r.vec()};
    });
    roundTrips<ObjectFd>([](Random& r) {
        return ObjectFd{r.any<uint8_t>(), r.any<uint8_t>(), r.vec(), r.any<int16_t>(),
                        r.any<int16_t>(), r.any<int16_t>(), r.any<uint16_t>()};
    });
    roundTrips<SetpointFd>([](Random& r) {
        return SetpointFd{SetpointKind(r.below(kSetpointKindMax + 1)), r.any<uint8_t>(), r.vec(),
                          r.any<int16_t>(), r.any<uint16_t>(), GripAction(r.below(kGripActionMax + 1)),
                          r.any<uint8_t>()};
    });
}

// Every possible 8-byte payload of every classic type either decodes to a message that
// re-encodes to the same bytes (reserved bits aside) or is rejected: no silent change.
TEST(ProtocolProperty, DecodedPayloadsReEncodeIdentically) {
    Random r(42);
    for (int i = 0; i < 200000; ++i) {
        uint8_t in[24];
        for (auto& b : in) b = r.any<uint8_t>();
        const auto type = MessageType(r.below(0x13));
        const uint8_t len = payloadLength(type);
        if (len == 0) continue;
        Message m{};
        if (decodePayload(type, in, len, m) != DecodeStatus::kOk) continue;
        uint8_t out[24] = {};
        ASSERT_EQ(encodePayload(m, out), len);
        if (type == MessageType::kHeartbeat) in[2] &= 0x1F;  // reserved mode bits
        if (type == MessageType::kTargetFd) in[3] = 0;       // reserved byte
        if (type == MessageType::kSetpointFd) in[14] = in[15] = 0;
        ASSERT_EQ(0, memcmp(in, out, len)) << "type " << int(type);
    }
}

struct SignedUnit {
    const char* name;
    int16_t (*toRaw)(double);
    double (*toSi)(int16_t);
    double lsb;
};
const SignedUnit kSignedUnits[] = {
    {"position", positionRaw, positionMetres, 0.000125},
    {"velocity", velocityRaw, velocityMetresPerSecond, 0.0005},
};

TEST(UnitsProperty, SignedFieldsQuantizeWithinHalfLsbAndSaturate) {
    for (const auto& u : kSignedUnits) {
        SCOPED_TRACE(u.name);
        for (int raw = -32767; raw <= 32767; ++raw) {
            ASSERT_EQ(u.toRaw(u.toSi(int16_t(raw))), raw);
        }
        EXPECT_TRUE(std::isnan(u.toSi(kNotAvailable)));
        EXPECT_EQ(u.toRaw(std::nan("")), kNotAvailable);
        const double max = 32767 * u.lsb;
        Random r(7);
        for (int i = 0; i < 100000; ++i) {
            const double v = r.uniform(-max * 1.1, max * 1.1);
            const double back = u.toSi(u.toRaw(v));
            if (std::fabs(v) <= max)
                ASSERT_LE(std::fabs(back - v), u.lsb / 2 * (1 + 1e-9)) << v;
            else
                ASSERT_EQ(back, std::copysign(max, v)) << v;
        }
        EXPECT_EQ(u.toRaw(max), 32767);
        EXPECT_EQ(u.toRaw(-max), -32767);
        EXPECT_EQ(u.toRaw(max + u.lsb), 32767);
        EXPECT_EQ(u.toRaw(-max - u.lsb), -32767) << "saturation never produces 'not available'";
        EXPECT_EQ(u.toRaw(1e300), 32767);
        EXPECT_EQ(u.toRaw(-std::numeric_limits<double>::infinity()), -32767);
        EXPECT_EQ(u.toRaw(u.lsb * 0.49), 0);
        EXPECT_EQ(u.toRaw(u.lsb * 0.51), 1);
        EXPECT_EQ(u.toRaw(-u.lsb * 0.51), -1);
    }
    EXPECT_GE(positionMetres(32767), 4.0) << "range covers +-4 m";
    EXPECT_LT(0.000125, 0.001) << "sub-millimetre";
}

TEST(UnitsProperty, UnsignedFieldsQuantizeAndSaturate) {
    struct U {
        const char* name;
        uint16_t (*toRaw)(double);
        double (*toSi)(uint16_t);
        double lsb;
    };
    const U units[] = {{"uncertainty", uncertaintyRaw, uncertaintyMetres, 0.000125},
                       {"width", widthRaw, widthMetres, 0.00001},
                       {"age", ageRaw, ageSeconds, 0.00001},
                       {"fps", fpsRaw, fpsHertz, 0.01}};
    for (const auto& u : units) {
        SCOPED_TRACE(u.name);
        for (int raw = 0; raw <= 0xFFFF; ++raw) {
            ASSERT_EQ(u.toRaw(u.toSi(uint16_t(raw))), raw);
        }
        const double max = 0xFFFF * u.lsb;
        Random r(11);
        for (int i = 0; i < 100000; ++i) {
            const double v = r.uniform(-0.1 * max, max * 1.1);
            const double back = u.toSi(u.toRaw(v));
            const double expected = v < 0 ? 0 : v > max ? max : v;
            ASSERT_LE(std::fabs(back - expected), u.lsb / 2 * (1 + 1e-9)) << v;
        }
        EXPECT_EQ(u.toRaw(std::nan("")), 0);
        EXPECT_EQ(u.toRaw(-1), 0);
        EXPECT_EQ(u.toRaw(max * 2), 0xFFFF);
    }
    EXPECT_EQ(ageRawFromNs(-5), 0);
    EXPECT_EQ(ageRawFromNs(4'999), 0);
    EXPECT_EQ(ageRawFromNs(5'000), 1);
    EXPECT_EQ(ageRawFromNs(12'345'678), 1235);
    EXPECT_EQ(ageRawFromNs(655'350'000), 0xFFFF);
    EXPECT_EQ(ageRawFromNs(int64_t(1) << 62), 0xFFFF);
}

TEST(UnitsProperty, ConfidenceQuantizesToHalfPercent) {
    for (int raw = 0; raw <= kConfidenceMax; ++raw)
        ASSERT_EQ(confidenceRaw(confidenceFraction(uint8_t(raw))), raw);
    EXPECT_EQ(confidenceRaw(1.7), kConfidenceMax);
    EXPECT_EQ(confidenceRaw(-0.2), 0);
    EXPECT_EQ(confidenceRaw(std::nan("")), 0);
    Random r(3);
    for (int i = 0; i < 10000; ++i) {
        const double c = r.uniform(0, 1);
        ASSERT_LE(std::fabs(confidenceFraction(confidenceRaw(c)) - c), 0.0025 + 1e-12);
    }
}

TEST(UnitsProperty, AnglesWrapAndQuantizeWithinHalfLsb) {
    const double lsb = kPi / 32768;
    for (int raw = -32768; raw <= 32767; ++raw)
        ASSERT_EQ(angleRaw(angleRadians(int16_t(raw))), raw);
    EXPECT_EQ(angleRaw(kPi), -32768) << "+pi wraps to -pi";
    EXPECT_EQ(angleRaw(-kPi), -32768);
    EXPECT_EQ(angleRaw(kPi / 2), 16384);
    EXPECT_EQ(angleRaw(std::nan("")), 0);
    Random r(5);
    for (int i = 0; i < 100000; ++i) {
        const double a = r.uniform(-kPi, kPi);
        const int16_t raw = angleRaw(a);
        double err = std::remainder(angleRadians(raw) - a, 2 * kPi);
        ASSERT_LE(std::fabs(err), lsb / 2 * (1 + 1e-6)) << a;
        for (int turns : {-1000, -3, -1, 1, 2, 1000}) {
            const int16_t wrapped = angleRaw(a + turns * 2 * kPi);
            ASSERT_LE(std::abs(int16_t(uint16_t(wrapped - raw))), 1) << a << " + " << turns << " turns";
        }
    }
    EXPECT_EQ(angleRaw(1e300), angleRaw(1e300)) << "huge angles are deterministic";
}

}  // namespace
}  // namespace st::proto
