// The SIR filter's settings (niw/track/sir.hpp): what validate() refuses, the improved
// configuration of SirConfig::improved(), and the frame statuses' descriptions.
#include <cmath>
#include <cstdio>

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
    if (!(c.min_duration_share > 0.0 && c.min_duration_share <= 1.0)) return "min duration share: not in (0, 1]";
    if (!nonnegative_finite(c.gain_sigmas)) return "gain sigmas: not finite >= 0";
    if (!(c.start_stance_share >= 0.0 && c.start_stance_share <= 1.0) || !(c.start_stand_share >= 0.0 && c.start_stand_share <= 1.0))
        return "start shares: not in [0, 1]";
    if (!nonnegative_finite(c.start_edge_m) || !nonnegative_finite(c.start_spread_m) || !nonnegative_finite(c.start_lift_s))
        return "start edge, spread or lift: not finite >= 0";
    if (!(c.max_step_dt >= 1.0 && std::isfinite(c.max_step_dt))) return "max step dt: not finite >= 1";
    if (!(c.anneal_from > 0.0 && c.anneal_from <= 1.0)) return "anneal from: not in (0, 1]";
    if (!(c.group_show_ratio >= 1.0 && std::isfinite(c.group_show_ratio))) return "group show ratio: not finite >= 1";
    if (!positive_finite(c.body_follow_s)) return "body follow time: not a positive time";
    if (!nonnegative_finite(c.standing_load_sigma)) return "standing load sigma: not finite >= 0";
    if (!nonnegative_finite(c.short_step_m)) return "short step: not finite >= 0";
    if (!positive_finite(c.apart_sigma_m)) return "apart sigma: not a positive length";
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

SirParts parts_of(const SirConfig& c)
{
    SirParts p;
    p.motion = c.gait_model ? SirParts::Motion::gait : SirParts::Motion::seed;
    p.observation = c.tile_likelihood ? SirParts::Observation::tiles : SirParts::Observation::similarity;
    p.resampler = !c.systematic_resampling                ? SirParts::Resampler::multinomial
                  : c.gait_model && c.label_groups        ? SirParts::Resampler::grouped
                                                          : SirParts::Resampler::systematic;
    p.estimator = !c.mean_estimate ? SirParts::Estimator::map : c.gait_model ? SirParts::Estimator::groups : SirParts::Estimator::mean;
    return p;
}

const char* validate(const SirConfig& c, const SirParts& p)
{
    if (const char* why = validate(c)) return why;
    const bool gait = p.motion == SirParts::Motion::gait;
    if (gait && !c.log_weights) return "gait motion: needs log weights";
    if (c.rolling_sole && !gait) return "rolling sole: needs the gait motion (its stance phase and headings)";
    if (c.landing_proposal > 0.0 && !gait) return "landing proposal: needs the gait motion";
    if (p.resampler == SirParts::Resampler::grouped && !gait) return "grouped resampler: needs the gait motion (its label groups)";
    if (p.estimator == SirParts::Estimator::groups && !gait) return "groups estimator: needs the gait motion (its label groups)";
    return nullptr;
}

namespace {

struct PartName {
    const char* part;
    const char* name;
    void (*set)(SirParts&);
};
constexpr PartName kPartNames[] = {
    {"motion", "seed", [](SirParts& p) { p.motion = SirParts::Motion::seed; }},
    {"motion", "gait", [](SirParts& p) { p.motion = SirParts::Motion::gait; }},
    {"observation", "similarity", [](SirParts& p) { p.observation = SirParts::Observation::similarity; }},
    {"observation", "tiles", [](SirParts& p) { p.observation = SirParts::Observation::tiles; }},
    {"resampler", "multinomial", [](SirParts& p) { p.resampler = SirParts::Resampler::multinomial; }},
    {"resampler", "systematic", [](SirParts& p) { p.resampler = SirParts::Resampler::systematic; }},
    {"resampler", "grouped", [](SirParts& p) { p.resampler = SirParts::Resampler::grouped; }},
    {"estimator", "map", [](SirParts& p) { p.estimator = SirParts::Estimator::map; }},
    {"estimator", "mean", [](SirParts& p) { p.estimator = SirParts::Estimator::mean; }},
    {"estimator", "groups", [](SirParts& p) { p.estimator = SirParts::Estimator::groups; }},
};

}  // namespace

bool parse_part(std::string_view a, SirParts& parts, const char*& why)
{
    const std::size_t eq = a.find('=');
    if (eq == std::string_view::npos) {
        why = "not PART=NAME (motion, observation, resampler, estimator)";
        return false;
    }
    const std::string_view part = a.substr(0, eq), name = a.substr(eq + 1);
    bool known_part = false;
    for (const PartName& n : kPartNames) {
        if (part != n.part) continue;
        known_part = true;
        if (name != n.name) continue;
        n.set(parts);
        return true;
    }
    why = known_part ? "no such part of that kind (motion: seed gait; observation: similarity tiles; resampler: "
                       "multinomial systematic grouped; estimator: map mean groups)"
                     : "not a part (motion, observation, resampler, estimator)";
    return false;
}

const char* describe(const SirParts& p, char* buf, std::size_t size)
{
    static constexpr const char* kMotion[] = {"seed", "gait"};
    static constexpr const char* kObservation[] = {"similarity", "tiles"};
    static constexpr const char* kResampler[] = {"multinomial", "systematic", "grouped"};
    static constexpr const char* kEstimator[] = {"map", "mean", "groups"};
    std::snprintf(buf, size, "motion=%s observation=%s resampler=%s estimator=%s", kMotion[static_cast<int>(p.motion)],
                  kObservation[static_cast<int>(p.observation)], kResampler[static_cast<int>(p.resampler)],
                  kEstimator[static_cast<int>(p.estimator)]);
    return buf;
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
