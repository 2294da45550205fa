#pragma once
// Hex strings for exact-byte tests ("03113412" <-> {0x03, 0x11, 0x34, 0x12}).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace st::test {

inline std::string hexify(const uint8_t* p, size_t n) {
    static const char* kDigits = "0123456789abcdef";
    std::string s;
    for (size_t i = 0; i < n; ++i) {
        s += kDigits[p[i] >> 4];
        s += kDigits[p[i] & 15];
    }
    return s;
}

inline std::vector<uint8_t> unhex(const std::string& s) {
    std::vector<uint8_t> out;
    auto nibble = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        throw std::invalid_argument(std::string("not a hex digit: ") + c);
    };
    std::string digits;
    for (char c : s)
        if (c != ' ') digits += c;
    if (digits.size() % 2) throw std::invalid_argument("odd number of hex digits: " + s);
    for (size_t i = 0; i < digits.size(); i += 2)
        out.push_back(uint8_t(nibble(digits[i]) * 16 + nibble(digits[i + 1])));
    return out;
}

}  // namespace st::test
