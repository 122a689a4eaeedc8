// SPRING (dsp/include/niw/dtw/spring.hpp): the textbook case, agreement with a brute-force
// subsequence DTW on random signals (costs exact, no better overlapping match), the
// warping and length limits, skipped NaN samples and refused templates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "niw/dtw/spring.hpp"
#include "test_dtw_support.hpp"

using namespace niw::dtw;
using namespace niw::dtw::testing;

TEST(DtwSpring, TextbookCaseGivesTheTwoMatches)
{
    const std::vector<float> x = {5, 12, 6, 10, 6, 5, 13};
    SpringMatcher sm(make_template({11, 6, 9, 4}, 15));
    const auto r = run(sm, x);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].match.cost, 12);
    EXPECT_EQ(r[0].match.start, 0);
    EXPECT_EQ(r[0].match.end, 0);
    EXPECT_EQ(r[1].match.cost, 4);
    EXPECT_EQ(r[1].match.start, 1);
    EXPECT_EQ(r[1].match.end, 4);
    // each is reported as soon as no path that started at or before its end can beat
    // it: the first at sample 1 (the tie at D(1,3) = 10 goes to the path from sample 1),
    // the second at sample 6, as in the paper's example (t = 7, 1-based)
    EXPECT_EQ(r[0].at, 1);
    EXPECT_EQ(r[1].at, 6);
}

TEST(DtwSpring, TextbookCaseThroughTheBankWithEveryKernel)
{
    const std::vector<float> x = {5, 12, 6, 10, 6, 5, 13};
    for (Kernel k : {Kernel::scalar, Kernel::sse2, Kernel::avx2}) {
        if (k == Kernel::avx2 && !avx2_available()) continue;
        TemplateBank bank({}, k);
        bank.add(make_template({11, 6, 9, 4}, 15));
        const auto m = run(bank, x);
        ASSERT_EQ(m.size(), 2u) << to_string(k);
        EXPECT_TRUE(same(m[0], Match{0, 0, 0, 12})) << to_string(k);
        EXPECT_TRUE(same(m[1], Match{0, 1, 4, 4})) << to_string(k);
    }
}

// Every reported match costs exactly the brute-force DTW of its subsequence; matches do
// not overlap; and no subsequence overlapping a match is cheaper among those SPRING
// weighs against it: starting after the previous match, ending after the previous match
// was reported and before this one was.
TEST(DtwSpring, AgreesWithBruteForceOnRandomSignals)
{
    std::mt19937 rng(7);
    int reported = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const std::size_t k = trial % 3 == 2 ? 2 : 1;
        const std::size_t m = 3 + rng() % 12, n = 60 + rng() % 120;
        const auto y = random_ints(rng, m * k, 0, 9);
        auto x = random_ints(rng, n * k, 0, 9);
        // plant a few warped copies so that there is something to find
        for (int c = 0; c < 3; ++c) {
            const std::size_t at = rng() % (n - 2 * m);
            std::size_t p = at;
            for (std::size_t i = 0; i < m && p < n; ++i) {
                const int reps = 1 + static_cast<int>(rng() % 2);
                for (int r = 0; r < reps && p < n; ++r, ++p)
                    for (std::size_t ch = 0; ch < k; ++ch) x[p * k + ch] = y[i * k + ch] + float(rng() % 2);
            }
        }
        const auto bf = brute_force(x, y, k);
        double best = 1e300;
        for (std::size_t s = 0; s < n; ++s)
            for (std::size_t e = s; e < n; ++e) best = std::min(best, bf[s][e]);
        const double threshold = best * 1.5 + 2 * m;
        Template t = make_template(y, threshold, k);
        SpringMatcher sm(t, StreamSettings{.channels = k});
        const auto r = run(sm, x, k);
        ASSERT_FALSE(r.empty());
        int64_t prev_end = -1, prev_at = 0;
        for (const auto& rep : r) {
            const Match& mt = rep.match;
            ASSERT_GT(mt.start, prev_end) << "overlap";
            ASSERT_LE(mt.start, mt.end);
            ASSERT_LE(mt.cost, threshold);
            EXPECT_EQ(mt.cost, bf[std::size_t(mt.start)][std::size_t(mt.end)]) << "trial " << trial;
            for (int64_t s = prev_end + 1; s <= mt.end; ++s)
                for (int64_t e = std::max({s, mt.start, prev_at}); e < rep.at && e < int64_t(n); ++e)
                    ASSERT_GE(bf[std::size_t(s)][std::size_t(e)], mt.cost)
                        << "trial " << trial << ": x[" << s << ".." << e << "] beats the match " << mt.start
                        << ".." << mt.end;
            prev_end = mt.end;
            prev_at = rep.at;
            ++reported;
        }
        // the best subsequence of all is always among the matches
        double best_reported = 1e300;
        for (const auto& rep : r) best_reported = std::min(best_reported, rep.match.cost);
        EXPECT_EQ(best_reported, best) << "trial " << trial;
    }
    EXPECT_GT(reported, 100);
}

