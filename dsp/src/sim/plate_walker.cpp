// The plate walker's body and feet over time, and its shoe sole (plate_walker.hpp). The
// curves marked "fitted" come from bench/fit_plate_walker.py on the BTKData force-plate
// walk (Eb015pi; licence in COPYRIGHT-BTKData.txt beside this file).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"
#include "integrate.hpp"
#include "niw/sim/plate_walker.hpp"

namespace niw::sim {

namespace {

using std::numbers::pi;

// Fitted: a foot's share of the load over the double support after heel strike (u = 0,
// 0.1, ..., 1 of it), and the centre of pressure's progress along and across the sole
// over a stance (fractions of PlateTuning::cop_travel and cop_medial).
constexpr double kAccept[11] = {0.000, 0.133, 0.227, 0.341, 0.479, 0.595, 0.694, 0.757, 0.804, 0.859, 1.000};
constexpr double kCopAlong[11] = {0.000, 0.061, 0.061, 0.061, 0.203, 0.203, 0.208, 0.566, 0.788, 0.875, 1.000};
constexpr double kCopMedial[11] = {0.000, 0.259, 0.528, 0.528, 0.606, 0.606, 0.606, 0.986, 1.000, 1.000, 1.000};

double table(const double (&v)[11], double u)
{
    u = std::clamp(u, 0.0, 1.0) * 10.0;
    const int i = std::min(9, static_cast<int>(u));
    return v[i] + (u - i) * (v[i + 1] - v[i]);
}

// The cycloid: zero velocity at both ends, the peak speed (2x the mean) at the middle.
double cycloid(double u)
{
    u = std::clamp(u, 0.0, 1.0);
    return u - std::sin(2.0 * pi * u) / (2.0 * pi);
}

double ramp(double a, double b, double x)  // raised-cosine step from 0 at a to 1 at b
{
    if (x <= a) return 0.0;
    if (x >= b) return 1.0;
    return 0.5 - 0.5 * std::cos(pi * (x - a) / (b - a));
}

double wrap(double a) { return std::remainder(a, 2.0 * pi); }

Pose between(const Pose& a, const Pose& b, double w)
{
    return {a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m), wrap(a.theta_rad + w * wrap(b.theta_rad - a.theta_rad))};
}

// Jump: the push-off's unweighting dip (body weights below standing) and the part of the
// push-off it takes; the propulsion then ends where the force falls to zero at take-off.
constexpr double kJumpDip = 0.5, kJumpDipPart = 0.35, kJumpPropulsionEnd = 0.85;
constexpr double kLandingTau_s = 0.05;  // the landing's absorption peaks this long after touch-down

// Jump push-off over tau in [0, 1]: body-weight multiple with propulsion gain P.
double push_bw(double tau, double P)
{
    if (tau < kJumpDipPart) return 1.0 - kJumpDip * std::sin(pi * tau / kJumpDipPart);
    if (tau < kJumpPropulsionEnd) return 1.0 + P * std::sin(pi * (tau - kJumpDipPart) / (kJumpPropulsionEnd - kJumpDipPart));
    return 1.0 - (tau - kJumpPropulsionEnd) / (1.0 - kJumpPropulsionEnd);  // to zero at take-off
}
// Landing, t seconds after touch-down: from zero load to an absorption peak, back to 1.
double land_bw(double t, double K)
{
    const double x = t / kLandingTau_s;
    return 1.0 - std::exp(-t / 0.01) + K * x * std::exp(1.0 - x);
}

}  // namespace

// --- the sole --------------------------------------------------------------------------

