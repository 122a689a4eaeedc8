// Walkers for the floor simulator: the gait (footfalls, stance and swing, roll, vertical
// force), the standing scripts (sway, one-foot stance, crouch, jump) and the paths of the
// walking scripts.
#include <algorithm>
#include <cmath>
#include <tuple>
#include <numbers>
#include <stdexcept>
#include <string>

#include "floor_random.hpp"
#include "integrate.hpp"
#include "niw/util/curves.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/sim/scenario.hpp"

namespace niw::sim {

namespace {

using std::numbers::pi;


using gait_curves::min_jerk;
using gait_curves::min_jerk_acc;
using gait_curves::smoothstep;

// A raised cosine on [a, b], 1 at the middle, smooth at both ends.
double hump(double x, double a, double b)
{
    if (!(x > a && x < b)) return 0.0;
    return 0.5 * (1.0 - std::cos(2.0 * pi * (x - a) / (b - a)));
}

double wrap_angle(double a) { return std::remainder(a, 2.0 * pi); }

SoleRoll mix(const SoleRoll& a, const SoleRoll& b, double w)
{
    return {a.heel + w * (b.heel - a.heel), a.mid + w * (b.mid - a.mid), a.fore + w * (b.fore - a.fore),
            a.toe + w * (b.toe - a.toe), a.tilt + w * (b.tilt - a.tilt)};
}

// Moves the load of a roll towards the heel (balance > 0) or the forefoot (< 0), and tilts
// it sideways: postural sway within one foot.
SoleRoll swayed(SoleRoll r, double balance, double tilt)
{
    r.heel *= 1.0 + balance;
    r.fore *= 1.0 - balance;
    r.tilt = std::clamp(r.tilt + tilt, -0.8, 0.8);
    return r;
}

// The double hump of one foot's vertical force over stance: the fundamental plus a third
// harmonic (peaks near 22% and 78% of stance, valley at mid-stance).
constexpr double kThirdHarmonic = 0.35;

// Jump: countermovement dip of the push-off, in body weights below standing.
constexpr double kJumpDip = 0.6;

// The push-off of a countermovement jump over tau in [0, 1], in body weights: unweighting
// (dip), then propulsion (peak), fading to zero at take-off. `gain` scales the propulsion.
double push_off_bw(double tau, double gain)
{
    return (1.0 - kJumpDip * hump(tau, 0.0, 0.42) + gain * hump(tau, 0.30, 0.95)) * (1.0 - smoothstep(0.80, 1.0, tau));
}
// The landing after touch-down (t seconds): an impact peak within 50 ms, then a broader
// absorption, back to standing by kJumpLanding.
double landing_bw(double t, double gain)
{
    return smoothstep(0.0, 0.015, t) + gain * (hump(t, 0.0, 0.09) + 0.35 * hump(t, 0.05, timeline::kJumpLanding));
}


constexpr int kSwaySignals = 5;

}  // namespace

SoleRoll gait_roll(double s)
{
    SoleRoll r;
    r.heel = 1.0 - smoothstep(0.15, 0.55, s);                                     // heel off by mid-stance
    r.mid = 0.3 * smoothstep(0.05, 0.30, s) * (1.0 - smoothstep(0.45, 0.75, s));  // foot flat
    r.fore = smoothstep(0.20, 0.55, s) * (1.0 - 0.55 * smoothstep(0.80, 1.0, s));
    r.toe = 0.9 * smoothstep(0.60, 0.98, s);                                      // push-off over the toes
    return r;
}

SoleRoll standing_roll() { return {0.55, 0.10, 0.40, 0.08, 0.0}; }
SoleRoll tiptoe_roll() { return {0.0, 0.05, 0.70, 0.50, 0.0}; }

double gait_force_bw(double s, double stance_fraction)
{
    if (!(s >= 0.0 && s <= 1.0)) return 0.0;
    // Two stances per stride carry m g T: 2 A Ts (2/pi)(1 + a3/3) = T.
    const double a = 1.0 / (2.0 * stance_fraction * (2.0 / pi) * (1.0 + kThirdHarmonic / 3.0));
    return a * (std::sin(pi * s) + kThirdHarmonic * std::sin(3.0 * pi * s));
}

const char* validate(const WalkerParams& p)
{
    auto in = [](double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; };
    if (!in(p.mass_kg, 10.0, 300.0)) return "mass must be 10..300 kg";
    if (!in(p.cadence_steps_per_min, 30.0, 200.0)) return "cadence must be 30..200 steps/min";
    if (!in(p.step_length_m, 0.05, 1.2)) return "step length must be 0.05..1.2 m";
    if (!in(p.step_width_m, 0.0, 0.5)) return "step width must be 0..0.5 m";
    if (!in(p.stance_width_m, 0.0, 0.8)) return "stance width must be 0..0.8 m";
    if (!in(p.stance_fraction, 0.5, 0.8)) return "stance fraction must be 0.5..0.8";
    if (!in(p.toe_out_rad, -0.5, 0.8)) return "toe-out must be -0.5..0.8 rad";
    if (!in(p.variation, 0.0, 3.0)) return "variation must be 0..3";
    if (!in(p.gesture_speed, 0.3, 3.0)) return "gesture speed must be 0.3..3";
    if (!in(p.gesture_depth, 0.2, 2.0)) return "gesture depth must be 0.2..2";
    if (!in(p.gesture_pause_s, 0.0, 10.0)) return "gesture pause must be 0..10 s";
    if (!in(p.foot_length_m, 0.15, 0.40)) return "foot length must be 0.15..0.4 m";
    if (!in(p.foot_width_m, 0.05, 0.16)) return "foot width must be 0.05..0.16 m";
    return nullptr;
}

namespace {
constexpr struct {
    FloorScript script;
    const char* name;
} kScripts[] = {
    {FloorScript::cross, "cross"},       {FloorScript::diagonal, "diagonal"}, {FloorScript::turn, "turn"},
    {FloorScript::stand, "stand"},       {FloorScript::one_foot, "one-foot"}, {FloorScript::crouch, "crouch"},
    {FloorScript::jump, "jump"},         {FloorScript::two_walkers, "two-walkers"}, {FloorScript::shift, "shift"},
    {FloorScript::pivot, "pivot"},       {FloorScript::slide, "slide"},       {FloorScript::tape, "tape"},
    {FloorScript::arrow, "arrow"},       {FloorScript::slider, "slider"},
    {FloorScript::spin_90, "spin-90"},   {FloorScript::spin_180, "spin-180"}, {FloorScript::side_step, "side-step"},
    {FloorScript::backward, "backward"}, {FloorScript::stop_and_stand, "stop-and-stand"},
    {FloorScript::step_in_place, "step-in-place"}, {FloorScript::anywhere, "anywhere"},
    {FloorScript::random_walk, "random-walk"},
};
constexpr struct {
    WalkerModel model;
    const char* name;
} kModels[] = {{WalkerModel::standard, "standard"}, {WalkerModel::plate, "plate"}};
}  // namespace

const char* script_name(FloorScript s)
{
    for (const auto& k : kScripts)
        if (k.script == s) return k.name;
    return "?";
}

const char* script_names()
{
    static const std::string all = [] {
        std::string s;
        for (const auto& k : kScripts) s += (s.empty() ? "" : ", ") + std::string(k.name);
        return s;
    }();
    return all.c_str();
}

const char* model_name(WalkerModel m)
{
    for (const auto& k : kModels)
        if (k.model == m) return k.name;
    return "?";
}

bool parse_model(std::string_view name, WalkerModel& out)
{
    for (const auto& k : kModels)
        if (name == k.name) {
            out = k.model;
            return true;
        }
    return false;
}

bool parse_script(std::string_view name, FloorScript& out)
{
    for (const auto& k : kScripts)
        if (name == k.name) {
            out = k.script;
            return true;
        }
    return false;
}

// --- walkers ---------------------------------------------------------------------------

Walker::Walker(const WalkerParams& p, std::vector<Footfall> footfalls) : kind_(Kind::walk), params_(p)
{
    for (const Footfall& f : footfalls) falls_[f.side & 1].push_back(f);
}

Walker::Walker(Kind kind, const WalkerParams& p, const Pose& at, std::uint64_t seed) : kind_(kind), params_(p)
{
    if (kind == Kind::walk) throw std::invalid_argument("a walking walker needs footfalls");
    const double c = std::cos(at.theta_rad), s = std::sin(at.theta_rad), half = p.stance_width_m / 2.0;
    for (int side = 0; side < 2; ++side) {
        const double sign = side == 0 ? 1.0 : -1.0;  // the left foot is on the walker's left
        stand_feet_[side] = {at.x_m - sign * half * s, at.y_m + sign * half * c, at.theta_rad + sign * p.toe_out_rad};
    }
    // Quiet-standing sway has most of its power between 0.1 and 0.7 Hz.
    for (int k = 0; k < kSwaySignals; ++k)
        for (int j = 0; j < 3; ++j) {
            sway_freq_[k][j] = 2.0 * pi * (0.1 + 0.6 * random::uniform01(seed, 100 + k, j));
            sway_phase_[k][j] = 2.0 * pi * random::uniform01(seed, 200 + k, j);
        }
    using namespace timeline;
    // The variations scale the movement's durations (speed), the crouch's depth and the
    // jump's height h = g Tf^2 / 8 (depth, so the flight lasts sqrt(depth) x as long); a
    // pause lengthens the crouch's hold, or stands on the toes before the jump. The
    // repetition period grows by what the gesture gained, keeping the rest between.
    const double sp = p.gesture_speed, pause = p.gesture_pause_s;
    g_.start = kCrouchStart;
    g_.descent = kCrouchDescent * sp;
    g_.hold = kCrouchHold * sp + pause;
    g_.ascent = kCrouchAscent * sp;
    g_.depth_m = kCrouchDepth_m * p.gesture_depth;
    g_.push = kJumpPushOff * sp;
    g_.flight = kJumpFlight * std::sqrt(p.gesture_depth);
    g_.landing = kJumpLanding * sp;
    g_.pause = pause > 0.0 ? pause + kJumpToesRise : 0.0;
    if (kind == Kind::crouch)
        g_.period = kCrouchPeriod + ((g_.descent + g_.hold + g_.ascent) - (kCrouchDescent + kCrouchHold + kCrouchAscent));
    else if (kind == Kind::jump)
        g_.period = kJumpPeriod + ((g_.pause + g_.push + g_.flight + g_.landing) - (kJumpPushOff + kJumpFlight + kJumpLanding));
    else
        g_.period = kind == Kind::shift ? kShiftPeriod : kOneFootPeriod;
    // The take-off velocity g Tf / 2 is the push-off's impulse per unit mass, and the
    // landing must take it back: both gains solve those linear conditions.
    const double need_push = g_.flight / (2.0 * g_.push);  // integral of (F/mg - 1) dtau
    const double p0 = integrate([](double u) { return push_off_bw(u, 0.0) - 1.0; }, 0.0, 1.0);
    const double p1 = integrate([](double u) { return push_off_bw(u, 1.0) - push_off_bw(u, 0.0); }, 0.0, 1.0);
    push_gain_ = (need_push - p0) / p1;
    // integral of (F/mg - 1) dt in seconds; the landing's shape is stretched by the speed
    const double need_land = g_.flight / 2.0 / sp;
    const double l0 = integrate([](double t) { return landing_bw(t, 0.0) - 1.0; }, 0.0, kJumpLanding);
    const double l1 = integrate([](double t) { return landing_bw(t, 1.0) - landing_bw(t, 0.0); }, 0.0, kJumpLanding);
    landing_gain_ = (need_land - l0) / l1;
}

Walker::Walker(const WalkerParams& p, std::array<std::vector<FootMove>, 2> moves, double period_s, std::uint64_t seed)
    : Walker(Kind::stand, p, Pose{}, seed)
{
    kind_ = Kind::moves;
    if (!(period_s > 0.0)) throw std::invalid_argument("scripted moves need a period");
    for (const auto& side : moves)
        if (side.empty()) throw std::invalid_argument("scripted moves: each foot needs at least one move");
    moves_ = std::move(moves);
    moves_period_ = period_s;
}

WalkerState Walker::moves_state(double t) const
{
    WalkerState out;
    const double tau = std::fmod(std::max(0.0, t), moves_period_);
    std::array<double, 2> load{};
    for (int side = 0; side < 2; ++side) {
        const auto& mv = moves_[side];
        std::size_t k = 0;
        while (k + 1 < mv.size() && tau >= mv[k].end_s) ++k;
        const FootMove& m = mv[k];
        const double span = m.end_s - m.start_s;
        const double u = span > 0.0 ? std::clamp((tau - m.start_s) / span, 0.0, 1.0) : 1.0;
        const double w = m.steady ? u : min_jerk(u);
        FootState& f = out.feet[side];
        f.pose.x_m = m.from.x_m + w * (m.to.x_m - m.from.x_m);
        f.pose.y_m = m.from.y_m + w * (m.to.y_m - m.from.y_m);
        f.pose.theta_rad = wrap_angle(m.from.theta_rad + w * wrap_angle(m.to.theta_rad - m.from.theta_rad));
        f.stance = m.contact;
        if (m.contact) {
            // weight taken over after landing, given away before lifting
            const FootMove& prev = mv[(k + mv.size() - 1) % mv.size()];
            const FootMove& next = mv[(k + 1) % mv.size()];
            double l = 1.0;
            if (!prev.contact) l *= smoothstep(m.start_s, m.start_s + kMoveLoadRamp_s, tau);
            if (!next.contact) l *= 1.0 - smoothstep(m.end_s - kMoveLoadRamp_s, m.end_s, tau);
            load[side] = std::max(l, 1e-3);
        }
        f.roll = swayed(standing_roll(), 0.2 * sway(1 + side, t), 0.1 * sway(3 + side, t));
    }
    // both down and fully loaded: half each, with the sway
    const double share = load[0] >= 1.0 && load[1] >= 1.0 ? 0.5 + 0.03 * sway(0, t) : load[0] / (load[0] + load[1]);
    const double weight = params_.mass_kg * kGravity;
    out.feet[0].force_n = out.feet[0].stance ? weight * share : 0.0;
    out.feet[1].force_n = out.feet[1].stance ? weight * (1.0 - share) : 0.0;
    return out;
}

std::vector<GestureEvent> Walker::gestures(double seconds) const
{
    std::vector<GestureEvent> out;
    if (kind_ != Kind::crouch && kind_ != Kind::jump) return out;
    const double length = kind_ == Kind::crouch ? g_.descent + g_.hold + g_.ascent : g_.push + g_.flight + g_.landing;
    const double lead = kind_ == Kind::crouch ? 0.0 : g_.pause;
    for (long k = 0;; ++k) {
        const double start = static_cast<double>(k) * g_.period + g_.start + lead;
        if (start >= seconds) break;
        out.push_back({kind_ == Kind::crouch ? "crouch" : "jump", start, start + length});
    }
    return out;
}

double Walker::sway(int k, double t) const
{
    double s = 0.0;
    for (int j = 0; j < 3; ++j) s += std::sin(sway_freq_[k][j] * t + sway_phase_[k][j]);
    return s / 3.0;
}

WalkerState Walker::state(double t_s) const
{
    return kind_ == Kind::walk ? walk_state(t_s) : kind_ == Kind::moves ? moves_state(t_s) : stand_state(t_s);
}

WalkerState Walker::walk_state(double t) const
{
    WalkerState out;
    const double weight = params_.mass_kg * kGravity;
    for (int side = 0; side < 2; ++side) {
        FootState& f = out.feet[side];
        const auto& falls = falls_[side];
        if (falls.empty()) continue;
        auto it = std::upper_bound(falls.begin(), falls.end(), t, [](double x, const Footfall& ff) { return x < ff.on_s; });
        if (it == falls.begin()) {
            f.pose = falls.front().pose;
            continue;
        }
        const Footfall& cur = *(it - 1);
        if (t < cur.off_s) {
            const double s = (t - cur.on_s) / (cur.off_s - cur.on_s);
            f.pose = cur.pose;
            f.stance = true;
            f.force_n = weight * gait_force_bw(s, params_.stance_fraction);
            f.roll = gait_roll(s);
        } else if (it != falls.end()) {
            // Swing: the foot travels to its next footfall on a minimum-jerk path.
            const Footfall& next = *it;
            const double w = min_jerk((t - cur.off_s) / (next.on_s - cur.off_s));
            f.pose.x_m = cur.pose.x_m + w * (next.pose.x_m - cur.pose.x_m);
            f.pose.y_m = cur.pose.y_m + w * (next.pose.y_m - cur.pose.y_m);
            f.pose.theta_rad = wrap_angle(cur.pose.theta_rad + w * wrap_angle(next.pose.theta_rad - cur.pose.theta_rad));
        } else {
            f.pose = cur.pose;
        }
    }
    return out;
}

double Walker::body_force_n(double t) const
{
    using namespace timeline;
    const double weight = params_.mass_kg * kGravity;
    switch (kind_) {
    case Kind::walk: {
        const WalkerState s = walk_state(t);
        return s.feet[0].force_n + s.feet[1].force_n;
    }
    case Kind::stand:
    case Kind::one_foot:
    case Kind::shift:
    case Kind::moves:
        return weight;
    case Kind::crouch: {
        // F = m (g + z''), z the centre of mass going down by the depth and back up (no
        // pulling on the floor: a very fast, deep crouch falls freely at first).
        const double tau = std::fmod(t, g_.period) - g_.start;
        const double up = g_.descent + g_.hold;
        double acc = 0.0;
        if (tau > 0.0 && tau < g_.descent)
            acc = -g_.depth_m / (g_.descent * g_.descent) * min_jerk_acc(tau / g_.descent);
        else if (tau > up && tau < up + g_.ascent)
            acc = g_.depth_m / (g_.ascent * g_.ascent) * min_jerk_acc((tau - up) / g_.ascent);
        return std::max(0.0, params_.mass_kg * (kGravity + acc));
    }
    case Kind::jump: {
        const double tau = std::fmod(t, g_.period) - g_.start - g_.pause;
        if (tau <= 0.0) return weight;
        if (tau < g_.push) return weight * push_off_bw(tau / g_.push, push_gain_);
        if (tau < g_.push + g_.flight) return 0.0;
        if (tau < g_.push + g_.flight + g_.landing)
            return weight * landing_bw((tau - g_.push - g_.flight) / params_.gesture_speed, landing_gain_);
        return weight;
    }
    }
    return weight;
}

WalkerState Walker::stand_state(double t) const
{
    using namespace timeline;
    WalkerState out;
    double share = 0.5 + 0.03 * sway(0, t);  // of the load on the left foot
    double balance = 0.2, tilt = 0.1;        // sway amplitudes within a foot
    std::array<SoleRoll, 2> base = {standing_roll(), standing_roll()};
    std::array<bool, 2> stance = {true, true};

    switch (kind_) {
    case Kind::shift: {
        // Side to side: more sway within the loaded foot while the weight is on it.
        const double tau = std::fmod(t, kShiftPeriod);
        const double side = smoothstep(kShiftLeft, kShiftLeft + kShiftTime, tau) -
                            2.0 * smoothstep(kShiftRight, kShiftRight + 2.0 * kShiftTime, tau) +
                            smoothstep(kShiftBack, kShiftBack + kShiftTime, tau);
        share = share + side * (kShiftShare - 0.5);
        balance += 0.1 * std::fabs(side);
        tilt += 0.15 * std::fabs(side);
        break;
    }
    case Kind::one_foot: {
        const double tau = std::fmod(t, kOneFootPeriod);
        const double on_left = smoothstep(kOneFootShift, kOneFootShift + kOneFootShiftTime, tau) *
                               (1.0 - smoothstep(kOneFootDown, kOneFootDown + kOneFootShiftTime, tau));
        share = share + on_left * (1.0 - share);
        // Balancing on one foot sways more, within that foot.
        balance += 0.25 * on_left;
        tilt += 0.3 * on_left;
        stance[1] = !(tau >= kOneFootShift + kOneFootShiftTime && tau <= kOneFootDown);
        break;
    }
    case Kind::crouch: {
        const double tau = std::fmod(t, g_.period) - g_.start;
        const double up = g_.descent + g_.hold;
        const double depth = tau < up ? min_jerk(tau / g_.descent) : 1.0 - min_jerk((tau - up) / g_.ascent);
        // Knees forward: the load moves a little towards the forefoot.
        for (auto& r : base) r = swayed(r, -0.25 * depth, 0.0);
        break;
    }
    case Kind::jump: {
        const double tau = std::fmod(t, g_.period) - g_.start - g_.pause;
        double toes = 0.0;
        if (g_.pause > 0.0 && tau > -g_.pause && tau <= 0.0)
            toes = smoothstep(-g_.pause, -g_.pause + kJumpToesRise, tau);  // up on the toes, holding
        else if (tau > 0.0 && tau < g_.push)
            toes = std::max(g_.pause > 0.0 ? 1.0 - smoothstep(0.0, 0.3, tau / g_.push) : 0.0,
                            smoothstep(0.55, 0.9, tau / g_.push));  // rising onto the toes before take-off
        else if (tau >= g_.push + g_.flight)
            toes = 1.0 - smoothstep(0.02, 0.15, tau - g_.push - g_.flight);  // forefoot first
        else if (tau >= g_.push)
            stance = {false, false};
        for (auto& r : base) r = mix(r, tiptoe_roll(), toes);
        break;
    }
    default:
        break;
    }

    const double total = body_force_n(t);
    const std::array<double, 2> part = {total * share, total - total * share};
    for (int side = 0; side < 2; ++side) {
        FootState& f = out.feet[side];
        f.pose = stand_feet_[side];
        f.stance = stance[side];
        f.force_n = stance[side] ? part[side] : 0.0;
        f.roll = swayed(base[side], balance * sway(1 + side, t), tilt * sway(3 + side, t));
    }
    return out;
}

// --- the scripts' paths ----------------------------------------------------------------

namespace {

// Lays footfalls along a path of body poses, one per step, sides alternating; step k's
// heel strikes at t0 + k T_step (jittered), its toe leaves a stance later.
class Planner {
public:
    Planner(const WalkerParams& p, std::uint64_t seed, Pose start, double t0)
        : p_(p), seed_(seed), body_(start), t0_(t0), step_s_(60.0 / p.cadence_steps_per_min),
          stance_s_(2.0 * step_s_ * p.stance_fraction)
    {
        place();
    }

