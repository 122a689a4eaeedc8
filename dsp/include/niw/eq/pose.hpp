// A tile's pose from its own sensors (seed section 4, last paragraph): tilt and
// deflection from the tile's accelerometer, refined by its four corner force sensors.
//
// Conventions: deflection is downward, metres, 0 when unloaded (the sensors are tared);
// slopes are dz/dx and dz/dy of the tile's surface (z up), so a tile sinking on its +x
// side has a negative slope_x. The accelerometer's axes are the tile's; at rest it reads
// (g slope_x, g slope_y, g), and a_z = g - (deflection)''.
//
// Tilt: gravity by a second-order low-pass of the accelerometer (slopes a_x / a_z); the
// force sensors give the fast part (corner deflections F_i / k_corner, a plane through
// them); fused by a complementary pair at the same crossover.
//
// Deflection, the integration techniques compared (displacement()):
//   naive             trapezoidal double integration of a_z - g0 (g0: the mean of the first
//                     half second, at rest): drifts with any bias and with the noise's
//                     random walk
//   highpass          band-limited double integration: a second-order high-pass before
//                     and after each integration (drift removal that runs live)
//   frequency_domain  offline: the whole record's spectrum divided by -w^2 inside
//                     [drift_hz, rate/4], zero outside
//   detrended         offline: naive double integration minus its least-squares quadratic
//   force_only        live: total force / stiffness (what the force sensors alone give)
//   force_fused       live: the force sensors' static deflection (total force / stiffness)
//                     below the crossover, the band-limited double integral above it
//
// Measured on the simulated tile (niw/sim/tile_pose.hpp; tests/unit/test_eq_pose.cpp
// prints the table): a footstep's deflection is mostly quasi-static, which no
// accelerometer sees; the noise's double integral dominates below a few hertz, so the
// force sensors carry the estimate and the accelerometer only its fast part.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace niw::eq {

struct PoseConfig {
    double rate_hz = 1000.0;
    double gravity_lowpass_hz = 1.0;   // tilt from the accelerometer below this
    double drift_hz = 1.0;             // the integrations' high-pass
    double crossover_hz = 10.0;        // force sensors below, accelerometer above
    double stiffness_n_per_m = 2.0e6;  // the tile's support, all four corners together
    double span_m = 0.3048;            // between the force sensors along x and along y
    double g = 9.81;
};

// Why a configuration is refused, or nullptr.
const char* validate(const PoseConfig& c);

enum class Integration { naive, highpass, frequency_domain, detrended, force_only, force_fused };
const char* integration_name(Integration m);
inline constexpr Integration kIntegrations[] = {Integration::naive, Integration::highpass, Integration::frequency_domain,
                                                Integration::detrended, Integration::force_only,
                                                Integration::force_fused};

// The tile's deflection over a whole record: accel_z (m/s^2, the accelerometer's z axis,
// gravity included), and for the force methods the corner forces' sum (N), same length.
// Throws std::invalid_argument.
std::vector<double> displacement(std::span<const double> accel_z, std::span<const double> total_force_n,
                                 const PoseConfig& c, Integration method);

struct Pose {
    double slope_x = 0.0, slope_y = 0.0;  // fused tilt
    double deflection_m = 0.0;            // force_fused
    double accel_slope_x = 0.0, accel_slope_y = 0.0;  // the accelerometer's alone
    double force_slope_x = 0.0, force_slope_y = 0.0;  // the force sensors' alone
};

// The live estimator: one sample at a time, no allocation. Forces in corner order
// (a, b) = 00, 01, 10, 11 (docs/formats.md, the floor: b along x, a along y).
class TilePoseEstimator {
public:
    explicit TilePoseEstimator(const PoseConfig& c);
    const Pose& update(const std::array<double, 3>& accel, const std::array<double, 4>& forces_n);
    const Pose& pose() const { return pose_; }

    // A second-order section with its state (the estimator's filters, and displacement()'s).
    struct Section {
        double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
        double run(double x)
        {
            const double y = b0 * x + z1;
            z1 = b1 * x - a1 * y + z2;
            z2 = b2 * x - a2 * y;
            return y;
        }
    };

private:
    PoseConfig c_;
    Section lp_ax_, lp_ay_, lp_az_;  // gravity
    Section lp_tx_, lp_ty_;          // the accelerometer-minus-force tilt, slow part
    Section hp_a_, hp_v_, hp_x_;     // band-limited double integration
    Section lp_def_;                 // complementary deflection
    double v_ = 0, x_ = 0, prev_a_ = 0, prev_v_ = 0;
    bool primed_ = false;
    double g0_ = 0;
    Pose pose_;
};

}  // namespace niw::eq
