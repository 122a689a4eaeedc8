// The data server's frame filters (dsp/include/niw/floor/filters.hpp): re-zero of an
// offset that drifts while a sensor is unloaded, and never of a loaded sensor; the median
// removes spikes and passes steps; the low-pass follows the one-pole law; the gate; NaN,
// Inf and absurd readings held and counted, never passed on; tare; configuration; and no
// allocation per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/filters.hpp"

using niw::floor::FilterConfig;
using niw::floor::FrameFilter;

namespace {

FilterConfig only_offsets()
{
    FilterConfig c;
    c.median_window = 1;
    c.lowpass_hz = 0.0;
    c.gate_n = 0.0;
    return c;
}

FilterConfig passthrough()
{
    FilterConfig c = only_offsets();
    c.remove_offsets = false;
    return c;
}

// Runs one sensor's readings through a filter of `n` sensors (the others read 0).
std::vector<float> run(FrameFilter& f, const std::vector<float>& x, int sensor = 0)
{
    std::vector<float> frame(static_cast<std::size_t>(f.sensors()));
    std::vector<float> out;
    for (float v : x) {
        std::fill(frame.begin(), frame.end(), 0.0f);
        frame[static_cast<std::size_t>(sensor)] = v;
        f.process(frame);
        out.push_back(frame[static_cast<std::size_t>(sensor)]);
    }
    return out;
}

}  // namespace

TEST(FloorFilters, DriftingOffsetOfAnUnloadedSensorIsRemoved)
{
    FrameFilter f(4, only_offsets());
    // 100 Hz; the offset starts at 1.5 N and climbs to 25 N over 10 minutes: far more than
    // the 2 N band, but slowly enough for the re-zero to follow it.
    std::vector<float> x;
    for (int n = 0; n < 60000; ++n) x.push_back(static_cast<float>(1.5 + 23.5 * n / 60000.0));
    const auto y = run(f, x);
    // The tracker's lag is drift rate x time constant: 0.039 N/s x 2 s = 0.08 N.
    // (The first 1.5 N decays from 0.5 s on with the 2 s time constant.)
    for (std::size_t n = 1000; n < y.size(); ++n) ASSERT_LT(std::fabs(y[n]), 0.1f) << "frame " << n;
    EXPECT_NEAR(f.offsets()[0], 25.0f, 0.1f);
}

TEST(FloorFilters, LoadedSensorIsNotRezeroedAway)
{
    FrameFilter f(4, only_offsets());
    // 20 s unloaded at a 1 N offset: the re-zero starts after 0.5 s and has 9.75 time
    // constants to settle on it.
    std::vector<float> x(2000, 1.0f);
    x.insert(x.end(), 6000, 301.0f);              // 60 s under 300 N
    x.insert(x.end(), 6000, 4.0f);                // 60 s under 3 N: above the 2 N band
    x.insert(x.end(), 100, 1.0f);                 // unloaded again
    const auto y = run(f, x);
    for (std::size_t n = 2000; n < 8000; ++n) ASSERT_NEAR(y[n], 300.0f, 0.05f) << "frame " << n;
    for (std::size_t n = 8000; n < 14000; ++n) ASSERT_NEAR(y[n], 3.0f, 0.05f) << "frame " << n;
    for (std::size_t n = 14000; n < y.size(); ++n) ASSERT_NEAR(y[n], 0.0f, 0.05f) << "frame " << n;
}

TEST(FloorFilters, LoadWithinTheBandBecomesTheOffset)
{
    // What the band means: a reading within rezero_below_n of the offset for longer than
    // rezero_after_s is taken as the unloaded level, and followed with rezero_tau_s.
    FilterConfig c = only_offsets();
    FrameFilter f(1, c);
    const std::vector<float> x(49, 1.5f);  // 0.49 s: not long enough yet
    const auto y1 = run(f, x);
    EXPECT_FLOAT_EQ(y1.back(), 1.5f);
    const auto y2 = run(f, std::vector<float>(2000, 1.5f));  // 20 s = 10 time constants
    EXPECT_NEAR(y2.front(), 1.5f * std::exp(-0.005f), 1e-4f);  // first step of the tracker
    EXPECT_NEAR(y2.back(), 0.0f, 1e-3f);
    EXPECT_NEAR(f.offsets()[0], 1.5f, 1e-3f);
}

TEST(FloorFilters, RezeroOffMeansOffsetsStay)
{
    FilterConfig c = only_offsets();
    c.remove_offsets = false;
    FrameFilter f(1, c);
    const auto y = run(f, std::vector<float>(1000, 1.5f));
    EXPECT_FLOAT_EQ(y.back(), 1.5f);
    EXPECT_FLOAT_EQ(f.offsets()[0], 0.0f);
}