    void walk(double distance)
    {
        const int n = std::max(1, static_cast<int>(std::ceil(distance / p_.step_length_m - 1e-9)));
        const double step = distance / n;
        for (int i = 0; i < n; ++i) {
            body_.x_m += step * std::cos(body_.theta_rad);
            body_.y_m += step * std::sin(body_.theta_rad);
            place();
        }
    }
    // Turning on the spot: each step turns the body by angle / steps.
    void turn(double angle, int steps)
    {
        for (int i = 0; i < steps; ++i) {
            body_.theta_rad = std::remainder(body_.theta_rad + angle / steps, 2.0 * pi);
            place();
        }
    }
    double end_s() const { return t0_ + k_ * step_s_; }
    std::vector<Footfall> take() { return std::move(falls_); }

private:
    void place()
    {
        const int side = static_cast<int>(k_ % 2);
        const double sign = side == 0 ? 1.0 : -1.0;
        const double v = p_.variation;
        auto g = [&](int j) { return random::gaussian(seed_, static_cast<std::uint64_t>(k_), j); };
        // Step-to-step variation: ~8 mm of placement, 1.5 degrees of heading, 1% of timing.
        const double along = 0.008 * v * g(0), across = sign * p_.step_width_m / 2.0 + 0.008 * v * g(1);
        const double c = std::cos(body_.theta_rad), s = std::sin(body_.theta_rad);
        Footfall f;
        f.side = side;
        f.pose.x_m = body_.x_m + along * c - across * s;
        f.pose.y_m = body_.y_m + along * s + across * c;
        f.pose.theta_rad = std::remainder(body_.theta_rad + sign * p_.toe_out_rad + 0.025 * v * g(2), 2.0 * pi);
        f.on_s = t0_ + static_cast<double>(k_) * step_s_ + 0.01 * v * step_s_ * g(3);
        f.off_s = f.on_s + stance_s_ * (1.0 + 0.01 * v * g(4));
        falls_.push_back(f);
        ++k_;
    }

