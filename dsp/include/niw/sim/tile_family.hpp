// A family of random tiles for judging the equaliser on responses it was not written
// for (test material for seed section 4): each member is a TileParams (niw/sim/tile.hpp)
// with 5-12 damped modes spread log-uniformly over 20-800 Hz, Q 2-25, peak levels -10 to
// +10 dB against the broadband share, and an actuator roll-off (a second-order high-pass
// at 15-45 Hz, Q 0.5-1); a load shifts its modes as it does the default tile's.
#pragma once

#include <cstdint>

#include "niw/sim/tile.hpp"

namespace niw::sim {

struct TileFamilyConfig {
    int min_modes = 5, max_modes = 12;
    double lo_hz = 20.0, hi_hz = 800.0;   // where the modes lie
    double min_q = 2.0, max_q = 25.0;
    double min_db = -10.0, max_db = 10.0; // a mode's peak against the broadband share
    double min_rolloff_hz = 15.0, max_rolloff_hz = 45.0;
    double min_rolloff_q = 0.5, max_rolloff_q = 1.0;
};

// Family member `seed` (any seed gives a valid tile; the same seed, the same tile).
TileParams family_tile(std::uint64_t seed, double rate_hz = 48000.0, const TileFamilyConfig& config = {});

}  // namespace niw::sim
