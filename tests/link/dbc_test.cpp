// docs/stereotrack.dbc against the header: a small DBC reader (only what the file uses:
// BO_, SG_ with Intel byte order, BA_ "VFrameFormat") checks every message and signal, then
// decodes a recorded pose sequence, encoded by the header into real CAN frames, through
// the DBC description alone and compares with the SI inputs within quantization.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "dbc_reader.h"
#include "link/protocol/stereotrack_protocol_spec.h"
#include "pose_sequence.h"
#include "protocol_docgen.h"

namespace st::test {
namespace {

const std::string kDbcPath = std::string(STEREOTRACK_SOURCE_DIR) + "/docs/stereotrack.dbc";

TEST(DbcReader, ParsesItsOwnInput) {
    const Dbc dbc = parseDbc(
        "BO_ 291 Foo: 8 Box\n SG_ Bar : 4|12@1- (0.5,-1) [-10|10] \"m\" Controller\n"
        "BA_ \"VFrameFormat\" BO_ 291 14;\n",
        "inline");
    ASSERT_EQ(dbc.messages.size(), 1u);
    const auto& m = dbc.messages.at(291);
    EXPECT_EQ(m.name, "Foo");
    EXPECT_TRUE(m.fd);
    const auto& s = m.signals.at(0);
    EXPECT_EQ(s.startBit, 4u);
    EXPECT_EQ(s.bitLength, 12u);
    EXPECT_TRUE(s.isSigned);
    const uint8_t data[8] = {0xF0, 0xFF};  // raw -1 in bits 4..15
    EXPECT_DOUBLE_EQ(s.physical(data), -1.5);
    EXPECT_THROW(parseDbc("BO_ 1 X: 8 Box\n SG_ Y : 0|8@0+ (1,0) [0|1] \"\" Box\n", "motorola"),
                 std::runtime_error);
}

TEST(Dbc, DescribesEveryMessageExactlyAsTheHeader) {
    const Dbc dbc = loadDbc(kDbcPath);
    EXPECT_EQ(dbc.messages.size(), std::size(proto::spec::kMessages));
    for (const auto& m : proto::spec::kMessages) {
        const uint32_t id = proto::canId(kDocAddress, m.type);
        SCOPED_TRACE(m.name);
        ASSERT_TRUE(dbc.messages.count(id)) << "no BO_ " << id;
        const DbcMessage& d = dbc.messages.at(id);
        EXPECT_EQ(d.name, m.name);
        EXPECT_EQ(d.length, m.length);
        EXPECT_EQ(d.fd, m.fd);
        EXPECT_EQ(d.sender, m.fromController ? "Controller" : "Box");
        ASSERT_EQ(d.signals.size(), m.signalCount);
        for (size_t i = 0; i < m.signalCount; ++i) {
            const auto& want = m.signals[i];
            const DbcSignal* got = d.find(want.name);
            ASSERT_NE(got, nullptr) << want.name;
            EXPECT_EQ(got->startBit, want.startBit) << want.name;
            EXPECT_EQ(got->bitLength, want.bitLength) << want.name;
            EXPECT_EQ(got->isSigned, want.isSigned) << want.name;
            EXPECT_DOUBLE_EQ(got->factor, want.factor) << want.name;
            EXPECT_DOUBLE_EQ(got->offset, want.offset) << want.name;
            EXPECT_DOUBLE_EQ(got->minimum, want.minimum) << want.name;
            EXPECT_DOUBLE_EQ(got->maximum, want.maximum) << want.name;
            EXPECT_EQ(got->unit, want.unit) << want.name;
        }
    }
}

// Angles compare modulo a full turn.
double difference(const std::string& name, double got, double want) {
    double d = got - want;
    if (name == "Roll" || name == "Pitch" || name == "Yaw") d = std::remainder(d, 360.0);
    return std::fabs(d);
}

TEST(Dbc, DecodesRealEncodedFramesToTheRecordedValues) {
    const Dbc dbc = loadDbc(kDbcPath);
    const auto recording = recordedSequence(240, 3);
    size_t frames = 0, signals = 0, saturated = 0;
    for (const auto& e : recording) {
        proto::CanFrame f{};
        f.id = proto::canId(kDocAddress, e.message.type);
        f.len = uint8_t(proto::encodePayload(e.message, f.data));
        const auto it = dbc.messages.find(f.id);
        ASSERT_NE(it, dbc.messages.end()) << "frame id " << f.id << " not in the DBC";
        const DbcMessage& d = it->second;
        ASSERT_EQ(f.len, d.length) << d.name;
        ASSERT_EQ(d.signals.size(), e.physical.size()) << d.name;
        for (const auto& s : d.signals) {
            ASSERT_TRUE(e.physical.count(s.name)) << d.name << "." << s.name;
            const double want = e.physical.at(s.name);
            const double got = s.physical(f.data);
            ASSERT_LE(difference(s.name, got, want), s.factor / 2 * (1 + 1e-9))
                << d.name << "." << s.name << " decoded " << got << " recorded " << want;
            if (std::fabs(got) == s.maximum && s.isSigned) ++saturated;
            ++signals;
        }
        ++frames;
    }
    EXPECT_GT(frames, 240u * 15);
    EXPECT_GT(saturated, 0u) << "the recording is meant to exercise saturation";
    RecordProperty("frames", int(frames));
    RecordProperty("signals", int(signals));
}

TEST(Dbc, CheckedInFileIsTheGeneratedOne) {
    std::ifstream in(kDbcPath);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_EQ(ss.str(), dbcText()) << "regenerate: build/release/tests/link/protocol_docgen dbc > "
                                      "docs/stereotrack.dbc (after checking the layout change)";
}

}  // namespace
}  // namespace st::test
