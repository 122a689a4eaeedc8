// The floor's geometry and the static equilibrium of one tile (seed section 1;
// docs/formats.md, the floor). A tile is a rigid plate on four corner force sensors: its net
// force is their sum and its pressure centroid their force-weighted mean position; the
// inverse spreads a point load over the four corners with bilinear weights, the solution
// of the (statically indeterminate) plate that reproduces force and both moments exactly.
// Sensor (i, j) with i = 2r + a, j = 2c + b sits at
//   x = c p + inset + b (p - 2 inset),   y = r p + inset + a (p - 2 inset),
// and its index in a frame is sensor_cols() * i + j (12 i + j on the NIW floor).
#pragma once

#include <array>
#include <span>

namespace niw::floor {

struct Point {
    double x_m = 0.0;
    double y_m = 0.0;
};

struct Geometry {
    int rows = 6;
    int cols = 6;
    double pitch_m = 0.3048;
    double inset_m = 0.0;

    int tiles() const { return rows * cols; }
    int sensor_rows() const { return 2 * rows; }
    int sensor_cols() const { return 2 * cols; }
    int sensors() const { return 4 * rows * cols; }
    double width_m() const { return cols * pitch_m; }   // along x
    double depth_m() const { return rows * pitch_m; }   // along y
    bool valid() const;  // positive sizes, 0 <= inset < pitch / 2

    int tile_index(int r, int c) const { return r * cols + c; }
    // Corner (a, b) of tile (r, c); a along y, b along x, as in the contract.
    int sensor_index(int r, int c, int a, int b) const
    {
        return sensor_cols() * (2 * r + a) + (2 * c + b);
    }
    Point sensor_position(int index) const;
    // The tile that holds (x, y), or -1 off the floor. Tiles are closed: a point on a
    // shared edge goes to the tile above it in x or y; the floor's far edges are on it.
    int tile_at(Point p) const;
    Point tile_centre(int r, int c) const;
};

// The NIW floor: 6 x 6 tiles of one foot, sensors in the corners.
inline Geometry niw_floor() { return Geometry{}; }

struct TileLoad {
    double force_n = 0.0;  // net normal force
    Point centroid;        // pressure centroid, floor coordinates (tile centre if unloaded)
};

// Net force and pressure centroid of tile (r, c) from a force frame (geometry.sensors()
// values in contract order).
TileLoad tile_load(const Geometry& g, int r, int c, std::span<const float> frame);

// The four corner forces, in corner order a,b = 00, 01, 10, 11, that carry a point load of
// `force_n` at `at` on tile (r, c). A point outside the sensors' rectangle (only possible
// with an inset) gives negative corner forces: such a tile would tip.
std::array<double, 4> corner_forces(const Geometry& g, int r, int c, double force_n, Point at);

}  // namespace niw::floor
