#pragma once
// A deliberately small DBC reader for the tests: messages (BO_), signals (SG_, Intel byte
// order only, no multiplexing) and the VFrameFormat attribute that marks CAN FD frames.
// Debian ships no C++ DBC library; this reads only what docs/stereotrack.dbc uses and
// throws on anything in those lines it does not understand. Compiled once (dbc_reader.cpp):
// std::regex costs ~8 s of compile time in every file that instantiates it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace st::test {

struct DbcSignal {
    std::string name;
    unsigned startBit = 0, bitLength = 0;
    bool isSigned = false;
    double factor = 1, offset = 0, minimum = 0, maximum = 0;
    std::string unit;

    int64_t raw(const uint8_t* data) const {
        uint64_t v = 0;
        for (unsigned i = 0; i < bitLength; ++i) {
            const unsigned bit = startBit + i;
            v |= uint64_t((data[bit / 8] >> (bit % 8)) & 1u) << i;
        }
        if (isSigned && bitLength < 64 && ((v >> (bitLength - 1)) & 1u)) v |= ~uint64_t(0) << bitLength;
        return int64_t(v);
    }
    double physical(const uint8_t* data) const { return double(raw(data)) * factor + offset; }
};

struct DbcMessage {
    uint32_t id = 0;
    std::string name, sender;
    unsigned length = 0;
    bool fd = false;
    std::vector<DbcSignal> signals;

    const DbcSignal* find(const std::string& n) const {
        for (const auto& s : signals)
            if (s.name == n) return &s;
        return nullptr;
    }
};

struct Dbc {
    std::map<uint32_t, DbcMessage> messages;
};

// Throws std::runtime_error naming origin:line and what is wrong.
Dbc parseDbc(const std::string& text, const std::string& origin);
Dbc loadDbc(const std::string& path);

}  // namespace st::test
