// The band-limited resampler (dsp/include/niw/util/resample.hpp): a sine keeps its
// amplitude and phase through up- and down-sampling at ratios whole and not; what lies
// above the lower Nyquist frequency is rejected, not folded back; lengths follow the
// ratio; channels stay apart; bad input is refused with a line.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "niw/util/resample.hpp"

namespace {

using niw::util::resample;

std::vector<float> sine(double hz, double rate, std::size_t frames, double phase = 0.0, int channels = 1, int channel = 0)
{
    std::vector<float> x(frames * static_cast<std::size_t>(channels), 0.0f);
    for (std::size_t n = 0; n < frames; ++n)
        x[n * static_cast<std::size_t>(channels) + static_cast<std::size_t>(channel)] =
            static_cast<float>(std::sin(2.0 * std::numbers::pi * hz * static_cast<double>(n) / rate + phase));
    return x;
}

// Amplitude and phase of `hz` in channel `channel` of y (rate `rate`) over the middle
// half, away from the edges: the least-squares fit of a sine and a cosine, and the rms of
// what is left (anything that is not that tone).
struct Fit {
    double amplitude, phase, residual_rms;
};
Fit fit(const std::vector<float>& y, int channels, int channel, double hz, double rate)
{
    const std::size_t frames = y.size() / static_cast<std::size_t>(channels), a = frames / 4, b = 3 * frames / 4;
    const auto at = [&](std::size_t n) { return static_cast<double>(y[n * static_cast<std::size_t>(channels) + static_cast<std::size_t>(channel)]); };
    double ss = 0.0, sc = 0.0, cc = 0.0, ys = 0.0, yc = 0.0;
    for (std::size_t n = a; n < b; ++n) {
        const double t = 2.0 * std::numbers::pi * hz * static_cast<double>(n) / rate, s = std::sin(t), c = std::cos(t);
        ss += s * s, sc += s * c, cc += c * c, ys += at(n) * s, yc += at(n) * c;
    }
    const double det = ss * cc - sc * sc;
    const double s = (ys * cc - yc * sc) / det, co = (yc * ss - ys * sc) / det;
    double r = 0.0;
    for (std::size_t n = a; n < b; ++n) {
        const double t = 2.0 * std::numbers::pi * hz * static_cast<double>(n) / rate;
        const double e = at(n) - (s * std::sin(t) + co * std::cos(t));
        r += e * e;
    }
    return {std::hypot(s, co), std::atan2(co, s), std::sqrt(r / static_cast<double>(b - a))};
}

double rms_middle(const std::vector<float>& y)
{
    double r = 0.0;
    const std::size_t a = y.size() / 4, b = 3 * y.size() / 4;
    for (std::size_t n = a; n < b; ++n) r += static_cast<double>(y[n]) * y[n];
    return std::sqrt(r / static_cast<double>(b - a));
}

struct Case {
    double from, to, hz;
};

}  // namespace

TEST(Resample, SineKeepsAmplitudeAndPhase)
{
    // Up and down, whole ratios and not (Pd's 44.1 kHz against 48 kHz; a library at 8 or
    // 16 kHz against either); each sine below 0.75 of the lower Nyquist.
    for (const Case k : {Case{8000, 48000, 1000}, Case{8000, 44100, 2900}, Case{16000, 44100, 300}, Case{44100, 48000, 15000},
                         Case{48000, 44100, 12000}, Case{48000, 8000, 2500}, Case{22050, 16000, 5000}}) {
        const double phase = 0.7;
        const std::vector<float> y = resample(sine(k.hz, k.from, 8000, phase), 1, k.from, k.to);
        const Fit f = fit(y, 1, 0, k.hz, k.to);
        SCOPED_TRACE(testing::Message() << k.from << " -> " << k.to << " Hz, a sine at " << k.hz << " Hz");
        EXPECT_NEAR(f.amplitude, 1.0, 1e-3);  // 0.01 dB
        EXPECT_NEAR(f.phase, phase, 1e-3);    // no delay
        EXPECT_LT(f.residual_rms, 1e-4);      // nothing else: -80 dB
    }
}

