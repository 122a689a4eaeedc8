// The filter-bank equaliser and its run-time filter (niw/eq/filterbank.hpp,
// niw/eq/warped_fir.hpp): unity gains are a pure delay; the Bark warp; the same output for
// block sizes 1, 64 and 1024 (gains changing mid-stream); no clicks when gains change
// (bounded sample-to-sample jump); bad gains, bands and warps refused with the previous
// filter kept; no allocation per block; non-finite input counted, output finite; the
// 36-channel bank equals 36 single channels.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "alloc_count.hpp"
#include "niw/eq/filterbank.hpp"
#include "niw/eq/spectrum.hpp"
#include "niw/eq/warp.hpp"
#include "niw/eq/warped_fir.hpp"

using namespace niw::eq;

namespace {

std::vector<float> noise(std::size_t n, unsigned seed)
{
    std::mt19937 rng(seed);
    std::normal_distribution<float> d(0.0f, 0.3f);
    std::vector<float> x(n);
    for (float& v : x) v = d(rng);
    return x;
}

std::vector<double> tilted_gains(int bands, double depth)
{
    std::vector<double> g(static_cast<std::size_t>(bands));
    for (int i = 0; i < bands; ++i) g[static_cast<std::size_t>(i)] = std::pow(10.0, depth * std::sin(0.7 * i) / 20.0);
    return g;
}

FbeConfig config(bool low_delay)
{
    FbeConfig c = default_fbe_config(48000.0);
    c.low_delay = low_delay;
    return c;
}

// Runs x through an equaliser in blocks of `block`, switching gains at sample `at`.
std::vector<float> run(bool low_delay, std::size_t block, const std::vector<float>& x, std::size_t at)
{
    FilterBankEqualiser eq(48000.0, config(low_delay));
    eq.set_gains(tilted_gains(eq.bands(), 6.0));
    std::vector<float> y(x.size());
    for (std::size_t i = 0; i < x.size(); i += block) {
        if (i == at) eq.set_gains(tilted_gains(eq.bands(), -9.0));
        eq.process(x.data() + i, y.data() + i, std::min(block, x.size() - i));
    }
    return y;
}

}  // namespace

TEST(EqWarp, BarkMatchedCoefficientFollowsSmithAndAbel)
{
    EXPECT_NEAR(bark_warp(44100.0), 0.7564, 5e-4);
    EXPECT_NEAR(bark_warp(48000.0), 0.7660, 5e-4);
}

TEST(EqWarp, UnwarpInvertsWarpAndBandMatchingHitsItsTarget)
{
    for (double w : {0.01, 0.3, 1.5, 3.0}) EXPECT_NEAR(unwarp_frequency(warp_frequency(w, 0.9), 0.9), w, 1e-12);
    const double l = warp_for(48000.0, 800.0, 0.8);
    EXPECT_NEAR(warp_frequency(to_omega(800.0, 48000.0), l), 0.8 * kPi, 1e-9);
    EXPECT_NEAR(l, 0.9665, 1e-3);
}

TEST(EqFilterBank, UnityGainsArePureDelay)
{
    FbeConfig c = config(false);
    const std::vector<double> ones(static_cast<std::size_t>(c.bands), 1.0);
    const auto h = fbe_taps(c, ones);
    ASSERT_EQ(h.size(), fbe_tap_count(c));
    const std::size_t centre = h.size() / 2;
    for (std::size_t n = 0; n < h.size(); ++n) EXPECT_NEAR(h[n], n == centre ? 1.0 : 0.0, 1e-12) << n;
    c.low_delay = true;
    const auto m = fbe_taps(c, ones);
    EXPECT_NEAR(m[0], 1.0, 1e-6);
    for (std::size_t n = 1; n < m.size(); ++n) EXPECT_NEAR(m[n], 0.0, 1e-6);
}

TEST(EqFilterBank, ResponseFollowsGainsAtBandCentres)
{
    // Smooth gains: the bank's magnitude at each band centre is the gain (within 0.5 dB)
    // for the linear-phase and the low-delay bank alike.
    for (bool ld : {false, true}) {
        FbeConfig c = config(ld);
        std::vector<double> g(static_cast<std::size_t>(c.bands));
        for (int i = 0; i < c.bands; ++i) g[static_cast<std::size_t>(i)] = std::pow(10.0, 6.0 * std::cos(0.2 * i) / 20.0);
        FilterBankEqualiser eq(48000.0, c);
        eq.set_gains(g);
        const auto centres = band_centres_hz(c, 48000.0);
        for (int i = 1; i < c.bands - 1; ++i) {
            const double db = 20 * std::log10(std::abs(eq.response(to_omega(centres[static_cast<std::size_t>(i)], 48000.0))));
            EXPECT_NEAR(db, 20 * std::log10(g[static_cast<std::size_t>(i)]), 0.5) << "band " << i << " low delay " << ld;
        }
    }
}

