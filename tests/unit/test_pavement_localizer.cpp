// The time-reversal localizer (dsp/include/niw/pavement/localizer.hpp): its NCC against a
// direct time-domain computation (full band exactly; band-limited against band-passed
// signals), a footprint's own window scores 1 at its corner, the seed's four estimators
// by hand, the default warning levels, bad input, and no allocation per step.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "alloc_count.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "test_pavement_support.hpp"

using namespace niw::pavement;
using namespace niw::pavement::testing;

namespace {

// A 3 x 3-corner library (2 x 2 tiles) of synthetic taps in memory, 2 channels.
std::shared_ptr<const FootprintLibrary> library(int channels = 2)
{
    std::vector<FootprintRecording> taps;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            FootprintRecording t;
            t.file = "c" + std::to_string(r) + std::to_string(c);
            t.row = r, t.col = c, t.x_m = 0.5 * c, t.y_m = 0.5 * r;
            t.samples = burst(channels, 2000, 800, static_cast<std::uint32_t>(10 * r + c + 1));
            taps.push_back(std::move(t));
        }
    return FootprintLibrary::from_recordings(kRate, channels, std::move(taps), small_config());
}

std::vector<float> random_window(int channels, std::uint32_t seed)
{
    std::mt19937 g(seed);
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::vector<float> w(static_cast<std::size_t>(channels) * 512);
    for (float& v : w) v = n(g);
    return w;
}

// max over |tau| <= lags of |sum_t x(t + tau) f(t)| / sqrt(sum x^2 sum f^2), linear
// correlation of two windows, directly.
double direct_peak(std::span<const float> x, std::span<const float> f, int lags)
{
    double ex = 0.0, ef = 0.0, best = 0.0;
    for (float v : x) ex += static_cast<double>(v) * v;
    for (float v : f) ef += static_cast<double>(v) * v;
    const int n = static_cast<int>(x.size());
    for (int tau = -lags; tau <= lags; ++tau) {
        double s = 0.0;
        for (int t = 0; t < n; ++t)
            if (t + tau >= 0 && t + tau < n) s += static_cast<double>(x[static_cast<std::size_t>(t + tau)]) * f[static_cast<std::size_t>(t)];
        best = std::max(best, std::fabs(s));
    }
    return best / std::sqrt(ex * ef);
}

// The band-passed signal: x zero-padded to p, its DFT times the raised-cosine band weight
// (as LocalizerConfig describes it), back; by plain O(p^2) DFTs.
std::vector<double> band_passed(std::span<const float> x, std::size_t p, const LocalizerConfig& c, double rate)
{
    std::vector<std::complex<double>> spec(p / 2 + 1);
    const double taper = c.taper * (c.band_hi_hz - c.band_lo_hz);
    for (std::size_t k = 0; k <= p / 2; ++k) {
        std::complex<double> s = 0.0;
        for (std::size_t t = 0; t < x.size(); ++t) s += static_cast<double>(x[t]) * std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * t) / static_cast<double>(p));
        const double f = static_cast<double>(k) * rate / static_cast<double>(p);
        double w = f < c.band_lo_hz || f > c.band_hi_hz ? 0.0 : 1.0;
        if (w > 0 && f < c.band_lo_hz + taper) w = 0.5 * (1 - std::cos(std::numbers::pi * (f - c.band_lo_hz) / taper));
        else if (w > 0 && f > c.band_hi_hz - taper) w = 0.5 * (1 - std::cos(std::numbers::pi * (c.band_hi_hz - f) / taper));
        spec[k] = s * w;
    }
    std::vector<double> y(p);
    for (std::size_t t = 0; t < p; ++t) {
        double s = spec[0].real();
        for (std::size_t k = 1; k <= p / 2; ++k) {
            const double m = (p % 2 == 0 && k == p / 2) ? 1.0 : 2.0;
            s += m * (spec[k] * std::polar(1.0, 2.0 * std::numbers::pi * static_cast<double>(k * t) / static_cast<double>(p))).real();
        }
        y[t] = s / static_cast<double>(p);
    }
    return y;
}

}  // namespace

TEST(PavementLocalizer, FullBandNccEqualsTheDirectTimeDomainComputation)
{
    const auto lib = library();
    LocalizerConfig c;
    c.band_lo_hz = 0.0;
    c.band_hi_hz = kRate / 2;
    c.taper = 0.0;
    c.oversample = 1;
    c.interpolate = false;
    c.remove_dc = false;  // the formula below, as it stands
    Localizer loc(lib, c);
    ASSERT_EQ(loc.correlation_length(), lib->fft_size());  // no decimation at full band
    const std::vector<float> w = random_window(2, 3);
    loc.correlate(w);
    const int lags = static_cast<int>(lib->max_lag());
    ASSERT_EQ(lags, 16);
    for (int i = 0; i < static_cast<int>(lib->footprints().size()); ++i)
        for (int ch = 0; ch < 2; ++ch) {
            const double direct = direct_peak(std::span<const float>(w).subspan(static_cast<std::size_t>(ch) * 512, 512), lib->window_samples(i, ch), lags);
            EXPECT_NEAR(loc.ncc_peak(ch, i), direct, 1e-9 * std::max(1.0, direct)) << "footprint " << i << " channel " << ch;
        }
}

