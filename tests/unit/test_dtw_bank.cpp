// The template bank (dsp/include/niw/dtw/bank.hpp): the same matches as one SpringMatcher
// per template, identical results from the scalar, SSE2 and AVX2 kernels (templates of
// mixed lengths, limits, several channels, normalisations), body-weight and z-score
// normalisation, refused input leaving the bank as it was, and no allocation per sample.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "alloc_count.hpp"
#include "niw/dtw/bank.hpp"
#include "test_dtw_support.hpp"

using namespace niw::dtw;
using namespace niw::dtw::testing;

namespace {

std::vector<Kernel> kernels()
{
    std::vector<Kernel> k = {Kernel::scalar, Kernel::sse2};
    if (avx2_available()) k.push_back(Kernel::avx2);
    return k;
}

// A stream with planted, warped, noisy copies of the templates.
std::vector<float> planted_stream(std::mt19937& rng, const std::vector<Template>& ts, std::size_t n,
                                  std::size_t k)
{
    std::normal_distribution<float> g(0, 1);
    std::vector<float> x(n * k);
    float level = 0;
    for (auto& v : x) v = (level += 0.1f * g(rng));
    for (int c = 0; c < 40; ++c) {
        const Template& t = ts[rng() % ts.size()];
        std::size_t p = rng() % (n - 3 * t.length());
        for (std::size_t i = 0; i < t.length(); ++i) {
            const int reps = 1 + int(rng() % 3) / 2;
            for (int r = 0; r < reps; ++r, ++p)
                for (std::size_t ch = 0; ch < k; ++ch) x[p * k + ch] = t.at(i, ch) + 0.2f * g(rng);
        }
    }
    return x;
}

std::vector<Template> random_templates(std::mt19937& rng, std::size_t count, std::size_t k, bool limits)
{
    std::normal_distribution<float> g(0, 1);
    std::vector<Template> ts;
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t m = 5 + rng() % 40;
        std::vector<float> v(m * k);
        for (auto& f : v) f = 2 * g(rng);
        Template t = make_template(v, 0.5 * double(m * k), k, "t" + std::to_string(j));
        if (limits && j % 2) {
            t.options.max_stretch = 1.5 + double(j % 3);
            t.options.min_length = m / 2;
            if (j % 4 == 1) t.options.max_length = m + 5;
        }
        ts.push_back(t);
    }
    return ts;
}

}  // namespace

TEST(DtwBank, SameMatchesAsOneMatcherPerTemplate)
{
    std::mt19937 rng(5);
    for (std::size_t k : {std::size_t{1}, std::size_t{3}})
        for (bool limits : {false, true}) {
            const auto ts = random_templates(rng, 37, k, limits);
            const auto x = planted_stream(rng, ts, 3000, k);
            StreamSettings s{.channels = k};
            for (Kernel kern : kernels()) {
                TemplateBank bank(s, kern);
                bank.set_templates(ts);
                const auto got = run(bank, x);
                std::vector<Match> want;
                for (std::size_t j = 0; j < ts.size(); ++j) {
                    SpringMatcher sm(ts[j], s);
                    for (auto& r : run(sm, x, k)) {
                        r.match.template_index = j;
                        want.push_back(r.match);
                    }
                }
                // the bank reports in time order, templates in index order within a sample;
                // compare as sets ordered by (template, end)
                auto key = [](const Match& a, const Match& b) {
                    return std::tie(a.template_index, a.end) < std::tie(b.template_index, b.end);
                };
                auto g2 = got;
                std::sort(g2.begin(), g2.end(), key);
                std::sort(want.begin(), want.end(), key);
                ASSERT_EQ(g2.size(), want.size()) << to_string(kern) << " k=" << k << " limits=" << limits;
                for (std::size_t i = 0; i < want.size(); ++i)
                    ASSERT_TRUE(same(g2[i], want[i])) << to_string(kern) << " match " << i;
                EXPECT_GT(want.size(), 25u);
            }
        }
}

TEST(DtwBank, SimdKernelsGiveTheScalarResultsExactly)
{
    std::mt19937 rng(9);
    for (Normalisation norm : {Normalisation::none, Normalisation::body_weight, Normalisation::z_score}) {
        const std::size_t k = norm == Normalisation::none ? 2 : 1;
        const auto ts = random_templates(rng, 53, k, true);
        const auto x = planted_stream(rng, ts, 2500, k);
        StreamSettings s{.channels = k, .normalisation = norm, .standing_weight = 1.3};
        TemplateBank ref(s, Kernel::scalar);
        ref.set_templates(ts);
        const auto want = run(ref, x);
        for (Kernel kern : kernels()) {
            TemplateBank bank(s, kern);
            bank.set_templates(ts);
            EXPECT_EQ(bank.kernel(), kern);
            const auto got = run(bank, x);
            ASSERT_EQ(got.size(), want.size()) << to_string(kern) << " " << to_string(norm);
            for (std::size_t i = 0; i < want.size(); ++i) ASSERT_TRUE(same(got[i], want[i])) << i;
        }
        EXPECT_GT(want.size(), 20u) << to_string(norm);
    }
}

