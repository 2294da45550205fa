#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "capture/skew_stats.h"

namespace st {
namespace {

TEST(SkewStats, BucketsTileTheNumberLine) {
    // Every value falls in the bucket whose edges enclose it, and bucket edges ascend
    // without gaps: the upper edge of bucket b is one below the lower edge of b + 1.
    for (int b = 0; b + 1 < SkewStats::kBuckets; ++b) {
        const uint64_t upper = SkewStats::bucketUpperEdge(b);
        EXPECT_EQ(SkewStats::bucketOf(upper), b) << "bucket " << b;
        EXPECT_EQ(SkewStats::bucketOf(upper + 1), b + 1) << "bucket " << b;
    }
    EXPECT_EQ(SkewStats::bucketOf(0), 0);
    EXPECT_EQ(SkewStats::bucketOf(~uint64_t(0)), SkewStats::kBuckets - 1);
}

TEST(SkewStats, BucketsAreAtMostAQuarterOctaveWide) {
    for (int b = 4; b + 1 < SkewStats::kBuckets; ++b) {
        const double lower = double(SkewStats::bucketUpperEdge(b - 1) + 1);
        const double upper = double(SkewStats::bucketUpperEdge(b));
        EXPECT_LE(upper / lower, 1.25) << "bucket " << b;
    }
}

TEST(SkewStats, EmptyReportsZeros) {
    SkewStats s;
    EXPECT_EQ(s.count(), 0u);
    EXPECT_EQ(s.minNs(), 0);
    EXPECT_EQ(s.maxNs(), 0);
    EXPECT_EQ(s.absPercentileNs(0.5), 0);
    EXPECT_EQ(s.stddevNs(), 0.0);
}

TEST(SkewStats, MomentsAndPercentilesMatchADirectComputation) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 20; ++trial) {
        std::normal_distribution<double> skew(double(int(rng() % 2000) - 1000) * 1e3,
                                              1e3 + double(rng() % 500'000));
        SkewStats s;
        std::vector<int64_t> values;
        const int n = 1 + int(rng() % 3000);
        for (int i = 0; i < n; ++i) {
            values.push_back(int64_t(std::llround(skew(rng))));
            s.record(values.back());
        }
        double mean = 0;
        for (int64_t v : values) mean += double(v);
        mean /= n;
        double ss = 0;
        for (int64_t v : values) ss += (double(v) - mean) * (double(v) - mean);
        ASSERT_EQ(s.count(), uint64_t(n));
        EXPECT_EQ(s.minNs(), *std::min_element(values.begin(), values.end()));
        EXPECT_EQ(s.maxNs(), *std::max_element(values.begin(), values.end()));
        EXPECT_EQ(s.lastNs(), values.back());
        EXPECT_NEAR(s.meanNs(), mean, 1e-6 * (1 + std::abs(mean)));
        if (n > 1) {
            EXPECT_NEAR(s.stddevNs(), std::sqrt(ss / (n - 1)), 1e-6 * std::sqrt(ss));
        }

        std::vector<uint64_t> magnitudes;
        for (int64_t v : values) magnitudes.push_back(uint64_t(std::llabs(v)));
        std::sort(magnitudes.begin(), magnitudes.end());
        for (double q : {0.01, 0.5, 0.9, 0.99, 1.0}) {
            const size_t rank = size_t(std::max(1.0, std::ceil(q * n)));
            const double exact = double(magnitudes[rank - 1]);
            const double reported = double(s.absPercentileNs(q));
            EXPECT_GE(reported, exact) << "q=" << q;
            EXPECT_LE(reported, exact * 1.25 + 4) << "q=" << q;
        }
    }
}

TEST(SkewStats, ResetForgetsEverything) {
    SkewStats s;
    s.record(-5);
    s.record(12345);
    s.reset();
    EXPECT_EQ(s.count(), 0u);
    s.record(3);
    EXPECT_EQ(s.minNs(), 3);
    EXPECT_EQ(s.maxNs(), 3);
    EXPECT_EQ(s.absPercentileNs(1.0), 3);
}

}  // namespace
}  // namespace st
