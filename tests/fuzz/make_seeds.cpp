// Writes the seed corpus (tests/fuzz/corpus): valid CAN records and serial streams of
// every message type, and COBS blocks. Run once when the protocol changes:
//   c++ -std=c++20 -Isrc tests/fuzz/make_seeds.cpp -o /tmp/make_seeds && /tmp/make_seeds tests/fuzz/corpus
#include <cstdio>
#include <string>
#include <vector>

#include "link/protocol/serial_framing.h"
#include "link/protocol/stereotrack_protocol_spec.h"

using namespace st::proto;

static void write(const std::string& path, const std::vector<uint8_t>& bytes) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return;
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
}

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    const std::string dir = argv[1];
    std::vector<uint8_t> can = {0}, serial = {1};
    for (const auto& spec : spec::kMessages) {
        // A payload with every signal at a mid-range value that decodes.
        Message m{};
        uint8_t payload[kMaxPayload] = {};
        for (size_t i = 0; i < spec.signalCount; ++i) {
            const auto& s = spec.signals[i];
            const auto raw = uint64_t((s.maximum - s.offset) / s.factor / 2 + (s.minimum > 0 ? s.minimum / s.factor : 0));
            for (unsigned b = 0; b < s.bitLength; ++b)
                if ((raw >> b) & 1u) payload[(s.startBit + b) / 8] |= uint8_t(1u << ((s.startBit + b) % 8));
        }
        if (decodePayload(spec.type, payload, spec.length, m) != DecodeStatus::kOk) {
            std::fprintf(stderr, "seed for %s does not decode\n", spec.name);
            return 1;
        }
        const uint32_t id = canId(CanAddress{kDefaultBaseId, 0}, spec.type);
        can.push_back(uint8_t(id));
        can.push_back(uint8_t(id >> 8));
        can.push_back(spec.length);
        can.insert(can.end(), payload, payload + spec.length);
        uint8_t wire[kMaxWireFrame];
        const size_t n = encodeSerialPacket(m, wire);
        serial.insert(serial.end(), wire, wire + n);
    }
    write(dir + "/can_all_types", can);
    write(dir + "/serial_all_types", serial);
    write(dir + "/cobs_mixed", {2, 0x11, 0x22, 0x00, 0x33, 0x00, 0x00, 0xFF});
    std::vector<uint8_t> longRun = {2};
    for (int i = 1; i < 300; ++i) longRun.push_back(uint8_t(i % 255 + 1));
    write(dir + "/cobs_long_run", longRun);
    return 0;
}
