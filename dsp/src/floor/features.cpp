#include "niw/floor/features.hpp"

#include <cmath>
#include <stdexcept>

namespace niw::floor {

void compute_features(const Geometry& g, std::span<const float> frame, Features& out)
{
    if (frame.size() != static_cast<std::size_t>(g.sensors()) ||
        out.tiles.size() != static_cast<std::size_t>(g.tiles()))
        throw std::invalid_argument("compute_features: frame or features not sized for the geometry");
    const double span = g.pitch_m - 2.0 * g.inset_m;
    double total = 0.0, mx = 0.0, my = 0.0;
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            TileLoad t = tile_load(g, r, c, frame);
            const auto at = [&](int a, int b) {
                return static_cast<double>(frame[static_cast<std::size_t>(g.sensor_index(r, c, a, b))]);
            };
            // The floor's moments straight from the corners: a tile whose net force is 0
            // or less has no centroid (tile_load gives its centre) but still a moment.
            const double f01 = at(0, 1), f10 = at(1, 0), f11 = at(1, 1);
            const double x0 = c * g.pitch_m + g.inset_m, y0 = r * g.pitch_m + g.inset_m;
            const double tx = t.force_n * x0 + span * (f01 + f11), ty = t.force_n * y0 + span * (f10 + f11);
            if (!std::isfinite(t.force_n) || !std::isfinite(tx) || !std::isfinite(ty)) {
                // Unfiltered input may hold NaN or Inf: such a tile carries nothing rather
                // than poisoning the floor's totals (FrameFilter's output never does this).
                t = TileLoad{0.0, g.tile_centre(r, c)};
            } else {
                total += t.force_n;
                mx += tx;
                my += ty;
            }
            out.tiles[static_cast<std::size_t>(g.tile_index(r, c))] = t;
        }
    out.total_n = total;
    if (total > 0.0) out.centre_of_pressure = {mx / total, my / total};
    else out.centre_of_pressure = {g.width_m() / 2.0, g.depth_m() / 2.0};
}

}  // namespace niw::floor
