// Floor geometry and tile equilibrium (dsp/include/niw/floor/geometry.hpp): sensor
// positions and indices as docs/formats.md, the floor writes them, and the round trip point
// load -> four corner forces -> net force and pressure centroid, anywhere on a tile, with
// and without an inset; superposition of loads; features of whole frames.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "niw/floor/features.hpp"
#include "niw/floor/geometry.hpp"

using niw::floor::Geometry;
using niw::floor::Point;

namespace {

std::vector<float> frame_with(const Geometry& g, int r, int c, const std::array<double, 4>& f)
{
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()), 0.0f);
    for (int k = 0; k < 4; ++k)
        frame[static_cast<std::size_t>(g.sensor_index(r, c, k >> 1, k & 1))] = static_cast<float>(f[static_cast<std::size_t>(k)]);
    return frame;
}

}  // namespace

TEST(FloorGeometry, NiwFloorMatchesTheContract)
{
    const Geometry g = niw::floor::niw_floor();
    EXPECT_EQ(g.tiles(), 36);
    EXPECT_EQ(g.sensors(), 144);
    EXPECT_DOUBLE_EQ(g.width_m(), 6 * 0.3048);
    EXPECT_TRUE(g.valid());
    // Sensor (i, j) has index 12 i + j and sits at x = c p + b p, y = r p + a p.
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) {
            const int r = i / 2, a = i % 2, c = j / 2, b = j % 2;
            EXPECT_EQ(g.sensor_index(r, c, a, b), 12 * i + j);
            const Point p = g.sensor_position(12 * i + j);
            EXPECT_NEAR(p.x_m, c * 0.3048 + b * 0.3048, 1e-12);
            EXPECT_NEAR(p.y_m, r * 0.3048 + a * 0.3048, 1e-12);
        }
}

TEST(FloorGeometry, InsetMovesSensorsInward)
{
    Geometry g;
    g.inset_m = 0.02;
    const Point p00 = g.sensor_position(g.sensor_index(1, 2, 0, 0));
    const Point p11 = g.sensor_position(g.sensor_index(1, 2, 1, 1));
    EXPECT_NEAR(p00.x_m, 2 * 0.3048 + 0.02, 1e-12);
    EXPECT_NEAR(p00.y_m, 1 * 0.3048 + 0.02, 1e-12);
    EXPECT_NEAR(p11.x_m, 3 * 0.3048 - 0.02, 1e-12);
    EXPECT_NEAR(p11.y_m, 2 * 0.3048 - 0.02, 1e-12);
}

TEST(FloorGeometry, ValidRefusesNonsense)
{
    Geometry g;
    g.inset_m = 0.1524;  // half the pitch: the four sensors would coincide
    EXPECT_FALSE(g.valid());
    g = Geometry{};
    g.pitch_m = NAN;
    EXPECT_FALSE(g.valid());
    g = Geometry{};
    g.rows = 0;
    EXPECT_FALSE(g.valid());
}

TEST(FloorGeometry, TileAtCoversTheFloorAndNothingElse)
{
    const Geometry g;
    EXPECT_EQ(g.tile_at({0.0, 0.0}), 0);
    EXPECT_EQ(g.tile_at({0.31, 0.0}), 1);
    EXPECT_EQ(g.tile_at({0.0, 0.31}), 6);
    EXPECT_EQ(g.tile_at({1.8287, 1.8287}), 35);
    EXPECT_EQ(g.tile_at({-0.001, 0.5}), -1);
    // The tiles are closed intervals: the floor's far edges belong to its last tiles.
    EXPECT_EQ(g.tile_at({0.5, g.depth_m()}), 31);
    EXPECT_EQ(g.tile_at({g.width_m(), 0.0}), 5);
    EXPECT_EQ(g.tile_at({0.5, 1.8289}), -1);
    EXPECT_EQ(g.tile_at({NAN, 0.5}), -1);
}