ShoeSole::ShoeSole(double length_m, double width_m, double spacing_m) : length_m_(length_m), width_m_(width_m)
{
    if (!(std::isfinite(length_m) && std::isfinite(width_m) && std::isfinite(spacing_m) && length_m > 0 &&
          width_m > 0 && spacing_m > 0 && spacing_m <= std::min(length_m, width_m) / 4))
        throw std::invalid_argument("shoe sole: length, width > 0 and spacing <= a quarter of both");
    // A hexagonal lattice: rows across the foot sqrt(3)/2 spacing apart, every other row
    // shifted by half a spacing.
    const double row = spacing_m * std::sqrt(3.0) / 2.0;
    const int rows = static_cast<int>(std::floor(length_m / row));
    for (int i = 0; i < rows; ++i) {
        const double a = -length_m / 2 + (i + 0.5) * (length_m / rows);
        const double shift = (i % 2) * spacing_m / 2;
        for (double l = -width_m / 2 + shift; l <= width_m / 2; l += spacing_m)
            if (covers(a, l)) {
                along_.push_back(a);
                lateral_.push_back(l);
            }
    }
}

double ShoeSole::half_width(double t) const
{
    if (!(t >= 0.0 && t <= 1.0)) return 0.0;
    // widest across the metatarsal heads (72% of the length), two thirds of that at the heel
    double w = 0.66 + 0.34 * std::exp(-std::pow((t - 0.72) / 0.25, 2));
    constexpr double heel = 0.12, toe = 0.84;  // where the rounded ends begin
    if (t < heel) w *= std::sqrt(std::max(0.0, 1.0 - std::pow((heel - t) / heel, 2)));
    if (t > toe) w *= std::sqrt(std::max(0.0, 1.0 - std::pow((t - toe) / (1.0 - toe), 2)));
    return w * width_m_ / 2;
}

bool ShoeSole::covers(double along_m, double lateral_m) const
{
    return std::abs(lateral_m) <= half_width(along_m / length_m_ + 0.5);
}

Footprint::Load ShoeSole::press(const floor::Geometry& g, const PlateFoot& foot, int side,
                                std::span<Footprint::TileSum> tiles) const
{
    Footprint::Load out;
    out.centroid = {foot.pose.x_m, foot.pose.y_m};
    if (!(foot.force_n > 0.0) || !std::isfinite(foot.force_n)) return out;
    // The part of the sole on the ground: `ground` foot lengths around the centre of pressure.
    const double c = std::clamp(foot.cop_along, -0.5, 0.5) * length_m_;
    const double half = std::clamp(foot.ground, 0.05, 1.0) * length_m_ / 2;
    const double lo = std::max(-length_m_ / 2, c - half), hi = std::min(length_m_ / 2, c + half);
    const double target_l = foot.cop_lateral * width_m_;
    // p = 1 + alpha (a - mean a) + beta (l - mean l) over that part puts its centroid on
    // (c, target_l): the 2 x 2 system of the part's second moments.
    double n = 0, sa = 0, sl = 0;
    for (std::size_t k = 0; k < along_.size(); ++k)
        if (along_[k] >= lo && along_[k] <= hi) {
            n += 1;
            sa += along_[k];
            sl += lateral_[k];
        }
    if (n == 0) return out;
    const double ma = sa / n, ml = sl / n;
    double vaa = 0, val = 0, vll = 0;
    for (std::size_t k = 0; k < along_.size(); ++k)
        if (along_[k] >= lo && along_[k] <= hi) {
            const double da = along_[k] - ma, dl = lateral_[k] - ml;
            vaa += da * da / n;
            val += da * dl / n;
            vll += dl * dl / n;
        }
    const double det = vaa * vll - val * val, ea = c - ma, el = target_l - ml;
    const double alpha = det > 0 ? (ea * vll - el * val) / det : 0.0, beta = det > 0 ? (el * vaa - ea * val) / det : 0.0;
    const auto pressure = [&](std::size_t k) {
        return std::max(0.0, 1.0 + alpha * (along_[k] - ma) + beta * (lateral_[k] - ml));
    };
    double total = 0;
    for (std::size_t k = 0; k < along_.size(); ++k)
        if (along_[k] >= lo && along_[k] <= hi) total += pressure(k);
    if (!(total > 0)) return out;
    const double scale = foot.force_n / total;
    const double cs = std::cos(foot.pose.theta_rad), sn = std::sin(foot.pose.theta_rad);
    const double outward = side == 0 ? 1.0 : -1.0;  // the left foot's lateral edge is on its left
    Footprint::Accumulator sum{tiles, out};
    for (std::size_t k = 0; k < along_.size(); ++k) {
        if (!(along_[k] >= lo && along_[k] <= hi)) continue;
        const double v = outward * lateral_[k];
        const double x = foot.pose.x_m + along_[k] * cs - v * sn, y = foot.pose.y_m + along_[k] * sn + v * cs;
        const int tile = g.tile_at({x, y});
        if (tile >= 0) sum.add(tile, scale * pressure(k), x, y);
    }
    sum.finish();
    return out;
}

