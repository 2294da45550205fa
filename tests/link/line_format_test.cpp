// Line mode text: every message type formats to one line, commands parse or say why not.

#include <gtest/gtest.h>

#include "link/line_format.h"
#include "link/protocol/stereotrack_protocol_units.h"

namespace st::link {
namespace {

using namespace proto;

TEST(LineFormat, EveryTypeIsOneLine) {
    for (int t = 0; t < kTypeSlots; ++t) {
        if (payloadLength(MessageType(t)) == 0) continue;
        Message m{};
        uint8_t zeros[kMaxPayload] = {};
        zeros[0] = t == 0 ? 4 : t == 1 ? kProtocolVersion : 0;  // a valid Command / Heartbeat
        ASSERT_EQ(decodePayload(MessageType(t), zeros, payloadLength(MessageType(t)), m), DecodeStatus::kOk) << t;
        const std::string line = formatLine(m);
        EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
        EXPECT_EQ(line.back(), '\n');
        EXPECT_EQ(line.find("UNKNOWN"), std::string::npos) << t;
    }
    Message m{};
    m.type = MessageType::kTargetPosition;
    m.targetPosition = TargetPosition{1, 2, Vec3{kNotAvailable, 8000, -8000}};
    EXPECT_EQ(formatLine(m), "TPOS node=0 id=1 seq=2 x=nan y=1.000000 z=-1.000000\n");
}

TEST(LineFormat, CommandsParse) {
    std::string err;
    auto c = parseCommandLine("goto 0.1 -0.2 0.3", err);
    ASSERT_TRUE(c) << err;
    EXPECT_EQ(c->code, CommandCode::kSetDesiredPosition);
    EXPECT_TRUE(c->position == positionRaw(0.1, -0.2, 0.3));
    c = parseCommandLine("  Disarm ", err);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->code, CommandCode::kDisarm);
    c = parseCommandLine("reinit all", err);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->arg, kAllTargets);
    EXPECT_FALSE(parseCommandLine("reinit 255", err));
    EXPECT_NE(err.find("0..254"), std::string::npos);
    EXPECT_FALSE(parseCommandLine("goto 5 0 0", err));
    EXPECT_NE(err.find("outside"), std::string::npos);
    EXPECT_FALSE(parseCommandLine("profile fast", err));
    EXPECT_NE(err.find("none, track, mocap or servo"), std::string::npos);
    EXPECT_FALSE(parseCommandLine("arm now", err));
    EXPECT_NE(err.find("unexpected 'now'"), std::string::npos);
}

}  // namespace
}  // namespace st::link