TEST(PavementLocalizer, BandLimitedNccMatchesBandPassedSignalsDirectly)
{
    const auto lib = library();
    const LocalizerConfig c;  // 40-400 Hz, reduced inverse length, parabolic peak
    Localizer loc(lib, c);
    ASSERT_LT(loc.correlation_length(), lib->fft_size());
    // A step: footprint 4's window shifted by 3 samples, plus noise.
    std::vector<float> w(2 * 512);
    std::mt19937 g(5);
    std::normal_distribution<float> n(0.0f, 0.01f);
    for (int ch = 0; ch < 2; ++ch) {
        const std::span<const float> f = lib->window_samples(4, ch);
        for (int t = 0; t < 512; ++t) w[static_cast<std::size_t>(ch * 512 + t)] = (t >= 3 ? f[static_cast<std::size_t>(t - 3)] : 0.0f) + n(g);
    }
    loc.correlate(w);
    const std::size_t p = lib->fft_size();
    const int lags = static_cast<int>(lib->max_lag());
    for (int i : {4, 0, 8})
        for (int ch = 0; ch < 2; ++ch) {
            const std::vector<double> xb = band_passed(std::span<const float>(w).subspan(static_cast<std::size_t>(ch) * 512, 512), p, c, kRate);
            const std::vector<double> fb = band_passed(lib->window_samples(i, ch), p, c, kRate);
            double ex = 0, ef = 0, best = 0;
            for (std::size_t t = 0; t < p; ++t) ex += xb[t] * xb[t], ef += fb[t] * fb[t];
            for (int tau = -lags; tau <= lags; ++tau) {
                double s = 0;
                for (std::size_t t = 0; t < p; ++t) s += xb[(t + p + static_cast<std::size_t>(tau + static_cast<int>(p))) % p] * fb[t];
                best = std::max(best, std::fabs(s));
            }
            best /= std::sqrt(ex * ef);
            const double got = loc.ncc_peak(ch, i);
            if (i == 4) {
                EXPECT_GT(best, 0.9);
                EXPECT_NEAR(got, best, 0.01 * best) << "channel " << ch;  // the peak lies inside the searched lags
            } else {
                EXPECT_LE(got, best * 1.01 + 1e-6) << "footprint " << i << " channel " << ch;  // sampled, never above
                EXPECT_GE(got, best * 0.5) << "footprint " << i << " channel " << ch;
            }
        }
}

TEST(PavementLocalizer, AFootprintsOwnWindowScoresOneAtItsCorner)
{
    const auto lib = library(3);
    // The synthetic corners are unrelated noise (no slab between them), so every tile
    // scores low, as a step far outside would: the outside rule is off here.
    LocalizerConfig c;
    c.outside_below = 0.0;
    Localizer loc(lib, c);
    for (int i = 0; i < static_cast<int>(lib->footprints().size()); ++i) {
        std::vector<float> w;
        for (int ch = 0; ch < 3; ++ch) {
            const auto s = lib->window_samples(i, ch);
            w.insert(w.end(), s.begin(), s.end());
        }
        loc.correlate(w);
        const int q = lib->corner_index(lib->footprints()[static_cast<std::size_t>(i)].row, lib->footprints()[static_cast<std::size_t>(i)].col);
        for (int s = 0; s < 3; ++s) {
            EXPECT_NEAR(loc.corner_score(s, q), 1.0, 1e-9);
            for (int other = 0; other < lib->corners(); ++other) {
                if (other == q) continue;
                EXPECT_LT(loc.corner_score(s, other), 0.9) << "footprint " << i << " sensor " << s << " corner " << other;
            }
        }
        // The winning tile is one of the corner's.
        const StepEstimate e = loc.estimate();
        const auto& f = lib->footprints()[static_cast<std::size_t>(i)];
        EXPECT_TRUE(e.row == f.row || e.row == f.row - 1) << i;
        EXPECT_TRUE(e.col == f.col || e.col == f.col - 1) << i;
        EXPECT_EQ(e.line, e.row + 1);
        EXPECT_DOUBLE_EQ(e.centre_x_m, 0.5 * e.col + 0.25);
        EXPECT_DOUBLE_EQ(e.centre_y_m, 0.5 * e.row + 0.25);
        EXPECT_GE(e.x_m, 0.5 * e.col);  // the interpolated position: inside the tile
        EXPECT_LE(e.x_m, 0.5 * e.col + 0.5);
        EXPECT_GE(e.y_m, 0.5 * e.row);
        EXPECT_LE(e.y_m, 0.5 * e.row + 0.5);
        EXPECT_GE(e.confidence, 0.0);
        EXPECT_LE(e.confidence, 1.0);
    }
}