// --- the walker ------------------------------------------------------------------------

double PlateWalker::stance_fraction(double cadence, const PlateTuning& k)
{
    const double u = (cadence - k.slow_cadence) / (k.brisk_cadence - k.slow_cadence);
    return std::clamp(k.slow_stance + u * (k.brisk_stance - k.slow_stance), 0.55, 0.82);
}

PlateWalker::PlateWalker(const WalkerParams& p, std::array<std::vector<PlateSegment>, 2> feet,
                         std::vector<BodyEvent> events, double period_s, std::uint64_t seed)
    : params_(p), feet_(std::move(feet)), events_(std::move(events)), period_(period_s),
      sole_(p.foot_length_m, p.foot_width_m)
{
    for (const auto& f : feet_)
        if (f.empty()) throw std::invalid_argument("plate walker: each foot needs a segment");
    const double step_s = 60.0 / p.cadence_steps_per_min, beta = stance_fraction(p.cadence_steps_per_min, k_);
    stance_s_ = 2.0 * step_s * beta;
    ramp_s_ = std::max(0.08, step_s * (2.0 * beta - 1.0));  // a double support
    for (BodyEvent& e : events_) {
        if (e.kind != BodyEvent::Kind::jump) continue;
        // The push-off's impulse gives the take-off speed g flight / 2 and the landing's
        // takes it back (integrals of F / m g - 1): each gain solves its linear condition.
        const double push = e.a, need = e.b / 2.0, landing = e.c;
        const double p0 = integrate([](double u) { return push_bw(u, 0.0) - 1.0; }, 0.0, 1.0, 4000) * push;
        const double p1 = integrate([](double u) { return push_bw(u, 1.0) - push_bw(u, 0.0); }, 0.0, 1.0, 4000) * push;
        e.gain_push = (need - p0) / p1;
        const double l0 = integrate([](double s) { return land_bw(s, 0.0) - 1.0; }, 0.0, landing, 4000);
        const double l1 = integrate([](double s) { return land_bw(s, 1.0) - land_bw(s, 0.0); }, 0.0, landing, 4000);
        e.gain_land = (need - l0) / l1;
    }
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 3; ++j) {
            // quiet standing sways at 0.1-0.7 Hz
            sway_freq_[k][j] = 2.0 * pi * (0.1 + 0.6 * random::uniform01(seed, 300 + k, j));
            sway_phase_[k][j] = 2.0 * pi * random::uniform01(seed, 400 + k, j);
        }
}

double PlateWalker::sway(int k, double t) const
{
    double s = 0.0;
    for (int j = 0; j < 3; ++j) s += std::sin(sway_freq_[k][j] * t + sway_phase_[k][j]);
    return s / 3.0;
}

// How much of the weight a foot can take (0 in the air, 1 settled): the fitted acceptance
// after landing, its mirror before lifting.
double PlateWalker::capacity(int side, double tau, const PlateSegment*& seg) const
{
    const auto& f = feet_[static_cast<std::size_t>(side)];
    auto it = std::upper_bound(f.begin(), f.end(), tau, [](double x, const PlateSegment& s) { return x < s.start_s; });
    const std::size_t k = it == f.begin() ? 0 : static_cast<std::size_t>(it - f.begin() - 1);
    seg = &f[k];
    if (seg->kind == PlateSegment::Kind::swing) return 0.0;
    const bool wrap_ok = period_ > 0.0;
    const PlateSegment* prev = k > 0 ? &f[k - 1] : wrap_ok ? &f.back() : nullptr;
    const PlateSegment* next = k + 1 < f.size() ? &f[k + 1] : wrap_ok ? &f.front() : nullptr;
    double c = 1.0;
    if (prev && prev->kind == PlateSegment::Kind::swing) c *= table(kAccept, (tau - seg->start_s) / ramp_s_);
    if (next && next->kind == PlateSegment::Kind::swing) c *= table(kAccept, (seg->end_s - tau) / ramp_s_);
    return c;
}

