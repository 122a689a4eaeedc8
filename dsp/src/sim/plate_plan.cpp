// The plate walker's stepping: scenario intents (scenario.hpp) turned into each foot's
// segments and the body's events. Every step is placed from the foot that stays down (a
// step ahead of it and a step width beside it; on a turn, a stance width beside it at the
// new heading, so the feet pivot about the stance foot); timing from the cadence, with a
// stance fraction that falls from the real walk's towards brisk walking's.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <stdexcept>

#include "floor_random.hpp"
#include "niw/sim/plate_walker.hpp"

namespace niw::sim {

namespace {

using std::numbers::pi;
using K = Intent::Kind;
using Seg = PlateSegment::Kind;

class PlatePlanner {
public:
    PlatePlanner(const WalkerParams& p, std::uint64_t seed, const Pose& start)
        : p_(p), seed_(seed), heading_(start.theta_rad)
    {
        step_s_ = 60.0 / p.cadence_steps_per_min;
        const double beta = PlateWalker::stance_fraction(p.cadence_steps_per_min, k_);
        swing_s_ = 2.0 * step_s_ * (1.0 - beta);
        const double c = std::cos(start.theta_rad), s = std::sin(start.theta_rad), h = p.stance_width_m / 2;
        for (int side = 0; side < 2; ++side) {
            const double sg = side == 0 ? 1.0 : -1.0;
            feet_[side] = {start.x_m - sg * h * s, start.y_m + sg * h * c, start.theta_rad + sg * p.toe_out_rad};
            segs_[side].push_back({Seg::stance, 0.0, 0.0, feet_[side], feet_[side], false});
        }
    }

    void play(const Intent& i)
    {
        switch (i.kind) {
        case K::walk: walk(i.amount, 1.0); break;
        case K::back: walk(i.amount, -1.0); break;
        case K::side: side(i.amount); break;
        case K::turn: turn(i.amount, std::max(1, i.steps)); break;
        case K::in_place:
            for (int j = 0; j < i.steps; ++j) step(next_, feet_[next_], step_s_, 0.4);
            break;
        case K::stand: t_ += i.amount; break;
        case K::go_to: {
            const Pose body{(feet_[0].x_m + feet_[1].x_m) / 2, (feet_[0].y_m + feet_[1].y_m) / 2, heading_};
            for (const Intent& j : resolve_go_to(i, body)) play(j);
            break;
        }
        case K::lift: {
            // the right foot up in place for `amount` seconds
            lift(1, feet_[1], i.amount);
            t_ += i.amount + step_s_ - swing_s_;
            break;
        }
        case K::shift:
            events_.push_back({BodyEvent::Kind::shift, t_, i.times[0], i.amount, 0.0, 0.0});
            t_ += i.times[0];
            break;
        case K::crouch:
            events_.push_back({BodyEvent::Kind::crouch, t_, i.times[0], i.times[1], i.times[2], i.amount});
            t_ += i.times[0] + i.times[1] + i.times[2];
            break;
        case K::jump: {
            const double start = t_ + i.amount, push = i.times[0], flight = i.times[1];
            events_.push_back({BodyEvent::Kind::jump, start, push, flight, i.times[2], i.amount});
            for (int side = 0; side < 2; ++side) {
                close(side, start + push);
                segs_[side].push_back({Seg::swing, start + push, start + push + flight, feet_[side], feet_[side], false});
                segs_[side].push_back({Seg::stance, start + push + flight, 0.0, feet_[side], feet_[side], false});
            }
            t_ = start + push + flight + i.times[2];
            break;
        }
        }
    }