TEST(PavementLocalizer, TheFourEstimatorsByHand)
{
    // Sensor i's NCC with corners 0..3 of one tile.
    const std::vector<double> s = {1, 2, 3, 10, 4, 5, 6, 8, 0, 1, 2, 9};
    auto run = [&](Estimator e) {
        std::vector<double> v = s;
        return tile_score(e, v, 3);
    };
    EXPECT_DOUBLE_EQ(run(Estimator::median_of_corner_means), 4.0);     // median(4, 5.75, 3)
    EXPECT_DOUBLE_EQ(run(Estimator::median_of_corner_medians), 2.5);   // median(2.5, 5.5, 1.5)
    EXPECT_DOUBLE_EQ(run(Estimator::mean_of_sensor_medians), 3.75);    // mean(1, 2, 3, 9)
    EXPECT_DOUBLE_EQ(run(Estimator::median_of_sensor_medians), 2.5);   // median(1, 2, 3, 9)
    // Two sensors: a median of two is their mean.
    std::vector<double> two = {1, 2, 3, 4, 3, 6, 9, 12};
    EXPECT_DOUBLE_EQ(tile_score(Estimator::median_of_corner_means, two, 2), 5.0);
    // Weighted sensors (1, 1, 2): their weighted mean takes the median's place.
    const std::vector<double> w = {1, 1, 2};
    auto weighted = [&](Estimator e) {
        std::vector<double> v = s;
        return tile_score(e, v, 3, w);
    };
    EXPECT_DOUBLE_EQ(weighted(Estimator::median_of_corner_means), 3.9375);    // (4 + 5.75 + 2 x 3) / 4
    EXPECT_DOUBLE_EQ(weighted(Estimator::median_of_corner_medians), 2.75);    // (2.5 + 5.5 + 2 x 1.5) / 4
    EXPECT_DOUBLE_EQ(weighted(Estimator::mean_of_sensor_medians), 3.9375);    // mean(1.25, 2.25, 3.25, 9)
    EXPECT_DOUBLE_EQ(weighted(Estimator::median_of_sensor_medians), 2.75);    // median(1.25, 2.25, 3.25, 9)
    std::vector<double> v = s;
    EXPECT_DOUBLE_EQ(tile_score(Estimator::median_of_corner_means, v, 3, std::vector<double>{0, 1, 0}), 5.75);  // sensor 1 alone
    EXPECT_EQ(parse_estimator("median-of-means"), Estimator::median_of_corner_means);
    EXPECT_EQ(parse_estimator("mean-of-medians"), Estimator::mean_of_sensor_medians);
    for (Estimator e : kEstimators) EXPECT_EQ(parse_estimator(estimator_name(e)), e);
    EXPECT_FALSE(parse_estimator("mode"));
}

TEST(PavementLocalizer, DefaultWarningLevelsFollowTheContract)
{
    const LocalizerConfig c;
    const int expect[8] = {0, 3, 3, 2, 2, 1, 1, 0};  // lines 0 (none) .. 7 (farther)
    for (int line = 0; line <= 7; ++line) EXPECT_EQ(warning_level(c, line), expect[line]) << line;
    LocalizerConfig two;
    two.level_by_line = {5, 1};
    EXPECT_EQ(warning_level(two, 1), 5);
    EXPECT_EQ(warning_level(two, 3), 0);
}

TEST(PavementLocalizer, NonFiniteSamplesAndBadConfigurations)
{
    const auto lib = library();
    Localizer loc(lib);
    std::vector<float> w = random_window(2, 9);
    w[7] = std::nanf("");
    w[600] = -INFINITY;
    EXPECT_EQ(loc.correlate(w), 2u);
    const StepEstimate e = loc.estimate();
    EXPECT_TRUE(std::isfinite(e.score));
    EXPECT_THROW(loc.correlate(std::vector<float>(10)), std::invalid_argument);
    LocalizerConfig bad;
    bad.band_lo_hz = 500, bad.band_hi_hz = 100;
    EXPECT_THROW(Localizer(lib, bad), std::invalid_argument);
    EXPECT_THROW(Localizer(nullptr), std::invalid_argument);
}

TEST(PavementLocalizer, ALocalisedStepAllocatesNothing)
{
    const auto lib = library(8);
    Localizer loc(lib);
    const std::vector<float> w = random_window(8, 4);
    loc.correlate(w);  // warm
    niw::test::AllocationCounter count;
    for (int k = 0; k < 3; ++k) {
        loc.correlate(w);
        for (Estimator e : kEstimators) (void)loc.estimate(e);
    }
    EXPECT_EQ(count.allocations(), 0u);
}