TEST(FloorFilters, TareTakesTheNextReadings)
{
    FrameFilter f(3, only_offsets());
    std::vector<float> frame{10.0f, -7.0f, 100.0f};
    f.rezero();
    f.process(frame);
    EXPECT_EQ(frame, (std::vector<float>{0.0f, 0.0f, 0.0f}));
    EXPECT_EQ(std::vector<float>(f.offsets().begin(), f.offsets().end()), (std::vector<float>{10.0f, -7.0f, 100.0f}));
    frame = {15.0f, -7.0f, 400.0f};
    f.process(frame);
    EXPECT_EQ(frame, (std::vector<float>{5.0f, 0.0f, 300.0f}));
    // A sensor whose reading is dropped at the tare takes its first good one.
    f.rezero();
    frame = {NAN, 1.0f, 1.0f};
    f.process(frame);
    frame = {20.0f, 1.0f, 1.0f};
    f.process(frame);
    EXPECT_FLOAT_EQ(f.offsets()[0], 20.0f);
    EXPECT_FLOAT_EQ(frame[0], 0.0f);
}

TEST(FloorFilters, MedianRemovesSpikesAndPassesSteps)
{
    FilterConfig c = passthrough();
    c.median_window = 3;
    FrameFilter f(2, c);
    std::vector<float> x(20, 50.0f);
    x[5] = 900.0f;  // a one-frame spike
    x[9] = -600.0f;
    for (std::size_t n = 12; n < 20; ++n) x[n] = 200.0f;  // a step
    const auto y = run(f, x);
    for (std::size_t n = 0; n < 12; ++n) EXPECT_FLOAT_EQ(y[n], 50.0f) << "frame " << n;
    EXPECT_FLOAT_EQ(y[12], 50.0f);  // the step arrives one frame late (window 3)
    for (std::size_t n = 13; n < 20; ++n) EXPECT_FLOAT_EQ(y[n], 200.0f) << "frame " << n;

    c.median_window = 5;
    FrameFilter f5(2, c);
    std::vector<float> z(30, 10.0f);
    z[10] = z[11] = 500.0f;  // two frames: window 5 removes it
    z[20] = 1e5f;
    const auto w = run(f5, z);
    for (std::size_t n = 0; n < w.size(); ++n) EXPECT_FLOAT_EQ(w[n], 10.0f) << "frame " << n;
}

TEST(FloorFilters, MedianOfEachSensorIsItsOwn)
{
    FilterConfig c = passthrough();
    c.median_window = 3;
    FrameFilter f(3, c);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 100.0f);
    std::vector<std::vector<float>> in(50, std::vector<float>(3));
    for (auto& fr : in)
        for (auto& v : fr) v = u(rng);
    for (std::size_t n = 0; n < in.size(); ++n) {
        std::vector<float> frame = in[n];
        f.process(frame);
        for (std::size_t s = 0; s < 3; ++s) {
            // The first frame fills the window; after that, the median of the last three.
            float a = in[n >= 2 ? n - 2 : 0][s], b = in[n >= 1 ? n - 1 : 0][s], d = in[n][s];
            const float med = std::max(std::min(a, b), std::min(std::max(a, b), d));
            ASSERT_FLOAT_EQ(frame[s], med) << "frame " << n << " sensor " << s;
        }
    }
}

TEST(FloorFilters, LowpassIsTheOnePoleLaw)
{
    FilterConfig c = passthrough();
    c.rate_hz = 1000.0;
    c.lowpass_hz = 10.0;
    FrameFilter f(1, c);
    const auto y = run(f, std::vector<float>(400, 100.0f));
    const double a = 1.0 - std::exp(-2.0 * M_PI * 10.0 / 1000.0);
    for (std::size_t n = 0; n < y.size(); ++n)
        ASSERT_NEAR(y[n], 100.0 * (1.0 - std::pow(1.0 - a, static_cast<double>(n + 1))), 1e-3) << n;
    // The time constant 1 / (2 pi fc) = 15.9 ms: 63% after 16 frames.
    EXPECT_NEAR(y[15], 63.2f, 1.0f);
}

TEST(FloorFilters, RestartForgetsTheLastStreamsLoadsNotTheOffsets)
{
    FilterConfig c;
    c.rate_hz = 100.0;
    c.lowpass_hz = 5.0;
    c.median_window = 5;
    c.gate_n = 0.0;
    FrameFilter f(2, c);
    // sensor 1 unloaded with an offset of 3 N (tared), sensor 0 loaded with 400 N
    std::vector<float> frame{0.0f, 3.0f};
    f.rezero();
    f.process(frame);
    for (int n = 0; n < 1000; ++n) frame = {400.0f, 3.0f}, f.process(frame);
    ASSERT_NEAR(frame[0], 400.0f, 0.5f);
    ASSERT_NEAR(f.offsets()[1], 3.0f, 0.05f);
    // a new stream: the walker has gone; without restart() the median and the low-pass
    // would carry 400 N on for several frames
    f.restart();
    frame = {0.0f, 3.0f};
    f.process(frame);
    EXPECT_NEAR(frame[0], 0.0f, 1e-6) << "the old load is forgotten at once";
    EXPECT_NEAR(frame[1], 0.0f, 0.05f) << "the offset is kept";
    EXPECT_NEAR(f.offsets()[1], 3.0f, 0.05f);
    // and the filters run on as before: a step is low-passed again
    for (int n = 0; n < 4; ++n) frame = {0.0f, 3.0f}, f.process(frame);
    frame = {100.0f, 3.0f};
    for (int n = 0; n < 3; ++n) f.process(frame), frame[0] = 100.0f;
    f.process(frame);
    EXPECT_GT(frame[0], 0.0f);
    EXPECT_LT(frame[0], 100.0f) << "the low-pass still smooths";
}

