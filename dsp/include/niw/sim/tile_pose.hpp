// A tile under a user's feet, as its accelerometer and four corner force sensors see it
// (test material for the pose estimates of seed section 4, niw/eq/pose.hpp). The tile is
// a mass on four springs (its load cells) with viscous damping; the user steps on (heel
// impact, then the body's weight with a slow sway of load and centre of pressure), stands,
// steps off, and on again. The support reaction is shared between the corners by the
// centre of pressure (bilinear weights), which tilts the tile; the floor itself may be
// installed with a tilt. The accelerometer has white noise and a bias; the force sensors
// white noise and a common gain error. Integrated at 16 times the output rate.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace niw::sim {

struct TilePoseSimParams {
    double rate_hz = 1000.0;
    double seconds = 12.0;
    double tile_mass_kg = 12.0;
    double stiffness_n_per_m = 2.0e6;   // all four corners together
    double damping_ratio = 0.06;
    double span_m = 0.3048;
    double body_mass_kg = 70.0;
    double install_slope_x = 0.004, install_slope_y = -0.002;
    double accel_noise = 0.03;          // m/s^2 rms per sample
    double accel_bias = 0.05;           // m/s^2 on z
    double force_noise_n = 2.0;         // per sensor, rms
    double force_gain_error = 0.03;     // the sensors read this much high
    uint64_t seed = 1;
};

struct TilePoseRecord {
    std::vector<std::array<double, 3>> accel;   // m/s^2
    std::vector<std::array<double, 4>> forces;  // N, corners 00, 01, 10, 11
    std::vector<double> deflection_m;           // truth: mean corner deflection, downward
    std::vector<double> slope_x, slope_y;       // truth, installation tilt included
};

TilePoseRecord simulate_tile_pose(const TilePoseSimParams& p);

}  // namespace niw::sim
