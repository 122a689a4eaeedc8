// The floor simulator's scenario suite, in terms any walker model can play (seed section 3
// is tracked on these): what the body does (walk, step back or sideways, turn on the spot,
// stand, step in place, lift a foot, crouch, jump, shift the weight), from where, in what
// order. Each walker model lays its own footfalls for these intents (standard: the
// Planner's placements around the body's path, played as scripted feet; plate:
// plate_walker.hpp's planner relative to the stance foot). Also the run-to-run variation of
// walker and sensors (`niw sim floor --vary SEED`). docs/tracking-scenarios.md lists them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "niw/sim/floor_walker.hpp"

namespace niw::sim {

struct Intent {
    enum class Kind { walk, back, side, turn, stand, in_place, lift, crouch, jump, shift, go_to };
    Kind kind = Kind::stand;
    // walk, back: metres along the heading; side: metres, + to the walker's left; turn:
    // radians, + counter-clockwise; stand, lift (the right foot): seconds; shift: the left
    // foot's share of the weight to move to; crouch: depth, metres; jump: seconds up on
    // the toes before it
    double amount = 0.0;
    int steps = 0;  // turn, in_place: steps (walk/back/side: 0, as the step length gives)
    // shift: {time the move takes}; crouch: {descent, hold, ascent}; jump: {push-off,
    // flight, landing}, seconds
    std::array<double, 3> times{};
    // go_to: walk to this point (turning towards it on the spot first) from wherever the
    // walker model's own steps have brought it
    double to_x = 0.0, to_y = 0.0;
};

// Where the walker starts (standing, feet stance width apart around the midpoint, facing
// its heading; off the floor for the walks that come in from outside) and what it does.
struct ScenarioPlan {
    Pose start;
    std::vector<Intent> intents;
};

// The scripts played from intents: today's walks and standing scripts (for the plate
// walker) and the new ones (for both). Navigation scripts have none (they are scripted
// feet: navigation_moves). `at` moves the standing start, `lane` the walks' y. The
// intents cover at least seconds + 3.
bool has_plan(FloorScript s);
std::vector<ScenarioPlan> scenario_plans(FloorScript s, const WalkerParams& p, const floor::Geometry& g,
                                         double seconds, std::uint64_t seed, std::optional<Pose> at,
                                         std::optional<double> lane);

// A go_to from a body pose (midpoint between the feet, heading): the turn on the spot
// towards the point (none if within 0.2 rad) and the walk there (none within 0.1 m).
std::vector<Intent> resolve_go_to(const Intent& go, const Pose& body);

// The navigation scripts as each foot's moves over one period (floor_walker.cpp's list).
std::pair<std::array<std::vector<FootMove>, 2>, double> navigation_moves(FloorScript s, const WalkerParams& p,
                                                                         const floor::Geometry& g,
                                                                         std::optional<Pose> at);

// The standard walker playing a plan: footfalls placed as its Planner places them (body
// pose, half the step width to each side, toe-out), swings on minimum-jerk paths, the
// weight handed over as in its scripted-feet scripts.
Walker standard_plan_walker(const ScenarioPlan& plan, const WalkerParams& p, double seconds, std::uint64_t seed);

// The run-to-run variation (--vary SEED): each drawn uniformly in its range.
struct VariationRanges {
    double mass_kg[2] = {40.0, 120.0};
    double foot_length_m[2] = {0.22, 0.30};
    double step_scale[2] = {0.7, 1.3};     // step length
    double cadence_scale[2] = {0.7, 1.3};
    double gain_error = 0.05;              // each sensor's gain within 1 +- this
    double noise_bw[2] = {0.005, 0.02};    // noise on the floor's sum, fraction of body weight
    double offset_n[2] = {0.0, 3.0};
    double drift_n[2] = {0.0, 2.0};
};
struct Variation {
    double mass_kg, foot_length_m, step_length_m, cadence_steps_per_min;
    double gain_error, noise_n, offset_n, drift_n;
};
Variation draw_variation(std::uint64_t vary_seed, const WalkerParams& base, const floor::Geometry& g,
                         const VariationRanges& r = {});

}  // namespace niw::sim
