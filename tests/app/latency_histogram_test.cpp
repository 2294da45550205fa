#include "app/latency_histogram.h"

#include <gtest/gtest.h>

namespace st {
namespace {

TEST(LatencyHistogram, MicrosecondResolutionBelowFourMilliseconds) {
    LatencyHistogram h;
    for (int us = 1; us <= 100; ++us) h.record(int64_t(us) * 1000 + 500);
    EXPECT_EQ(h.count(), 100u);
    EXPECT_EQ(h.quantileNs(0.5), 51'000);   // 50th sample is 50.5 us, bucket [50, 51) us
    EXPECT_EQ(h.quantileNs(0.99), 100'000);
    EXPECT_EQ(h.quantileNs(1.0), 101'000);
    EXPECT_EQ(h.maxNs(), 100'500);
}

TEST(LatencyHistogram, LogBucketsAboveBoundTheValueWithinOneEighth) {
    for (int64_t us : {4096LL, 5000LL, 12345LL, 1'000'000LL, 60'000'000LL}) {
        const int b = LatencyHistogram::bucketOf(us * 1000);
        const int64_t upper = LatencyHistogram::upperEdgeNs(b);
        EXPECT_GT(upper, us * 1000) << us;
        EXPECT_LE(double(upper), double(us * 1000) * 1.126) << us;
    }
}

TEST(LatencyHistogram, EmptyAndReset) {
    LatencyHistogram h;
    EXPECT_EQ(h.quantileNs(0.99), 0);
    h.record(3'000'000);
    EXPECT_EQ(h.quantileNs(0.5), 3'001'000);
    h.reset();
    EXPECT_EQ(h.count(), 0u);
    EXPECT_EQ(h.quantileNs(0.5), 0);
}

}  // namespace
}  // namespace st
