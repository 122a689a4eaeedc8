// Simulated motion capture of the walkers' feet (for the fusion): a heel and a
// toe marker on each shoe (ids 1 left heel, 2 left toe, 3 right heel, 4 right toe; walker
// w adds 4 w), offset_m behind and ahead of the sole's midpoint along its heading, at
// marker_height_m above the ground in stance and on a swing arc (up to swing_height_m more,
// a half sine between toe-off and heel strike) in the air, with Gaussian noise; each foot
// occluded (both its markers missing) in a frame with probability `occlusion`.
// Deterministic in the seed.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "niw/sim/floor_walker.hpp"

namespace niw::sim {

struct MocapParams {
    double noise_m = 0.001;
    double occlusion = 0.0;
    double marker_height_m = 0.02;
    double swing_height_m = 0.08;
    double offset_m = 0.10;
    std::uint64_t seed = 1;
};
const char* validate(const MocapParams& p);

struct Marker {
    int id = 0;
    double x_m = 0.0, y_m = 0.0, z_m = 0.0;
};

// Records the feet frame by frame; the markers come after the run (a swing's arc needs
// its landing).
class MocapRecorder {
public:
    void add(double t_s, std::span<const FootTruth> feet);
    // Per recorded frame, its visible markers.
    std::vector<std::vector<Marker>> markers(const MocapParams& p) const;
    std::span<const double> times() const { return times_; }

private:
    std::vector<double> times_;
    std::vector<std::vector<FootTruth>> feet_;
};

}  // namespace niw::sim