    PlateWalker finish(const WalkerParams& p, std::uint64_t seed)
    {
        for (auto& s : segs_) s.back().end_s = std::numeric_limits<double>::infinity();
        // a stance between two swings of a walk rolls from heel to toe
        const double stance = 2.0 * step_s_ - swing_s_;
        for (auto& segs : segs_)
            for (std::size_t k = 1; k + 1 < segs.size(); ++k)
                if (segs[k].kind == Seg::stance && segs[k - 1].kind == Seg::swing && segs[k + 1].kind == Seg::swing &&
                    segs[k].end_s - segs[k].start_s <= 1.5 * stance && walking_[&segs - segs_.data()].count(k))
                    segs[k].step = true;
        return PlateWalker(p, std::move(segs_), std::move(events_), 0.0, seed);
    }

private:
    double jitter(int j) const
    {
        return (2.0 * random::uniform01(seed_, 5000 + static_cast<std::uint64_t>(n_), static_cast<std::uint64_t>(j)) - 1.0) *
               p_.variation;
    }
    static Pose offset(const Pose& from, double heading, double along, double left, double theta)
    {
        const double c = std::cos(heading), s = std::sin(heading);
        return {from.x_m + along * c - left * s, from.y_m + along * s + left * c, std::remainder(theta, 2 * pi)};
    }
    void close(int side, double at)
    {
        PlateSegment& last = segs_[side].back();
        last.end_s = at;
    }
    void lift(int side, const Pose& to, double swing)
    {
        close(side, t_);
        segs_[side].push_back({Seg::swing, t_, t_ + swing, feet_[side], to, false});
        segs_[side].push_back({Seg::stance, t_ + swing, 0.0, to, to, false});
        feet_[side] = to;
    }
    // One step of `side` to `to`, taking `period`; the body bounces by `bounce` of a walk's.
    void step(int side, Pose to, double period, double bounce, bool walking = false)
    {
        to.x_m += 0.006 * jitter(0);
        to.y_m += 0.006 * jitter(1);
        to.theta_rad = std::remainder(to.theta_rad + 0.02 * jitter(2), 2 * pi);
        const double ds = period - swing_s_;
        const double amp = std::min(k_.bounce_max, k_.bounce_fit * p_.cadence_steps_per_min / k_.bounce_fit_cadence) * bounce;
        events_.push_back({BodyEvent::Kind::bounce, t_ - ds / 2 - period / 2, period, amp, 0.0, 0.0});
        lift(side, to, swing_s_ * (1.0 + 0.02 * jitter(3)));
        if (walking) walking_[side].insert(segs_[side].size() - 1);
        t_ += period;
        next_ = 1 - side;
        ++n_;
    }
    void walk(double distance, double direction)
    {
        const double len = direction > 0 ? p_.step_length_m : p_.step_length_m * k_.back_step;
        const int n = std::max(1, static_cast<int>(std::ceil(distance / len - 1e-9)));
        const double s = direction * distance / n;
        for (int i = 0; i <= n; ++i) {
            const int side = next_, other = 1 - side;
            const double sg = side == 0 ? 1.0 : -1.0;
            // a step ahead of the stance foot (the last one closes beside it), a step width
            // to its side, measured along the walk's heading
            const double along = i < n ? s : 0.0, width = i < n ? p_.step_width_m : p_.stance_width_m;
            const Pose& st = feet_[other];
            step(side, offset(st, heading_, along, sg * width, heading_ + sg * p_.toe_out_rad), step_s_,
                 direction > 0 ? 1.0 : 0.7, i > 0 && i < n);
        }
    }
    void side(double distance)
    {
        const int n = std::max(1, static_cast<int>(std::ceil(std::abs(distance) / k_.side_step_m - 1e-9)));
        const int lead = distance > 0 ? 0 : 1;
        const double reach = std::abs(distance) / n, sg = lead == 0 ? 1.0 : -1.0;
        for (int i = 0; i < n; ++i) {
            step(lead, offset(feet_[lead], heading_, 0.0, sg * reach, feet_[lead].theta_rad), 1.1 * step_s_, 0.6);
            step(1 - lead, offset(feet_[lead], heading_, 0.0, -sg * p_.stance_width_m, feet_[1 - lead].theta_rad),
                 1.1 * step_s_, 0.6);
        }
    }
    void turn(double angle, int n)
    {
        int side = angle > 0 ? 0 : 1;  // the inside foot opens the turn
        const double period = k_.turn_step_s * step_s_;
        for (int k = 1; k <= n + 1; ++k) {
            const double h = heading_ + angle * std::min(k, n) / n, sg = side == 0 ? 1.0 : -1.0;
            step(side, offset(feet_[1 - side], h, 0.0, sg * p_.stance_width_m, h + sg * p_.toe_out_rad), period, 0.5);
            side = 1 - side;
        }
        heading_ = std::remainder(heading_ + angle, 2 * pi);
    }

