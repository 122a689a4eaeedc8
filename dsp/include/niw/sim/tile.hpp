// A simulated vibrotactile floor tile and its actuator (test material for seed section 4):
// a voice-coil actuator (a resonant second-order high-pass and a first-order coil
// low-pass) driving a few damped plate modes. A load on the tile (a user standing on it)
// adds a share of the user's mass to every mode, which lowers the modal frequencies as
// 1/sqrt(1 + added/moving mass) and the modal peaks with them, and adds damping in
// proportion to the load (the body is a damper). Each mode is the driving-point velocity
// response g w0 s / (s^2 + 2 zeta w s + w^2); every analogue section is discretised by the
// bilinear transform prewarped at its own frequency.
#pragma once

#include <vector>

namespace niw::sim {

struct TileMode {
    double freq_hz;  // unloaded
    double damping;  // unloaded damping ratio
    double gain;     // relative strength at the driving point
};

struct TileParams {
    double rate_hz = 48000.0;
    double actuator_hz = 35.0;       // the actuator's suspension resonance
    double actuator_q = 0.8;
    double coil_lowpass_hz = 1500.0;
    std::vector<TileMode> modes = {
        {85.0, 0.10, 1.0}, {190.0, 0.09, 0.8}, {340.0, 0.08, 0.7}, {560.0, 0.09, 0.6}, {900.0, 0.10, 0.5}};
    double direct = 0.4;             // a broadband (mass-like) share, which keeps antiresonances shallow
    double moving_mass_kg = 12.0;    // the tile's own share of every mode
    double coupled_fraction = 0.08;  // of the user's mass (load / g) that moves with the tile
    double damping_per_kn = 0.10;    // damping ratio added per kN of load
};

// Why parameters are refused, or nullptr.
const char* validate(const TileParams& p);

// The modes at a load (N >= 0): frequency and damping after the shift.
std::vector<TileMode> loaded_modes(const TileParams& p, double load_n);

// The tile's impulse response (velocity at the actuator per unit drive), `seconds` long.
// Throws std::invalid_argument for bad parameters or a negative or non-finite load.
std::vector<double> tile_impulse_response(const TileParams& p, double load_n, double seconds);

}  // namespace niw::sim
