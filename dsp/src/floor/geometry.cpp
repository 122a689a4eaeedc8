#include "niw/floor/geometry.hpp"

#include <cmath>

namespace niw::floor {

bool Geometry::valid() const
{
    return rows > 0 && cols > 0 && rows <= 256 && cols <= 256 && std::isfinite(pitch_m) && pitch_m > 0.0 &&
           std::isfinite(inset_m) && inset_m >= 0.0 && inset_m < pitch_m / 2.0;
}

Point Geometry::sensor_position(int index) const
{
    const int i = index / sensor_cols(), j = index % sensor_cols();
    const int r = i / 2, a = i % 2, c = j / 2, b = j % 2;
    const double span = pitch_m - 2.0 * inset_m;
    return {c * pitch_m + inset_m + b * span, r * pitch_m + inset_m + a * span};
}

int Geometry::tile_at(Point p) const
{
    if (!(p.x_m >= 0.0 && p.y_m >= 0.0 && p.x_m <= width_m() && p.y_m <= depth_m())) return -1;
    const int c = static_cast<int>(p.x_m / pitch_m), r = static_cast<int>(p.y_m / pitch_m);
    return tile_index(r < rows ? r : rows - 1, c < cols ? c : cols - 1);
}

Point Geometry::tile_centre(int r, int c) const
{
    return {(c + 0.5) * pitch_m, (r + 0.5) * pitch_m};
}

TileLoad tile_load(const Geometry& g, int r, int c, std::span<const float> frame)
{
    double f[4];
    double total = 0.0;
    for (int k = 0; k < 4; ++k) {
        f[k] = frame[static_cast<std::size_t>(g.sensor_index(r, c, k >> 1, k & 1))];
        total += f[k];
    }
    TileLoad out;
    out.force_n = total;
    out.centroid = g.tile_centre(r, c);
    if (total > 0.0) {
        // Force-weighted mean of the corners; the corner rectangle is axis-aligned, so each
        // coordinate is the low corner plus the span times the share on the far side.
        const double span = g.pitch_m - 2.0 * g.inset_m;
        out.centroid.x_m = c * g.pitch_m + g.inset_m + span * (f[1] + f[3]) / total;
        out.centroid.y_m = r * g.pitch_m + g.inset_m + span * (f[2] + f[3]) / total;
    }
    return out;
}

std::array<double, 4> corner_forces(const Geometry& g, int r, int c, double force_n, Point at)
{
    const double span = g.pitch_m - 2.0 * g.inset_m;
    const double u = (at.x_m - (c * g.pitch_m + g.inset_m)) / span;  // 0 at b = 0, 1 at b = 1
    const double v = (at.y_m - (r * g.pitch_m + g.inset_m)) / span;  // 0 at a = 0, 1 at a = 1
    return {force_n * (1 - u) * (1 - v), force_n * u * (1 - v), force_n * (1 - u) * v, force_n * u * v};
}

}  // namespace niw::floor