TEST(Resample, RejectsWhatTheLowerRateCannotCarry)
{
    // Down from 48 kHz to 8 kHz, a 5 kHz sine would alias to 3 kHz: it must vanish; one at
    // 3 kHz passes. And 44.1 -> 16 kHz with 9 kHz (would fold to 7 kHz).
    {
        const std::vector<float> y = resample(sine(5000, 48000, 48000), 1, 48000, 8000);
        EXPECT_LT(20.0 * std::log10(rms_middle(y) / std::sqrt(0.5)), -90.0);
        EXPECT_LT(fit(y, 1, 0, 3000, 8000).amplitude, 3e-5);
    }
    {
        const std::vector<float> y = resample(sine(9000, 44100, 44100), 1, 44100, 16000);
        EXPECT_LT(20.0 * std::log10(rms_middle(y) / std::sqrt(0.5)), -90.0);
    }
    // From 0.99 of the 4 kHz Nyquist on, and just past it, the stopband (about -100 dB).
    for (const double hz : {3960.0, 4100.0}) {
        const std::vector<float> y = resample(sine(hz, 48000, 48000), 1, 48000, 8000);
        EXPECT_LT(20.0 * std::log10(rms_middle(y) / std::sqrt(0.5)), -90.0) << hz << " Hz";
    }
    // Up from 8 kHz the images above 4 kHz are not made: the output holds only the tone.
    const std::vector<float> up = resample(sine(3000, 8000, 8000), 1, 8000, 48000);
    EXPECT_LT(fit(up, 1, 0, 5000, 48000).amplitude, 3e-5);  // 8 - 3 kHz, the first image
    EXPECT_LT(fit(up, 1, 0, 11000, 48000).amplitude, 3e-5);
}

TEST(Resample, LengthsFollowTheRatioAndChannelsStayApart)
{
    EXPECT_EQ(niw::util::resampled_frames(8000, 8000, 48000), 48000u);
    EXPECT_EQ(niw::util::resampled_frames(1000, 48000, 44100), 919u);  // 918.75
    EXPECT_EQ(niw::util::resampled_frames(0, 8000, 48000), 0u);
    // Three channels, a sine in the middle one only, another in the last.
    std::vector<float> x = sine(440, 16000, 4001, 0.0, 3, 1);
    const std::vector<float> other = sine(1200, 16000, 4001, 0.3, 3, 2);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] += other[k];
    const std::vector<float> y = resample(x, 3, 16000, 44100);
    ASSERT_EQ(y.size(), 3u * niw::util::resampled_frames(4001, 16000, 44100));
    EXPECT_EQ(y.size(), 3u * 11028u);  // 4001 x 2.75625 = 11027.8
    double zero = 0.0;
    for (std::size_t n = 0; n < y.size() / 3; ++n) zero = std::max(zero, std::fabs(static_cast<double>(y[3 * n])));
    EXPECT_EQ(zero, 0.0);
    EXPECT_NEAR(fit(y, 3, 1, 440, 44100).amplitude, 1.0, 1e-3);
    EXPECT_LT(fit(y, 3, 1, 440, 44100).residual_rms, 1e-4);  // no 1200 Hz from its neighbour
    EXPECT_NEAR(fit(y, 3, 2, 1200, 44100).amplitude, 1.0, 1e-3);
    EXPECT_NEAR(fit(y, 3, 2, 1200, 44100).phase, 0.3, 1e-3);
    // An impulse stays where it was in time (a tap's onset keeps its place).
    std::vector<float> imp(2000, 0.0f);
    imp[500] = 1.0f;
    const std::vector<float> u = resample(imp, 1, 8000, 48000);
    std::size_t at = 0;
    for (std::size_t n = 0; n < u.size(); ++n)
        if (std::fabs(u[n]) > std::fabs(u[at])) at = n;
    EXPECT_EQ(at, 3000u);
    // The same rate: the samples as they were.
    EXPECT_EQ(resample(x, 3, 16000, 16000), x);
}

TEST(Resample, BadInputIsRefusedWithALine)
{
    const std::vector<float> x(10, 0.0f);
    EXPECT_THROW(resample(x, 1, 0.0, 48000), std::invalid_argument);
    EXPECT_THROW(resample(x, 1, 8000, NAN), std::invalid_argument);
    EXPECT_THROW(resample(x, 0, 8000, 48000), std::invalid_argument);
    EXPECT_THROW(resample(x, 3, 8000, 48000), std::invalid_argument);  // 10 is not whole frames of 3
    niw::util::ResampleConfig c;
    c.cutoff = 1.5;
    EXPECT_NE(niw::util::validate(c), nullptr);
    EXPECT_THROW(resample(x, 1, 8000, 48000, c), std::invalid_argument);
    EXPECT_EQ(niw::util::validate(niw::util::ResampleConfig{}), nullptr);
}
