// Features of a force frame (dsp/include/niw/floor/features.hpp) against point loads put
// on the sensors by static equilibrium: the floor's total force and centre of pressure,
// each tile's net force and pressure centroid; tiles holding NaN or Inf are ignored.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "niw/floor/features.hpp"
#include "niw/floor/geometry.hpp"
#include "test_floor_walk.hpp"

using niw::floor::Features;
using niw::floor::Geometry;
using niw::floor::Point;
using niw::floor::testing::Load;

namespace {

struct Expected {
    std::vector<double> force, mx, my;
    double total = 0.0, tx = 0.0, ty = 0.0;
};

// Random point loads anywhere on the floor, several per tile on some, into a frame; and
// what each tile and the floor must report.
std::vector<float> random_loads(const Geometry& g, std::mt19937& rng, int count, Expected& e)
{
    std::uniform_real_distribution<double> ux(0.0, g.width_m()), uy(0.0, g.depth_m()), uf(5.0, 400.0);
    std::vector<double> acc(static_cast<std::size_t>(g.sensors()), 0.0);
    e = Expected{};
    e.force.assign(static_cast<std::size_t>(g.tiles()), 0.0);
    e.mx = e.force;
    e.my = e.force;
    for (int i = 0; i < count; ++i) {
        const Load l{{ux(rng), uy(rng)}, uf(rng)};
        niw::floor::testing::add_load(g, acc, l);
        const auto t = static_cast<std::size_t>(g.tile_at(l.at));
        e.force[t] += l.force_n;
        e.mx[t] += l.force_n * l.at.x_m;
        e.my[t] += l.force_n * l.at.y_m;
        e.total += l.force_n;
        e.tx += l.force_n * l.at.x_m;
        e.ty += l.force_n * l.at.y_m;
    }
    return std::vector<float>(acc.begin(), acc.end());
}

void expect_features(const Geometry& g, const Features& f, const Expected& e, double tol_n, double tol_m)
{
    EXPECT_NEAR(f.total_n, e.total, tol_n);
    EXPECT_NEAR(f.centre_of_pressure.x_m, e.tx / e.total, tol_m);
    EXPECT_NEAR(f.centre_of_pressure.y_m, e.ty / e.total, tol_m);
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            const auto t = static_cast<std::size_t>(g.tile_index(r, c));
            EXPECT_NEAR(f.tiles[t].force_n, e.force[t], tol_n) << "tile " << r << "," << c;
            const Point want = e.force[t] > 0.0 ? Point{e.mx[t] / e.force[t], e.my[t] / e.force[t]} : g.tile_centre(r, c);
            EXPECT_NEAR(f.tiles[t].centroid.x_m, want.x_m, tol_m) << "tile " << r << "," << c;
            EXPECT_NEAR(f.tiles[t].centroid.y_m, want.y_m, tol_m) << "tile " << r << "," << c;
        }
}

}  // namespace

TEST(FloorFeatures, ManyPointLoadsGiveEachTilesForceAndCentroid)
{
    std::mt19937 rng(7);
    for (const double inset : {0.0, 0.02}) {
        Geometry g;
        g.inset_m = inset;
        // With an inset only loads inside the sensors' rectangles keep every corner >= 0;
        // equilibrium holds either way, so the features are exact regardless.
        Features f(g);
        for (int round = 0; round < 20; ++round) {
            Expected e;
            const auto frame = random_loads(g, rng, 1 + round * 3, e);
            niw::floor::compute_features(g, frame, f);
            // float frame: about 1e-7 relative per sensor.
            expect_features(g, f, e, 1e-3, 2e-6);
        }
    }
}

