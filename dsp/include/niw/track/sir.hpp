// Tracking a pedestrian's feet from the floor's force frames with the SIR particle filter
// of seed section 3 (Algorithm 1): the 19-dimensional state of 3.1 (each foot's midpoint
// and heading, their velocities now and one step back, and the contact pair beta), the
// observation model H of 3.1.1 (one contact centroid per touched tile, body weight shared
// among them, corner forces by the tile's static equilibrium), the similarity S of 3.1.2,
// the postural priors, the hybrid dynamics 3.7-3.9 with the contact transitions of Figure
// 3.5, and roughening. Defaults are Table 3.2's values in SI units.
//
// Readings of the seed where its text is ambiguous, each documented at its parameter:
// beta_i in 3.7-3.8 gates the *swing* of foot i (the text: "phi_i is constant when there
// is contact"); Gamma_i scales the noise along and across the foot's heading; S of two
// zero readings (0/0) is 1 (both agree that nothing is there), negative readings count as
// 0; the body weight F is the frame's total force.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "niw/floor/geometry.hpp"

namespace niw::track {

// How a contact centroid reaches its tile's four corner sensors.
enum class CornerModel {
    equilibrium,       // bilinear weights: force and both moments exact (floor/geometry.hpp)
    inverse_distance,  // seed 3.1.1 as printed: f_i = F d_i^-1 / sum_j d_j^-1
};

struct SirConfig {
    int particles = 200;                 // N_s
    double initial_sigma_m = 0.04572;    // sigma_S for positions (4.572 cm)
    double initial_sigma_rad = 0.04572;  // sigma_S for headings (the same number, radians)
    double roughen_sigma_m = 3.048e-5;   // sigma_x, positions (0.003048 cm)
    double roughen_sigma_rad = 0.003048; // sigma_x, headings
    double stance_mean_m = 0.3048;       // postural prior on ||u_l - u_r||
    double stance_sigma_m = 0.3048;
    double angle_mean_rad = 0.0;         // postural prior on |theta_l - theta_r|
    double angle_sigma_rad = 1.5707963267948966;
    double noise_sigma_m = 0.003048;     // sigma_u = sigma_v of eta (0.3048 cm)
    double noise_sigma_rad = 0.003048;   // sigma_theta
    double gamma = 0.9;                  // longitudinal bias of Gamma
    double alpha = 0.55;                 // velocity mixing rate
    double delta = 0.55;                 // probability that beta does not change in a step
    // Gamma as printed in the seed, diag(cos th (g + s), sin th (g - s), 1) with
    // s = sqrt(1 - g^2), instead of the gains g + s along and g - s across the heading.
    bool literal_gamma = false;
    CornerModel corners = CornerModel::equilibrium;
    double body_weight_n = 0.0;  // F; 0: each frame's total measured force
    double start_force_n = 50.0; // the filter starts on the first frame carrying this much
    double default_dt_s = 0.05;  // step of the first frame (20 Hz, as in the seed)
    std::uint64_t seed = 1;

    // Improvements on the seed (issue 4), each off here and all on in improved().
    // 1. Gait-aware swing: a foot in the air while the other is on the floor is drawn
    //    towards its predicted landing, step_length_m ahead of the other foot along the
    //    walker's heading (the mean of the feet's headings) and step_width_m to its own
    //    side, through the velocity state: v <- alpha v + (1 - alpha) (landing - u) /
    //    swing_time_s, u <- u + v dt + noise of swing_sigma_m (per frame). Its heading
    //    turns towards the walker's. Without the other foot on the floor it drifts as in
    //    the seed (nothing to step from).
    bool gait_swing = false;
    double step_length_m = 0.65;
    double step_width_m = 0.12;
    double swing_time_s = 0.12;
    double swing_sigma_m = 0.02;
    // 2. Weights kept as logarithms (no underflow however sharp the prior), and
    //    systematic resampling only when the effective sample size 1 / sum w^2 falls below
    //    ess_fraction * particles; between resamplings the weights accumulate.
    bool log_weights = false;
    bool systematic_resampling = false;
    double likelihood_power = 1.0;  // weights use S^power (tempering; 1 in the seed)
    double reading_floor_n = 0.0;   // readings at or below this count as 0 (sensor noise)
    double ess_fraction = 0.5;
    // 3. Kinematic limits as a prior: the feet at most max_reach_m apart, and the left foot
    //    between min_width_m and max_width_m to the left of the right one (across the
    //    walker's heading); outside, a Gaussian fall-off of limit_sigma_m per metre.
    bool kinematic_limits = false;
    double max_reach_m = 1.0;
    double min_width_m = -0.02;
    double max_width_m = 0.45;
    double limit_sigma_m = 0.02;

