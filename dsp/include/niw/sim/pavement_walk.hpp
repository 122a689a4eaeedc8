// The pavement simulator's scene (seed sections 6.1-6.2): the monitored area and
// its tiling (seed Figure 6.2), the eight accelerometers (Figure 6.1), walkers' steps
// towards, along and around the boundary (Figures 6.3-6.5), a tap at every tile corner
// for the footprint library, and the recordings they make on the slab with sensor noise.
//
// The seed's area is 2.5 m x 3 m in 6 lines (0.5 m deep, line 1 on the boundary). Its
// Figure 6.2 names tiles up to column 3 and counts 32 sampling points, which no full
// grid of 6 lines has; we use 4 columns of 0.625 m, so 7 x 5 = 35 corners, the count the
// issue's benchmark takes. The sensors sit, as in Figure 6.1, just beyond the boundary
// near line 1 on an arc of radius 2 m about the area's centre: about equidistant from it.
// Every random draw is a pure function of (seed, what, index): the same seed gives the
// same recording, byte for byte.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "niw/sim/pavement_slab.hpp"

namespace niw::sim {

struct PavementArea {
    int lines = 6;         // tile rows; corner rows 0..lines
    int cols = 4;          // tile columns; corner columns 0..cols
    double width_m = 2.5;  // x, along the boundary
    double depth_m = 3.0;  // y, away from it
    double tile_w() const { return width_m / cols; }
    double tile_d() const { return depth_m / lines; }
    Point2 corner(int row, int col) const { return {col * tile_w(), row * tile_d()}; }
    bool inside(double x_m, double y_m) const { return x_m >= 0 && x_m <= width_m && y_m >= 0 && y_m <= depth_m; }
    // The tile a step belongs to: the one containing it, or for a step outside the area
    // the nearest tile (the edge tile the seed observed such steps go to).
    void nearest_tile(double x_m, double y_m, int& row, int& col) const;
};

// Eight sensors on an arc of `radius_m` about the area's centre, from `first_deg` to
// `last_deg` (angles from +x; the defaults put them just beyond the boundary y = 0 and
// beside line 1).
std::vector<Point2> seed_sensors(const PavementArea& a, int count = 8, double radius_m = 2.0, double first_deg = -145.0,
                                 double last_deg = -35.0);

enum class Shoe { hard, soft };
std::string_view shoe_name(Shoe s);

// A shoe's nominal heel strike: hard soles (leather, heels) an impact peaking at 4 ms
// with a click, soft (sneakers) at 12 ms and no click.
StrikePulse nominal_pulse(Shoe s);

enum class WalkScript {
    towards,  // lanes walked straight at the boundary from 1 m behind line 6 to 0.5 m beyond it
    along,    // lanes along the boundary (lines 1-3), from 1 m beside the area to 1 m past it
    random,   // steps anywhere in the area and up to 0.7 m around it
    mixed,    // towards, along and random in turn (the default)
};
bool parse_walk_script(std::string_view name, WalkScript& out);
std::string_view walk_script_name(WalkScript s);

struct WalkParams {
    WalkScript script = WalkScript::mixed;
    int steps = 60;
    double cadence_steps_per_min = 105.0;
    double step_length_m = 0.6;
    double step_width_m = 0.14;  // left and right heels either side of the path
    double lead_in_s = 0.6;      // quiet before the first step
    double tail_s = 1.0;         // after the last
    double turn_pause_s = 0.8;   // between lanes
    double variation = 1.0;      // 1: placement sigma 3 cm, timing 2%, force 15%, rise time 10%
    // hard, soft, or alternate per lane (the default)
    enum class Shoes { hard, soft, alternate } shoes = Shoes::alternate;
};

// The shoe of a lane's steps: WalkParams::shoes, alternating per lane by default.
Shoe lane_shoe(const WalkParams& w, int lane);

struct StepTruth {
    double t_s = 0.0;
    double x_m = 0.0, y_m = 0.0;
    bool inside = false;
    int row = 0, col = 0;  // PavementArea::nearest_tile
    Shoe shoe = Shoe::hard;
    double peak_n = 0.0;
};

// The steps of a walk (times and positions; every step on the slab).
std::vector<StepTruth> walk_steps(const PavementArea& a, const SlabParams& slab, const WalkParams& w, std::uint64_t seed);

struct NoiseParams {
    // White Gaussian sensor noise, m/s^2 rms per sensor (a good IEPE accelerometer and
    // preamplifier over 4 kHz: ~1e-3 m/s^2).
    double rms_m_s2 = 1e-3;
};

// The recording: `seconds` of the sensors' accelerations at `rate_hz`, interleaved, in g
// (1.0 = 9.80665 m/s^2: the samples stay well inside +-1 for a float WAV), with noise.
std::vector<float> render(const PavementSlab& slab, std::span<const Strike> strikes, double seconds,
                          const NoiseParams& noise, std::uint64_t seed, std::uint64_t stream);

// Adds the white sensor noise of `render` (in g) to a recording: stream 0 is the walk's,
// 1, 2, ... the library's taps.
void add_sensor_noise(std::span<float> out, const NoiseParams& noise, std::uint64_t seed, std::uint64_t stream);

// Strikes for the steps (each step's pulse from its shoe, varied).
std::vector<Strike> step_strikes(std::span<const StepTruth> steps, const WalkParams& w, std::uint64_t seed);

// The footprint library's taps: one recording per corner and take, each `seconds` long
// with the tap at `lead_in_s`, with a nominal heel strike of `shoe` (varied like steps).
struct TapParams {
    Shoe shoe = Shoe::hard;
    int takes = 1;
    double seconds = 1.0;
    double lead_in_s = 0.2;
    double variation = 1.0;
};
struct Tap {
    int row = 0, col = 0, take = 0;
    Strike strike;
};
std::vector<Tap> corner_taps(const PavementArea& a, const TapParams& p, std::uint64_t seed);

constexpr double kStandardGravity = 9.80665;

}  // namespace niw::sim
