#pragma once
// Serial framing of stereotrack messages, shared by the daemon and the firmware.
//
// Packet (before stuffing):  [version][type][node][payload: 8, 16 or 24 bytes][crc lo][crc hi]
// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no xor-out; check value
// 0x29B1 for "123456789") over version..payload, stored little-endian.
// The packet is COBS-encoded (no zero bytes inside) and followed by one 0x00 delimiter,
// so a receiver that lost sync, or saw a corrupted or truncated packet, resynchronises at
// the next 0x00. Corruption is caught by the CRC, the length check against the type and
// the COBS structure; a packet longer than the longest valid one is dropped unread.
//
// Freestanding: fixed buffers, no heap.

#include <cstddef>
#include <cstdint>

#include "link/protocol/stereotrack_protocol.h"

namespace st::proto {

constexpr uint16_t crc16(const uint8_t* data, size_t len, uint16_t crc = 0xFFFF) {
    for (size_t i = 0; i < len; ++i) {
        crc = uint16_t(crc ^ (uint16_t(data[i]) << 8));
        for (int b = 0; b < 8; ++b)
            crc = (crc & 0x8000u) ? uint16_t((crc << 1) ^ 0x1021u) : uint16_t(crc << 1);
    }
    return crc;
}

// COBS: worst-case output is n + n/254 + 1 bytes. Returns the encoded length.
constexpr size_t cobsEncode(const uint8_t* in, size_t n, uint8_t* out) {
    size_t codeAt = 0, o = 1;
    uint8_t code = 1;
    for (size_t i = 0; i < n; ++i) {
        if (in[i] == 0) {
            out[codeAt] = code;
            codeAt = o++;
            code = 1;
        } else {
            out[o++] = in[i];
            // A full block ends without an implied zero; only open another if input remains.
            if (++code == 0xFF && i + 1 < n) {
                out[codeAt] = code;
                codeAt = o++;
                code = 1;
            }
        }
    }
    out[codeAt] = code;
    return o;
}

// Decodes one COBS block (without its delimiter). Returns the decoded length, or -1 if the
// block is malformed (a zero byte inside, or a code pointing past the end) or does not fit.
constexpr int cobsDecode(const uint8_t* in, size_t n, uint8_t* out, size_t outCap) {
    size_t i = 0, o = 0;
    while (i < n) {
        const uint8_t code = in[i++];
        if (code == 0) return -1;
        if (i + code - 1 > n) return -1;
        for (uint8_t k = 1; k < code; ++k) {
            if (in[i] == 0 || o >= outCap) return -1;
            out[o++] = in[i++];
        }
        if (code != 0xFF && i < n) {
            if (o >= outCap) return -1;
            out[o++] = 0;
        }
    }
    return int(o);
}

inline constexpr size_t kPacketHeader = 3;
inline constexpr size_t kPacketCrc = 2;
inline constexpr size_t kMaxPacket = kPacketHeader + kMaxPayload + kPacketCrc;
inline constexpr size_t kMaxStuffed = kMaxPacket + kMaxPacket / 254 + 1;
inline constexpr size_t kMaxWireFrame = kMaxStuffed + 1;  // with the 0x00 delimiter

// Writes the stuffed packet and its delimiter; returns the number of bytes, 0 if the
// message type is unknown. out needs kMaxWireFrame bytes.
constexpr size_t encodeSerialPacket(const Message& m, uint8_t* out) {
    uint8_t raw[kMaxPacket] = {};
    raw[0] = kProtocolVersion;
    raw[1] = uint8_t(m.type);
    raw[2] = m.node;
    const size_t len = encodePayload(m, raw + kPacketHeader);
    if (len == 0) return 0;
    const uint16_t crc = crc16(raw, kPacketHeader + len);
    raw[kPacketHeader + len] = uint8_t(crc);
    raw[kPacketHeader + len + 1] = uint8_t(crc >> 8);
    const size_t n = cobsEncode(raw, kPacketHeader + len + kPacketCrc, out);
    out[n] = 0;
    return n + 1;
}

// Validates and decodes one unstuffed packet.
enum class PacketStatus : uint8_t {
    kOk = 0,
    kCobsError,     // malformed stuffing
    kTooShort,      // fewer bytes than header + CRC (e.g. truncated)
    kCrcMismatch,
    kVersionMismatch,
    kBadPayload,    // CRC fine but type/length/enum invalid (sender bug or version skew)
    kOverflow,      // more bytes than any valid packet before a delimiter
};

constexpr PacketStatus decodeSerialPacket(const uint8_t* raw, size_t n, Message& out) {
    if (n < kPacketHeader + kPacketCrc) return PacketStatus::kTooShort;
    const uint16_t crc = uint16_t(raw[n - 2] | (raw[n - 1] << 8));
    if (crc16(raw, n - kPacketCrc) != crc) return PacketStatus::kCrcMismatch;
    if (raw[0] != kProtocolVersion) return PacketStatus::kVersionMismatch;
    Message m{};
    const DecodeStatus s =
        decodePayload(MessageType(raw[1]), raw + kPacketHeader, n - kPacketHeader - kPacketCrc, m);
    if (s != DecodeStatus::kOk) return PacketStatus::kBadPayload;
    m.node = raw[2];
    out = m;
    return PacketStatus::kOk;
}

// Byte-at-a-time receiver: feed every received byte; returns true when a valid message
// completed (copied to `out`). Errors are counted per kind and never yield a message.
class SerialDeframer {
public:
    struct Counters {
        uint32_t packets;
        uint32_t cobsErrors;
        uint32_t tooShort;
        uint32_t crcErrors;
        uint32_t versionErrors;
        uint32_t badPayload;
        uint32_t overflows;
        uint32_t emptyFrames;  // back-to-back delimiters (harmless, used to flush)
    };

