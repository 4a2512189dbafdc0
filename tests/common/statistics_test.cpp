#include "common/statistics.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace plateau;

TEST(Statistics, PercentileIsTheNearestRank) {
    // Hyndman & Fan (1996), definition 1: the ⌈q·n⌉-th smallest value.
    std::vector<double> v;
    for (int i = 1; i <= 100; ++i) v.push_back(i);
    const std::span<const double> s(v);
    EXPECT_EQ(percentile_of_sorted(s, 0.95), 95.0);
    EXPECT_EQ(percentile_of_sorted(s, 0.951), 96.0);
    EXPECT_EQ(percentile_of_sorted(s, 0.99), 99.0);
    EXPECT_EQ(percentile_of_sorted(s, 1.0), 100.0);
    EXPECT_EQ(percentile_of_sorted(s, 0.0), 1.0);
    // The median of an even count is the lower middle value; of one value, that value.
    const std::vector<double> four = {1, 2, 3, 4}, one = {7};
    EXPECT_EQ(percentile_of_sorted(std::span<const double>(four), 0.5), 2.0);
    EXPECT_EQ(percentile_of_sorted(std::span<const double>(one), 0.95), 7.0);
    EXPECT_EQ(percentile_of_sorted(std::span<const double>(), 0.5), 0.0);
}

TEST(Statistics, SelectingAPercentileEqualsSortingFirst) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<float> u(0, 10);
    for (size_t n : {1u, 2u, 3u, 10u, 1001u, 20000u}) {
        std::vector<float> v(n);
        for (auto& x : v) x = u(rng);
        std::vector<float> sorted = v;
        std::sort(sorted.begin(), sorted.end());
        for (double q : {0.0, 0.5, 0.95, 0.99, 0.995, 1.0}) {
            std::vector<float> w = v;
            EXPECT_EQ(select_percentile(std::span<float>(w), q), percentile_of_sorted(std::span<const float>(sorted), q))
                << n << " " << q;
        }
    }
}

TEST(Statistics, DeltaEStatsSummariseAndLocateTheMaximum) {
    const std::vector<double> v = {0.5, 3.0, 1.0, 3.0, 2.0}, at = {10, 20, 30, 40, 50};
    const DeltaEStats s = delta_e_stats(v, at);
    EXPECT_EQ(s.count, 5u);
    EXPECT_DOUBLE_EQ(s.mean, 1.9);
    EXPECT_EQ(s.p50, 2.0);
    EXPECT_EQ(s.p95, 3.0);
    EXPECT_EQ(s.max, 3.0);
    EXPECT_EQ(s.max_at, 20.0);  // the first maximum
    const std::vector<float> f = {0.5f, 3.0f, 1.0f, 3.0f, 2.0f};
    const DeltaEStats sf = delta_e_stats(f);
    EXPECT_EQ(sf.p50, s.p50);
    EXPECT_EQ(sf.max, s.max);
    EXPECT_EQ(delta_e_stats(std::vector<double>{}).count, 0u);
}
