// COBS and CRC-16 known answers, and the deframer's behaviour on corrupted, truncated and
// concatenated streams (the pty test repeats the latter over a real terminal).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "hex.h"
#include "link/protocol/serial_framing.h"

namespace st::proto {
namespace {

using test::hexify;
using test::unhex;

std::string cobs(const std::string& hex) {
    const auto in = unhex(hex);
    std::vector<uint8_t> out(in.size() + in.size() / 254 + 2);
    const size_t n = cobsEncode(in.data(), in.size(), out.data());
    std::vector<uint8_t> back(in.size() + 1);
    const int m = cobsDecode(out.data(), n, back.data(), back.size());
    EXPECT_EQ(m, int(in.size()));
    if (!in.empty()) {
        EXPECT_EQ(0, memcmp(back.data(), in.data(), in.size()));
    }
    return hexify(out.data(), n);
}

std::string run(uint8_t first, uint8_t last) {
    std::string s;
    for (int b = first; b <= last; ++b) s += hexify(reinterpret_cast<const uint8_t*>(&b), 1);
    return s;
}

TEST(Cobs, KnownVectors) {
    EXPECT_EQ(cobs(""), "01");
    EXPECT_EQ(cobs("00"), "0101");
    EXPECT_EQ(cobs("0000"), "010101");
    EXPECT_EQ(cobs("00110000"), "0102110101");
    EXPECT_EQ(cobs("11220033"), "0311220233");
    EXPECT_EQ(cobs("11223344"), "0511223344");
    EXPECT_EQ(cobs("11000000"), "0211010101");
    EXPECT_EQ(cobs(run(0x01, 0xFE)), "ff" + run(0x01, 0xFE));
    EXPECT_EQ(cobs("00" + run(0x01, 0xFE)), "01ff" + run(0x01, 0xFE));
    EXPECT_EQ(cobs(run(0x01, 0xFF)), "ff" + run(0x01, 0xFE) + "02ff");
    EXPECT_EQ(cobs(run(0x02, 0xFF) + "00"), "ff" + run(0x02, 0xFF) + "0101");
    EXPECT_EQ(cobs(run(0x03, 0xFF) + "0001"), "fe" + run(0x03, 0xFF) + "0201");
}

TEST(Cobs, RejectsMalformedBlocks) {
    uint8_t out[16];
    const auto zeroInside = unhex("031100");
    EXPECT_EQ(cobsDecode(zeroInside.data(), zeroInside.size(), out, sizeof(out)), -1);
    const auto pastEnd = unhex("0511");
    EXPECT_EQ(cobsDecode(pastEnd.data(), pastEnd.size(), out, sizeof(out)), -1);
    const auto tooLong = unhex("0511223344");
    EXPECT_EQ(cobsDecode(tooLong.data(), tooLong.size(), out, 3), -1);
}

TEST(Crc16, CcittFalseCheckValue) {
    const char* check = "123456789";
    EXPECT_EQ(crc16(reinterpret_cast<const uint8_t*>(check), 9), 0x29B1);
    EXPECT_EQ(crc16(nullptr, 0), 0xFFFF);
}

Message heartbeat(uint8_t counter) {
    Message m{};
    m.type = MessageType::kHeartbeat;
    m.node = 2;
    m.heartbeat = Heartbeat{counter, Profile::kServo, true, true, 0x1F, 6000, 0};
    return m;
}

TEST(SerialPacket, ExactBytes) {
    uint8_t wire[kMaxWireFrame];
    const size_t n = encodeSerialPacket(heartbeat(0x2A), wire);
    // Unstuffed: 01 01 02 | 01 2a 1b 1f 70 17 00 00 | crc; the zeros are stuffed away.
    uint8_t raw[] = {1, 1, 2, 1, 0x2A, 0x1B, 0x1F, 0x70, 0x17, 0, 0};
    const uint16_t crc = crc16(raw, sizeof(raw));
    std::string crcHex = hexify(reinterpret_cast<const uint8_t*>(&crc), 2);
    ASSERT_EQ(crc, 0x430C) << "CRC of the header+payload above (computed independently)";
    EXPECT_EQ(hexify(wire, n), "0a010102012a1b1f701701030c4300");
    EXPECT_EQ(crcHex, "0c43");
}

std::vector<Message> sequence(int n) {
    std::vector<Message> out;
    for (int i = 0; i < n; ++i) {
        Message m{};
        m.node = uint8_t(i % 3);
        switch (i % 4) {
            case 0: out.push_back(heartbeat(uint8_t(i))); continue;
            case 1:
                m.type = MessageType::kTargetPosition;
                m.targetPosition = TargetPosition{uint8_t(i % 5), uint8_t(i), Vec3{int16_t(i * 37), 0, int16_t(-i)}};
                break;
            case 2:
                m.type = MessageType::kTargetFd;
                m.targetFd = TargetFd{uint8_t(i % 5), TargetState::kTracked, 3, 200, uint32_t(i) << 8, 0,
                                      0, Vec3{0, int16_t(i), 0}, Vec3{1, 0, 0}};
                break;
            default:
                m.type = MessageType::kSetpointFd;
                m.setpointFd = SetpointFd{SetpointKind::kPick, uint8_t(i), Vec3{1, 2, 3}, 0, 0,
                                          GripAction::kClose, 0};
        }
        out.push_back(m);
    }
    return out;
}

bool sameMessage(const Message& a, const Message& b) {
    uint8_t pa[kMaxPayload] = {}, pb[kMaxPayload] = {};
    const size_t na = encodePayload(a, pa), nb = encodePayload(b, pb);
    return a.type == b.type && a.node == b.node && na == nb && memcmp(pa, pb, na) == 0;
}

TEST(SerialDeframer, CleanStreamDeliversEverything) {
    const auto msgs = sequence(400);
    std::vector<uint8_t> wire;
    for (const auto& m : msgs) {
        uint8_t buf[kMaxWireFrame];
        const size_t n = encodeSerialPacket(m, buf);
        wire.insert(wire.end(), buf, buf + n);
    }
    SerialDeframer d;
    Message out{};
    size_t got = 0;
    for (uint8_t b : wire)
        if (d.push(b, out)) {
            ASSERT_TRUE(sameMessage(out, msgs[got++]));
        }
    EXPECT_EQ(got, msgs.size());
    EXPECT_EQ(d.counters().crcErrors + d.counters().cobsErrors + d.counters().tooShort, 0u);
}

TEST(SerialDeframer, CorruptionAndTruncationAreRejectedAndResynchronised) {
    const auto msgs = sequence(3000);
    std::mt19937 rng(1234);
    std::vector<uint8_t> wire;
    std::vector<bool> intact;
    for (const auto& m : msgs) {
        uint8_t buf[kMaxWireFrame];
        size_t n = encodeSerialPacket(m, buf);
        const int fate = int(rng() % 10);
        if (fate == 0) {
            buf[rng() % (n - 1)] ^= uint8_t(1 + rng() % 255);  // corrupt one byte (maybe to 0x00)
        } else if (fate == 1) {
            n = 1 + rng() % (n - 1);  // truncate: the tail and its delimiter are lost
        } else if (fate == 2) {
            buf[rng() % (n - 1)] = uint8_t(rng());  // replace a byte
            buf[rng() % (n - 1)] ^= 0x10;
        }
        intact.push_back(fate >= 3);
        wire.insert(wire.end(), buf, buf + n);
    }
    SerialDeframer d;
    Message out{};
    size_t accepted = 0, matched = 0;
    for (uint8_t b : wire) {
        if (!d.push(b, out)) continue;
        ++accepted;
        // Whatever is accepted must be one of the messages actually sent, unchanged.
        bool found = false;
        for (size_t i = 0; i < msgs.size() && !found; ++i) found = intact[i] && sameMessage(out, msgs[i]);
        ASSERT_TRUE(found) << "accepted a message that was never sent intact";
        ++matched;
    }
    const size_t intactCount = size_t(std::count(intact.begin(), intact.end(), true));
    EXPECT_EQ(matched, accepted);
    // An intact packet is lost only when it follows a truncated one (the two merge).
    EXPECT_GE(accepted, intactCount * 85 / 100);
    EXPECT_LE(accepted, intactCount);
    const auto& c = d.counters();
    EXPECT_GT(c.crcErrors + c.cobsErrors + c.tooShort + c.badPayload, msgs.size() / 10);
}

TEST(SerialDeframer, OverlongGarbageIsDroppedUntilTheNextDelimiter) {
    SerialDeframer d;
    Message out{};
    for (int i = 0; i < 1000; ++i) {
        EXPECT_FALSE(d.push(uint8_t(1 + i % 200), out));
    }
    EXPECT_FALSE(d.push(0, out));
    EXPECT_EQ(d.counters().overflows, 1u);
    uint8_t buf[kMaxWireFrame];
    const size_t n = encodeSerialPacket(heartbeat(9), buf);
    bool ok = false;
    for (size_t i = 0; i < n; ++i) ok = d.push(buf[i], out);
    EXPECT_TRUE(ok);
    EXPECT_EQ(out.heartbeat.counter, 9);
}

TEST(SerialDeframer, OtherVersionIsRejected) {
    uint8_t raw[] = {2, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    const uint16_t crc = crc16(raw, 11);
    raw[11] = uint8_t(crc);
    raw[12] = uint8_t(crc >> 8);
    uint8_t wire[32];
    size_t n = cobsEncode(raw, sizeof(raw), wire);
    wire[n++] = 0;
    SerialDeframer d;
    Message out{};
    for (size_t i = 0; i < n; ++i) {
        EXPECT_FALSE(d.push(wire[i], out));
    }
    EXPECT_EQ(d.counters().versionErrors, 1u);
}

}  // namespace
}  // namespace st::proto
