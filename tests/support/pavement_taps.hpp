// The simulator's footprint library for the pavement tests: one tap at each corner of an
// area (niw/sim/pavement_walk.hpp corner_taps, tap seed 1), rendered on a slab, one second
// each, noise streams 1, 2, ... in corner order.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "niw/pavement/library.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "niw/sim/pavement_walk.hpp"

namespace niw::test {

inline std::vector<niw::pavement::FootprintRecording> corner_recordings(const niw::sim::PavementArea& area,
                                                                         const niw::sim::PavementSlab& slab)
{
    std::vector<niw::pavement::FootprintRecording> taps;
    std::uint64_t stream = 1;
    for (const niw::sim::Tap& t : niw::sim::corner_taps(area, {}, 1)) {
        niw::pavement::FootprintRecording r;
        r.file = "corner";
        r.row = t.row, r.col = t.col;
        r.x_m = area.corner(t.row, t.col).x_m, r.y_m = area.corner(t.row, t.col).y_m;
        r.samples = niw::sim::render(slab, std::span<const niw::sim::Strike>(&t.strike, 1), 1.0, {}, 1, stream++);
        taps.push_back(std::move(r));
    }
    return taps;
}

}  // namespace niw::test