TEST(EqFilterBank, SameOutputForBlockSizes1And64And1024)
{
    const std::vector<float> x = noise(16384, 3);
    for (bool ld : {false, true}) {
        const auto y1 = run(ld, 1, x, 4096);
        const auto y64 = run(ld, 64, x, 4096);
        const auto y1024 = run(ld, 1024, x, 4096);
        ASSERT_EQ(y1, y64) << "low delay " << ld;
        ASSERT_EQ(y1, y1024) << "low delay " << ld;
    }
}

TEST(EqFilterBank, NoClicksWhenGainsChange)
{
    // A 200 Hz sine; gains jump from +6 to -9 dB of ripple. With the ramp the largest
    // sample-to-sample step stays within the steady states' own (the sine's slope times
    // the larger gain); without a ramp (0 s) the taps jump and the step is larger.
    const double rate = 48000.0;
    std::vector<float> x(48000);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(0.5 * std::sin(2 * kPi * 200.0 * i / rate));
    for (bool ld : {false, true}) {
        auto jumps = [&](double ramp_s, double& steady, double& change) {
            FilterBankEqualiser eq(rate, config(ld), ramp_s);
            eq.set_gains(tilted_gains(eq.bands(), 6.0));
            std::vector<float> y(x.size());
            const std::size_t at = 24000 + 17;
            eq.process(x.data(), y.data(), at);
            eq.set_gains(tilted_gains(eq.bands(), -9.0));
            eq.process(x.data() + at, y.data() + at, x.size() - at);
            steady = change = 0.0;
            for (std::size_t i = 4000; i < y.size(); ++i) {
                const double d = std::fabs(y[i] - y[i - 1]);
                if (i >= at && i < at + 2000) change = std::max(change, d);
                else if (i < at || i > at + 6000) steady = std::max(steady, d);
            }
        };
        double steady, change, steady0, change0;
        jumps(0.02, steady, change);
        jumps(0.0, steady0, change0);
        EXPECT_LE(change, 1.05 * steady) << "low delay " << ld;
        EXPECT_GT(change0, change) << "low delay " << ld;
    }
}

TEST(EqFilterBank, BadGainsRefusedPreviousFilterStays)
{
    FilterBankEqualiser eq(48000.0, config(true));
    eq.set_gains(tilted_gains(eq.bands(), 3.0));
    const std::vector<double> taps(eq.taps().begin(), eq.taps().end());
    const std::vector<double> wrong(static_cast<std::size_t>(eq.bands() - 1), 1.0);
    try {
        eq.set_gains(wrong);
        FAIL() << "a gains list of the wrong length was taken";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "expected 32 gains (one per band), got 31");
    }
    std::vector<double> bad = tilted_gains(eq.bands(), 3.0);
    bad[3] = std::nan("");
    EXPECT_THROW(eq.set_gains(bad), std::invalid_argument);
    bad[3] = -1.0;
    EXPECT_THROW(eq.set_gains(bad), std::invalid_argument);
    EXPECT_THROW(eq.set_gains(std::vector<double>(32, 0.0)), std::invalid_argument);
    EXPECT_EQ(std::vector<double>(eq.taps().begin(), eq.taps().end()), taps);
}

TEST(EqFilterBank, WarpOfOneOrMoreRefusedPreviousStructureStays)
{
    FilterBankEqualiser eq(48000.0, config(false));
    const FbeConfig before = eq.config();
    for (double w : {1.0, -1.0, 1.5, std::nan("")}) {
        FbeConfig c = before;
        c.warp = w;
        try {
            eq.configure(c);
            FAIL() << "warp " << w << " was taken";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("warp"), std::string::npos) << e.what();
        }
        EXPECT_EQ(eq.config().warp, before.warp);
    }
    EXPECT_THROW(WarpedFir(8, 1.0, 0), std::invalid_argument);
    FbeConfig c = before;
    c.bands = 1;
    EXPECT_THROW(eq.configure(c), std::invalid_argument);
    EXPECT_EQ(eq.bands(), before.bands);
}

TEST(EqFilterBank, ProcessAllocatesNothingEvenWhileRamping)
{
    FilterBankEqualiser eq(48000.0, config(true));
    const std::vector<float> x = noise(4096, 5);
    std::vector<float> y(x.size());
    eq.set_gains(tilted_gains(eq.bands(), 4.0));
    niw::test::AllocationCounter count;
    for (std::size_t i = 0; i < x.size(); i += 64) eq.process(x.data() + i, y.data() + i, 64);
    EXPECT_EQ(count.allocations(), 0u);
}

TEST(EqFilterBank, NonFiniteInputIsCountedAndTheOutputStaysFinite)
{
    FilterBankEqualiser eq(48000.0, config(false));
    std::vector<float> x = noise(512, 6);
    x[10] = std::nanf("");
    x[20] = INFINITY;
    std::vector<float> y(x.size());
    EXPECT_EQ(eq.process(x.data(), y.data(), x.size()), 2u);
    for (float v : y) EXPECT_TRUE(std::isfinite(v));
}