// The equilibrium round trip: a point load anywhere on any tile comes back as the same
// force at the same place (to float rounding of the corner values), with and without an
// inset; a load outside the sensors' rectangle (inside the tile, with an inset) too.
TEST(FloorEquilibrium, PointLoadRoundTrip)
{
    std::mt19937_64 rng(7);
    for (const double inset : {0.0, 0.015, 0.05}) {
        Geometry g;
        g.inset_m = inset;
        std::uniform_real_distribution<double> u(0.0, 1.0), force(1.0, 1500.0);
        for (int n = 0; n < 2000; ++n) {
            const int r = static_cast<int>(u(rng) * g.rows), c = static_cast<int>(u(rng) * g.cols);
            const Point at{(c + u(rng)) * g.pitch_m, (r + u(rng)) * g.pitch_m};
            const double f = force(rng);
            const auto corners = niw::floor::corner_forces(g, r, c, f, at);
            double sum = 0.0;
            for (double x : corners) sum += x;
            EXPECT_NEAR(sum, f, 1e-9 * f);
            const auto frame = frame_with(g, r, c, corners);
            const auto load = niw::floor::tile_load(g, r, c, frame);
            // Float corners: relative error ~6e-8 of the force, times the tile size.
            EXPECT_NEAR(load.force_n, f, 2e-7 * f) << "inset " << inset;
            EXPECT_NEAR(load.centroid.x_m, at.x_m, 1e-6) << "inset " << inset << " load " << n;
            EXPECT_NEAR(load.centroid.y_m, at.y_m, 1e-6) << "inset " << inset << " load " << n;
        }
    }
}

TEST(FloorEquilibrium, CornersCarryTheirShare)
{
    const Geometry g;
    // On a corner sensor, all of it; at the centre, a quarter each; on an edge's middle,
    // half on each of its two sensors.
    auto f = niw::floor::corner_forces(g, 0, 0, 100.0, {0.0, 0.0});
    EXPECT_NEAR(f[0], 100.0, 1e-12);
    EXPECT_NEAR(f[1] + f[2] + f[3], 0.0, 1e-12);
    f = niw::floor::corner_forces(g, 2, 3, 100.0, g.tile_centre(2, 3));
    for (double x : f) EXPECT_NEAR(x, 25.0, 1e-9);
    f = niw::floor::corner_forces(g, 2, 3, 100.0, {3.5 * g.pitch_m, 2 * g.pitch_m});
    EXPECT_NEAR(f[0], 50.0, 1e-9);
    EXPECT_NEAR(f[1], 50.0, 1e-9);
    EXPECT_NEAR(f[2] + f[3], 0.0, 1e-9);
}

TEST(FloorEquilibrium, OutsideTheSensorsTipsTheTile)
{
    Geometry g;
    g.inset_m = 0.03;
    // Between the tile's edge and its sensors: the far corners pull (negative).
    const auto f = niw::floor::corner_forces(g, 0, 0, 100.0, {0.01, 0.15});
    EXPECT_LT(f[1], 0.0);
    EXPECT_LT(f[3], 0.0);
    const auto load = niw::floor::tile_load(g, 0, 0, frame_with(g, 0, 0, f));
    EXPECT_NEAR(load.centroid.x_m, 0.01, 1e-6);
}

// Statics is linear: two loads on a tile give their sum at their force-weighted centroid.
TEST(FloorEquilibrium, LoadsSuperpose)
{
    Geometry g;
    g.inset_m = 0.01;
    const Point a{1.0, 0.4}, b{1.15, 0.55};  // both on tile (1, 3)
    const auto fa = niw::floor::corner_forces(g, 1, 3, 300.0, a);
    const auto fb = niw::floor::corner_forces(g, 1, 3, 100.0, b);
    std::array<double, 4> sum{};
    for (int k = 0; k < 4; ++k) sum[static_cast<std::size_t>(k)] = fa[static_cast<std::size_t>(k)] + fb[static_cast<std::size_t>(k)];
    const auto load = niw::floor::tile_load(g, 1, 3, frame_with(g, 1, 3, sum));
    EXPECT_NEAR(load.force_n, 400.0, 1e-4);
    EXPECT_NEAR(load.centroid.x_m, (300.0 * a.x_m + 100.0 * b.x_m) / 400.0, 1e-6);
    EXPECT_NEAR(load.centroid.y_m, (300.0 * a.y_m + 100.0 * b.y_m) / 400.0, 1e-6);
}

TEST(FloorEquilibrium, UnloadedTileCentroidIsItsCentre)
{
    const Geometry g;
    const std::vector<float> frame(144, 0.0f);
    const auto load = niw::floor::tile_load(g, 4, 1, frame);
    EXPECT_EQ(load.force_n, 0.0);
    EXPECT_DOUBLE_EQ(load.centroid.x_m, 1.5 * g.pitch_m);
    EXPECT_DOUBLE_EQ(load.centroid.y_m, 4.5 * g.pitch_m);
}