    WalkerParams p_;
    std::uint64_t seed_;
    Pose body_;
    double t0_, step_s_, stance_s_;
    long k_ = 0;
    std::vector<Footfall> falls_;
};

// Back and forth between two points: walk there, turn round on the spot in four steps,
// walk back, turn round, until the footfalls cover `until_s`.
Walker shuttle(const WalkerParams& p, std::uint64_t seed, Pose start, double distance, double t0, double until_s)
{
    Planner plan(p, seed, start, t0);
    while (plan.end_s() < until_s) {
        plan.walk(distance);
        plan.turn(pi, 4);
    }
    return Walker(p, plan.take());
}

// The navigation scripts (seed 2.1 and 2.2.1), one repetition each; feet facing +x, the
// left 0.1 m to the left of `at`, the right 0.1 m to its right. Steps take 0.4 s in the air.
//   pivot   at x = 2.5 tiles: stand 1.5 s; the left foot steps out one tile east and one
//           north of the right (the pivot: 0.43 m at 45 degrees) and stays 2 s; back; 6 s
//   slide   at x = 2.5 tiles: stand 1.5 s; the left foot lands 0.5 m north of the right,
//           rests 0.4 s, slides one tile east at a steady 0.61 m/s, lifts while still
//           moving (a flick) and comes back; 6 s
//   tape    from x = 2.5 tiles, three steps east to x = 5.5 tiles (1.68 m: past the magic
//           tape, 0.35 m from the edge), stand 3 s, four steps back; 10 s
//   arrow   standing in the middle of the classic interface's arrows (navigate.hpp's
//           layout, x = 1.5 tiles), the left foot presses the north arrow for 1.5 s; 6 s
//   slider  standing at x = 3.5 tiles, the right foot lands on the zoom slider (the last
//           column) at y = 0.45 and slides up to y = 1.35 in 1.5 s; back; 8 s
}  // namespace

std::pair<std::array<std::vector<FootMove>, 2>, double> navigation_moves(FloorScript script, const WalkerParams& p,
                                                                         const floor::Geometry& g,
                                                                         std::optional<Pose> at)
{
    // Feet lengthwise in the middle of a tile's column (the sole is 0.26 m long, a tile
    // 0.3048 m): a foot put down flat across two tiles may read as two contacts.
    const double tile = g.pitch_m, cy = g.depth_m() / 2.0;
    Pose c{2.5 * tile, cy, 0.0};
    if (script == FloorScript::arrow) c.x_m = 1.5 * tile;
    if (script == FloorScript::slider) c.x_m = 3.5 * tile;
    if (at) c = *at;
    const auto pose = [](double x, double y) { return Pose{x, y, 0.0}; };
    const Pose l0 = pose(c.x_m, c.y_m + 0.1), r0 = pose(c.x_m, c.y_m - 0.1);
    std::array<std::vector<FootMove>, 2> m;
    // A foot's timeline from a list of (until, pose, contact): it moves from where it was.
    const auto plan = [&](int side, Pose start, std::initializer_list<std::tuple<double, Pose, bool>> steps) {
        double t = 0.0;
        Pose at_ = start;
        for (const auto& [until, to, contact] : steps) {
            m[side].push_back({t, until, at_, to, contact});
            t = until;
            at_ = to;
        }
    };
    double period = 6.0;
    switch (script) {
    case FloorScript::pivot: {
        const Pose ne = pose(r0.x_m + tile, r0.y_m + tile);  // 0.43 m out at 45 degrees
        plan(0, l0, {{1.5, l0, true}, {1.9, ne, false}, {3.9, ne, true}, {4.3, l0, false}, {6.0, l0, true}});
        plan(1, r0, {{6.0, r0, true}});
        break;
    }
    case FloorScript::slide: {
        const Pose s1 = pose(r0.x_m, r0.y_m + 0.5), s2 = pose(r0.x_m + tile, r0.y_m + 0.5);
        plan(0, l0, {{1.5, l0, true}, {1.9, s1, false}, {2.3, s1, true}, {2.8, s2, true}, {3.2, l0, false}, {6.0, l0, true}});
        m[0][3].steady = true;  // a flick: still moving as it lifts
        plan(1, r0, {{6.0, r0, true}});
        break;
    }
    case FloorScript::tape: {
        period = 10.0;
        const Pose r1 = pose(c.x_m + tile, r0.y_m), l1 = pose(c.x_m + 2 * tile, l0.y_m);
        const Pose r2 = pose(c.x_m + 3 * tile, r0.y_m), l2 = pose(c.x_m + 3 * tile, l0.y_m);
        plan(0, l0, {{1.6, l0, true}, {2.0, l1, false}, {2.8, l1, true}, {3.2, l2, false}, {6.0, l2, true},
                     {6.4, l1, false}, {7.2, l1, true}, {7.6, l0, false}, {10.0, l0, true}});
        plan(1, r0, {{1.0, r0, true}, {1.4, r1, false}, {2.2, r1, true}, {2.6, r2, false}, {6.6, r2, true},
                     {7.0, r1, false}, {7.8, r1, true}, {8.2, r0, false}, {10.0, r0, true}});
        break;
    }
    case FloorScript::arrow: {
        const Pose north = pose(c.x_m, cy + tile + 0.03);
        plan(0, l0, {{1.5, l0, true}, {1.9, north, false}, {3.4, north, true}, {3.8, l0, false}, {6.0, l0, true}});
        plan(1, r0, {{6.0, r0, true}});
        break;
    }
    case FloorScript::slider: {
        period = 8.0;
        const Pose z1 = pose(g.width_m() - tile / 2, 0.45), z2 = pose(g.width_m() - tile / 2, 1.35);
        plan(0, l0, {{8.0, l0, true}});
        plan(1, r0, {{1.5, r0, true}, {1.9, z1, false}, {2.3, z1, true}, {3.8, z2, true}, {4.2, r0, false}, {8.0, r0, true}});
        break;
    }
    default:
        throw std::invalid_argument("not a navigation script");
    }
    (void)p;
    return {std::move(m), period};
}

namespace {

Walker navigation_walker(FloorScript script, const WalkerParams& p, const floor::Geometry& g, std::optional<Pose> at,
                         std::uint64_t seed)
{
    auto [m, period] = navigation_moves(script, p, g, at);
    return Walker(p, std::move(m), period, seed);
}

}  // namespace

std::vector<Walker> make_walkers(FloorScript script, const WalkerParams& p, const floor::Geometry& g, double seconds,
                                 std::uint64_t seed, std::optional<Pose> at, std::optional<double> lane)
{
    if (const char* why = validate(p)) throw std::invalid_argument(why);
    if (!g.valid()) throw std::invalid_argument("invalid floor geometry");
    if (!(std::isfinite(seconds) && seconds >= 0.0)) throw std::invalid_argument("seconds must be >= 0");
    const double w = g.width_m(), d = g.depth_m();
    // Walks start and turn 0.6 m beyond the floor's edges, out of its reach.
    const double margin = 0.6;
    const double y = lane.value_or(d / 2.0);
    if (!std::isfinite(y)) throw std::invalid_argument("lane must be finite");
    const double until = seconds + 3.0;
    const double step_s = 60.0 / p.cadence_steps_per_min;
    const std::uint64_t s0 = random::mix(seed, 1), s1 = random::mix(seed, 2);

    Pose stand_at{(std::floor(g.cols / 2.0) - 0.5) * g.pitch_m, std::floor(g.rows / 2.0) * g.pitch_m, 0.0};
    if (at) stand_at = *at;
    if (!(std::isfinite(stand_at.x_m) && std::isfinite(stand_at.y_m) && std::isfinite(stand_at.theta_rad)))
        throw std::invalid_argument("the standing place must be finite");

    std::vector<Walker> out;
    switch (script) {
    case FloorScript::cross:
        out.push_back(shuttle(p, s0, {-margin, y, 0.0}, w + 2.0 * margin, -step_s, until));
        break;
    case FloorScript::diagonal: {
        const double k = margin / std::numbers::sqrt2;
        out.push_back(shuttle(p, s0, {-k, -k * d / w, std::atan2(d, w)}, std::hypot(w + 2.0 * k, d + 2.0 * k * d / w),
                              -step_s, until));
        break;
    }
    case FloorScript::turn:
        // In to the middle, turn round there, out again (and round, off the floor).
        out.push_back(shuttle(p, s0, {-margin, y, 0.0}, w / 2.0 + margin, -step_s, until));
        break;
    case FloorScript::two_walkers: {
        // Opposite directions on lanes 0.45 m apart; the second walker lighter, quicker
        // and with shorter steps, half a step out of phase.
        out.push_back(shuttle(p, s0, {-margin, y - 0.225, 0.0}, w + 2.0 * margin, -step_s, until));
        WalkerParams q = p;
        q.mass_kg = 0.8 * p.mass_kg;
        q.cadence_steps_per_min = std::min(200.0, 1.06 * p.cadence_steps_per_min);
        q.step_length_m = 0.94 * p.step_length_m;
        const double q_step_s = 60.0 / q.cadence_steps_per_min;
        out.push_back(shuttle(q, s1, {w + margin, y + 0.225, pi}, w + 2.0 * margin, -1.5 * q_step_s, until));
        break;
    }
    case FloorScript::stand:
        out.emplace_back(Walker::Kind::stand, p, stand_at, s0);
        break;
    case FloorScript::one_foot:
        out.emplace_back(Walker::Kind::one_foot, p, stand_at, s0);
        break;
    case FloorScript::crouch:
        out.emplace_back(Walker::Kind::crouch, p, stand_at, s0);
        break;
    case FloorScript::jump:
        out.emplace_back(Walker::Kind::jump, p, stand_at, s0);
        break;
    case FloorScript::shift:
        out.emplace_back(Walker::Kind::shift, p, stand_at, s0);
        break;
    case FloorScript::pivot:
    case FloorScript::slide:
    case FloorScript::tape:
    case FloorScript::arrow:
    case FloorScript::slider:
        out.push_back(navigation_walker(script, p, g, at, s0));
        break;
    default:
        for (const ScenarioPlan& plan : scenario_plans(script, p, g, seconds, seed, at, lane))
            out.push_back(standard_plan_walker(plan, p, seconds, s0));
        break;
    }
    return out;
}

}  // namespace niw::sim
