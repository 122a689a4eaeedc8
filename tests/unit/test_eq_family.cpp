// The equaliser on tiles it was not written for (niw/sim/tile_family.hpp): random
// damped-mode tiles with the size chosen for each (niw/eq/auto_design.hpp), judged on
// held-out family seeds that nothing was tuned on (docs/eq.md lists the whole family);
// the simulated tile at loads up to 1500 N; a tile measured back through the sweep and
// its deconvolution (niw/eq/sweep.hpp), the design judged on the true tile; and load
// tables whose rows are 250 and 500 N apart, the loads halfway between rows within the
// target and flatter than with the dB mix band by band.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "../../dsp/src/eq/fft.hpp"
#include "niw/eq/adaptive.hpp"
#include "niw/eq/auto_design.hpp"
#include "niw/eq/compensation.hpp"
#include "niw/eq/filterbank.hpp"
#include "niw/eq/sweep.hpp"
#include "niw/sim/tile.hpp"
#include "niw/sim/tile_family.hpp"

using namespace niw::eq;

namespace {

constexpr double kRate = 48000.0;

DesignOptions low_delay()
{
    DesignOptions o = band_design_options(kRate, 20.0, 800.0);
    o.method = Method::fbe_lowdelay;
    return o;
}

Spectrum spectrum(const niw::sim::TileParams& p, double load)
{
    return Spectrum(niw::sim::tile_impulse_response(p, load, 1.0), kRate);
}

void expect_meets(const AutoChoice& a, const Spectrum& s, const char* what)
{
    const Figures judged = evaluate(s, a.compensation, a.judged_lo_hz, 800.0);
    std::printf("%-22s %3d bands warp %.4f order %3d: +-%.2f dB over %.0f-800 Hz, %.3f ms (%zu trials)\n", what,
                a.options.fbe.bands, a.options.fbe.warp, a.options.fbe.order > 0 ? a.options.fbe.order : a.options.fbe.bands,
                judged.after.plus_minus(), a.judged_lo_hz, 1000 * judged.added_delay / kRate, a.trials.size());
    EXPECT_TRUE(a.met) << what << ": " << a.why;
    EXPECT_LE(judged.after.plus_minus(), 1.5) << what;
    EXPECT_LE(judged.added_delay / kRate, 0.002) << what;
}

}  // namespace

// Held out: seeds 101-106 were never looked at while the rule's candidates were set.
TEST(EqFamily, HeldOutRandomTilesMeetTheTargetWithTheChosenSize)
{
    for (std::uint64_t seed = 101; seed <= 106; ++seed) {
        const auto p = niw::sim::family_tile(seed);
        const Spectrum s = spectrum(p, 0.0);
        char what[32];
        std::snprintf(what, sizeof what, "family %llu", static_cast<unsigned long long>(seed));
        expect_meets(auto_design(s, low_delay()), s, what);
    }
}

TEST(EqFamily, TheSimulatedTileUnderLoadMeetsTheTarget)
{
    for (double load : {0.0, 750.0, 1500.0}) {
        const Spectrum s = spectrum(niw::sim::TileParams{}, load);
        char what[32];
        std::snprintf(what, sizeof what, "sim tile %4.0f N", load);
        expect_meets(auto_design(s, low_delay()), s, what);
    }
}

TEST(EqFamily, ATileMeasuredBackThroughTheSweepIsEqualisedAsTheTrueOne)
{
    const auto p = niw::sim::family_tile(107);
    const auto h = niw::sim::tile_impulse_response(p, 300.0, 1.0);
    SweepParams sp;
    sp.seconds = 2.0;
    const auto x = exp_sweep(sp);
    const auto rec = detail::convolve(x, h);  // the recording: the sweep through the tile
    const auto measured = deconvolve(rec, sp, h.size());
    const Spectrum truth(h, kRate), m(measured, kRate);
    const AutoChoice a = auto_design(m, low_delay());
    expect_meets(a, truth, "family 107 measured");
}

namespace {

struct BetweenRows {
    double rows = 0.0, aligned = 0.0, per_band = 0.0;  // the worst +-dB of each
};

// A load table of the simulated tile with rows `step` N apart from 0 to 1500 N (one bank
// for every row, as [niw/fbeq~ 64 band 1] runs it), and the loads halfway between rows
// equalised by its interpolated gains, aligned and dB per band.
BetweenRows between_rows(double step, double design_hi_hz = 800.0)
{
    DesignOptions o = low_delay();
    o.hi_hz = design_hi_hz;
    LoadGainTable aligned, per_band;
    per_band.set_blend(LoadGainTable::Blend::per_band);
    BetweenRows r;
    for (double load = 0.0; load <= 1500.0; load += step) {
        const Spectrum s = spectrum(niw::sim::TileParams{}, load);
        const Compensation c = design_compensation(s, o);
        r.rows = std::max(r.rows, evaluate(s, c, 20.0, 800.0).after.plus_minus());
        std::vector<double> g = c.gains;
        for (double& v : g) v = std::max(v, 1e-6);
        aligned.add(load, g);
        per_band.add(load, g);
    }
    FbeConfig c = o.fbe;
    c.low_delay = true;
    FilterBankEqualiser eq(kRate, c);
    for (double load = step / 2; load < 1500.0; load += step) {
        const Spectrum s = spectrum(niw::sim::TileParams{}, load);
        std::vector<double> g(aligned.bands());
        auto dev = [&](const LoadGainTable& t) {
            t.gains_at(load, g);
            eq.set_gains(g);
            return band_deviation([&](double w) { return s.at(w) * eq.response(w); }, kRate, 20.0, 800.0).plus_minus();
        };
        const double a = dev(aligned), b = dev(per_band);
        std::printf("rows %3.0f N apart, load %6.1f N: aligned +-%.2f dB, dB per band +-%.2f dB\n", step, load, a, b);
        r.aligned = std::max(r.aligned, a);
        r.per_band = std::max(r.per_band, b);
    }
    std::printf("rows %3.0f N apart: rows +-%.2f dB at worst; halfway between them +-%.2f dB (dB per band +-%.2f)\n",
                step, r.rows, r.aligned, r.per_band);
    return r;
}

}  // namespace

TEST(EqFamily, LoadsBetweenRowsAreWithinTheTarget)
{
    // Rows 500 N apart (the modes move by 7% in frequency from row to row), designed over
    // the band: the case, +-1.99 dB at 250 N with the dB mix band by band.
    const BetweenRows wide = between_rows(500.0);
    EXPECT_LE(wide.aligned, 1.5);
    EXPECT_LT(wide.aligned, wide.per_band - 0.3);
    // The same rows designed up to 1 kHz: the rows' held edge (their gains are flat above
    // the band) lies outside the band, and halfway between rows is as flat as the rows.
    const BetweenRows edge = between_rows(500.0, 1000.0);
    EXPECT_LE(edge.aligned, edge.rows + 0.1);
    // Rows 250 N apart: the shipped table (patches/gen/tile_load_table.sh).
    const BetweenRows shipped = between_rows(250.0);
    EXPECT_LE(shipped.aligned, 1.5);
    EXPECT_LT(shipped.aligned, shipped.per_band);
}
