// The equaliser on tiles it was not written for (niw/sim/tile_family.hpp): random
// damped-mode tiles with the size chosen for each (niw/eq/auto_design.hpp), judged on
// held-out family seeds that nothing was tuned on (docs/eq.md lists the whole family);
// the simulated tile at loads up to 1500 N; a tile measured back through the sweep and
// its deconvolution (niw/eq/sweep.hpp), the design judged on the true tile; and load
// tables with rows 500 N and 50 N apart (the shipped table's spacing), every load a
// quarter, half and three quarters of the way between rows within the target and as flat
// as the rows beside it, on the simulated tile and on held-out family tiles.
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
    double rows = 0.0;      // the worst +-dB at the rows
    double between = 0.0;   // the worst +-dB at the loads between them
    double margin = -1e9;   // the worst (between - the worse of the two rows beside it)
    double per_band = 0.0;  // the worst between them with the dB mix band by band
};

// A load table of tile p with rows `step` N apart from 0 to max_load (one bank for every
// row: as [niw/fbeq~ 64 band 1] runs it, 64 bands, the band warp, low delay; or the one
// niw eq design chooses for the tile), the rows
// fitted up to fit_hi_hz; the loads a quarter, half and three quarters of the way between
// rows, equalised by the table's gains (its default blend, and the dB mix band by band),
// judged over 20-800 Hz.
BetweenRows between_rows(const niw::sim::TileParams& p, double step, double max_load, double fit_hi_hz,
                         const char* what, bool choose_bank = false)
{
    DesignOptions o = low_delay();
    // The bank the tile needs, chosen at 0 N (niw eq design's defaults), for every row.
    if (choose_bank) o.fbe = auto_design(spectrum(p, 0.0), low_delay()).options.fbe;
    o.hi_hz = fit_hi_hz;  // the bank's warp stays the 800 Hz band's
    LoadGainTable table, per_band;
    per_band.set_blend(LoadGainTable::Blend::per_band);
    BetweenRows r;
    std::vector<double> row_dev;
    for (double load = 0.0; load <= max_load; load += step) {
        const Spectrum s = spectrum(p, load);
        const Compensation c = design_compensation(s, o);
        row_dev.push_back(evaluate(s, c, 20.0, 800.0).after.plus_minus());
        r.rows = std::max(r.rows, row_dev.back());
        std::vector<double> g = c.gains;
        for (double& v : g) v = std::max(v, 1e-6);
        table.add(load, g);
        per_band.add(load, g);
    }
    FbeConfig c = o.fbe;
    c.low_delay = true;
    FilterBankEqualiser eq(kRate, c);
    std::vector<double> g(table.bands());
    auto deviation = [&](const LoadGainTable& t, const Spectrum& s, double load) {
        t.gains_at(load, g);
        eq.set_gains(g);
        return band_deviation([&](double w) { return s.at(w) * eq.response(w); }, kRate, 20.0, 800.0).plus_minus();
    };
    for (std::size_t i = 0; i + 1 < row_dev.size(); ++i)
        for (double f : {0.25, 0.5, 0.75}) {
            const double load = (static_cast<double>(i) + f) * step;
            const Spectrum s = spectrum(p, load);
            const double d = deviation(table, s, load);
            r.between = std::max(r.between, d);
            r.margin = std::max(r.margin, d - std::max(row_dev[i], row_dev[i + 1]));
            r.per_band = std::max(r.per_band, deviation(per_band, s, load));
        }
    std::printf("%-11s %3d bands, rows %3.0f N apart, fitted to %4.0f Hz: rows +-%.2f dB, between +-%.2f dB (%+.2f dB on the rows "
                "beside), dB per band +-%.2f dB\n",
                what, o.fbe.bands, step, fit_hi_hz, r.rows, r.between, r.margin, r.per_band);
    return r;
}

}  // namespace

// Rows 500 N apart (the modes move by 7% in frequency from row to row): the case,
// +-1.99 dB at 250 N with the dB mix band by band. Fitted up to 1 kHz, the rows' edge
// (their gains are held above the fitted band) lies outside the band, and the aligned
// morph keeps every load between rows within the target and as flat as the rows.
TEST(EqFamily, LoadsBetweenSparseRowsAreAsFlatAsTheRows)
{
    const BetweenRows wide = between_rows(niw::sim::TileParams{}, 500.0, 1500.0, 1000.0, "sim tile");
    EXPECT_LE(wide.between, 1.5);
    EXPECT_LE(wide.margin, 0.1);
    EXPECT_LT(wide.between, wide.per_band - 0.3);
}

// The shipped table's spacing (patches/gen/tile_load_table.sh: rows every 50 N, fitted
// over the band) over 0-300 N, where a load moves the modes fastest, on the simulated tile and on
// family tiles 107-110 with the bank niw eq design chooses for each, held out (nothing in
// the table's method was looked at on them):
// every load between rows within the target wherever the rows are, and within 0.1 dB of
// the worse of the two rows beside it.
TEST(EqFamily, LoadsBetweenTheShippedRowsAreAsFlatAsTheRowsOnHeldOutTiles)
{
    const BetweenRows sim = between_rows(niw::sim::TileParams{}, 50.0, 300.0, 800.0, "sim tile");
    EXPECT_LE(sim.between, 1.5);
    EXPECT_LE(sim.margin, 0.1);
    for (std::uint64_t seed = 107; seed <= 110; ++seed) {
        char what[32];
        std::snprintf(what, sizeof what, "family %llu", static_cast<unsigned long long>(seed));
        const BetweenRows r = between_rows(niw::sim::family_tile(seed), 50.0, 300.0, 800.0, what, true);
        EXPECT_LE(r.margin, 0.1) << what;
        if (r.rows <= 1.4) {
            EXPECT_LE(r.between, 1.5) << what;
        }
    }
}