double PlateWalker::body_force_n(double t) const
{
    const double m = params_.mass_kg, weight = m * kGravity;
    const double tau = period_ > 0.0 ? std::fmod(std::max(0.0, t), period_) : t;
    for (const BodyEvent& e : events_) {
        const double x = tau - e.start_s;
        switch (e.kind) {
        case BodyEvent::Kind::bounce:
            // one period of cos around the middle of a double support: integrates to 0
            if (x >= 0.0 && x < e.a) return weight * (1.0 + e.b * std::cos(2.0 * pi * (x / e.a - 0.5)));
            break;
        case BodyEvent::Kind::crouch: {
            // z = depth (1 - cos pi u) / 2 down, and back: z'' = +-depth pi^2 / (2 T^2) cos(pi u)
            const double down = e.a, hold = e.b, up = e.c, depth = e.d;
            if (x >= 0.0 && x < down) return std::max(0.0, m * (kGravity - depth * pi * pi / (2 * down * down) * std::cos(pi * x / down)));
            if (x >= down + hold && x < down + hold + up) {
                const double u = (x - down - hold) / up;
                return std::max(0.0, m * (kGravity + depth * pi * pi / (2 * up * up) * std::cos(pi * u)));
            }
            break;
        }
        case BodyEvent::Kind::jump: {
            const double push = e.a, flight = e.b, landing = e.c;
            if (x < 0.0 || x >= push + flight + landing) break;
            if (x < push) return weight * push_bw(x / push, e.gain_push);
            if (x < push + flight) return 0.0;
            return weight * land_bw(x - push - flight, e.gain_land);
        }
        case BodyEvent::Kind::shift:
            break;
        }
    }
    return weight;
}