TEST(FloorFilters, GateZeroesSmallValuesOfBothSigns)
{
    FilterConfig c = passthrough();
    c.gate_n = 0.5;
    FrameFilter f(5, c);
    std::vector<float> frame{0.49f, -0.49f, 0.5f, -3.0f, 120.0f};
    f.process(frame);
    EXPECT_EQ(frame, (std::vector<float>{0.0f, 0.0f, 0.5f, -3.0f, 120.0f}));
}

TEST(FloorFilters, NonFiniteInputHoldsAndCounts)
{
    FilterConfig c;  // every stage on
    c.lowpass_hz = 20.0;
    FrameFilter f(3, c);
    std::vector<float> frame;
    for (int n = 0; n < 50; ++n) {
        frame = {100.0f, 50.0f, 0.0f};
        f.process(frame);
    }
    const std::vector<float> before = frame;
    frame = {NAN, INFINITY, -INFINITY};
    f.process(frame);
    EXPECT_EQ(frame, before);
    EXPECT_EQ(f.nonfinite_values(), 3u);
    frame = {2e6f, -1e30f, 0.0f};  // no floor sensor carries this: dropped too
    f.process(frame);
    EXPECT_EQ(frame[0], before[0]);
    EXPECT_EQ(frame[1], before[1]);
    EXPECT_EQ(f.out_of_range_values(), 2u);
    // Many frames of garbage, interleaved: never a non-finite output.
    std::mt19937 rng(5);
    for (int n = 0; n < 2000; ++n) {
        for (auto& v : frame) {
            const unsigned k = rng() % 5;
            v = k == 0 ? NAN : k == 1 ? INFINITY : k == 2 ? -INFINITY : static_cast<float>(rng() % 1000);
        }
        f.process(frame);
        for (float v : frame) ASSERT_TRUE(std::isfinite(v));
    }
    // A sensor that has never read anything finite outputs 0.
    FrameFilter g(2, c);
    std::vector<float> first{NAN, 5.0f};
    g.process(first);
    EXPECT_EQ(first[0], 0.0f);
}

TEST(FloorFilters, ConfigurationIsValidatedAndKeptWhenBad)
{
    FilterConfig c;
    EXPECT_EQ(niw::floor::validate(c), nullptr);
    const auto bad = [](auto change) {
        FilterConfig b;
        change(b);
        return niw::floor::validate(b) != nullptr;
    };
    EXPECT_TRUE(bad([](FilterConfig& b) { b.median_window = 4; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.median_window = 33; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.median_window = 0; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.rate_hz = 0; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.lowpass_hz = 50; }));  // Nyquist at 100 Hz
    EXPECT_TRUE(bad([](FilterConfig& b) { b.gate_n = -1; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.rezero_tau_s = NAN; }));
    EXPECT_TRUE(bad([](FilterConfig& b) { b.rezero_below_n = INFINITY; }));
    EXPECT_THROW(FrameFilter(0, c), std::invalid_argument);

    FrameFilter f(2, only_offsets());
    std::vector<float> frame{1.0f, 1.0f};
    for (int n = 0; n < 3000; ++n) {
        frame = {1.0f, 1.0f};
        f.process(frame);
    }
    const float offset = f.offsets()[0];
    EXPECT_NEAR(offset, 1.0f, 1e-3f);
    FilterConfig b = only_offsets();
    b.median_window = 2;
    EXPECT_THROW(f.configure(b), std::invalid_argument);
    EXPECT_EQ(f.config().median_window, 1);
    // A good change keeps the offsets.
    b.median_window = 5;
    f.configure(b);
    EXPECT_EQ(f.offsets()[0], offset);
    EXPECT_THROW(f.process(std::span<float>(frame.data(), 1)), std::invalid_argument);
}

TEST(FloorFilters, NoAllocationPerFrameOrReconfiguration)
{
    FilterConfig c;
    c.lowpass_hz = 15.0;
    c.median_window = 5;
    FrameFilter f(144, c);
    std::vector<float> frame(144);
    std::mt19937 rng(1);
    niw::test::AllocationCounter count;
    for (int n = 0; n < 500; ++n) {
        for (auto& v : frame) v = static_cast<float>(rng() % 300);
        if (n == 100) frame[3] = NAN;
        f.process(frame);
        if (n == 250) {
            c.median_window = 3;
            f.configure(c);
            f.rezero();
        }
        if (n == 300) f.restart();
    }
    EXPECT_EQ(count.allocations(), 0u);
}
