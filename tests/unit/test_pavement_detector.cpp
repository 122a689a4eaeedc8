// The step detector (dsp/include/niw/pavement/detector.hpp): nothing in silence or in
// noise of any level; each burst found once, near its start, with the window around it
// copied exactly; the refractory time; non-finite input counted, not fatal; planar and
// interleaved input alike; no allocation after construction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "alloc_count.hpp"
#include "niw/pavement/detector.hpp"
#include "test_pavement_support.hpp"

using namespace niw::pavement;
using niw::pavement::testing::burst;
using niw::pavement::testing::kRate;

namespace {

DetectorConfig small()
{
    DetectorConfig c;
    c.window = 512;
    c.pre_trigger = 64;
    return c;
}

// Runs interleaved input through a detector in blocks of 64 frames; returns the onsets
// (windows popped as they complete).
std::vector<std::uint64_t> onsets(StepDetector& d, const std::vector<float>& x)
{
    std::vector<std::uint64_t> out;
    const std::size_t block = 64 * static_cast<std::size_t>(d.channels());
    for (std::size_t at = 0; at < x.size(); at += block) {
        d.process_interleaved(std::span<const float>(x).subspan(at, std::min(block, x.size() - at)));
        while (const StepWindow* w = d.front()) {
            out.push_back(w->onset);
            d.pop();
        }
    }
    d.finish();
    while (const StepWindow* w = d.front()) {
        out.push_back(w->onset);
        d.pop();
    }
    return out;
}

std::vector<float> noise(int channels, int frames, float rms, std::uint32_t seed)
{
    std::mt19937 g(seed);
    std::normal_distribution<float> n(0.0f, rms);
    std::vector<float> x(static_cast<std::size_t>(channels * frames));
    for (float& v : x) v = n(g);
    return x;
}

}  // namespace

TEST(PavementDetector, SilenceReportsNothing)
{
    StepDetector d(8, kRate);
    EXPECT_TRUE(onsets(d, std::vector<float>(8 * 8000 * 10, 0.0f)).empty());
    EXPECT_EQ(d.onsets(), 0u);
}

TEST(PavementDetector, NoiseOfAnyLevelReportsNothing)
{
    for (float rms : {1e-7f, 1e-4f, 1e-2f, 0.3f}) {
        StepDetector d(8, kRate);
        EXPECT_TRUE(onsets(d, noise(8, 8000 * 30, rms, 11)).empty()) << "rms " << rms;
    }
    // Noise whose level steps up 20 dB and down again: the floor follows, nothing fires
    // once it has (the first 2 s after the step up are the floor window's lag).
    std::vector<float> x = noise(8, 8000 * 20, 1e-4f, 5);
    for (std::size_t i = 8 * 8000 * 8; i < 8 * 8000 * 14; ++i) x[i] *= 10.0f;
    StepDetector d(8, kRate);
    const auto o = onsets(d, x);
    for (std::uint64_t t : o) EXPECT_LT(std::abs(static_cast<double>(t) - 8 * 8000.0), 2.5 * 8000.0) << t;
    EXPECT_LE(o.size(), 1u);
}

TEST(PavementDetector, EachBurstOnceNearItsStartWithItsWindow)
{
    // Bursts every 0.6 s on noise 70 dB down.
    const int ch = 4, frames = 8000 * 6;
    std::vector<float> x = noise(ch, frames, 1e-5f, 2);
    std::vector<int> starts;
    for (int k = 0; k < 8; ++k) {
        const int at = 4000 + k * 4800;
        starts.push_back(at);
        const std::vector<float> b = burst(ch, frames, at, static_cast<std::uint32_t>(k + 1), 0.2f, 0.0f);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] += b[i];
    }
    StepDetector d(ch, kRate, small());
    std::vector<std::vector<float>> windows;
    std::vector<std::uint64_t> at;
    const std::size_t block = 64 * ch;
    for (std::size_t i = 0; i < x.size(); i += block) {
        d.process_interleaved(std::span<const float>(x).subspan(i, std::min(block, x.size() - i)));
        while (const StepWindow* w = d.front()) {
            at.push_back(w->onset);
            windows.emplace_back(w->samples.begin(), w->samples.end());
            EXPECT_EQ(w->sequence, at.size() - 1);
            d.pop();
        }
    }
    ASSERT_EQ(at.size(), starts.size());
    for (std::size_t k = 0; k < at.size(); ++k) {
        EXPECT_GE(at[k], static_cast<std::uint64_t>(starts[k]));
        EXPECT_LE(at[k], static_cast<std::uint64_t>(starts[k] + 8)) << "burst " << k;
        // The window is the input from onset - pre_trigger, channel by channel.
        for (int c = 0; c < ch; ++c)
            for (int j = 0; j < 512; ++j)
                ASSERT_EQ(windows[k][static_cast<std::size_t>(c * 512 + j)], x[(at[k] - 64 + static_cast<std::uint64_t>(j)) * ch + static_cast<std::uint64_t>(c)]);
    }
}

