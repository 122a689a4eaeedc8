// Features of one force frame (seed section 1, the data server's "basic feature
// extraction"): total force, centre of pressure, and each tile's net force and pressure
// centroid by static equilibrium (geometry.hpp).
#pragma once

#include <span>
#include <vector>

#include "niw/floor/geometry.hpp"

namespace niw::floor {

struct Features {
    double total_n = 0.0;
    Point centre_of_pressure;          // of the whole floor (floor centre when unloaded)
    std::vector<TileLoad> tiles;       // geometry.tiles() entries, row-major

    explicit Features(const Geometry& g) : tiles(static_cast<std::size_t>(g.tiles())) {}
};

// Fills `out` (sized for g) from a frame of g.sensors() values; allocates nothing.
void compute_features(const Geometry& g, std::span<const float> frame, Features& out);

}  // namespace niw::floor
