// A small synthetic floor for the floor tests and the pipeline benchmark: feet as point
// loads or as footprints (a grid of point loads), each spread over its tile's four corner
// sensors by static equilibrium (corner_forces), so every tile's net force and centroid
// are known exactly. A walker takes steps with stance and double support and rolls the
// pressure from heel to forefoot. Independent of the floor simulator (niw sim floor).
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "niw/floor/geometry.hpp"

namespace niw::floor::testing {

struct Load {
    Point at;
    double force_n = 0.0;
};

// Adds a point load to a frame of doubles (sensor forces); off the floor it is lost.
inline void add_load(const Geometry& g, std::span<double> frame, const Load& l)
{
    const int tile = g.tile_at(l.at);
    if (tile < 0 || !(l.force_n > 0.0)) return;
    const int r = tile / g.cols, c = tile % g.cols;
    const auto f = corner_forces(g, r, c, l.force_n, l.at);
    for (int k = 0; k < 4; ++k) frame[static_cast<std::size_t>(g.sensor_index(r, c, k >> 1, k & 1))] += f[static_cast<std::size_t>(k)];
}

// What one foot puts on each tile: force and first moments, so a test knows the centroid
// of any subset of its tiles.
struct TileTruth {
    double force_n = 0.0, mx = 0.0, my = 0.0;
};

struct Foot {
    bool footprint = true;   // false: one point load at the pressure centroid
    Point mid;               // the foot's midpoint
    double theta = 0.0;      // heading of heel -> toe
    double force_n = 0.0;
    double cop_along_m = 0.0;  // where the pressure peaks along the foot, from mid
};

// The point loads of a foot: a 26 x 10 cm footprint sampled every 2 cm, pressure a
// Gaussian (sd 6 cm) along the foot around cop_along_m, uniform across.
inline void foot_loads(const Foot& f, std::vector<Load>& out)
{
    out.clear();
    if (!(f.force_n > 0.0)) return;
    const double ca = std::cos(f.theta), sa = std::sin(f.theta);
    const auto place = [&](double along, double across) {
        return Point{f.mid.x_m + along * ca - across * sa, f.mid.y_m + along * sa + across * ca};
    };
    if (!f.footprint) {
        out.push_back({place(f.cop_along_m, 0.0), f.force_n});
        return;
    }
    double total = 0.0;
    for (int i = 0; i < 13; ++i)
        for (int j = 0; j < 5; ++j) {
            const double along = -0.12 + 0.02 * i, across = -0.04 + 0.02 * j;
            const double z = (along - f.cop_along_m) / 0.06;
            const double w = std::exp(-0.5 * z * z);
            out.push_back({place(along, across), w});
            total += w;
        }
    for (Load& l : out) l.force_n *= f.force_n / total;
}

// Tile truths of a foot's loads (tiles() entries), and its true pressure centroid.
inline Point foot_truth(const Geometry& g, const std::vector<Load>& loads, std::vector<TileTruth>& tiles)
{
    tiles.assign(static_cast<std::size_t>(g.tiles()), TileTruth{});
    double f = 0.0, mx = 0.0, my = 0.0;
    for (const Load& l : loads) {
        const int t = g.tile_at(l.at);
        if (t < 0) continue;
        TileTruth& tt = tiles[static_cast<std::size_t>(t)];
        tt.force_n += l.force_n;
        tt.mx += l.force_n * l.at.x_m;
        tt.my += l.force_n * l.at.y_m;
        f += l.force_n;
        mx += l.force_n * l.at.x_m;
        my += l.force_n * l.at.y_m;
    }
    return f > 0.0 ? Point{mx / f, my / f} : Point{};
}

// The centroid and force of a foot's tiles that carry at least `threshold`: what a
// contact made of those tiles must report.
inline Point thresholded(const std::vector<TileTruth>& tiles, double threshold, double& force, int& count)
{
    double mx = 0.0, my = 0.0;
    force = 0.0;
    count = 0;
    for (const TileTruth& t : tiles)
        if (t.force_n >= threshold) {
            force += t.force_n;
            mx += t.mx;
            my += t.my;
            ++count;
        }
    return force > 0.0 ? Point{mx / force, my / force} : Point{};
}

// A straight walk: `steps` footfalls alternating left (0) and right (1), step_m apart
// along `heading`, the two feet's lines lateral_m apart. Each stance lasts
// stance_fraction of a stride (two steps), so consecutive stances overlap (double
// support); force rises and falls over the first and last 12% of a stance and the
// pressure rolls from 8 cm behind the midpoint to 9 cm ahead of it.
struct Walk {
    Point start{0.2, 0.9};  // midpoint between the feet at the first footfall
    double heading = 0.0;
    double step_m = 0.55;
    double lateral_m = 0.12;
    double cadence_hz = 1.8;  // steps per second
    double stance_fraction = 0.62;
    double weight_n = 700.0;
    int steps = 4;
    bool footprint = true;
    double start_s = 0.1;

    double step_s() const { return 1.0 / cadence_hz; }
    double stance_s() const { return stance_fraction * 2.0 * step_s(); }
    double end_s() const { return start_s + (steps - 1) * step_s() + stance_s() + 0.1; }

    static double smooth(double x)
    {
        x = std::clamp(x, 0.0, 1.0);
        return x * x * (3.0 - 2.0 * x);
    }

    // The stance of `foot` (0 left, 1 right) under way at time t, or -1; its step index.
    int stance_at(int foot, double t) const
    {
        for (int n = foot; n < steps; n += 2) {
            const double t0 = start_s + n * step_s();
            if (t >= t0 && t < t0 + stance_s()) return n;
        }
        return -1;
    }

    Foot foot(int which, double t) const
    {
        Foot f;
        f.footprint = footprint;
        f.theta = heading;
        const int n = stance_at(which, t);
        if (n < 0) return f;
        const double phase = (t - (start_s + n * step_s())) / stance_s();
        const double ca = std::cos(heading), sa = std::sin(heading);
        const double along = n * step_m, across = which == 0 ? lateral_m / 2.0 : -lateral_m / 2.0;
        f.mid = {start.x_m + along * ca - across * sa, start.y_m + along * sa + across * ca};
        f.force_n = weight_n * smooth(phase / 0.12) * smooth((1.0 - phase) / 0.12);
        f.cop_along_m = -0.08 + 0.17 * phase;
        return f;
    }
};

// Sums feet into a float frame (the contract's order), through a double accumulator.
inline void render(const Geometry& g, std::span<const Foot> feet, std::vector<double>& acc,
                   std::vector<Load>& scratch, std::span<float> frame)
{
    acc.assign(static_cast<std::size_t>(g.sensors()), 0.0);
    for (const Foot& f : feet) {
        foot_loads(f, scratch);
        for (const Load& l : scratch) add_load(g, acc, l);
    }
    for (std::size_t i = 0; i < acc.size(); ++i) frame[i] = static_cast<float>(acc[i]);
}

}  // namespace niw::floor::testing