TEST(PavementDetector, RefractoryTimeAndRiseRatio)
{
    // Two bursts 0.1 s apart: one onset (refractory 0.25 s); 0.3 s apart: two.
    for (int gap : {800, 2400}) {
        std::vector<float> x = noise(2, 16000, 1e-5f, 3);
        for (int at : {4000, 4000 + gap}) {
            const std::vector<float> b = burst(2, 16000, at, static_cast<std::uint32_t>(at), 0.2f, 0.0f);
            for (std::size_t i = 0; i < x.size(); ++i) x[i] += b[i];
        }
        StepDetector d(2, kRate, small());
        EXPECT_EQ(onsets(d, x).size(), gap < 2000 ? 1u : 2u) << "gap " << gap;
    }
}

TEST(PavementDetector, ALaterOnsetCutsTheWindow)
{
    DetectorConfig c = small();
    c.window = 4096;
    c.pre_trigger = 256;
    std::vector<float> x = noise(2, 16000, 1e-5f, 4);
    for (int at : {2000, 4400}) {  // 0.3 s apart, inside one 4096-sample window
        const std::vector<float> b = burst(2, 16000, at, static_cast<std::uint32_t>(at), 0.2f, 0.0f);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] += b[i];
    }
    StepDetector d(2, kRate, c);
    d.process_interleaved(x);
    const StepWindow* w = d.front();
    ASSERT_NE(w, nullptr);
    // Cut at the second onset less a quarter of the pre-trigger; zeros after.
    EXPECT_NEAR(w->valid, 256 + (4400 - 2000) - 64, 8);
    for (int j = w->valid; j < 4096; ++j) EXPECT_EQ(w->samples[static_cast<std::size_t>(j)], 0.0f);
    d.pop();
    ASSERT_NE(d.front(), nullptr);
    EXPECT_EQ(d.front()->valid, 4096);
}

TEST(PavementDetector, NonFiniteSamplesAreCountedAsZero)
{
    std::vector<float> x = noise(2, 8000, 1e-4f, 6);
    for (std::size_t i = 1000; i < 1100; ++i) x[i] = i % 2 ? std::nanf("") : INFINITY;
    StepDetector d(2, kRate, small());
    EXPECT_TRUE(onsets(d, x).empty());
    EXPECT_EQ(d.nonfinite(), 100u);
    EXPECT_TRUE(std::isfinite(d.noise_floor()));
}

TEST(PavementDetector, PlanarAndInterleavedAgree)
{
    const int ch = 3;
    std::vector<float> x = burst(ch, 8000, 3000, 9, 0.3f, 1e-4f);
    std::vector<std::vector<float>> planar(ch, std::vector<float>(8000));
    for (int f = 0; f < 8000; ++f)
        for (int c = 0; c < ch; ++c) planar[c][f] = x[static_cast<std::size_t>(f * ch + c)];
    StepDetector a(ch, kRate, small()), b(ch, kRate, small());
    a.process_interleaved(x);
    for (int f = 0; f < 8000; f += 64) {
        const float* p[ch] = {planar[0].data() + f, planar[1].data() + f, planar[2].data() + f};
        b.process(p, 64);
    }
    ASSERT_NE(a.front(), nullptr);
    ASSERT_NE(b.front(), nullptr);
    EXPECT_EQ(a.front()->onset, b.front()->onset);
    EXPECT_TRUE(std::equal(a.front()->samples.begin(), a.front()->samples.end(), b.front()->samples.begin()));
}

TEST(PavementDetector, BusySlotsDropAndCount)
{
    DetectorConfig c = small();
    c.slots = 1;
    std::vector<float> x = noise(2, 16000, 1e-5f, 8);
    for (int at : {2000, 5000, 8000}) {
        const std::vector<float> b = burst(2, 16000, at, static_cast<std::uint32_t>(at), 0.2f, 0.0f);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] += b[i];
    }
    StepDetector d(2, kRate, c);
    d.process_interleaved(x);  // nobody pops: the first window holds the only slot
    EXPECT_EQ(d.onsets(), 3u);
    EXPECT_EQ(d.dropped(), 2u);
}

TEST(PavementDetector, ProcessAllocatesNothing)
{
    StepDetector d(8, kRate);
    std::vector<float> x = burst(8, 8000 * 2, 4000, 12, 0.3f, 1e-4f);
    niw::test::AllocationCounter count;
    for (std::size_t i = 0; i < x.size(); i += 512) {
        d.process_interleaved(std::span<const float>(x).subspan(i, std::min<std::size_t>(512, x.size() - i)));
        if (d.front()) d.pop();
    }
    d.finish();
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_EQ(d.onsets(), 1u);
}

TEST(PavementDetector, BadConfigurationsAreRefused)
{
    DetectorConfig c;
    c.pre_trigger = c.window;
    EXPECT_NE(validate(c, kRate), nullptr);
    EXPECT_THROW(StepDetector(2, kRate, c), std::invalid_argument);
    EXPECT_NE(validate(DetectorConfig{}, 0.0), nullptr);
    EXPECT_EQ(validate(DetectorConfig{}, kRate), nullptr);
}
