// The pavement's second simulator (seed section 6; docs/pavement-slabs.md): a slab of other
// physics than the modal one (pavement_slab.hpp), to judge the localizer on data it was not
// developed on. Finite differences of a Kirchhoff thin plate on an irregular outline (a
// polygon mask, simply supported there), with a smooth random stiffness and density field,
// expansion joints (lines of much reduced bending stiffness: hinges that reflect part of a
// wave), an optional elastic subgrade (Winkler), and damping that rises with frequency.
//
// The equation, per unit area: m w_tt + 2 sigma0 m w_t - 2 sigma1 m_mean lap(w_t)
// + lap(D lap(w)) + k_f w = f, so that a mode of wavenumber beta decays at sigma0 + sigma1
// beta^2 = sigma0 + (eta / 2) omega (loss factor eta; sigma1 = eta kappa / 2, kappa =
// sqrt(D / m)). The scheme is Bilbao's explicit one (Numerical Sound Synthesis, 2009, ch.
// 12): centred second differences in time, the 5-point Laplacian twice in space, the
// sigma1 term by a backward difference. Mass, damping and stiffness operators are
// symmetric, so the discrete plate is exactly reciprocal: the response at B to a force at A
// equals the response at A to the same force at B. Rendering uses that: one run per
// sensor, with a band-limited impulse at the sensor, records the acceleration at every
// strike's position; each strike's recording is its force convolved with those.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "niw/sim/pavement_slab.hpp"

namespace niw::sim {

// A line of reduced coupling: the bending stiffness of the grid nodes within half a grid
// step of the segment a-b is multiplied by `stiffness_ratio`.
struct PlateJoint {
    Point2 a, b;
    double stiffness_ratio = 0.05;
};

// Area coordinates as in pavement_walk.hpp (monitored area x 0..width, y 0..depth, the
// boundary y = 0).
struct PlateParams {
    // The slab's outline (a simple polygon, any orientation). Empty: the default, an
    // irregular hexagon about the seed's 2.5 m x 3 m area.
    std::vector<Point2> outline;
    double thickness_m = 0.08;
    double youngs_pa = 30e9;
    double poisson = 0.2;
    double density_kg_m3 = 2400.0;
    double loss_factor = 0.02;          // eta: the frequency-proportional part of the decay
    double support_decay_per_s = 8.0;   // sigma0: every frequency (edge and subgrade losses)
    double subgrade_n_m3 = 0.0;         // Winkler modulus k_f (N/m^3); 0: none
    // Relative standard deviation of stiffness and density (log-normal, independent smooth
    // fields with correlation length `field_scale_m`) and their seed.
    double inhomogeneity = 0.1;
    double field_scale_m = 0.6;
    std::uint64_t field_seed = 1;
    std::vector<PlateJoint> joints;
    // Simulated band: up to max_hz (also at most 0.45 x the output rate and where the
    // bending wavelength is still 6 thicknesses: beyond that Kirchhoff's plate is too fast).
    double max_hz = 1000.0;
    double points_per_wavelength = 8.0;  // at max_hz on the slowest part of the slab
    double courant = 0.9;                // fraction of the stability limit used as the step (> 1: unstable; for tests)
    double ring_s = 0.0;                 // how long a strike is followed; 0: 60 dB of sigma0, at most 1.2 s
};

// The finite-difference grid: the state of one run. Public for the tests (energy,
// stability); PlateSlab below is what renders recordings.
class PlateGrid {
public:
    explicit PlateGrid(const PlateParams& p);

    double spacing_m() const { return h_; }
    double step_s() const { return k_; }
    double max_hz() const { return f_max_; }
    // The step's stability limit (the scheme's CFL-like bound, Gershgorin over the grid).
    double stable_step_s() const { return k_limit_; }
    std::size_t nodes_inside() const { return inside_; }
    int nx() const { return nx_; }
    int ny() const { return ny_; }
    bool on_plate(double x_m, double y_m) const;
    // Grid node (ix, iy) sits at (origin_x + ix h, origin_y + iy h); node_inside: on the
    // plate (the simply supported edge lies on the first node outside).
    double origin_x_m() const { return x0_; }
    double origin_y_m() const { return y0_; }
    bool node_inside(int ix, int iy) const { return mask_[static_cast<std::size_t>(iy) * nx_ + ix] != 0.0f; }
    // Mean bending stiffness over mass (m^2/s): the bending wave's phase speed is
    // sqrt(omega kappa), its group speed twice that.
    double kappa() const { return kappa_mean_; }

    void clear();
    // Adds a force (N) at a point for the next step (bilinearly spread over four nodes).
    void push(double x_m, double y_m, double force_n);
    void step();
    // Displacement (m) at a point, bilinear; acceleration over the last step (m/s^2).
    double displacement(double x_m, double y_m) const;
    double acceleration(double x_m, double y_m) const;
    // The scheme's conserved energy (J) when there is no damping: kinetic plus potential
    // between the last two steps.
    double energy() const;

    struct Stencil {
        std::size_t i[4];
        float w[4];
    };
    Stencil stencil(double x_m, double y_m) const;
    double read(const Stencil& s) const;       // at the newest step
    double read_prev(const Stencil& s) const;  // one step before
    double read_prev2(const Stencil& s) const;

private:
    void laplacian(const std::vector<float>& in, std::vector<float>& out) const;

    PlateParams p_;
    double h_ = 0.0, k_ = 0.0, k_limit_ = 0.0, f_max_ = 0.0, x0_ = 0.0, y0_ = 0.0;
    double kappa_mean_ = 0.0, m_mean_ = 0.0, sigma1_ = 0.0;
    int nx_ = 0, ny_ = 0;  // including a border of two empty nodes
    std::size_t inside_ = 0;
    std::vector<float> mask_, stiff_, mass_;  // D (0 outside), m per node
    std::vector<float> c_damp_, c_stiff_, c_sub_, c_force_;  // per-node update coefficients
    std::vector<float> w_, w1_, w2_, force_;  // w_ newest, w1_ one step older, w2_ two
    std::vector<float> lap_, lap1_, v_;       // lap(w_), lap(w1_), D lap(w_)
    float a0_ = 0.0f, a1_ = 0.0f;             // 1 / (1 + sigma0 k), (1 - sigma0 k)
    bool forced_ = false;
};

class PlateSlab {
public:
    PlateSlab(const PlateParams& p, std::span<const Point2> sensors, double rate_hz);

    // One recording and its strikes: `out` interleaved (frame f, sensor s at f * sensors +
    // s), frames at t = f / rate; accelerations (m/s^2 times `gain`) added.
    struct Job {
        std::span<const Strike> strikes;
        std::span<float> out;
        double gain = 1.0;
    };
    // All jobs at once: one grid run per sensor whatever the number of strikes.
    void add_strikes(std::span<const Job> jobs) const;
    void add_strike(const Strike& s, std::span<float> out, double gain = 1.0) const;

    bool on_plate(double x_m, double y_m) const { return grid_.on_plate(x_m, y_m); }
    std::size_t sensors() const { return sensors_.size(); }
    double rate_hz() const { return rate_; }
    const PlateGrid& grid() const { return grid_; }
    double ring_s() const { return ring_s_; }

private:
    PlateParams p_;
    std::vector<Point2> sensors_;
    double rate_ = 0.0, ring_s_ = 0.0;
    mutable PlateGrid grid_;
};

// The default outline: an irregular hexagon around the seed's area.
std::vector<Point2> default_plate_outline();

}  // namespace niw::sim
