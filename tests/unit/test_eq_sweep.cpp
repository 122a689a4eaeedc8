// Measurement (niw/eq/sweep.hpp): an exponential sweep played through the simulated tile
// and deconvolved gives back the tile's impulse response; the sweep spans its band.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../../dsp/src/eq/fft.hpp"
#include "niw/eq/spectrum.hpp"
#include "niw/eq/sweep.hpp"
#include "niw/sim/tile.hpp"

using namespace niw::eq;

TEST(EqSweep, DeconvolutionRecoversTheTileResponse)
{
    SweepParams p;
    p.f1_hz = 5.0;
    p.f2_hz = 4000.0;
    p.seconds = 3.0;
    const auto h = niw::sim::tile_impulse_response(niw::sim::TileParams{}, 400.0, 0.5);
    const auto x = exp_sweep(p);
    auto recorded = detail::convolve(x, h);
    // Room for the band limits' own ring-down after the tile's.
    const auto est = deconvolve(recorded, p, h.size() + 24000);
    const Spectrum a(h, p.rate_hz), b(est, p.rate_hz);
    double worst = 0.0;
    for (double f : log_grid_hz(20.0, 800.0, 200)) {
        const double w = to_omega(f, p.rate_hz);
        worst = std::max(worst, std::fabs(20 * std::log10(std::abs(b.at(w)) / std::abs(a.at(w)))));
    }
    // Measured 0.31 dB, at 20 Hz (the band limits' ring-down); 0.03 dB above 60 Hz.
    EXPECT_LT(worst, 0.35) << "dB";
}

TEST(EqSweep, BadParametersAndShortRecordingsRefused)
{
    SweepParams p;
    p.f2_hz = 30000.0;
    EXPECT_THROW(exp_sweep(p), std::invalid_argument);
    SweepParams q;
    q.seconds = 1.0;
    EXPECT_THROW(deconvolve(std::vector<double>(100, 0.0), q, 10), std::invalid_argument);
}
