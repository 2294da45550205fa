// libFuzzer target for every decoder of the wire protocol: CAN frame decoding (box and
// controller side), the serial deframer (COBS + CRC), raw COBS, and the firmware's
// receiver and control law fed by whatever decodes. Besides crashes and sanitizer
// findings it checks properties: anything accepted re-encodes to bytes that decode to the
// same message, and COBS round-trips.
//
// Input layout: byte 0 selects the mode; the rest is the mode's stream.
//   mode 0: CAN records  [id lo][id hi (3 bits)][len][len bytes]...
//   mode 1: serial bytes into the deframer and the firmware receiver
//   mode 2: raw COBS block to decode, then encode/decode round trip of the input

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/gripper_controller.h"
#include "core/protocol_receiver.h"
#include "link/protocol/serial_framing.h"
#include "link/protocol/stereotrack_protocol.h"

namespace {

using namespace st::proto;

void check(bool ok) {
    if (!ok) __builtin_trap();
}

void checkReencodes(const Message& m) {
    uint8_t payload[kMaxPayload] = {};
    const size_t n = encodePayload(m, payload);
    check(n == payloadLength(m.type));
    Message again{};
    check(decodePayload(m.type, payload, n, again) == DecodeStatus::kOk);
    uint8_t payload2[kMaxPayload] = {};
    check(encodePayload(again, payload2) == n && std::memcmp(payload, payload2, n) == 0);
    // And through the serial framing.
    Message withNode = m;
    uint8_t wire[kMaxWireFrame];
    const size_t w = encodeSerialPacket(withNode, wire);
    check(w > 0 && w <= kMaxWireFrame && wire[w - 1] == 0);
    SerialDeframer d;
    Message back{};
    bool got = false;
    for (size_t i = 0; i < w; ++i) got = d.push(wire[i], back) || got;
    check(got && back.type == m.type && back.node == m.node);
}

void fuzzCan(const uint8_t* p, size_t n) {
    st::fw::GripperController controller(st::fw::defaultControllerConfig());
    st::fw::ProtocolReceiver receiver(st::fw::defaultReceiverConfig(), controller);
    uint32_t now = 0;
    while (n >= 3) {
        CanFrame f{};
        f.id = uint32_t(p[0]) | (uint32_t(p[1] & 0x07) << 8);
        f.len = p[2];
        const size_t take = f.len < n - 3 ? f.len : n - 3;
        std::memcpy(f.data, p + 3, take > sizeof(f.data) ? sizeof(f.data) : take);
        f.fd = f.len > 8;
        p += 3 + take;
        n -= 3 + take;
        const Receiver receivers[] = {Receiver::kController, Receiver::kBox};
        for (Receiver who : receivers) {
            Message m{};
            if (decodeCanFrame(kDefaultBaseId, who, f, m) == DecodeStatus::kOk) {
                check(m.node < kMaxNodes);
                checkReencodes(m);
            }
        }
        now += 1000u * (f.data[0] & 0x3F);
        receiver.onCanFrame(now, f);
        controller.step(now, 1000u * (f.data[1] & 0x7F));
        CanFrame out{};
        if (receiver.pollOutgoing(now, out)) {
            Message cmd{};
            check(decodeCanFrame(kDefaultBaseId, Receiver::kBox, out, cmd) == DecodeStatus::kOk);
        }
    }
}

void fuzzSerial(const uint8_t* p, size_t n) {
    SerialDeframer d;
    st::fw::GripperController controller(st::fw::defaultControllerConfig());
    st::fw::ProtocolReceiver receiver(st::fw::defaultReceiverConfig(), controller);
    uint32_t now = 0;
    for (size_t i = 0; i < n; ++i) {
        Message m{};
        if (d.push(p[i], m)) checkReencodes(m);
        check(d.pending() <= kMaxStuffed);
        now += 250;
        receiver.onSerialByte(now, p[i]);
        if ((i & 3) == 0) controller.step(now, 1000);
    }
}

void fuzzCobs(const uint8_t* p, size_t n) {
    uint8_t out[512];
    const int m = cobsDecode(p, n, out, sizeof(out));
    check(m <= int(sizeof(out)));
    if (n > 254 * 2) return;
    uint8_t enc[600], dec[600];
    const size_t e = cobsEncode(p, n, enc);
    check(e <= n + n / 254 + 1);
    for (size_t i = 0; i < e; ++i) check(enc[i] != 0);
    check(cobsDecode(enc, e, dec, sizeof(dec)) == int(n));
    check(n == 0 || std::memcmp(dec, p, n) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size == 0) return 0;
    switch (data[0] % 3) {
        case 0: fuzzCan(data + 1, size - 1); break;
        case 1: fuzzSerial(data + 1, size - 1); break;
        default: fuzzCobs(data + 1, size - 1); break;
    }
    return 0;
}
