// The signal table (stereotrack_protocol_spec.h) against the hand-written encoders: same
// fields at the same bits, nothing overlapping, every uncovered bit reserved (zero).

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "link/protocol/stereotrack_protocol_spec.h"
#include "signal_values.h"

namespace st::proto {
namespace {

TEST(ProtocolSpec, EveryTypeIsDescribedOnceWithItsLength) {
    std::set<int> seen;
    for (const auto& msg : spec::kMessages) {
        EXPECT_TRUE(seen.insert(int(msg.type)).second) << msg.name;
        EXPECT_EQ(msg.length, payloadLength(msg.type)) << msg.name;
        EXPECT_EQ(msg.fd, msg.length > 8) << msg.name;
        EXPECT_EQ(msg.fromController, msg.type == MessageType::kCommand) << msg.name;
    }
    for (int t = 0; t < kTypeSlots; ++t)
        EXPECT_EQ(seen.count(t) == 1, payloadLength(MessageType(t)) != 0) << "type " << t;
}

TEST(ProtocolSpec, SignalsMatchTheEncodersBitForBit) {
    std::mt19937_64 rng(99);
    for (const auto& msg : spec::kMessages) {
        SCOPED_TRACE(msg.name);
        // Signals inside the payload and disjoint.
        std::vector<int> owner(msg.length * 8, -1);
        for (size_t i = 0; i < msg.signalCount; ++i) {
            const auto& sig = msg.signals[i];
            ASSERT_LE(sig.startBit + sig.bitLength, msg.length * 8u) << sig.name;
            for (unsigned b = sig.startBit; b < unsigned(sig.startBit + sig.bitLength); ++b) {
                ASSERT_EQ(owner[b], -1) << sig.name << " overlaps at bit " << b;
                owner[b] = int(i);
            }
        }
        for (int iter = 0; iter < 2000; ++iter) {
            // Every signal at a random raw value inside its documented range must decode.
            uint8_t random[kMaxPayload] = {};
            for (size_t i = 0; i < msg.signalCount; ++i) {
                const auto& sig = msg.signals[i];
                const auto lo = int64_t(std::llround((sig.minimum - sig.offset) / sig.factor));
                const auto hi = int64_t(std::llround((sig.maximum - sig.offset) / sig.factor));
                const int64_t raw = lo + int64_t(rng() % uint64_t(hi - lo + 1));
                for (unsigned b = 0; b < sig.bitLength; ++b)
                    if ((uint64_t(raw) >> b) & 1u) random[(sig.startBit + b) / 8] |= uint8_t(1u << ((sig.startBit + b) % 8));
            }
            // The one cross-field rule: SelectProfile's argument is a profile number.
            if (msg.type == MessageType::kCommand && random[0] == uint8_t(CommandCode::kSelectProfile))
                random[1] %= kProfileMax + 1;
            Message m{};
            ASSERT_EQ(decodePayload(msg.type, random, msg.length, m), DecodeStatus::kOk);
            uint8_t bytes[kMaxPayload] = {};
            ASSERT_EQ(encodePayload(m, bytes), msg.length);
            const test::RawSignals fields = test::rawSignals(m);
            ASSERT_EQ(fields.size(), msg.signalCount) << "signal count differs from the struct";
            for (size_t i = 0; i < msg.signalCount; ++i) {
                const auto& sig = msg.signals[i];
                ASSERT_TRUE(fields.count(sig.name)) << sig.name << " is not a field";
                ASSERT_EQ(test::extractSignal(bytes, sig.startBit, sig.bitLength, sig.isSigned),
                          fields.at(sig.name))
                    << sig.name;
            }
            for (unsigned b = 0; b < msg.length * 8u; ++b)
                if (owner[b] < 0) {
                    ASSERT_EQ((bytes[b / 8] >> (b % 8)) & 1, 0) << "reserved bit " << b;
                }
        }
    }
}

TEST(ProtocolSpec, ScalingMatchesTheUnitConstants) {
    for (const auto& msg : spec::kMessages)
        for (size_t i = 0; i < msg.signalCount; ++i) {
            const auto& s = msg.signals[i];
            const std::string unit = s.unit;
            if (unit == "m") {
                EXPECT_DOUBLE_EQ(s.factor, 1.0 / kPositionRawPerMetre) << s.name;
            }
            if (unit == "m/s") {
                EXPECT_DOUBLE_EQ(s.factor, 1.0 / kVelocityRawPerMetrePerS) << s.name;
            }
            if (unit == "deg") {
                EXPECT_DOUBLE_EQ(s.factor, 180.0 / kAngleRawPerHalfTurn) << s.name;
            }
            if (unit == "ms") {
                EXPECT_DOUBLE_EQ(s.factor, 1000.0 / kAgeRawPerSecond) << s.name;
            }
            if (unit == "Hz") {
                EXPECT_DOUBLE_EQ(s.factor, 1.0 / kFpsRawPerHz) << s.name;
            }
            if (unit == "mm") {
                EXPECT_DOUBLE_EQ(s.factor, 1000.0 / kWidthRawPerMetre) << s.name;
            }
            if (unit == "%") {
                EXPECT_DOUBLE_EQ(s.factor * kConfidenceMax, 100.0) << s.name;
            }
            if (s.isSigned && unit != "deg") {
                EXPECT_DOUBLE_EQ(s.maximum, kSignedMax * s.factor) << s.name;
            }
        }
}

}  // namespace
}  // namespace st::proto
