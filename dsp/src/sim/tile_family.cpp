// The random tile family (niw/sim/tile_family.hpp).
#include "niw/sim/tile_family.hpp"

#include <cmath>
#include <random>

namespace niw::sim {

namespace {

// A uniform draw in [lo, hi] from the generator's raw bits (the same on every standard
// library, unlike std::uniform_real_distribution).
double uniform(std::mt19937_64& rng, double lo, double hi)
{
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
}

}  // namespace

TileParams family_tile(std::uint64_t seed, double rate_hz, const TileFamilyConfig& f)
{
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 1);
    TileParams p;
    p.rate_hz = rate_hz;
    p.actuator_hz = uniform(rng, f.min_rolloff_hz, f.max_rolloff_hz);
    p.actuator_q = uniform(rng, f.min_rolloff_q, f.max_rolloff_q);
    p.direct = 1.0;
    p.modes.clear();
    const int n = f.min_modes + static_cast<int>(rng() % static_cast<std::uint64_t>(f.max_modes - f.min_modes + 1));
    for (int i = 0; i < n; ++i) {
        const double hz = f.lo_hz * std::pow(f.hi_hz / f.lo_hz, uniform(rng, 0.0, 1.0));
        // Q log-uniform: as many sharp modes as broad ones.
        const double q = f.min_q * std::pow(f.max_q / f.min_q, uniform(rng, 0.0, 1.0));
        const double db = uniform(rng, f.min_db, f.max_db);
        // The mode's peak is gain * Q (niw/sim/tile.hpp): gain = level / Q.
        p.modes.push_back({hz, 0.5 / q, std::pow(10.0, db / 20.0) / q});
    }
    return p;
}

}  // namespace niw::sim