TEST(DtwSpring, RealValuedSignalsMatchBruteForceToRounding)
{
    std::mt19937 rng(11);
    std::normal_distribution<float> g(0, 1);
    for (int trial = 0; trial < 20; ++trial) {
        const std::size_t m = 5 + rng() % 10, n = 150;
        std::vector<float> y(m), x(n);
        for (auto& v : y) v = g(rng);
        for (auto& v : x) v = g(rng);
        const auto bf = brute_force(x, y);
        SpringMatcher sm(make_template(y, 1.0 * double(m)));
        for (const auto& rep : run(sm, x))
            EXPECT_NEAR(rep.match.cost, bf[std::size_t(rep.match.start)][std::size_t(rep.match.end)],
                        1e-5 * (1 + rep.match.cost));
    }
}

TEST(DtwSpring, WarpingLimitRefusesAnOverStretchedCopy)
{
    std::vector<float> y;
    for (int i = 0; i < 20; ++i) y.push_back(std::sin(float(i) * 0.33f) * 10);
    // the stream: flat, the template stretched three times, flat
    std::vector<float> x(30, 0.0f);
    for (float v : y)
        for (int r = 0; r < 3; ++r) x.push_back(v);
    x.insert(x.end(), 30, 0.0f);

    Template t = make_template(y, 5.0);
    SpringMatcher free_warp(t);
    auto r = run(free_warp, x);
    ASSERT_EQ(r.size(), 1u);
    // the copy's first and last values equal the flat ends, so its ends may slide a little
    EXPECT_NEAR(double(r[0].match.start), 30, 3);
    EXPECT_NEAR(double(r[0].match.end), 89, 3);
    EXPECT_LT(r[0].match.cost, 1e-3);

    t.options.max_stretch = 2;
    SpringMatcher limited(t);
    for (const auto& rep : run(limited, x)) {
        EXPECT_LE(rep.match.length(), 40);
        EXPECT_GE(rep.match.length(), 10);
    }
    t.options.max_stretch = 3;
    SpringMatcher enough(t);
    r = run(enough, x);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_LT(r[0].match.cost, 1e-3);
}

TEST(DtwSpring, EveryMatchKeepsTheStretchAndLengthLimits)
{
    std::mt19937 rng(3);
    for (int trial = 0; trial < 30; ++trial) {
        const std::size_t m = 4 + rng() % 10;
        const auto y = random_ints(rng, m, 0, 9);
        const auto x = random_ints(rng, 400, 0, 9);
        Template t = make_template(y, 3.0 * double(m));
        t.options.max_stretch = 1.5 + (trial % 3);
        t.options.min_length = m / 2 + 1;
        t.options.max_length = 2 * m;
        SpringMatcher sm(t);
        const auto bf = brute_force(x, y);
        for (const auto& rep : run(sm, x)) {
            const auto L = double(rep.match.length());
            EXPECT_LE(L, t.options.max_stretch * double(m) + 1e-9);
            EXPECT_GE(L * t.options.max_stretch, double(m) - 1e-9);
            EXPECT_LE(L, double(t.options.max_length));
            EXPECT_GE(L, double(t.options.min_length));
            // a kept path is a real path: never cheaper than the unconstrained optimum
            EXPECT_GE(rep.match.cost, bf[std::size_t(rep.match.start)][std::size_t(rep.match.end)]);
        }
    }
}

TEST(DtwSpring, NanSamplesAreSkippedAndCounted)
{
    const float nan = std::nanf("");
    const std::vector<float> x = {5, 12, nan, 6, 10, 6, 5, 13};
    SpringMatcher sm(make_template({11, 6, 9, 4}, 15));
    const auto r = run(sm, x);
    EXPECT_EQ(sm.skipped(), 1u);
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[1].match.cost, 4);
    EXPECT_EQ(r[1].match.start, 1);   // indices count the skipped sample
    EXPECT_EQ(r[1].match.end, 5);
}

TEST(DtwSpring, BadTemplatesAreRefusedWithAReason)
{
    auto reason = [](const Template& t) {
        try {
            SpringMatcher sm(t);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(reason(make_template({}, 1)).find("empty"), std::string::npos);
    EXPECT_NE(reason(make_template(std::vector<float>(kMaxTemplateLength + 1, 1.0f), 1)).find("limit"),
              std::string::npos);
    EXPECT_NE(reason(make_template({1, 2}, 0)).find("threshold"), std::string::npos);
    EXPECT_NE(reason(make_template({1, 2}, -3)).find("threshold"), std::string::npos);
    EXPECT_NE(reason(make_template({1, std::nanf("")}, 1)).find("finite"), std::string::npos);
    Template t = make_template({1, 2}, 1);
    t.options.max_stretch = 0.5;
    EXPECT_NE(reason(t).find("max_stretch"), std::string::npos);
    for (const auto& r : {reason(make_template({}, 1)), reason(make_template({1, 2}, 0))})
        EXPECT_EQ(r.find('\n'), std::string::npos);
}
