// Choosing the bank's size (niw/eq/auto_design.hpp).
#include "niw/eq/auto_design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "niw/eq/warp.hpp"

namespace niw::eq {

namespace {

// Headroom under the boost limit: the regularised inverse reaches its limit smoothly, so
// a response exactly at the limit is already short of it.
constexpr double kBoostHeadroomDb = 1.0;

std::vector<FbeConfig> candidates(const DesignOptions& base, const AutoFixed& fixed, const AutoLimits& lim, double rate)
{
    std::vector<int> sizes = fixed.bands ? std::vector<int>{*fixed.bands} : lim.sizes;
    if (fixed.order && !fixed.bands) {
        // The order is fixed: the band counts still vary, cheapest (fewest bands) first.
    }
    std::vector<double> warps;
    if (fixed.warp) warps.push_back(*fixed.warp);
    else
        for (double f : lim.warp_fractions) warps.push_back(warp_for(rate, base.hi_hz, f));
    std::vector<FbeConfig> out;
    for (int k : sizes)
        for (double w : warps) {
            FbeConfig c = base.fbe;
            c.bands = k;
            c.warp = w;
            c.low_delay = base.method == Method::fbe_lowdelay;
            c.order = fixed.order ? *fixed.order : 0;
            if (validate(c)) continue;
            if (fbe_tap_count(c) > lim.max_taps) continue;
            out.push_back(c);
        }
    return out;
}

}  // namespace

double boost_reach_hz(const Spectrum& tile, double lo_hz, double hi_hz, double max_boost_db, double* shortfall_db)
{
    const double rate = tile.rate_hz();
    const auto grid = log_grid_hz(lo_hz, hi_hz, kBandGridPoints);
    double from = lo_hz;
    // The level depends on the band judged: two rounds settle it.
    for (int round = 0; round < 2; ++round) {
        const double level = band_level(tile, from, hi_hz);
        const double floor = level * std::pow(10.0, -(max_boost_db - kBoostHeadroomDb) / 20.0);
        double reach = lo_hz;
        for (double f : grid)
            if (std::abs(tile.at(to_omega(f, rate))) < floor) reach = f;
        if (round == 0 && shortfall_db) {
            *shortfall_db = std::max(0.0, 20.0 * std::log10(level / std::max(std::abs(tile.at(to_omega(lo_hz, rate))), 1e-300)) - max_boost_db);
        }
        // Just above the last frequency out of reach (the next grid point).
        if (reach > lo_hz) {
            auto it = std::upper_bound(grid.begin(), grid.end(), reach);
            from = it == grid.end() ? hi_hz : *it;
        } else {
            from = lo_hz;
        }
        if (from >= hi_hz / 2) break;
    }
    return std::min(from, hi_hz / 2);
}

AutoChoice auto_design(const Spectrum& tile, const DesignOptions& base, const AutoFixed& fixed, const AutoLimits& lim)
{
    if (base.method != Method::fbe && base.method != Method::fbe_lowdelay)
        throw std::invalid_argument("the size is chosen for the fbe methods only");
    if (const std::string why = check_options(base, tile.rate_hz()); !why.empty()) throw std::invalid_argument(why);
    const double rate = tile.rate_hz();
    AutoChoice best;
    best.judged_lo_hz = boost_reach_hz(tile, base.lo_hz, base.hi_hz, base.max_boost_db, &best.shortfall_db);
    const bool delay_applies = base.method == Method::fbe_lowdelay || lim.delay_limits_linear_phase;
    const std::vector<FbeConfig> tries = candidates(base, fixed, lim, rate);
    if (tries.empty()) throw std::invalid_argument("no bank size fits the limits (bands, order and taps)");
    double best_dev = 1e300;
    for (const FbeConfig& c : tries) {
        DesignOptions o = base;
        o.fbe = c;
        Compensation comp = design_compensation(tile, o);
        // Judged over the reachable band; the delay from the whole band's figures.
        const Figures judged = evaluate(tile, comp, best.judged_lo_hz, base.hi_hz);
        AutoTrial t;
        t.config = c;
        t.deviation_db = judged.after.plus_minus();
        t.delay_ms = 1000.0 * judged.added_delay / rate;
        t.taps = comp.taps.size();
        const bool delay_ok = !delay_applies || t.delay_ms <= lim.max_delay_ms;
        t.meets = delay_ok && t.deviation_db <= lim.target_db;
        best.trials.push_back(t);
        if (delay_ok && t.deviation_db < best_dev) {
            best_dev = t.deviation_db;
            best.options = o;
            best.compensation = std::move(comp);
        }
        if (t.meets) {
            best.met = true;
            break;  // the cheapest that meets the limits: the trials run cheapest first
        }
    }
    if (best_dev == 1e300) {
        // Nothing within the delay limit: the first (cheapest) trial, said so.
        DesignOptions o = base;
        o.fbe = tries.front();
        best.options = o;
        best.compensation = design_compensation(tile, o);
    }
    best.figures = evaluate(tile, best.compensation, base.lo_hz, base.hi_hz);
    const FbeConfig& c = best.options.fbe;
    char line[512];
    const int p = c.order > 0 ? c.order : c.bands;
    char band[96] = "";
    if (best.judged_lo_hz > base.lo_hz)
        std::snprintf(band, sizeof band, " over %.0f-%g Hz (below %.0f Hz the roll-off is beyond the %g dB boost)",
                      best.judged_lo_hz, base.hi_hz, best.judged_lo_hz, base.max_boost_db);
    const AutoTrial& last = best.trials.back();
    if (best.met)
        std::snprintf(line, sizeof line,
                      "chose %d bands, warp %.4f%s%s: the cheapest of %zu tried that meets +-%g dB%s (+-%.2f dB, %.2f ms)",
                      c.bands, c.warp, c.low_delay ? ", low-delay order " : "",
                      c.low_delay ? std::to_string(p).c_str() : "", best.trials.size(), lim.target_db, band,
                      last.deviation_db, last.delay_ms);
    else
        std::snprintf(line, sizeof line,
                      "chose %d bands, warp %.4f%s%s: none of the %zu tried meets +-%g dB%s within %g ms and %zu taps; "
                      "this one comes closest (+-%.2f dB)",
                      c.bands, c.warp, c.low_delay ? ", low-delay order " : "",
                      c.low_delay ? std::to_string(p).c_str() : "", best.trials.size(), lim.target_db, band,
                      lim.max_delay_ms, lim.max_taps, best_dev == 1e300 ? last.deviation_db : best_dev);
    best.why = line;
    return best;
}

}  // namespace niw::eq
