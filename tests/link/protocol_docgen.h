#pragma once
// Generates docs/stereotrack.dbc and the message tables of docs/PROTOCOL.md from the
// signal table (stereotrack_protocol_spec.h). The tests compare the checked-in files
// against it; `protocol_docgen dbc|markdown` prints them for regeneration.

#include <charconv>
#include <cstdio>
#include <string>

#include "link/protocol/stereotrack_protocol_spec.h"

namespace st::test {

// Shortest decimal that reads back as the same double ("0.000125", not 1.25e-04).
inline std::string num(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed);
    return std::string(buf, r.ptr);
}

inline std::string hex2(unsigned v) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "0x%02X", v);
    return buf;
}

inline constexpr proto::CanAddress kDocAddress{proto::kDefaultBaseId, 0};

inline std::string dbcText() {
    using namespace proto;
    std::string s =
        "VERSION \"stereotrack protocol " + std::to_string(kProtocolVersion) +
        "\"\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tBA_DEF_DEF_\n\tVAL_\n\nBS_:\n\n"
        "BU_: Box Controller\n\n";
    for (const auto& m : spec::kMessages) {
        const unsigned id = canId(kDocAddress, m.type);
        s += "BO_ " + std::to_string(id) + " " + m.name + ": " + std::to_string(m.length) + " " +
             (m.fromController ? "Controller" : "Box") + "\n";
        for (size_t i = 0; i < m.signalCount; ++i) {
            const auto& g = m.signals[i];
            s += " SG_ " + std::string(g.name) + " : " + std::to_string(g.startBit) + "|" +
                 std::to_string(g.bitLength) + "@1" + (g.isSigned ? "-" : "+") + " (" + num(g.factor) +
                 "," + num(g.offset) + ") [" + num(g.minimum) + "|" + num(g.maximum) + "] \"" + g.unit +
                 "\" " + (m.fromController ? "Box" : "Controller") + "\n";
        }
        s += "\n";
    }
    s += "CM_ \"stereotrack wire protocol version " + std::to_string(kProtocolVersion) +
         ", node 0 at base id 0x100 (id = base + node * 32 + type). Generated from "
         "src/link/protocol/stereotrack_protocol_spec.h; checked by tests/link/dbc_test.cpp.\";\n";
    for (const auto& m : spec::kMessages) {
        const std::string id = std::to_string(canId(kDocAddress, m.type));
        s += "CM_ BO_ " + id + " \"" + m.description + "\";\n";
        for (size_t i = 0; i < m.signalCount; ++i)
            s += "CM_ SG_ " + id + " " + m.signals[i].name + " \"" + m.signals[i].description + "\";\n";
    }
    s += "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\","
         "\"J1939PG\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
         "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\","
         "\"ExtendedCAN_FD\";\n";
    s += "BA_DEF_ \"BusType\" STRING ;\n";
    s += "BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n";
    s += "BA_DEF_DEF_ \"BusType\" \"CAN FD\";\n";
    for (const auto& m : spec::kMessages)
        s += "BA_ \"VFrameFormat\" BO_ " + std::to_string(canId(kDocAddress, m.type)) + " " +
             (m.fd ? "14" : "0") + ";\n";
    return s;
}

inline const char* kTablesBegin = "<!-- BEGIN GENERATED MESSAGE TABLES (tests/link/protocol_docgen.h) -->";
inline const char* kTablesEnd = "<!-- END GENERATED MESSAGE TABLES -->";

inline std::string markdownTables() {
    using namespace proto;
    std::string s = std::string(kTablesBegin) + "\n";
    for (const auto& m : spec::kMessages) {
        s += "\n### " + std::string(m.name) + " (type " + hex2(unsigned(m.type)) + ", id " +
             hex2(canId(kDocAddress, m.type)) + " on node 0, " + std::to_string(m.length) + " bytes, " +
             (m.fd ? "CAN FD" : "classic CAN") + ", " +
             (m.fromController ? "controller -> box" : "box -> controller") + ")\n\n";
        s += std::string(m.description) + ".\n\n";
        s += "| signal | bits | type | LSB | range | unit | meaning |\n";
        s += "|---|---|---|---|---|---|---|\n";
        for (size_t i = 0; i < m.signalCount; ++i) {
            const auto& g = m.signals[i];
            const unsigned first = g.startBit, last = g.startBit + g.bitLength - 1;
            std::string bits = "bits " + std::to_string(first) + ".." + std::to_string(last);
            if (g.bitLength == 8 && first % 8 == 0) bits = "byte " + std::to_string(first / 8);
            else if (g.bitLength % 8 == 0 && first % 8 == 0)
                bits = "bytes " + std::to_string(first / 8) + ".." + std::to_string(last / 8);
            s += "| " + std::string(g.name) + " | " + bits + " | " + (g.isSigned ? "int" : "uint") +
                 std::to_string(g.bitLength) + " | " + num(g.factor) + " | " + num(g.minimum) + " .. " +
                 num(g.maximum) + " | " + g.unit + " | " + g.description + " |\n";
        }
    }
    s += "\n" + std::string(kTablesEnd) + "\n";
    return s;
}

}  // namespace st::test