TEST(DtwBank, BodyWeightMakesAHeavierUserMatchTheSameTemplate)
{
    // a crouch-like dip in body weights: 1 -> 0.6 -> 1.3 -> 1
    std::vector<float> shape;
    for (int i = 0; i < 40; ++i) {
        const float u = float(i) / 39.0f;
        shape.push_back(1.0f - 0.4f * std::sin(u * 3.14159f) + 0.3f * std::sin(u * 6.28318f) * (u > 0.5f));
    }
    Template t = make_template(shape, 1.0);
    for (double weight : {500.0, 900.0}) {
        std::vector<float> x(50, float(weight));
        for (float v : shape) x.push_back(v * float(weight));
        x.insert(x.end(), 50, float(weight));
        TemplateBank bank(StreamSettings{.normalisation = Normalisation::body_weight, .standing_weight = weight});
        bank.add(t);
        const auto m = run(bank, x);
        ASSERT_EQ(m.size(), 1u) << weight;
        EXPECT_LT(m[0].cost, 1e-3);
        EXPECT_EQ(m[0].start, 50);
        // without normalisation the raw newtons are nowhere near the template
        TemplateBank raw;
        raw.add(make_template(shape, 1.0));
        EXPECT_TRUE(run(raw, x).empty());
    }
}

TEST(DtwBank, StandingWeightIsEstimatedFromAStillStretch)
{
    std::mt19937 rng(2);
    std::normal_distribution<float> g(0, 3);
    std::vector<float> still(200);
    for (auto& v : still) v = 700 + g(rng);
    EXPECT_NEAR(estimate_standing_weight(still), 700, 1.0);
    still[50] = 200;   // a step: not still
    EXPECT_THROW(estimate_standing_weight(still), std::invalid_argument);
    StandingWeightEstimator online(100);
    for (int i = 0; i < 99; ++i) online.push(400 + g(rng) * 10);   // moving
    EXPECT_FALSE(online.ready());
    for (int i = 0; i < 150; ++i) online.push(700 + g(rng));
    ASSERT_TRUE(online.ready());
    EXPECT_NEAR(online.weight(), 700, 1.0);
}

// The same cost at any offset and gain; the match ends where the gesture ends (its start
// lags a little: the trailing window still holds the flat floor at the gesture's onset,
// NSPRING's approximation). Without the flat guard, the floor's noise is blown up to
// unit variance and matches better than the gesture.
TEST(DtwBank, ZScoreMatchesAtAnyOffsetAndGain)
{
    std::vector<float> shape;
    for (int i = 0; i < 30; ++i) shape.push_back(std::sin(float(i) * 0.21f) + 0.5f * std::sin(float(i) * 0.6f));
    Template t = make_template(shape, 12.0);
    double first_cost = -1;
    for (float gain : {0.5f, 20.0f})
        for (float offset : {0.0f, 800.0f}) {
            std::vector<float> x;
            for (int i = 0; i < 60; ++i) x.push_back(offset + 0.001f * float(i % 3));
            for (float v : shape) x.push_back(offset + gain * v);
            for (int i = 0; i < 60; ++i) x.push_back(offset + 0.001f * float(i % 3));
            TemplateBank bank(StreamSettings{.normalisation = Normalisation::z_score, .flat_std = 0.05});
            bank.add(t);
            const auto m = run(bank, x);
            ASSERT_EQ(m.size(), 1u) << gain << " " << offset;
            EXPECT_NEAR(double(m[0].end), 89, 1);
            EXPECT_GE(m[0].start, 60);
            EXPECT_LE(m[0].start, 70);
            if (first_cost < 0) first_cost = m[0].cost;
            EXPECT_NEAR(m[0].cost, first_cost, 1e-2 * first_cost);

            TemplateBank unguarded(StreamSettings{.normalisation = Normalisation::z_score, .flat_std = 1e-4});
            unguarded.add(t);
            double best_flat = 1e30, best_gesture = 1e30;
            for (const auto& mt : run(unguarded, x))
                (mt.end < 60 || mt.start > 95 ? best_flat : best_gesture) =
                    std::min(mt.end < 60 || mt.start > 95 ? best_flat : best_gesture, mt.cost);
            EXPECT_LT(best_flat, best_gesture);
        }
}