PlateState PlateWalker::state(double t) const
{
    PlateState out;
    const double tau = period_ > 0.0 ? std::fmod(std::max(0.0, t), period_) : t;
    std::array<double, 2> cap{};
    std::array<const PlateSegment*, 2> seg{};
    for (int side = 0; side < 2; ++side) cap[side] = capacity(side, tau, seg[side]);
    // the standing share of the left foot: the weight shifts' targets, and the sway
    double share = 0.5;
    double toes = 0.0, knees = 0.0;  // jump: up on the toes; crouch: depth reached
    for (const BodyEvent& e : events_) {
        const double x = tau - e.start_s;
        if (e.kind == BodyEvent::Kind::shift && x > 0.0) share += (e.b - share) * ramp(0.0, e.a, x);
        if (e.kind == BodyEvent::Kind::crouch && x > 0.0 && x < e.a + e.b + e.c)
            knees = x < e.a + e.b ? ramp(0.0, e.a, x) : 1.0 - ramp(e.a + e.b, e.a + e.b + e.c, x);
        if (e.kind == BodyEvent::Kind::jump) {
            if (x > -e.d && x <= 0.0) toes = ramp(-e.d, -e.d + 0.25, x);
            else if (x > 0.0 && x < e.a) toes = std::max(e.d > 0.0 ? 1.0 - ramp(0.0, 0.3, x / e.a) : 0.0, ramp(0.5, 0.9, x / e.a));
            else if (x >= e.a + e.b && x < e.a + e.b + e.c) toes = 1.0 - ramp(0.0, 0.12, x - e.a - e.b);
        }
    }
    share = std::clamp(share + 0.03 * sway(0, t), 0.0, 1.0);
    const double sum = cap[0] + cap[1];
    const std::array<double, 2> part =
        cap[0] >= 1.0 && cap[1] >= 1.0 ? std::array<double, 2>{share, 1.0 - share}
        : sum > 0.0                    ? std::array<double, 2>{cap[0] / sum, cap[1] / sum}
                                       : std::array<double, 2>{0.0, 0.0};
    const double total = body_force_n(t);
    const double heel_strike = k_.cop_start - 0.5, toe_off = k_.cop_start + k_.cop_travel - 0.5;
    const double standing = k_.standing_cop - 0.5;
    for (int side = 0; side < 2; ++side) {
        const PlateSegment& s = *seg[side];
        PlateFoot& f = out.feet[side];
        const double span = s.end_s - s.start_s;
        const double u = span > 0.0 && std::isfinite(span) ? std::clamp((tau - s.start_s) / span, 0.0, 1.0) : 1.0;
        f.pose = between(s.from, s.to, s.kind == PlateSegment::Kind::slide_steady ? u : cycloid(u));
        f.stance = s.kind != PlateSegment::Kind::swing;
        if (!f.stance) continue;
        f.force_n = total * part[side];
        if (s.step) {
            // a walking stance: the fitted roll from heel to toe
            f.cop_along = heel_strike + k_.cop_travel * table(kCopAlong, u);
            f.cop_lateral = 0.05 - k_.cop_medial * table(kCopMedial, u);
            f.ground = 0.35 + 0.5 * ramp(0.0, 0.15, u) - 0.45 * ramp(0.6, 1.0, u);
            continue;
        }
        // standing: settled at the standing centre with sway, rolled from heel strike after
        // a landing and towards the toes before lifting
        f.cop_along = standing + 0.03 * sway(1 + side, t) + 0.06 * knees;
        f.cop_lateral = 0.04 * sway(3 - side, t);
        f.ground = 0.9;
        const double since = tau - s.start_s, until = s.end_s - tau;
        const auto& fs = feet_[static_cast<std::size_t>(side)];
        const bool after_swing = &s != &fs.front() && (&s - 1)->kind == PlateSegment::Kind::swing;
        const bool before_swing = &s != &fs.back() && (&s + 1)->kind == PlateSegment::Kind::swing;
        if (after_swing && since < 2.0 * ramp_s_) {
            const double w = ramp(0.0, 2.0 * ramp_s_, since);
            f.cop_along = heel_strike + w * (f.cop_along - heel_strike);
            f.ground = 0.35 + w * (f.ground - 0.35);
        }
        if (before_swing && until < 2.0 * ramp_s_) {
            const double w = ramp(0.0, 2.0 * ramp_s_, until);
            f.cop_along = toe_off + w * (f.cop_along - toe_off);
            f.ground = 0.4 + w * (f.ground - 0.4);
        }
        if (toes > 0.0) {
            f.cop_along += toes * (0.30 - f.cop_along);  // the forefoot, 0.8 of the length from the heel
            f.ground += toes * (0.4 - f.ground);
        }
    }
    return out;
}

std::vector<GestureEvent> PlateWalker::gestures(double seconds) const
{
    std::vector<GestureEvent> out;
    for (long rep = 0;; ++rep) {
        const double base = period_ > 0.0 ? static_cast<double>(rep) * period_ : 0.0;
        if (base >= seconds) break;
        for (const BodyEvent& e : events_) {
            const double start = base + e.start_s;
            if (start >= seconds) continue;
            if (e.kind == BodyEvent::Kind::crouch) out.push_back({"crouch", start, start + e.a + e.b + e.c});
            if (e.kind == BodyEvent::Kind::jump) out.push_back({"jump", start, start + e.a + e.b + e.c});
        }
        if (!(period_ > 0.0)) break;
    }
    std::sort(out.begin(), out.end(), [](const GestureEvent& a, const GestureEvent& b) { return a.start_s < b.start_s; });
    return out;
}

}  // namespace niw::sim