TEST(EqWarpedFirBank, ThirtySixChannelsEqualThirtySixSingleFilters)
{
    const int C = 36;
    FbeConfig c = config(false);
    WarpedFirBank bank(C, fbe_tap_count(c), c.warp, 0);
    std::vector<WarpedFir> mono;
    std::vector<std::vector<float>> in, out(C, std::vector<float>(1000)), ref(C, std::vector<float>(1000));
    for (int ch = 0; ch < C; ++ch) {
        const auto taps = fbe_taps(c, tilted_gains(c.bands, 0.2 * ch));
        bank.set_taps(ch, taps);
        mono.emplace_back(taps.size(), c.warp, 0);
        mono.back().set_taps_now(taps);
        in.push_back(noise(1000, 100 + static_cast<unsigned>(ch)));
    }
    std::vector<const float*> ip;
    std::vector<float*> op;
    for (int ch = 0; ch < C; ++ch) {
        ip.push_back(in[static_cast<std::size_t>(ch)].data());
        op.push_back(out[static_cast<std::size_t>(ch)].data());
    }
    for (std::size_t i = 0; i < 1000; i += 100) {
        std::vector<const float*> ib = ip;
        std::vector<float*> ob = op;
        for (int ch = 0; ch < C; ++ch) {
            ib[static_cast<std::size_t>(ch)] += i;
            ob[static_cast<std::size_t>(ch)] += i;
        }
        bank.process(ib.data(), ob.data(), 100);
    }
    for (int ch = 0; ch < C; ++ch) {
        auto& m = mono[static_cast<std::size_t>(ch)];
        m.process(in[static_cast<std::size_t>(ch)].data(), ref[static_cast<std::size_t>(ch)].data(), 1000);
        ASSERT_EQ(out[static_cast<std::size_t>(ch)], ref[static_cast<std::size_t>(ch)]) << "channel " << ch;
    }
}

// Each channel ramps on its own (taps sent at different times, mid-ramp too), through the
// same four-stage pass as steady taps: every channel equals its single filter to the bit,
// whatever the block sizes; and the multichannel equaliser equals single equalisers.
TEST(EqWarpedFirBank, StaggeredRampsEqualSingleFiltersToTheBit)
{
    const int C = 9;
    const std::size_t N = 3000;
    for (bool low_delay : {false, true}) {
        FbeConfig c = config(low_delay);
        FilterBankEqualiserBank bank(48000.0, c, C);
        std::vector<FilterBankEqualiser> mono;
        std::vector<std::vector<float>> in, out(C, std::vector<float>(N)), ref(C, std::vector<float>(N));
        for (int ch = 0; ch < C; ++ch) {
            mono.emplace_back(48000.0, c);
            in.push_back(noise(N, 300 + static_cast<unsigned>(ch)));
        }
        // (channel, sample at which its new gains arrive, tilt)
        const std::vector<std::tuple<int, std::size_t, double>> events = {
            {0, 0, 0.3}, {3, 100, -0.2}, {3, 400, 0.5}, {8, 401, 0.1}, {5, 999, -0.4}, {0, 1200, 0.0}, {7, 1201, 0.25}};
        const std::vector<std::size_t> blocks = {1, 63, 64, 100, 7, 200, 1000, 1565};
        std::size_t at = 0, b = 0, e = 0;
        while (at < N) {
            while (e < events.size() && std::get<1>(events[e]) == at) {
                bank.set_gains(std::get<0>(events[e]), tilted_gains(c.bands, std::get<2>(events[e])));
                ++e;
            }
            const std::size_t next = e < events.size() ? std::get<1>(events[e]) : N;
            const std::size_t n = std::min(blocks[b++ % blocks.size()], next - at);
            std::vector<const float*> ip;
            std::vector<float*> op;
            for (int ch = 0; ch < C; ++ch) {
                ip.push_back(in[static_cast<std::size_t>(ch)].data() + at);
                op.push_back(out[static_cast<std::size_t>(ch)].data() + at);
            }
            bank.process(ip.data(), op.data(), n);
            at += n;
        }
        for (int ch = 0; ch < C; ++ch) {
            auto& m = mono[static_cast<std::size_t>(ch)];
            std::size_t pos = 0;
            for (const auto& [c2, when, tilt] : events) {
                if (c2 != ch) continue;
                m.process(in[static_cast<std::size_t>(ch)].data() + pos, ref[static_cast<std::size_t>(ch)].data() + pos, when - pos);
                m.set_gains(tilted_gains(c.bands, tilt));
                pos = when;
            }
            m.process(in[static_cast<std::size_t>(ch)].data() + pos, ref[static_cast<std::size_t>(ch)].data() + pos, N - pos);
            ASSERT_EQ(out[static_cast<std::size_t>(ch)], ref[static_cast<std::size_t>(ch)])
                << "channel " << ch << (low_delay ? " (low delay)" : "");
        }
    }
}