TEST(DtwBank, FlatStretchesAreNotBlownUpByZScore)
{
    ZNormaliser guarded(1, 50, 0.05), bare(1, 50, 1e-12);
    std::mt19937 rng(4);
    std::normal_distribution<float> g(0, 1e-4f);
    float worst_guarded = 0, worst_bare = 0;
    for (int i = 0; i < 500; ++i) {
        const float x = 700 + g(rng);
        float a, b;
        guarded.push(&x, &a);
        bare.push(&x, &b);
        if (i > 50) {
            worst_guarded = std::max(worst_guarded, std::fabs(a));
            worst_bare = std::max(worst_bare, std::fabs(b));
        }
    }
    EXPECT_LT(worst_guarded, 0.1f);   // noise stays noise
    EXPECT_GT(worst_bare, 1.0f);      // unguarded, it becomes a unit-variance signal
}

TEST(DtwBank, MultichannelCostIsSummedOverChannels)
{
    // two channels; a match needs both to agree (dependent DTW)
    const std::vector<float> y = {0, 0, 5, 1, 9, 2, 5, 3, 0, 4};   // (ch0, ch1) x 5
    std::vector<float> x(20, 0.0f);
    x.insert(x.end(), y.begin(), y.end());
    x.insert(x.end(), 20, 0.0f);
    std::vector<float> wrong = x;
    for (std::size_t i = 21; i < 30; i += 2) wrong[i] += 3;   // channel 1 off by 3
    TemplateBank bank(StreamSettings{.channels = 2});
    bank.add(make_template(y, 1.0, 2));
    auto m = run(bank, x);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].cost, 0);
    EXPECT_EQ(m[0].start, 10);
    EXPECT_EQ(m[0].end, 14);
    bank.reset();
    m = run(bank, wrong);
    EXPECT_TRUE(m.empty());
}

TEST(DtwBank, RefusedInputLeavesThePreviousTemplates)
{
    TemplateBank bank;
    bank.add(make_template({11, 6, 9, 4}, 15));
    EXPECT_THROW(bank.add(make_template({}, 15)), std::invalid_argument);
    EXPECT_THROW(bank.add(make_template(std::vector<float>(kMaxTemplateLength + 1, 0.0f), 15)),
                 std::invalid_argument);
    EXPECT_THROW(bank.add(make_template({1, 2}, 0)), std::invalid_argument);
    EXPECT_THROW(bank.add(make_template({1, 2}, -1)), std::invalid_argument);
    EXPECT_THROW(bank.set_threshold(0, 0), std::invalid_argument);
    EXPECT_THROW(bank.add(make_template({1, 2, 3, 4}, 1, 2)), std::invalid_argument);   // 2 channels
    EXPECT_THROW(bank.set_settings(StreamSettings{.normalisation = Normalisation::body_weight}),
                 std::invalid_argument);   // no standing weight
    EXPECT_THROW(bank.push(std::vector<float>{1, 2}), std::invalid_argument);
    ASSERT_EQ(bank.size(), 1u);
    const std::vector<float> x = {5, 12, 6, std::nanf(""), 10, 6, 5, 13};
    const auto m = run(bank, x);
    EXPECT_EQ(bank.skipped(), 1u);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[1].cost, 4);
}

TEST(DtwBank, NoAllocationPerSample)
{
    std::mt19937 rng(8);
    const auto ts = random_templates(rng, 20, 1, true);
    const auto x = planted_stream(rng, ts, 4000, 1);
    for (Normalisation norm : {Normalisation::none, Normalisation::z_score})
        for (Kernel kern : kernels()) {
            TemplateBank bank(StreamSettings{.normalisation = norm}, kern);
            bank.set_templates(ts);
            for (std::size_t i = 0; i < 100; ++i) bank.push(x[i]);
            std::size_t matches = 0;
            niw::test::AllocationCounter count;
            for (std::size_t i = 100; i < x.size(); ++i) matches += bank.push(x[i]).size();
            bank.push(std::nanf(""));
            matches += bank.flush().size();
            EXPECT_EQ(count.allocations(), 0u) << to_string(kern);
            EXPECT_GT(matches, 10u);
        }
    SpringMatcher sm(ts[0]);
    niw::test::AllocationCounter count;
    for (float v : x) sm.push(v);
    sm.flush();
    EXPECT_EQ(count.allocations(), 0u);
}
