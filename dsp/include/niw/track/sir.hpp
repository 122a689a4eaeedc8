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
//
// Improvements on the seed are switches in SirConfig, each off by default (the
// defaults are the faithful filter, draw for draw) and all on in SirConfig::improved():
// 1-8 refine the seed's filter's parts (sir_seed.cpp, sir_observe.cpp); 9-13 replace its
// motion by a walking cycle (sir_gait_motion.cpp, sir_gait_start.cpp), its foot by a
// rolling sole and S by a likelihood of the tiles' forces and moments (sir_observe.cpp).
// The filter is a loop over four swappable parts (niw/track/sir_parts.hpp); the switches
// name the parts (parts_of), and SirTracker takes any other assembly for an ablation.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Dense>

#include "niw/floor/geometry.hpp"
#include "niw/track/sir_parts.hpp"
#include "niw/track/tracker.hpp"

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

    // Improvements on the seed, each off here and all on in improved().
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
    double min_apart_m = 0.0;  // and the midpoints at least this far apart (the soles do not
                               // overlap), a fall-off of 1 cm; 0.12 in improved()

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

    // --- 9-13: the gait model and its companions. Measured figures: `niw sim
    // floor` walks, 0.57 N/sensor noise, 10 s, sim seeds 1-6 x tracker seeds 1-3 unless
    // said; RMS over the frames with a true foot in contact (Table 3.1 as `niw track`
    // scores it) and, in brackets, over the frames where a true foot carries >= 20 N on
    // the floor (a toe over the edge is not seen by the sensors). Contact RMS (m):
    //             faithful               improvements 1-8       improved()
    //             20 Hz       100 Hz     20 Hz      100 Hz      20 Hz       100 Hz
    //   cross     0.87 [0.84] 0.78 [0.74] 0.25 [0.21] 0.29 [0.26] 0.19 [0.11] 0.23 [0.17]
    //   diagonal  0.99 [0.97] 0.98 [0.95] 0.78 [0.74] 0.89 [0.83] 0.13 [0.14] 0.15 [0.15]
    //   turn      0.43 [0.39] 0.43 [0.38] 1.07 [0.94] 1.09 [0.94] 0.29 [0.20] 0.26 [0.18]
    //   stand     0.065       0.071       0.021       0.016       0.007       0.007
    // From a crossing's third footfall on (20 Hz) the feet are held to 0.7 cm (cross), 1.1
    // cm (diagonal) in stance and 6-9 cm in swing, labels right in every frame; the error
    // left is the first step or two of each crossing (one foot, partly beyond the edge,
    // nothing to step from: its heading and which foot it is are not seen; before the
    // first 50 N nothing is tracked) and the turn on the spot. See docs/tracking.md.
    //
    // 9. Gait model: the seed's dynamics (and gait_swing, exit_step, delta) replaced by a
    //    walking cycle. Each foot is in stance (it does not move; stance_roughen_m and
    //    stance_roughen_rad of roughening a frame at 20 Hz, as a diffusion, shrinking by
    //    1 + time seen in stance / stance_roughen_time_s: the kernel of a static
    //    parameter; a turn of the heading pivots about the foot's centre of pressure, which
    //    the frame pins down, not about its midpoint) or in swing. A foot lands with a
    //    stance duration drawn from N(stance_time_s, stance_time_sigma_s) (with probability
    //    stand_share: no end, it stands), roughened by stance_time_jitter_s a frame; when it
    //    has passed and the other foot is down the foot lifts off (a standing one at
    //    stand_liftoff_per_s). A lifted foot flies a minimum-jerk path lasting
    //    N(swing_duration_s, swing_duration_sigma_s) to a landing drawn as it lifts: one
    //    step ahead of the other foot, step_length_m (+- step_length_sigma_m) along the
    //    walker's heading and step_width_m (+- step_width_sigma_m) to its own side, heading
    //    the walker's plus toe-out (toe_out_rad +- step_heading_sigma_rad); or, with
    //    probability turn_share, a turning step: within turn_sigma_m of beside the other
    //    foot, heading +- turn_heading_sigma_rad. The walker's heading (one per particle) is
    //    that of the last step: along it less its sideways part, or for a short step the
    //    new foot's heading less its toe-out; the foot put down last points along it
    //    (+- toe_out_sigma_rad, a prior applied each frame; 0: off). After resampling a
    //    foot in the air gets a fresh landing and swing duration from their prior (nothing
    //    has seen them). A gap between frames is walked through in steps of at most 1.5
    //    default_dt_s; a frame reading next to nothing (below start_force_n and
    //    start_tile_n) is not weighed. The filter starts (and restarts) from the frame: a
    //    foot at the load (a tile drawn by its force) up to 0.6 of a stance after landing,
    //    the other a step behind about to lift off or already swinging, the walker heading
    //    for the floor's centre +- entry_heading_sigma_rad; or (3 in 10, unless the load is
    //    within 0.4 m of an edge, where walkers come in) both feet standing on the load. It
    //    also starts on a tile carrying start_tile_n (0: off). Its draws come from its own
    //    generator (xoshiro256**), the seed's filter keeps mt19937_64. Needs log_weights.
    //    Improvements 1-8 -> improved() (9-13): the table above.
    bool gait_model = false;
    double stance_time_s = 0.709;  // a typical gait: cadence 105 steps/min, stance 62%
    double stance_time_sigma_s = 0.04;
    double stance_time_jitter_s = 0.008;  // without (tracker seed 1): cross 0.16 -> 0.22 m, diagonal 0.18 -> 0.23 m
    double swing_duration_s = 0.434;
    double swing_duration_sigma_s = 0.03;
    double stand_share = 0.02;
    double stand_liftoff_per_s = 0.3;
    double toe_out_rad = 0.12;
    double toe_out_sigma_rad = 0.1;
    double step_length_sigma_m = 0.06;
    double step_width_sigma_m = 0.03;
    double step_heading_sigma_rad = 0.1;
    double turn_share = 0.1;
    double turn_sigma_m = 0.3;
    double turn_heading_sigma_rad = 0.8;
    double stance_roughen_m = 0.003;
    double stance_roughen_rad = 0.03;
    double stance_roughen_time_s = 0.1;
    double entry_heading_sigma_rad = 0.5;
    double start_tile_n = 0.0;
    // Robustness of the search (with gait_model): the tile likelihood's power rises
    // linearly from a tenth over anneal_s after a (re)start (the cloud stays wide while
    // the first, partial frames come in; without, tracker seeds 2-4: cross 0.21 -> 0.25 m,
    // diagonal 0.10 -> 0.12 m); frames closer than error_time_s share their
    // evidence (power x dt / error_time_s, 0: off; the model's errors are alike from one
    // frame to the next, so 100 Hz frames must not count five times what 20 Hz frames do:
    // at 100 Hz, sim seeds 1-6, tracker seed 1, contact RMS cross 0.26 -> 0.22 m,
    // diagonal 0.25 -> 0.13 m; no change at 20 Hz); a particle's labels swap at
    // label_flip_per_s (off: label groups do it better).
    double anneal_s = 0.0;
    double error_time_s = 0.0;
    double label_flip_per_s = 0.0;
    // 10. Rolling sole: H puts a stance foot's load on its sole as four pressure regions
    //     (heel, lateral midfoot, metatarsal heads, toes; each a 2 x 2 pattern with its
    //     region's spread, mirrored for the right foot), weighted by the stance phase (time
    //     since landing over the stance's duration): the centre of pressure rolls heel ->
    //     toe, ~0.19 m over a stance, as in gait analysis (the description the floor
    //     simulator follows, so on its walks the model is near exact: on real feet expect
    //     larger errors); past the stance (standing) the quiet-standing balance (centre of
    //     pressure at 41% of the foot). Off (point feet, the same H otherwise): cross 0.16
    //     -> 0.39 m, diagonal 0.18 -> 0.40 m (tracker seed 1).
    bool rolling_sole = false;  // needs gait_model (validate() refuses it without)
    // 11. Tile likelihood: instead of S, a Gaussian likelihood of each tile's net force and
    //     moments (the sums over its corners, which carry all that the tile tells: the
    //     floor is a set of plates in equilibrium), with the standard deviation tile_sigma_n
    //     on the force (tile_sigma_n * pitch / 2 on the moments) plus a model error of
    //     tile_kappa x the force and tile_model_m x the force on the moments. The load on
    //     each foot is not a fixed share of body weight but solved per particle in closed
    //     form (least squares for the two loads, 2 x 2): a foot in stance on the floor
    //     carries at least min_load_n and no foot more than load_cap body weights (given, or
    //     the largest total seen, at least typical_body_n); with load_prior_sigma > 0 a
    //     stance foot's load is expected to follow the vertical force of gait over its
    //     stance (the double hump: peaks 1.1 body weights, valley 0.74), +- that many body
    //     weights (the body weight followed as the mean force on the floor): it says how
    //     much of a foot is off the floor at an edge, and how the load passes from foot to
    //     foot in double support. tile_power tempers the likelihood (likelihood_power stays
    //     S's). With the gait model and rolling sole, S^50 in its place measured about the
    //     same on cross (0.165 vs 0.163 m) and worse on diagonal and turn (0.21 vs 0.18,
    //     0.36 vs 0.30 m, tracker seed 1); without the load prior: turn 0.30 -> 0.32 m.
    bool tile_likelihood = false;
    double tile_sigma_n = 3.0;
    double tile_kappa = 0.05;
    double tile_model_m = 0.01;
    double tile_power = 1.0;
    double min_load_n = 35.0;
    double load_cap = 1.3;
    double typical_body_n = 700.0;
    double load_prior_sigma = 0.0;
    // 12. Landing proposal (with gait_model; 0: off): a foot landing in a frame takes, with
    //     this probability, its landing from the frame rather than from its prior: a tile
    //     that gained load since the last frame and is not under the other foot, drawn by
    //     the load gained, at the centre of pressure of it and its gaining neighbours less
    //     the heel's offset, +- proposal_sigma_m; the weight is corrected by prior /
    //     proposal (the mixture's density), so the filter stays a proper SIR. Off: turn
    //     0.30 -> 0.67 m, cross 0.16 -> 0.21 m (tracker seed 1).
    double landing_proposal = 0.0;
    double proposal_sigma_m = 0.04;
    // 13. Label groups (with gait_model): on a (re)start half the particles call the loaded
    //     foot left, half right, and each half is resampled on its own (its share of the
    //     weight kept), so the two readings are weighed against each other until one falls
    //     below group_drop of the weight; the estimate is the heavier half's (the one shown
    //     keeps it until the other weighs 4 times as much). From a crossing's third
    //     footfall on, diagonal: labels right 99.3% -> 100% of the frames, stance RMS 6.9 ->
    //     1.1 cm; over all the frames it costs a little (contact RMS, tracker seeds 2-4:
    //     cross 0.19 -> 0.21 m, diagonal 0.08 -> 0.10 m): the first steps stay ambiguous.
    bool label_groups = false;
    double group_drop = 1e-4;

    // The gait model's other constants, named (the values it was measured with):
    double min_duration_share = 0.3;   // a stance or swing drawn lasts at least this share of its mean
    double gain_sigmas = 4.0;          // a tile gains load (or, at the start, carries it) above this many tile_sigma_n
    double start_stance_share = 0.6;   // at a (re)start the loaded foot landed up to this share of a stance ago,
    double start_stand_share = 0.3;    // or this often both feet stand on the load,
    double start_edge_m = 0.4;         // unless the load is this near an edge (where walkers come in);
    double start_spread_m = 0.05;      // the load's centre is that of the part on the floor: a foot this far off,
    double start_lift_s = 0.25;        // and the foot behind lifts within this of the other's landing
    double max_step_dt = 1.5;          // a gap between frames is walked in steps of at most this x default_dt_s
    double anneal_from = 0.1;          // the tempered power rises from this share over anneal_s
    double group_show_ratio = 4.0;     // the group shown keeps the estimate until the other weighs this many times as much
    double body_follow_s = 3.0;        // the body weight is followed over this long
    double standing_load_sigma = 0.3;  // a standing foot's load prior is at least this many body weights wide
    double short_step_m = 0.3;         // a shorter step turns: the walker's heading from the foot's, not the step's
    double apart_sigma_m = 0.01;       // the fall-off of min_apart_m

    // Table 3.2 with the improvements on: 1-8 as before (1 and 8 superseded by 9) and 9-13,
    // 5000 particles, tile_power 0.5, step_length_m 0.6, min_apart_m 0.12, anneal_s 0.5,
    // label groups (group_drop 1e-8), entry_heading_sigma_rad 0.2, load_prior_sigma 0.3,
    // landing_proposal 0.3 (proposal_sigma_m 0.015), start_tile_n 30, error_time_s 0.05.
    static SirConfig improved();
};
const char* validate(const SirConfig& c);  // why it is refused, or nullptr