TEST(FloorFeatures, TotalCentreOfPressureAndTiles)
{
    const Geometry g;
    std::vector<double> acc(144, 0.0);
    const struct {
        int r, c;
        double f;
        Point at;
    } loads[] = {{0, 0, 200.0, {0.1, 0.2}}, {3, 4, 500.0, {1.3, 1.0}}, {5, 5, 50.0, {1.7, 1.8}}};
    double fx = 0.0, fy = 0.0, ft = 0.0;
    for (const auto& l : loads) {
        const auto f = niw::floor::corner_forces(g, l.r, l.c, l.f, l.at);
        for (int k = 0; k < 4; ++k) acc[static_cast<std::size_t>(g.sensor_index(l.r, l.c, k >> 1, k & 1))] += f[static_cast<std::size_t>(k)];
        ft += l.f;
        fx += l.f * l.at.x_m;
        fy += l.f * l.at.y_m;
    }
    std::vector<float> frame(acc.begin(), acc.end());
    niw::floor::Features feat(g);
    niw::floor::compute_features(g, frame, feat);
    EXPECT_NEAR(feat.total_n, 750.0, 1e-3);
    EXPECT_NEAR(feat.centre_of_pressure.x_m, fx / ft, 1e-6);
    EXPECT_NEAR(feat.centre_of_pressure.y_m, fy / ft, 1e-6);
    for (const auto& l : loads) {
        const auto& t = feat.tiles[static_cast<std::size_t>(g.tile_index(l.r, l.c))];
        EXPECT_NEAR(t.force_n, l.f, 1e-3);
        EXPECT_NEAR(t.centroid.x_m, l.at.x_m, 1e-6);
        EXPECT_NEAR(t.centroid.y_m, l.at.y_m, 1e-6);
    }
    EXPECT_EQ(feat.tiles[1].force_n, 0.0);
}

// A tile with zero net force (one corner pushes, one pulls: a tipping tile with an inset)
// has no centroid but still a moment; the floor's centre of pressure keeps it.
TEST(FloorFeatures, CentreOfPressureKeepsMomentsOfBalancedTiles)
{
    const Geometry g;
    std::vector<float> frame(144, 0.0f);
    frame[static_cast<std::size_t>(g.sensor_index(0, 0, 0, 0))] = 100.0f;  // (0, 0)
    frame[static_cast<std::size_t>(g.sensor_index(2, 2, 0, 0))] = 10.0f;   // tile (2, 2): +10 at
    frame[static_cast<std::size_t>(g.sensor_index(2, 2, 0, 1))] = -10.0f;  // x0, -10 at x0 + p
    niw::floor::Features feat(g);
    niw::floor::compute_features(g, frame, feat);
    EXPECT_NEAR(feat.total_n, 100.0, 1e-9);
    // Moments: 100 N at x = 0, and the couple -10 N x p: x = -0.1 p.
    EXPECT_NEAR(feat.centre_of_pressure.x_m, -0.1 * g.pitch_m, 1e-7);
}

TEST(FloorFeatures, UnloadedFloorAndBadValues)
{
    const Geometry g;
    std::vector<float> frame(144, 0.0f);
    niw::floor::Features feat(g);
    niw::floor::compute_features(g, frame, feat);
    EXPECT_EQ(feat.total_n, 0.0);
    EXPECT_DOUBLE_EQ(feat.centre_of_pressure.x_m, g.width_m() / 2);
    EXPECT_DOUBLE_EQ(feat.centre_of_pressure.y_m, g.depth_m() / 2);
    // NaN or Inf in a raw frame: that tile carries nothing, nothing else is poisoned.
    frame[0] = NAN;
    frame[13] = 50.0f;  // tile (0, 0) too
    frame[50] = INFINITY;
    frame[100] = 30.0f;
    compute_features(g, frame, feat);
    EXPECT_TRUE(std::isfinite(feat.total_n));
    EXPECT_NEAR(feat.total_n, 30.0, 1e-9);
    EXPECT_EQ(feat.tiles[0].force_n, 0.0);
    EXPECT_TRUE(std::isfinite(feat.centre_of_pressure.x_m));
    EXPECT_TRUE(std::isfinite(feat.centre_of_pressure.y_m));
    std::vector<float> short_frame(143, 0.0f);
    EXPECT_THROW(compute_features(g, short_frame, feat), std::invalid_argument);
}
