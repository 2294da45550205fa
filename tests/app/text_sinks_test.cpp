#include "app/text_sinks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace st {
namespace {

PoseBatch twoTargets() {
    PoseBatch b;
    b.pairSequence = 7;
    b.leftSequence = 70;
    b.rightSequence = 71;
    b.timestampNs = 1'500'000'000;
    b.count = 2;
    TargetPose& a = b.targets[0];
    strcpy(a.name.data(), "red \"ball\"");
    a.state = PoseState::kTracked;
    a.confidence = 0.5f;
    a.hasPosition = true;
    a.position = {0.125f, -0.25f, 1.5f};
    a.seenLeft = a.seenRight = true;
    a.left = {100.5f, 200.25f};
    a.right = {80.5f, 200.25f};
    TargetPose& c = b.targets[1];
    strcpy(c.name.data(), "blue");
    c.state = PoseState::kLost;
    return b;
}

TEST(TextSinks, JsonLineHasEveryFieldAndEscapesNames) {
    char out[4096];
    const size_t n = formatJsonl(twoTargets(), out, sizeof out);
    const std::string line(out, n);
    EXPECT_EQ(line,
              "{\"pair\":7,\"t\":1.500000,\"left_seq\":70,\"right_seq\":71,\"targets\":["
              "{\"name\":\"red \\\"ball\\\"\",\"state\":\"tracked\",\"confidence\":0.500,"
              "\"position\":[0.12500,-0.25000,1.50000],\"left\":[100.50,200.25],\"right\":[80.50,200.25]},"
              "{\"name\":\"blue\",\"state\":\"lost\",\"confidence\":0.000,\"position\":null,\"left\":null,\"right\":null}]}\n");
}

TEST(TextSinks, CsvRowPerTargetWithEmptyFieldsWhenAbsent) {
    char out[4096];
    const size_t n = formatCsv(twoTargets(), out, sizeof out);
    EXPECT_EQ(std::string(out, n),
              "7,1.500000,70,71,red \"ball\",tracked,0.500,0.12500,-0.25000,1.50000,100.50,200.25,80.50,200.25\n"
              "7,1.500000,70,71,blue,lost,0.000,,,,,,,\n");
    // as many fields as the header names
    const std::string header = kCsvHeader;
    const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
    EXPECT_EQ(commas(header), commas("7,1.500000,70,71,blue,lost,0.000,,,,,,,"));
}

TEST(TextSinks, TruncatesInsteadOfOverflowing) {
    char out[64];
    memset(out, 'x', sizeof out);
    const size_t n = formatJsonl(twoTargets(), out, 40);
    EXPECT_LE(n, 40u);
    EXPECT_EQ(out[n - 1], '\n');
    EXPECT_EQ(out[50], 'x');
}

}  // namespace
}  // namespace st