    WalkerParams p_;
    PlateTuning k_;
    std::uint64_t seed_;
    double heading_, t_ = 0.0, step_s_ = 0.6, swing_s_ = 0.4;
    long n_ = 0;
    int next_ = 0;
    std::array<Pose, 2> feet_;
    std::array<std::vector<PlateSegment>, 2> segs_;
    std::array<std::set<std::size_t>, 2> walking_;
    std::vector<BodyEvent> events_;
};

// The navigation scripts' moves as segments: each foot's timeline kept, its curves the
// plate walker's.
PlateWalker navigation_plate(FloorScript script, const WalkerParams& p, const floor::Geometry& g, std::optional<Pose> at,
                             std::uint64_t seed)
{
    auto [moves, period] = navigation_moves(script, p, g, at);
    std::array<std::vector<PlateSegment>, 2> segs;
    for (int side = 0; side < 2; ++side)
        for (const FootMove& m : moves[side]) {
            const bool still = m.from.x_m == m.to.x_m && m.from.y_m == m.to.y_m && m.from.theta_rad == m.to.theta_rad;
            const Seg kind = !m.contact ? Seg::swing : still ? Seg::stance : m.steady ? Seg::slide_steady : Seg::slide;
            segs[side].push_back({kind, m.start_s, m.end_s, m.from, m.to, false});
        }
    return PlateWalker(p, std::move(segs), {}, period, seed);
}

}  // namespace

std::vector<PlateWalker> make_plate_walkers(FloorScript script, const WalkerParams& p, const floor::Geometry& g,
                                            double seconds, std::uint64_t seed, std::optional<Pose> at,
                                            std::optional<double> lane)
{
    if (const char* why = validate(p)) throw std::invalid_argument(why);
    if (!g.valid()) throw std::invalid_argument("invalid floor geometry");
    if (!(std::isfinite(seconds) && seconds >= 0.0)) throw std::invalid_argument("seconds must be >= 0");
    if (lane && !std::isfinite(*lane)) throw std::invalid_argument("lane must be finite");
    if (at && !(std::isfinite(at->x_m) && std::isfinite(at->y_m) && std::isfinite(at->theta_rad)))
        throw std::invalid_argument("the standing place must be finite");
    const std::uint64_t s0 = random::mix(seed, 31);
    std::vector<PlateWalker> out;
    if (!has_plan(script)) {
        out.push_back(navigation_plate(script, p, g, at, s0));
        return out;
    }
    const auto plans = scenario_plans(script, p, g, seconds, seed, at, lane);
    for (std::size_t w = 0; w < plans.size(); ++w) {
        WalkerParams q = p;
        if (w == 1) {  // two-walkers: the second lighter, quicker, shorter steps (as the standard's)
            q.mass_kg = 0.8 * p.mass_kg;
            q.cadence_steps_per_min = std::min(200.0, 1.06 * p.cadence_steps_per_min);
            q.step_length_m = 0.94 * p.step_length_m;
        }
        const std::uint64_t sw = random::mix(s0, w);
        PlatePlanner plan(q, sw, plans[w].start);
        for (const Intent& i : plans[w].intents) plan.play(i);
        out.push_back(plan.finish(q, sw));
    }
    return out;
}

}  // namespace niw::sim
