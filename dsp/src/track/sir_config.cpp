// The SIR filter's settings (niw/track/sir.hpp): what validate() refuses, the improved
// configuration of SirConfig::improved(), and the frame statuses' descriptions.
#include <cmath>

#include "niw/track/sir.hpp"

namespace niw::track {

namespace {

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }
bool nonnegative_finite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

const char* validate(const SirConfig& c)
{
    if (c.particles < 1 || c.particles > 10'000'000) return "particles: not 1 to 10000000";
    if (!nonnegative_finite(c.initial_sigma_m) || !nonnegative_finite(c.initial_sigma_rad))
        return "initial noise: not a finite sigma >= 0";
    if (!nonnegative_finite(c.roughen_sigma_m) || !nonnegative_finite(c.roughen_sigma_rad))
        return "roughening noise: not a finite sigma >= 0";
    if (!std::isfinite(c.stance_mean_m) || !positive_finite(c.stance_sigma_m)) return "stance prior: bad mean or sigma";
    if (!std::isfinite(c.angle_mean_rad) || !positive_finite(c.angle_sigma_rad)) return "angle prior: bad mean or sigma";
    if (!nonnegative_finite(c.noise_sigma_m) || !nonnegative_finite(c.noise_sigma_rad))
        return "dynamics noise: not a finite sigma >= 0";
    if (!(c.gamma > 0.0 && c.gamma < 1.0)) return "gamma: not in (0, 1)";
    if (!(c.alpha >= 0.0 && c.alpha <= 1.0)) return "alpha: not in [0, 1]";
    if (!(c.delta >= 0.0 && c.delta <= 1.0)) return "delta: not in [0, 1]";
    if (!nonnegative_finite(c.body_weight_n)) return "body weight: not a finite force >= 0";
    if (!nonnegative_finite(c.start_force_n) || !nonnegative_finite(c.start_tile_n)) return "start force: not a finite force >= 0";
    if (!positive_finite(c.default_dt_s)) return "default dt: not a positive time";
    if (!std::isfinite(c.step_length_m) || !std::isfinite(c.step_width_m)) return "step length or width: not finite";
    if (!positive_finite(c.swing_time_s)) return "swing time: not a positive time";
    if (!nonnegative_finite(c.swing_sigma_m)) return "swing noise: not a finite sigma >= 0";
    if (!nonnegative_finite(c.restart_after_s)) return "restart time: not a finite time >= 0";
    if (!positive_finite(c.likelihood_power) || !positive_finite(c.tile_power)) return "likelihood power: not a positive number";
    if (!nonnegative_finite(c.reading_floor_n)) return "reading floor: not a finite force >= 0";
    if (!(c.ess_fraction > 0.0 && c.ess_fraction <= 1.0)) return "ess fraction: not in (0, 1]";
    if (!positive_finite(c.max_reach_m) || !positive_finite(c.limit_sigma_m)) return "kinematic limits: bad reach or sigma";
    if (!std::isfinite(c.min_width_m) || !std::isfinite(c.max_width_m) || !(c.min_width_m < c.max_width_m))
        return "kinematic limits: stance width range empty";
    if (!positive_finite(c.sole_length_m) || !nonnegative_finite(c.sole_width_m)) return "sole: bad length or width";
    if (c.sole_samples < 1 || c.sole_samples > SirConfig::kMaxSoleSamples) return "sole samples: not 1 to 8";
    if (!(c.contact_stay >= 0.0 && c.contact_stay <= 1.0)) return "contact stay: not in [0, 1]";
    if (c.gait_model && !c.log_weights) return "gait model: needs log weights";
    if (!positive_finite(c.stance_time_s) || !nonnegative_finite(c.stance_time_sigma_s)) return "stance time: bad mean or sigma";
    if (!positive_finite(c.swing_duration_s) || !nonnegative_finite(c.swing_duration_sigma_s)) return "swing duration: bad mean or sigma";
    if (!(c.stand_share >= 0.0 && c.stand_share <= 1.0)) return "stand share: not in [0, 1]";
    if (!nonnegative_finite(c.stand_liftoff_per_s)) return "stand lift-off rate: not a finite rate >= 0";
    if (!std::isfinite(c.toe_out_rad) || !nonnegative_finite(c.toe_out_sigma_rad)) return "toe-out: not finite";
    if (!positive_finite(c.step_length_sigma_m) || !positive_finite(c.step_width_sigma_m) ||
        !nonnegative_finite(c.step_heading_sigma_rad))
        return "step noise: not a positive sigma";
    if (!(c.turn_share >= 0.0 && c.turn_share <= 1.0)) return "turn share: not in [0, 1]";
    if (!positive_finite(c.turn_sigma_m) || !nonnegative_finite(c.turn_heading_sigma_rad)) return "turn noise: not a positive sigma";
    if (!nonnegative_finite(c.stance_roughen_m) || !nonnegative_finite(c.stance_roughen_rad) || !positive_finite(c.stance_roughen_time_s))
        return "stance roughening: not a finite sigma >= 0";
    if (!positive_finite(c.tile_sigma_n) || !nonnegative_finite(c.tile_kappa) || !nonnegative_finite(c.tile_model_m))
        return "tile likelihood: bad sigma or model error";
    if (!nonnegative_finite(c.min_load_n)) return "minimum load: not a finite force >= 0";
    if (!positive_finite(c.load_cap) || !nonnegative_finite(c.typical_body_n) || !nonnegative_finite(c.load_prior_sigma))
        return "load cap: bad factor or body weight";
    if (!(c.landing_proposal >= 0.0 && c.landing_proposal <= 1.0)) return "landing proposal: not in [0, 1]";
    if (c.landing_proposal > 0.0 && !c.gait_model) return "landing proposal: needs the gait model";
    if (c.rolling_sole && !c.gait_model) return "rolling sole: needs the gait model (its stance phase and headings)";
    if (!positive_finite(c.proposal_sigma_m)) return "proposal sigma: not a positive length";
    if (!nonnegative_finite(c.anneal_s) || !nonnegative_finite(c.label_flip_per_s)) return "anneal or label flip: not finite >= 0";
    if (!(c.group_drop > 0.0 && c.group_drop < 0.5)) return "group drop: not in (0, 0.5)";
    if (!nonnegative_finite(c.error_time_s)) return "error time: not finite >= 0";
    if (!nonnegative_finite(c.entry_heading_sigma_rad)) return "entry heading sigma: not finite >= 0";
    return nullptr;
}

SirConfig SirConfig::improved()
{
    SirConfig c;
    c.gait_swing = true;
    c.log_weights = true;
    c.systematic_resampling = true;
    c.kinematic_limits = true;
    c.likelihood_power = 50.0;
    c.reading_floor_n = 2.0;
    c.mean_estimate = true;
    c.restart_after_s = 0.5;
    c.exit_step = true;  // (1 and 8 are superseded by the gait model: on for the CLI's copy)
    c.particles = 5000;
    c.gait_model = true;
    c.rolling_sole = true;
    c.tile_likelihood = true;
    c.tile_power = 0.5;
    c.step_length_m = 0.6;
    c.landing_proposal = 0.3;
    c.proposal_sigma_m = 0.015;
    c.min_apart_m = 0.12;
    c.anneal_s = 0.5;
    c.label_groups = true;
    c.group_drop = 1e-8;
    c.entry_heading_sigma_rad = 0.2;
    c.load_prior_sigma = 0.3;
    c.start_tile_n = 30.0;
    c.error_time_s = 0.05;
    return c;
}

const char* describe(FrameStatus s)
{
    switch (s) {
    case FrameStatus::ok: return "ok";
    case FrameStatus::waiting: return "waiting for force on the floor";
    case FrameStatus::bad_width: return "frame of the wrong width";
    case FrameStatus::not_finite: return "frame with a value that is not finite";
    case FrameStatus::time_backwards: return "time not after the previous frame's";
    }
    return "?";
}

}  // namespace niw::track
