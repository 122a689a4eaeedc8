// The pavement simulator (seed section 6): bending waves in a slab under footsteps
// and the eight accelerometers that hear them. The slab is a thin (Kirchhoff) plate,
// rectangular with simply supported edges, whose response is the sum of its modes
// (modal synthesis): phi_mn(x, y) = sin(m pi x / a) sin(n pi y / b), omega_mn =
// sqrt(D / rho h) ((m pi / a)^2 + (n pi / b)^2), D = E h^3 / 12 (1 - nu^2) (Graff, Wave
// Motion in Elastic Solids, 4.3; Leissa, Vibration of Plates). The dispersion omega = k^2
// sqrt(D / rho h) is the bending wave's; every mode decays with a loss factor plus a
// frequency-independent support loss, so that a tap rings for a few tenths of a second
// and its wave reflects many times: the reverberant "chaotic cavity" the time-reversal
// method relies on (seed 6.1). A rectangle's modes are separable, so the monitored area
// sits off the plate's centre and the sides are incommensurate: no two points of the area
// share a response. The force of a heel strike is the impact transient, a smooth
// asymmetric bump (an alpha function, F = peak (t / rise) exp(1 - t / rise): its spectrum
// falls as f^-2 with no zeros, unlike a half-sine's), plus, for hard soles, a short click;
// the slow body-weight load (below ~20 Hz, under the accelerometers' band) is left out.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace niw::sim {

// Area coordinates: the monitored area spans x in [0, width], y in [0, depth]; y = 0 is
// the boundary (the forbidden side is y < 0), y grows away from it. The slab is a
// rectangle in the same coordinates.
struct SlabParams {
    double origin_x_m = -2.0, origin_y_m = -1.5;  // the plate's corner
    double length_x_m = 7.3, length_y_m = 6.5;    // a, b: incommensurate, area off-centre
    // A 12 cm concrete floor slab: bending wavelength ~2 m at 200 Hz, ~1.4 m at 400 Hz.
    double thickness_m = 0.12;
    double youngs_pa = 30e9;
    double poisson = 0.2;
    double density_kg_m3 = 2400.0;
    double loss_factor = 0.01;        // eta: each mode decays as exp(-eta omega t / 2) (concrete)
    double support_decay_per_s = 6.0; // + exp(-s t) for every mode (edge and support losses)
};

// A heel strike's vertical force: F(t) = peak (t / rise) exp(1 - t / rise) for 0 <= t <=
// 10 rise (the peak at t = rise), plus click sin^2(pi t / click_duration) for 0 <= t <=
// click_duration (hard soles).
struct StrikePulse {
    double rise_s = 0.004;
    double peak_n = 500.0;
    double click_n = 0.0;
    double click_duration_s = 0.0008;
    double force_n(double t) const;
    double length_s() const;
};

// One force event on the slab: its start time and position (area coordinates).
struct Strike {
    double t_s = 0.0;
    double x_m = 0.0, y_m = 0.0;
    StrikePulse pulse;
};

struct Point2 {
    double x_m = 0.0, y_m = 0.0;
};

// The slab's modes below a frequency, evaluated at the sensors once; adds the
// accelerations a strike causes at the sensors to a recording.
class PavementSlab {
public:
    // Modes up to max_hz (default 0.45 rate: everything the recording can carry).
    PavementSlab(const SlabParams& p, std::span<const Point2> sensors, double rate_hz, double max_hz = 0.0);

    // Adds the strike's acceleration at every sensor (m/s^2 times `gain`) to `out`,
    // interleaved (frame f, sensor s at f * sensors + s), frames 0..frames-1 at t = f / rate.
    // Each mode is run until it has decayed by 90 dB or the recording ends.
    void add_strike(const Strike& s, std::span<float> out, double gain = 1.0) const;

    bool on_plate(double x_m, double y_m) const;
    std::size_t modes() const { return omega_.size(); }
    std::size_t sensors() const { return sensors_; }
    double rate_hz() const { return rate_; }
    // Bending wave speed (phase) and wavelength at a frequency.
    double phase_speed_m_s(double hz) const;
    double wavelength_m(double hz) const { return phase_speed_m_s(hz) / hz; }

private:
    double mode_shape(std::size_t mode, double x_m, double y_m) const;

    SlabParams p_;
    double rate_ = 0.0;
    double stiffness_ = 0.0;  // sqrt(D / rho h), m^2/s
    std::size_t sensors_ = 0;
    std::vector<int> m_, n_;
    std::vector<double> omega_, sigma_;  // rad/s, decay 1/s
    std::vector<double> at_sensor_;      // [mode * sensors + s]: phi at the sensor
};

}  // namespace niw::sim