    constexpr bool push(uint8_t byte, Message& out) {
        if (byte != 0) {
            if (len_ < sizeof(buf_)) {
                buf_[len_++] = byte;
            } else {
                overflowed_ = true;
            }
            return false;
        }
        const bool ok = finishFrame(out);
        len_ = 0;
        overflowed_ = false;
        return ok;
    }

    // Bytes of an unfinished packet, e.g. after a truncated tail.
    constexpr size_t pending() const { return len_; }
    constexpr const Counters& counters() const { return counters_; }
    constexpr PacketStatus lastError() const { return lastError_; }

private:
    constexpr bool finishFrame(Message& out) {
        if (overflowed_) return fail(PacketStatus::kOverflow, counters_.overflows);
        if (len_ == 0) {
            ++counters_.emptyFrames;
            return false;
        }
        uint8_t raw[kMaxPacket] = {};
        const int n = cobsDecode(buf_, len_, raw, sizeof(raw));
        if (n < 0) return fail(PacketStatus::kCobsError, counters_.cobsErrors);
        const PacketStatus s = decodeSerialPacket(raw, size_t(n), out);
        switch (s) {
            case PacketStatus::kOk: ++counters_.packets; return true;
            case PacketStatus::kTooShort: return fail(s, counters_.tooShort);
            case PacketStatus::kCrcMismatch: return fail(s, counters_.crcErrors);
            case PacketStatus::kVersionMismatch: return fail(s, counters_.versionErrors);
            case PacketStatus::kBadPayload: return fail(s, counters_.badPayload);
            case PacketStatus::kCobsError:
            case PacketStatus::kOverflow: break;
        }
        return fail(s, counters_.cobsErrors);
    }
    constexpr bool fail(PacketStatus s, uint32_t& counter) {
        ++counter;
        lastError_ = s;
        return false;
    }

    uint8_t buf_[kMaxStuffed] = {};
    size_t len_ = 0;
    bool overflowed_ = false;
    PacketStatus lastError_ = PacketStatus::kOk;
    Counters counters_ = {};
};

}  // namespace st::proto
