// docs/PROTOCOL.md carries the message tables generated from the header's signal table,
// verbatim, and states the version and units the header defines.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "link/protocol/stereotrack_protocol.h"
#include "protocol_docgen.h"

namespace st::test {
namespace {

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TEST(ProtocolDoc, TablesAreTheGeneratedOnes) {
    const std::string doc = readFile(std::string(STEREOTRACK_SOURCE_DIR) + "/docs/PROTOCOL.md");
    ASSERT_FALSE(doc.empty()) << "docs/PROTOCOL.md missing";
    const size_t begin = doc.find(kTablesBegin);
    const size_t end = doc.find(kTablesEnd);
    ASSERT_NE(begin, std::string::npos);
    ASSERT_NE(end, std::string::npos);
    const std::string block = doc.substr(begin, end + std::string(kTablesEnd).size() + 1 - begin);
    EXPECT_EQ(block, markdownTables())
        << "regenerate with build/release/tests/link/protocol_docgen markdown";
}

TEST(ProtocolDoc, StatesVersionAndUnits) {
    const std::string doc = readFile(std::string(STEREOTRACK_SOURCE_DIR) + "/docs/PROTOCOL.md");
    EXPECT_NE(doc.find("Protocol version: " + std::to_string(proto::kProtocolVersion)), std::string::npos);
    for (const char* unit : {"0.125 mm", "0.5 mm/s", "pi/32768 rad", "10 us", "0.5 %", "0.01 Hz",
                             "0.01 mm", "+-4.095875 m", "0x100", "CRC-16/CCITT-FALSE", "COBS"})
        EXPECT_NE(doc.find(unit), std::string::npos) << unit;
}

}  // namespace
}  // namespace st::test