// Where the particles start (mu_S): the midpoint between the feet and the heading. Left
// is at +stance/2 to the left of the heading.
struct InitialPose {
    bool from_first_frame = true;  // centre on the first frame's centre of pressure
    double x_m = 0.9144, y_m = 0.9144, theta_rad = 0.0;
    double stance_m = 0.2;
};


class SirTracker final : public FeetTracker {
public:
    // Throws std::invalid_argument for a bad config or geometry. The parts are the ones the
    // config's switches name (parts_of), or given (an ablation: one part swapped).
    explicit SirTracker(const floor::Geometry& g, const SirConfig& c = {}, const InitialPose& init = {});
    SirTracker(const floor::Geometry& g, const SirConfig& c, const SirParts& parts, const InitialPose& init = {});
    ~SirTracker() override;
    SirTracker(const SirTracker&) = delete;  // (its parts hold references to its config)
    SirTracker& operator=(const SirTracker&) = delete;

    // One SIR step on a force frame at time t_s (g.sensors() values, docs/formats.md order).
    // A frame of the wrong width, with a non-finite value or a time not after the last
    // frame's is skipped: the estimate stays and the status says why. Allocates nothing.
    FrameStatus update(double t_s, std::span<const float> frame) override;

    const Estimate& estimate() const override { return estimate_; }
    void reset() override;  // back to the state before the first frame, same seed

    // The particle cloud (for display): 18 x N continuous states, columns
    // [x y th | dx dy dth | dx' dy' dth'] left then right; and the contact pairs.
    const Eigen::Matrix<double, 18, Eigen::Dynamic>& particles() const { return cloud_.x; }
    std::span<const std::uint8_t> contacts() const { return cloud_.beta; }
    const SirConfig& config() const { return config_; }
    const SirParts& parts() const { return parts_; }

private:
    void weigh(int& best, double& best_w, double& best_s);
    void start(std::span<const float> frame);

    floor::Geometry g_;
    SirConfig config_;
    SirParts parts_;
    InitialPose init_;
    SirRandom rng_;
    SirCloud cloud_;
    SirFrame frame_;
    struct Parts;  // the parts and what they share (sir.cpp)
    std::unique_ptr<Parts> p_;
    Estimate estimate_;
    double last_t_ = 0.0;
    bool started_ = false;
    bool restarted_ = false;  // started once, then restarted after an empty floor
    double empty_s_ = 0.0;    // how long the floor has carried less than start_force_n
    double since_start_s_ = 0.0;  // time since the filter (re)started
};

}  // namespace niw::track
