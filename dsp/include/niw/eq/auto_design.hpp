// Choosing the filter-bank equaliser's size for the response in front of it (seed
// section 4): `niw eq design` and [niw/fbeq~]'s design time try banks from the cheapest
// up (the low-delay predictor's order and the band count together, each with a few band
// warps) and keep the first that meets the band target (+-1.5 dB by default) within the
// delay and CPU limits; fixed bands, warp or order narrow the search to them. The target
// is judged over the band, or, where the tile's low-frequency roll-off falls further
// under the band's level than the largest boost allowed, over the part of the band the
// boost can reach (reported as such: no equaliser within the boost limit flattens more).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "niw/eq/compensation.hpp"

namespace niw::eq {

struct AutoLimits {
    double target_db = 1.5;      // +-dB over the band
    double max_delay_ms = 2.0;   // added delay; applies to the low-delay bank (linear phase: see below)
    bool delay_limits_linear_phase = false;  // the linear-phase bank's delay is M/2 by design
    std::size_t max_taps = 257;  // CPU: the run-time filter's taps per channel
    // The sizes tried, cheapest first: bands K with the low-delay order p = K.
    std::vector<int> sizes = {16, 24, 32, 48, 64, 96, 128, 192, 256};
    // The band's upper edge at these fractions of the warped axis (niw/eq/warp.hpp
    // warp_for): 0.8 is the bank's default; the others move resolution down or up.
    std::vector<double> warp_fractions = {0.8, 0.7, 0.9};
};

// What the caller fixed (the rest is chosen).
struct AutoFixed {
    std::optional<int> bands;
    std::optional<double> warp;
    std::optional<int> order;  // low-delay order
};

struct AutoTrial {
    FbeConfig config;
    double deviation_db = 0.0;  // +-dB over the judged band
    double delay_ms = 0.0;      // added delay
    std::size_t taps = 0;
    bool meets = false;
};

struct AutoChoice {
    DesignOptions options;       // what was chosen (options.fbe)
    Compensation compensation;
    Figures figures;             // over the band the caller gave
    double judged_lo_hz = 0.0;   // the band the target was judged over: judged_lo_hz .. hi
    double shortfall_db = 0.0;   // how far the roll-off lies beyond the boost limit at the band's low edge
    bool met = false;            // a trial met every limit (else: the best deviation within the limits)
    std::vector<AutoTrial> trials;
    std::string why;             // one line: what was chosen and why
};

// The lowest frequency from which the tile stays within max_boost_db (less 1 dB of
// headroom) of its level over [lo, hi]: lo itself when the roll-off is within reach.
double boost_reach_hz(const Spectrum& tile, double lo_hz, double hi_hz, double max_boost_db, double* shortfall_db);

// Chooses and designs. `base` gives the method (fbe or fbe-lowdelay), band and boost;
// its fbe fields are replaced. Throws std::invalid_argument (another method, bad options).
AutoChoice auto_design(const Spectrum& tile, const DesignOptions& base, const AutoFixed& fixed = {},
                       const AutoLimits& limits = {});

}  // namespace niw::eq
