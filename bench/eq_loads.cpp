// Loads between the rows of a load table (seed section 4; docs/eq.md): not a timing but
// an evaluation, one iteration per case, its figures as counters. A table of the tile's
// low-delay gains (one bank for every row) with rows STEP N apart from 0 to the last
// load, fitted over 20-800 Hz or 20-1000 Hz; the loads a quarter, half and three quarters
// of the way between rows equalised by the table's gains, each blend (the default:
// morph where a feature moves more than 1.5 bands, else the dB mix; the morph always;
// the dB mix always; the family tiles the first and last), judged over 20-800 Hz. Counters (dB): rows = the worst row,
// between = the worst load between rows, margin = the worst (between - the worse of
// the two rows beside it). Tiles: 0 = the simulated tile with [niw/fbeq~ 64 band 1]'s
// bank, 0-1500 N; family seeds 1-6 (looked at while the blend's rule was set) and 107-112
// (held out), each with the bank niw eq design chooses at 0 N, 0-300 N (where a load
// moves the modes fastest; the coarse steps to 1500 N).
// Run: build/bench/eq_loads [--benchmark_filter=...]  (a few minutes)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "niw/eq/adaptive.hpp"
#include "niw/eq/auto_design.hpp"
#include "niw/eq/compensation.hpp"
#include "niw/eq/filterbank.hpp"
#include "niw/eq/spectrum.hpp"
#include "niw/sim/tile.hpp"
#include "niw/sim/tile_family.hpp"

namespace {

using namespace niw::eq;
constexpr double kRate = 48000.0;

Spectrum at_load(const niw::sim::TileParams& p, double load)
{
    return Spectrum(niw::sim::tile_impulse_response(p, load, 1.0), kRate);
}

// Arguments: tile (0 or a family seed), step (N), fit's upper edge (Hz), blend (0
// default, 1 morph, 2 dB mix).
void BM_LoadsBetweenRows(benchmark::State& state)
{
    const int tile = static_cast<int>(state.range(0));
    const double step = static_cast<double>(state.range(1));
    const niw::sim::TileParams p = tile == 0 ? niw::sim::TileParams{} : niw::sim::family_tile(static_cast<std::uint64_t>(tile));
    const double last = tile == 0 || step >= 250 ? 1500.0 : 300.0;
    DesignOptions o = band_design_options(kRate, 20.0, 800.0);
    o.method = Method::fbe_lowdelay;
    if (tile != 0) o.fbe = auto_design(at_load(p, 0.0), o).options.fbe;
    o.hi_hz = static_cast<double>(state.range(2));
    LoadGainTable table;
    table.set_blend(state.range(3) == 0   ? LoadGainTable::Blend::automatic
                    : state.range(3) == 1 ? LoadGainTable::Blend::aligned
                                          : LoadGainTable::Blend::per_band);
    double rows = 0, between = 0, margin = -1e9;
    for (auto _ : state) {
        std::vector<double> row;
        for (double load = 0.0; load <= last; load += step) {
            const Spectrum s = at_load(p, load);
            const Compensation c = design_compensation(s, o);
            row.push_back(evaluate(s, c, 20.0, 800.0).after.plus_minus());
            std::vector<double> g = c.gains;
            for (double& v : g) v = std::max(v, 1e-6);
            table.add(load, g);
        }
        FbeConfig c = o.fbe;
        c.low_delay = true;
        FilterBankEqualiser eq(kRate, c);
        std::vector<double> g(table.bands());
        for (std::size_t i = 0; i + 1 < row.size(); ++i)
            for (double f : {0.25, 0.5, 0.75}) {
                const double load = (static_cast<double>(i) + f) * step;
                const Spectrum s = at_load(p, load);
                table.gains_at(load, g);
                eq.set_gains(g);
                const double d =
                    band_deviation([&](double w) { return s.at(w) * eq.response(w); }, kRate, 20.0, 800.0).plus_minus();
                between = std::max(between, d);
                margin = std::max(margin, d - std::max(row[i], row[i + 1]));
            }
        rows = *std::max_element(row.begin(), row.end());
    }
    state.counters["bands"] = o.fbe.bands;
    state.counters["rows"] = rows;
    state.counters["between"] = between;
    state.counters["margin"] = margin;
}

void cases(benchmark::internal::Benchmark* b)
{
    for (int blend : {0, 1, 2})
        for (int step : {500, 250, 100, 50}) b->Args({0, step, 800, blend})->Args({0, step, 1000, blend});
    for (int tile : {1, 2, 3, 4, 5, 6, 107, 108, 109, 110, 111, 112})
        for (int step : {250, 50})
            for (int blend : {0, 2}) b->Args({tile, step, 1000, blend});
}
BENCHMARK(BM_LoadsBetweenRows)->ArgNames({"tile", "step", "fit_hz", "blend"})->Apply(cases)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