    // 4. The estimate is the weighted mean of the cloud (per foot; contact by weighted
    //    majority) instead of the MAP particle.
    bool mean_estimate = false;
    // 5. Restart: after restart_after_s (0: never) with less than start_force_n on the
    //    floor the walker has left; the next loaded frame starts the filter afresh at its
    //    centre of pressure, heading towards the floor's centre.
    double restart_after_s = 0.0;
    // 6. Extended footprint: H puts a foot's load not on one point but spreads it over its
    //    sole, sole_length_m x sole_width_m centred on the foot's midpoint and along its
    //    heading, sampled at sole_samples points along it times 2 across; each touched
    //    tile gets the load and centroid of the samples on it. The body weight is shared
    //    among the samples on the floor (samples off the floor carry nothing). Off in
    //    improved() too: measured on cross walks at 20 Hz (sim seeds 1-6 x tracker seeds
    //    1-4) it did not help: with contact 0.25 -> 0.28 m, all frames 0.46 -> 0.47 m
    //    (the simulated load rolls heel to toe; a uniform sole does not model that).
    bool footprint = false;
    double sole_length_m = 0.26;
    double sole_width_m = 0.10;
    int sole_samples = 4;  // along the sole, 1 to kMaxSoleSamples
    static constexpr int kMaxSoleSamples = 8;
    // 8. Exit step (with gait_swing): on a frame with less than start_force_n on the
    //    floor, a foot in the air while the other is in contact off the floor swings to
    //    beside that foot (a closing step: the walker who has walked off the floor stops)
    //    instead of drifting as in the seed. With mean_estimate, a foot off the floor is
    //    then reported without contact (it touches no sensor). Cross walks at 20 Hz (sim
    //    seeds 1-6 x tracker seeds 1-4): all frames 0.46 -> 0.37 m, with contact 0.25 m
    //    either way, contact state right 71% -> 90%.
    bool exit_step = false;
    // 7. Contact persistence: 0 keeps Table 3.2's delta; otherwise the probability that
    //    beta does not change in a step, in place of delta.
    double contact_stay = 0.0;

    static SirConfig improved();  // Table 3.2 with every improvement on
};
const char* validate(const SirConfig& c);  // why it is refused, or nullptr

// Where the particles start (mu_S): the midpoint between the feet and the heading. Left
// is at +stance/2 to the left of the heading.
struct InitialPose {
    bool from_first_frame = true;  // centre on the first frame's centre of pressure
    double x_m = 0.9144, y_m = 0.9144, theta_rad = 0.0;
    double stance_m = 0.2;
};

struct FootEstimate {
    double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
    bool contact = false;
};

struct Estimate {
    std::array<FootEstimate, 2> feet;  // 0 left, 1 right
    double likelihood = 0.0;           // S of the MAP particle
    bool tracking = false;             // false until the first frame with force
};

enum class FrameStatus { ok, waiting, bad_width, not_finite, time_backwards };
const char* describe(FrameStatus s);

class SirTracker {
public:
    // Throws std::invalid_argument for a bad config or geometry.
    explicit SirTracker(const floor::Geometry& g, const SirConfig& c = {}, const InitialPose& init = {});

    // One SIR step on a force frame at time t_s (g.sensors() values, CONTRACTS.md order).
    // A frame of the wrong width, with a non-finite value or a time not after the last
    // frame's is skipped: the estimate stays and the status says why. Allocates nothing.
    FrameStatus update(double t_s, std::span<const float> frame);

    const Estimate& estimate() const { return estimate_; }
    void reset();  // back to the state before the first frame, same seed

    // The particle cloud (for display): 18 x N continuous states, columns
    // [x y th | dx dy dth | dx' dy' dth'] left then right; and the contact pairs.
    const Eigen::Matrix<double, 18, Eigen::Dynamic>& particles() const { return x_; }
    std::span<const std::uint8_t> contacts() const { return beta_; }
    const SirConfig& config() const { return config_; }

private:
    void initialise(std::span<const float> frame);
    double similarity(int particle, double body_n) const;
    double prior(int particle) const;
    void resample();
    void resample_systematic();
    double log_prior(int particle) const;
    void propagate(double dt);

    floor::Geometry g_;
    SirConfig config_;
    InitialPose init_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    std::uniform_real_distribution<double> uniform_{0.0, 1.0};

    Eigen::Matrix<double, 18, Eigen::Dynamic> x_, scratch_;
    std::vector<std::uint8_t> beta_, beta_scratch_;  // bit 0 left, bit 1 right in contact
    Eigen::VectorXd w_, cumulative_;  // w_: weights, or their logarithms with log_weights
    Eigen::VectorXd z_;          // the frame, negatives as 0
    Eigen::VectorXd zero_term_;  // per sensor: S's term when H predicts 0 there
    double zero_sum_ = 0.0;
    std::vector<floor::Point> sensor_pos_;
    Estimate estimate_;
    double last_t_ = 0.0;
    bool started_ = false;
    bool restarted_ = false;  // started once, then restarted after an empty floor
    double empty_s_ = 0.0;    // how long the floor has carried less than start_force_n
    bool empty_floor_ = false; // this frame carries less than start_force_n (exit_step)
};

}  // namespace niw::track