TEST(FloorFeatures, PointLoadOnATileCornerOrEdgeSplitsByEquilibrium)
{
    const Geometry g;
    const double p = g.pitch_m;
    // A load exactly on the corner shared by four tiles belongs to the one tile_at picks
    // (above in x and y), and all of it reaches that tile's corner sensor.
    std::vector<double> acc(144, 0.0);
    niw::floor::testing::add_load(g, acc, {{2 * p, 3 * p}, 500.0});
    std::vector<float> frame(acc.begin(), acc.end());
    Features f(g);
    niw::floor::compute_features(g, frame, f);
    const auto t = static_cast<std::size_t>(g.tile_index(3, 2));
    EXPECT_NEAR(f.tiles[t].force_n, 500.0, 1e-4);
    EXPECT_NEAR(f.tiles[t].centroid.x_m, 2 * p, 1e-7);
    EXPECT_NEAR(f.tiles[t].centroid.y_m, 3 * p, 1e-7);
    EXPECT_NEAR(f.total_n, 500.0, 1e-4);
    for (std::size_t k = 0; k < f.tiles.size(); ++k)
        if (k != t) {
            EXPECT_EQ(f.tiles[k].force_n, 0.0) << "tile " << k;
        }
}

TEST(FloorFeatures, NanAndInfTilesAreIgnoredTheRestExact)
{
    const Geometry g;
    std::mt19937 rng(11);
    Expected e;
    auto frame = random_loads(g, rng, 60, e);
    // Poison one corner of three tiles: each drops out whole; the others are untouched.
    const int bad[][2] = {{0, 0}, {2, 3}, {5, 5}};
    const float poison[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity()};
    for (int i = 0; i < 3; ++i) {
        const int r = bad[i][0], c = bad[i][1];
        frame[static_cast<std::size_t>(g.sensor_index(r, c, i & 1, 1))] = poison[i];
        const auto t = static_cast<std::size_t>(g.tile_index(r, c));
        e.total -= e.force[t];
        e.tx -= e.mx[t];
        e.ty -= e.my[t];
        e.force[t] = e.mx[t] = e.my[t] = 0.0;
    }
    Features f(g);
    niw::floor::compute_features(g, frame, f);
    expect_features(g, f, e, 1e-3, 2e-6);
    for (const auto& tl : f.tiles) {
        EXPECT_TRUE(std::isfinite(tl.force_n));
        EXPECT_TRUE(std::isfinite(tl.centroid.x_m) && std::isfinite(tl.centroid.y_m));
    }
}

TEST(FloorFeatures, FootprintOverSeveralTilesSumsToTheFootsCentroid)
{
    // A distributed foot (the test walker's footprint) across a tile corner: the tiles'
    // force-weighted centroids combine to the foot's pressure centroid.
    const Geometry g;
    niw::floor::testing::Foot foot;
    foot.mid = {2 * g.pitch_m + 0.02, 2 * g.pitch_m - 0.03};
    foot.theta = 0.7;
    foot.force_n = 650.0;
    std::vector<Load> loads;
    niw::floor::testing::foot_loads(foot, loads);
    std::vector<niw::floor::testing::TileTruth> tiles;
    const Point truth = niw::floor::testing::foot_truth(g, loads, tiles);
    std::vector<double> acc(144, 0.0);
    for (const Load& l : loads) niw::floor::testing::add_load(g, acc, l);
    std::vector<float> frame(acc.begin(), acc.end());
    Features f(g);
    niw::floor::compute_features(g, frame, f);
    double F = 0.0, mx = 0.0, my = 0.0;
    int loaded = 0;
    for (std::size_t t = 0; t < f.tiles.size(); ++t) {
        EXPECT_NEAR(f.tiles[t].force_n, tiles[t].force_n, 1e-3);
        if (tiles[t].force_n <= 0.0) continue;
        ++loaded;
        EXPECT_NEAR(f.tiles[t].centroid.x_m, tiles[t].mx / tiles[t].force_n, 1e-5);
        F += f.tiles[t].force_n;
        mx += f.tiles[t].force_n * f.tiles[t].centroid.x_m;
        my += f.tiles[t].force_n * f.tiles[t].centroid.y_m;
    }
    EXPECT_EQ(loaded, 4);
    EXPECT_NEAR(F, 650.0, 1e-3);
    EXPECT_NEAR(mx / F, truth.x_m, 1e-6);
    EXPECT_NEAR(my / F, truth.y_m, 1e-6);
    EXPECT_NEAR(f.centre_of_pressure.x_m, truth.x_m, 1e-6);
    EXPECT_NEAR(f.centre_of_pressure.y_m, truth.y_m, 1e-6);
}
