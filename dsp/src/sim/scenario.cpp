// The scenario suite's scripts as intents, the standard walker playing them, and the
// run-to-run variation (scenario.hpp; docs/tracking-scenarios.md).
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"
#include "niw/sim/scenario.hpp"

namespace niw::sim {

namespace {

using std::numbers::pi;
using K = Intent::Kind;

Intent walk(double d) { return {K::walk, d, 0, {}}; }
Intent back(double d) { return {K::back, d, 0, {}}; }
Intent side(double d) { return {K::side, d, 0, {}}; }
Intent turn(double a, int n) { return {K::turn, a, n, {}}; }
Intent stand(double s) { return {K::stand, s, 0, {}}; }
Intent in_place(int n) { return {K::in_place, 0.0, n, {}}; }
Intent shift_to(double share, double s) { return {K::shift, share, 0, {s, 0.0, 0.0}}; }

// A rough duration of an intent, to know when a plan covers the run.
double duration(const Intent& i, const WalkerParams& p)
{
    const double step = 60.0 / p.cadence_steps_per_min;
    switch (i.kind) {
    case K::walk: return step * (std::ceil(i.amount / p.step_length_m) + 1);
    case K::back: return step * (std::ceil(i.amount / (0.55 * p.step_length_m)) + 1);
    case K::side: return step * 2 * std::ceil(std::abs(i.amount) / 0.25);
    case K::turn: return step * (i.steps + 1);
    case K::in_place: return step * i.steps;
    case K::stand:
    case K::lift: return i.amount + step;
    case K::shift: return i.times[0];
    case K::crouch: return i.times[0] + i.times[1] + i.times[2];
    case K::jump: return i.amount + i.times[0] + i.times[1] + i.times[2];
    default: return 1.0;
    }
}

// Repeats `pattern` until the plan covers `until` seconds.
void repeat(ScenarioPlan& plan, const std::vector<Intent>& pattern, const WalkerParams& p, double until)
{
    double t = 0.0;
    while (t < until)
        for (const Intent& i : pattern) {
            plan.intents.push_back(i);
            t += duration(i, p);
        }
}

// The random walk: walks to points drawn inside the floor (0.5 m from the edges), each
// followed by one to three moves on the spot: turns (45-180 degrees in 1-4 steps), a side or
// back step, standing, stepping in place; a side or back step that would take the body's
// midpoint nearer than 0.35 m to an edge is left out. Walking to a point starts from where
// the walker really is, so small drifts of a model's own stepping do not add up.
void random_walk(ScenarioPlan& plan, const WalkerParams& p, const floor::Geometry& g, std::uint64_t seed, double until)
{
    const double w = g.width_m(), d = g.depth_m(), inner = 0.5, margin = 0.35;
    Pose b = plan.start;
    double t = 0.0;
    for (std::uint64_t k = 0; t < until; ++k) {
        const auto u = [&](int j) { return random::uniform01(seed, 1000 + k, static_cast<std::uint64_t>(j)); };
        Intent go{K::go_to, 0.0, 0, {}, inner + (w - 2 * inner) * u(0), inner + (d - 2 * inner) * u(1)};
        const double dist = std::hypot(go.to_x - b.x_m, go.to_y - b.y_m);
        if (dist > 0.1) b.theta_rad = std::atan2(go.to_y - b.y_m, go.to_x - b.x_m);
        b.x_m = go.to_x;
        b.y_m = go.to_y;
        plan.intents.push_back(go);
        t += duration(walk(dist), p) + duration(turn(pi, 4), p);
        const int moves = 1 + static_cast<int>(std::floor(3 * u(2)));
        for (int m = 0; m < moves; ++m) {
            const auto v = [&](int j) { return u(10 + 4 * m + j); };
            const double c = std::cos(b.theta_rad), s = std::sin(b.theta_rad), pick = v(0);
            Intent next = stand(1.0 + 2.0 * v(1));
            if (pick < 0.4) {
                const double a = (pi / 4 + v(1) * 3 * pi / 4) * (v(2) < 0.5 ? -1 : 1);
                const int least = static_cast<int>(std::ceil(std::abs(a) / (pi / 2) - 1e-9));
                next = turn(a, least + static_cast<int>(std::floor(v(3) * (5 - least))));
                b.theta_rad = std::remainder(b.theta_rad + a, 2 * pi);
            } else if (pick < 0.55 || pick < 0.65) {
                const bool sideways = pick < 0.55;
                const double reach = sideways ? (0.25 + 0.15 * v(1)) * (v(2) < 0.5 ? -1 : 1) : 0.55 * p.step_length_m;
                const double x = b.x_m + (sideways ? -reach * s : -reach * c), y = b.y_m + (sideways ? reach * c : -reach * s);
                if (x >= margin && x <= w - margin && y >= margin && y <= d - margin) {
                    next = sideways ? side(reach) : back(reach);
                    b.x_m = x;
                    b.y_m = y;
                }
            } else if (pick < 0.8) {
                next = in_place(2 + static_cast<int>(std::floor(3 * v(1))));
            }
            plan.intents.push_back(next);
            t += duration(next, p);
        }
    }
}

}  // namespace

std::vector<Intent> resolve_go_to(const Intent& go, const Pose& body)
{
    std::vector<Intent> out;
    const double dx = go.to_x - body.x_m, dy = go.to_y - body.y_m, dist = std::hypot(dx, dy);
    if (dist < 0.1) return out;
    const double a = std::remainder(std::atan2(dy, dx) - body.theta_rad, 2 * pi);
    if (std::abs(a) > 0.2) out.push_back(turn(a, std::clamp(static_cast<int>(std::ceil(std::abs(a) / (pi / 4))), 1, 4)));
    out.push_back(walk(dist));
    return out;
}

bool has_plan(FloorScript s)
{
    switch (s) {
    case FloorScript::pivot:
    case FloorScript::slide:
    case FloorScript::tape:
    case FloorScript::arrow:
    case FloorScript::slider:
        return false;
    default:
        return true;
    }
}

std::vector<ScenarioPlan> scenario_plans(FloorScript script, const WalkerParams& p, const floor::Geometry& g,
                                         double seconds, std::uint64_t seed, std::optional<Pose> at,
                                         std::optional<double> lane)
{
    if (!has_plan(script)) throw std::invalid_argument("a navigation script has no plan");
    const double w = g.width_m(), d = g.depth_m(), margin = 0.6, until = seconds + 3.0;
    const double y = lane.value_or(d / 2.0);
    const Pose centre = at.value_or(Pose{w / 2, d / 2, 0.0});
    // today's standing place (floor_walker.cpp's make_walkers)
    const Pose stand_at = at.value_or(Pose{(std::floor(g.cols / 2.0) - 0.5) * g.pitch_m, std::floor(g.rows / 2.0) * g.pitch_m, 0.0});
    std::vector<ScenarioPlan> out(1);
    ScenarioPlan& plan = out[0];
    plan.start = centre;
    const std::uint64_t key = random::mix(seed, 11);
    using namespace timeline;
    const double sp = p.gesture_speed, pause = p.gesture_pause_s;
    switch (script) {
    case FloorScript::cross:
        plan.start = {-margin, y, 0.0};
        repeat(plan, {walk(w + 2 * margin), turn(pi, 4)}, p, until);
        break;
    case FloorScript::diagonal: {
        const double k = margin / std::numbers::sqrt2;
        plan.start = {-k, -k * d / w, std::atan2(d, w)};
        repeat(plan, {walk(std::hypot(w + 2 * k, d + 2 * k * d / w)), turn(pi, 4)}, p, until);
        break;
    }
    case FloorScript::turn:
        plan.start = {-margin, y, 0.0};
        repeat(plan, {walk(w / 2 + margin), turn(pi, 4)}, p, until);
        break;
    case FloorScript::two_walkers: {
        plan.start = {-margin, y - 0.225, 0.0};
        repeat(plan, {walk(w + 2 * margin), turn(pi, 4)}, p, until);
        WalkerParams q = p;
        q.cadence_steps_per_min = std::min(200.0, 1.06 * p.cadence_steps_per_min);
        q.step_length_m = 0.94 * p.step_length_m;
        ScenarioPlan second;
        second.start = {w + margin, y + 0.225, pi};
        second.intents.push_back(stand(0.5 * 60.0 / q.cadence_steps_per_min));  // out of phase
        repeat(second, {walk(w + 2 * margin), turn(pi, 4)}, q, until);
        out.push_back(second);
        break;
    }
    case FloorScript::stand:
        plan.start = stand_at;
        plan.intents.push_back(stand(until));
        break;
    case FloorScript::one_foot:
        plan.start = stand_at;
        repeat(plan, {stand(kOneFootShift + kOneFootShiftTime), {K::lift, kOneFootDown - kOneFootShift - kOneFootShiftTime, 0, {}},
                      stand(kOneFootPeriod - kOneFootDown)}, p, until);
        break;
    case FloorScript::crouch: {
        plan.start = stand_at;
        const double down = kCrouchDescent * sp, hold = kCrouchHold * sp + pause, up = kCrouchAscent * sp;
        const double rest = kCrouchPeriod - kCrouchStart - (kCrouchDescent + kCrouchHold + kCrouchAscent);
        repeat(plan, {stand(kCrouchStart), {K::crouch, kCrouchDepth_m * p.gesture_depth, 0, {down, hold, up}}, stand(rest)}, p,
               until);
        break;
    }
    case FloorScript::jump: {
        plan.start = stand_at;
        const double push = kJumpPushOff * sp, flight = kJumpFlight * std::sqrt(p.gesture_depth), landing = kJumpLanding * sp;
        const double toes = pause > 0.0 ? pause + kJumpToesRise : 0.0;
        const double rest = kJumpPeriod - kJumpStart - (kJumpPushOff + kJumpFlight + kJumpLanding);
        repeat(plan, {stand(kJumpStart), {K::jump, toes, 0, {push, flight, landing}}, stand(rest)}, p, until);
        break;
    }
    case FloorScript::shift:
        plan.start = stand_at;
        repeat(plan, {stand(kShiftLeft), shift_to(kShiftShare, kShiftTime), stand(kShiftRight - kShiftLeft - kShiftTime),
                      shift_to(1.0 - kShiftShare, 2 * kShiftTime), stand(kShiftBack - kShiftRight - 2 * kShiftTime),
                      shift_to(0.5, kShiftTime), stand(kShiftPeriod - kShiftBack - kShiftTime)}, p, until);
        break;
    // --- the scenario suite ---
    case FloorScript::spin_90:
        repeat(plan, {stand(1.5), turn(pi / 2, 2), stand(1.5), turn(-pi / 2, 1)}, p, until);
        break;
    case FloorScript::spin_180:
        repeat(plan, {stand(1.5), turn(pi, 4), stand(1.5), turn(-pi, 3)}, p, until);
        break;
    case FloorScript::side_step:
        repeat(plan, {stand(1.0), side(0.45), stand(1.0), side(-0.9), stand(1.0), side(0.45)}, p, until);
        break;
    case FloorScript::backward:
        plan.start = at.value_or(Pose{1.3, y, 0.0});
        repeat(plan, {stand(1.0), back(0.8), stand(1.0), walk(0.8)}, p, until);
        break;
    case FloorScript::stop_and_stand:
        plan.start = {-margin, y, 0.0};
        repeat(plan, {walk(w / 2 + margin), stand(5.0), walk(w / 2 + margin), turn(pi, 4)}, p, until);
        break;
    case FloorScript::step_in_place:
        repeat(plan, {stand(1.0), in_place(8), stand(1.0)}, p, until);
        break;
    case FloorScript::anywhere: {
        // standing anywhere with its feet on the floor, facing anywhere; then a few steps
        // in place, a turn towards the middle and a step or two there
        const double reach = 0.35;
        if (!at)
            plan.start = {reach + (w - 2 * reach) * random::uniform01(key, 0, 0), reach + (d - 2 * reach) * random::uniform01(key, 0, 1),
                          std::remainder(2 * pi * random::uniform01(key, 0, 2), 2 * pi)};
        plan.intents = {stand(3.0), in_place(4)};
        const double dx = w / 2 - plan.start.x_m, dy = d / 2 - plan.start.y_m, dist = std::hypot(dx, dy);
        if (dist > 0.2) {
            const double a = std::remainder(std::atan2(dy, dx) - plan.start.theta_rad, 2 * pi);
            if (std::abs(a) > 0.2) plan.intents.push_back(turn(a, std::clamp(static_cast<int>(std::ceil(std::abs(a) / (pi / 4))), 1, 4)));
            plan.intents.push_back(walk(std::min(dist, 0.6)));
        }
        plan.intents.push_back(stand(until));
        break;
    }
    case FloorScript::random_walk:
        plan.start = at.value_or(Pose{w / 2, d / 2, std::remainder(2 * pi * random::uniform01(key, 1, 0), 2 * pi)});
        plan.intents.push_back(stand(1.0));
        random_walk(plan, p, g, key, until);
        break;
    default:
        throw std::invalid_argument("not a planned script");
    }
    return out;
}

// --- the standard walker playing a plan ------------------------------------------------

Walker standard_plan_walker(const ScenarioPlan& plan, const WalkerParams& p, double seconds, std::uint64_t seed)
{
    const double step_s = 60.0 / p.cadence_steps_per_min, swing_s = 2.0 * step_s * (1.0 - p.stance_fraction);
    const double v = p.variation;
    Pose body = plan.start;
    std::array<Pose, 2> foot;
    std::array<double, 2> since{0.0, 0.0};
    std::array<std::vector<FootMove>, 2> moves;
    const auto sign = [](int side) { return side == 0 ? 1.0 : -1.0; };
    // Where the Planner (floor_walker.cpp) puts a foot around the body pose.
    const auto at_body = [&](int side, double across, long k) {
        auto g = [&](int j) { return random::gaussian(seed, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(j)); };
        const double along = 0.008 * v * g(0), off = sign(side) * across + 0.008 * v * g(1);
        const double c = std::cos(body.theta_rad), s = std::sin(body.theta_rad);
        return Pose{body.x_m + along * c - off * s, body.y_m + along * s + off * c,
                    std::remainder(body.theta_rad + sign(side) * p.toe_out_rad + 0.025 * v * g(2), 2 * pi)};
    };
    for (int side = 0; side < 2; ++side) foot[side] = at_body(side, p.stance_width_m / 2, -1 - side);
    double t = 0.0;
    long k = 0;
    int next = 0;  // the foot that steps next
    const auto place = [&](int side, const Pose& to) {
        auto& m = moves[static_cast<std::size_t>(side)];
        if (t > since[side]) m.push_back({since[side], t, foot[side], foot[side], true});
        m.push_back({t, t + swing_s, foot[side], to, false});
        foot[side] = to;
        since[side] = t + swing_s;
        t += step_s;
        next = 1 - side;
        ++k;
    };
    const auto advance = [&](double dx_along, double dy_left, int n, double width) {
        for (int i = 0; i < n; ++i) {
            const double c = std::cos(body.theta_rad), s = std::sin(body.theta_rad);
            body.x_m += dx_along * c - dy_left * s;
            body.y_m += dx_along * s + dy_left * c;
            place(next, at_body(next, width / 2, k));
        }
        place(next, at_body(next, p.stance_width_m / 2, k));  // the other foot closes
    };
    std::function<void(const Intent&)> play = [&](const Intent& i) {
        switch (i.kind) {
        case K::go_to:
            for (const Intent& j : resolve_go_to(i, body)) play(j);
            break;
        case K::walk:
        case K::back: {
            const double len = i.kind == K::walk ? p.step_length_m : 0.6 * p.step_length_m;
            const int n = std::max(1, static_cast<int>(std::ceil(i.amount / len - 1e-9)));
            advance((i.kind == K::walk ? 1 : -1) * i.amount / n, 0.0, n, p.step_width_m);
            break;
        }
        case K::side: {
            const int n = std::max(1, static_cast<int>(std::ceil(std::abs(i.amount) / 0.25 - 1e-9)));
            next = i.amount > 0 ? 0 : 1;  // the leading foot first
            for (int j = 0; j < n; ++j) {
                const double c = std::cos(body.theta_rad), s = std::sin(body.theta_rad), dl = i.amount / n;
                body.x_m += -dl * s;
                body.y_m += dl * c;
                place(next, at_body(next, p.stance_width_m / 2, k));
                place(next, at_body(next, p.stance_width_m / 2, k));
                next = i.amount > 0 ? 0 : 1;
            }
            break;
        }
        case K::turn: {
            // as the Planner's turn: each step turns the body by angle / steps
            const int n = std::max(1, i.steps);
            next = i.amount > 0 ? 0 : 1;
            for (int j = 0; j < n; ++j) {
                body.theta_rad = std::remainder(body.theta_rad + i.amount / n, 2 * pi);
                place(next, at_body(next, p.stance_width_m / 2, k));
            }
            place(next, at_body(next, p.stance_width_m / 2, k));
            break;
        }
        case K::in_place:
            for (int j = 0; j < i.steps; ++j) place(next, at_body(next, p.stance_width_m / 2, k));
            break;
        case K::stand:
            t += i.amount;
            break;
        default:
            throw std::invalid_argument("the standard walker plays its own lift, crouch, jump and shift scripts");
        }
    };
    for (const Intent& i : plan.intents) play(i);
    const double period = std::max(t, seconds) + 10.0;
    for (int side = 0; side < 2; ++side) moves[side].push_back({since[side], period, foot[side], foot[side], true});
    return Walker(p, std::move(moves), period, seed);
}

// --- variation -------------------------------------------------------------------------

Variation draw_variation(std::uint64_t vary_seed, const WalkerParams& base, const floor::Geometry& g,
                         const VariationRanges& r)
{
    (void)g;
    const std::uint64_t key = random::mix(vary_seed, 21);
    const auto in = [&](const double (&range)[2], int j) {
        return range[0] + (range[1] - range[0]) * random::uniform01(key, 0, static_cast<std::uint64_t>(j));
    };
    Variation v{};
    v.mass_kg = in(r.mass_kg, 0);
    v.foot_length_m = in(r.foot_length_m, 1);
    v.step_length_m = std::clamp(base.step_length_m * in(r.step_scale, 2), 0.05, 1.2);
    v.cadence_steps_per_min = std::clamp(base.cadence_steps_per_min * in(r.cadence_scale, 3), 30.0, 200.0);
    v.gain_error = r.gain_error * random::uniform01(key, 0, 4);
    // the noise on the floor's sum of 144 sensors is 12 x a sensor's
    v.noise_n = in(r.noise_bw, 5) * v.mass_kg * kGravity / 12.0;
    v.offset_n = in(r.offset_n, 6);
    v.drift_n = in(r.drift_n, 7);
    return v;
}

}  // namespace niw::sim
