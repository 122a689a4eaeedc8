// The SIR filter's walking cycle (niw/track/sir.hpp, improvement 9): the gait prior, the
// landings and swings, the propagation with the landing proposal (12). Its start from a
// frame, the label groups' resampler and estimator are in sir_gait_start.cpp; the rolling
// sole and the tile likelihood in sir_observe.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sir_parts_impl.hpp"

namespace niw::track::sir_detail {

GaitMotion::GaitMotion(const floor::Geometry& g, const SirConfig& c, const InitialPose& init, const Sole& sole, SirRandom& rng)
    : g_(g), c_(c), init_(init), sole_(sole), rng_(rng)
{
    inv_stance_sigma_ = 1.0 / c.stance_sigma_m;
    inv_angle_sigma_ = 1.0 / c.angle_sigma_rad;
    inv_limit_var_ = 1.0 / (c.limit_sigma_m * c.limit_sigma_m);
    inv_toe_out_sigma_ = c.toe_out_sigma_rad > 0.0 ? 1.0 / c.toe_out_sigma_rad : 0.0;
    inv_stance_roughen_time_ = 1.0 / c.stance_roughen_time_s;
    inv_apart_sigma_ = 1.0 / c.apart_sigma_m;
}

// The gait motion's prior: the postural priors, the kinematic limits across the heading
// the walker took at the last step (its cosine and sine kept with it), and the toe-out of
// the foot put down last; divisions by the config's sigmas as products.
double GaitMotion::log_prior(const SirCloud& cl, int p) const
{
    const double dx = cl.x(0, p) - cl.x(kFootRows + 0, p), dy = cl.x(1, p) - cl.x(kFootRows + 1, p);
    const double width = std::sqrt(dx * dx + dy * dy);
    const double angle = std::abs(wrap(cl.x(2, p) - cl.x(kFootRows + 2, p)));
    const double zs = (width - c_.stance_mean_m) * inv_stance_sigma_;
    const double za = (angle - c_.angle_mean_rad) * inv_angle_sigma_;
    double q = zs * zs + za * za;
    if (c_.kinematic_limits) {
        const double ch = cl.aux(SirCloud::kAuxHeading + 1, p), sh = cl.aux(SirCloud::kAuxHeading + 2, p);
        const double lateral = -sh * dx + ch * dy;  // left's offset to the left of right
        const double o1 = std::max(0.0, width - c_.max_reach_m), o2 = std::max(0.0, c_.min_width_m - lateral),
                     o3 = std::max(0.0, lateral - c_.max_width_m);
        q += (o1 * o1 + o2 * o2 + o3 * o3) * inv_limit_var_;
        const double close = std::max(0.0, c_.min_apart_m - width) * inv_apart_sigma_;  // the soles overlap
        q += close * close;
    }
    if (c_.toe_out_sigma_rad > 0.0) {
        // The foot put down last points along the walker's heading, turned out by
        // toe_out_rad (the one before may still point the way the walker turned from).
        const std::uint8_t beta = cl.beta[static_cast<std::size_t>(p)];
        const int last = beta == 3 ? (cl.aux(0, p) <= cl.aux(SirCloud::kAuxFoot, p) ? 0 : 1) : (beta & 1u ? 0 : 1);
        if (beta & (1u << last)) {
            const double d = wrap(cl.x(last * kFootRows + 2, p) - cl.aux(SirCloud::kAuxHeading, p) - (last ? -1.0 : 1.0) * c_.toe_out_rad) *
                             inv_toe_out_sigma_;
            q += d * d;
        }
    }
    return -0.5 * q;
}

// The walker's heading as `foot` lifts (its lift-off in the aux rows) and the other foot
// is down: along the step from the lifted foot to the other one less the step's sideways
// part; for a short step (turning) the other foot's heading less its toe-out.
double GaitMotion::walker_heading_at_lift(const SirCloud& cl, int p, int foot) const
{
    const int ob = (1 - foot) * kFootRows, a = foot * SirCloud::kAuxFoot;
    const double side_b = foot == 0 ? -1.0 : 1.0;
    const double vx = cl.x(ob + 0, p) - cl.aux(a + kStartX, p), vy = cl.x(ob + 1, p) - cl.aux(a + kStartY, p);
    const double d2 = vx * vx + vy * vy, w = c_.step_width_m;
    if (d2 > c_.short_step_m * c_.short_step_m && d2 > 4.0 * w * w) return std::atan2(vy, vx) - std::atan2(side_b * w, std::sqrt(d2 - w * w));
    return cl.x(ob + 2, p) - side_b * c_.toe_out_rad;
}

// The prior of a landing, drawn as the foot lifts: a step ahead of the other foot, or a
// turning step beside it.
void GaitMotion::draw_landing(SirCloud& cl, int p, int foot)
{
    const int ob = (1 - foot) * kFootRows, a = foot * SirCloud::kAuxFoot;
    const double side = foot == 0 ? 1.0 : -1.0;
    const double psi = cl.aux(SirCloud::kAuxHeading, p);
    const double c = cl.aux(SirCloud::kAuxHeading + 1, p), s = cl.aux(SirCloud::kAuxHeading + 2, p);
    const bool turn = unif() < c_.turn_share;
    double along, across, th;
    if (!turn) {
        along = c_.step_length_m + c_.step_length_sigma_m * gauss();
        across = side * c_.step_width_m + c_.step_width_sigma_m * gauss();
        th = psi + side * c_.toe_out_rad + c_.step_heading_sigma_rad * gauss();
    } else {
        along = c_.turn_sigma_m * gauss();
        across = side * c_.step_width_m + c_.turn_sigma_m * gauss();
        th = psi + side * c_.toe_out_rad + c_.turn_heading_sigma_rad * gauss();
    }
    cl.aux(a + kLandX, p) = cl.x(ob + 0, p) + along * c - across * s;
    cl.aux(a + kLandY, p) = cl.x(ob + 1, p) + along * s + across * c;
    cl.aux(a + kLandTh, p) = th;
}

double GaitMotion::landing_density(const SirCloud& cl, int p, int foot, double x, double y) const
{
    const int ob = (1 - foot) * kFootRows;
    const double side = foot == 0 ? 1.0 : -1.0;
    const double c = cl.aux(SirCloud::kAuxHeading + 1, p), s = cl.aux(SirCloud::kAuxHeading + 2, p);  // as the foot lifted
    const double dx = x - cl.x(ob + 0, p), dy = y - cl.x(ob + 1, p);
    const double along = c * dx + s * dy, across = -s * dx + c * dy;
    const double straight =
        gauss2(along - c_.step_length_m, across - side * c_.step_width_m, c_.step_length_sigma_m, c_.step_width_sigma_m);
    const double turn = gauss2(along, across - side * c_.step_width_m, c_.turn_sigma_m, c_.turn_sigma_m);
    return (1.0 - c_.turn_share) * straight + c_.turn_share * turn;
}

// A swing's duration from its prior, given that it has lasted tau.
double GaitMotion::swing_duration_after(double tau)
{
    const double lo = std::max(c_.min_duration_share * c_.swing_duration_s, tau);
    for (int k = 0; k < 8; ++k) {
        const double d = c_.swing_duration_s + c_.swing_duration_sigma_s * gauss();
        if (d > lo) return d;
    }
    return lo + c_.swing_duration_sigma_s * unif();
}

// After resampling: a foot in the air has been seen by nothing since it lifted, so its
// landing and the swing's duration (given the time it has flown) are drawn afresh from
// their prior; copies of one particle then fly to different landings.
void GaitMotion::after_resample(SirCloud& cl)
{
    for (int p = 0; p < c_.particles; ++p) {
        const std::uint8_t beta = cl.beta[static_cast<std::size_t>(p)];
        for (int foot = 0; foot < 2; ++foot) {
            if (beta & (1u << foot) || !(beta & (2u >> foot))) continue;  // in the air, the other down
            const int a = foot * SirCloud::kAuxFoot, o = foot * kFootRows;
            cl.aux(a + kSwingDur, p) = swing_duration_after(cl.aux(a + kTau, p));
            draw_landing(cl, p, foot);
            const double w = min_jerk(cl.aux(a + kTau, p) / cl.aux(a + kSwingDur, p));
            cl.x(o + 0, p) = cl.aux(a + kStartX, p) + w * (cl.aux(a + kLandX, p) - cl.aux(a + kStartX, p));
            cl.x(o + 1, p) = cl.aux(a + kStartY, p) + w * (cl.aux(a + kLandY, p) - cl.aux(a + kStartY, p));
            // (a foot in the air keeps no cosine and sine of its heading: see kCos)
            cl.x(o + 2, p) = wrap(cl.aux(a + kStartTh, p) + w * wrap(cl.aux(a + kLandTh, p) - cl.aux(a + kStartTh, p)));
        }
    }
}

// Swaps which foot is called left in particle p (the feet stay where they are): the
// walker's heading follows from the new sides, a foot in the air gets a new landing.
void GaitMotion::flip_labels(SirCloud& cl, int p)
{
    for (int r = 0; r < kFootRows; ++r) std::swap(cl.x(r, p), cl.x(kFootRows + r, p));
    for (int r = 0; r < SirCloud::kAuxFoot; ++r) std::swap(cl.aux(r, p), cl.aux(SirCloud::kAuxFoot + r, p));
    std::uint8_t& beta = cl.beta[static_cast<std::size_t>(p)];
    beta = static_cast<std::uint8_t>(((beta & 1u) << 1) | ((beta >> 1) & 1u));
    // The walker's heading stays (it does not depend on the names); a foot in the air now
    // lands on its new side.
    for (int foot = 0; foot < 2; ++foot)
        if (!(beta & (1u << foot)) && (beta & (2u >> foot))) draw_landing(cl, p, foot);
}

void GaitMotion::propagate(SirCloud& cl, const SirFrame& fr, double dt)
{
    const double flip = 1.0 - std::exp(-c_.label_flip_per_s * dt);
    const double L = c_.sole_length_m, W = c_.sole_width_m;
    const double eps = fr.gain_count > 0 && fr.proposals_on ? c_.landing_proposal : 0.0;
    const double ps = c_.proposal_sigma_m;
    const double rough = std::sqrt(dt / 0.05);  // roughening per frame at 20 Hz, as a diffusion
    const double inv_dt = 1.0 / dt;
    for (int p = 0; p < c_.particles; ++p) {
        if (flip > 0.0 && unif() < flip) flip_labels(cl, p);
        std::uint8_t& beta = cl.beta[static_cast<std::size_t>(p)];
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows, a = foot * SirCloud::kAuxFoot;
            const unsigned bit = 1u << foot, other = 1u << (1 - foot);
            const double tau = cl.aux(a + kTau, p) + dt;
            auto pose = cl.x.block<3, 1>(o, p);
            if (beta & bit) {
                const double stance = cl.aux(a + kStanceDur, p);
                bool lift = false;
                double left = 0.0;  // time since lifting
                if (beta & other) {
                    if (stance < kStanding) {
                        lift = tau >= stance;
                        left = std::min(dt, tau - stance);
                    } else {
                        lift = unif() < 1.0 - std::exp(-c_.stand_liftoff_per_s * dt);
                        left = dt * unif();
                    }
                }
                if (lift) {
                    beta &= static_cast<std::uint8_t>(~bit);
                    cl.aux(a + kStartX, p) = pose(0);
                    cl.aux(a + kStartY, p) = pose(1);
                    cl.aux(a + kStartTh, p) = pose(2);
                    cl.aux(a + kSwingDur, p) = std::max(c_.min_duration_share * c_.swing_duration_s,
                                                      c_.swing_duration_s + c_.swing_duration_sigma_s * gauss());
                    cl.aux(a + kTau, p) = left;
                    set_walker_heading(cl, p, walker_heading_at_lift(cl, p, foot));
                    draw_landing(cl, p, foot);
                } else {
                    // A stance foot does not move: the roughening shrinks as its frames
                    // accumulate (the kernel of a static parameter's filter).
                    cl.aux(a + kTau, p) = tau;
                    const double seen = cl.aux(a + kSeen, p) += dt;
                    const double k = rough / (1.0 + std::min(seen, 10.0) * inv_stance_roughen_time_);
                    pose(0) += k * c_.stance_roughen_m * gauss();
                    pose(1) += k * c_.stance_roughen_m * gauss();
                    const double turn = k * c_.stance_roughen_rad * gauss(), t2 = turn * turn;
                    // cos and sin of the small angle `turn`, by their series
                    const double ct = 1.0 - t2 * 0.5 * (1.0 - t2 * (1.0 / 12.0)), st = turn * (1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * 0.05));
                    if (c_.rolling_sole) {
                        // Turn about the foot's centre of pressure, which the frame pins down,
                        // not about its midpoint, which it does not (early in a stance the
                        // load is all on the heel).
                        double along, lateral;
                        cop_offset(stance < kStanding ? tau / stance : 2.0, L, W, along, lateral);
                        lateral *= foot == 0 ? 1.0 : -1.0;
                        // the offset rotated by `turn` (a small angle: its series)
                        const double c0 = cl.aux(a + kCos, p), s0 = cl.aux(a + kSin, p);
                        const double ox = along * c0 - lateral * s0, oy = along * s0 + lateral * c0;
                        pose(0) += ox - (ct * ox - st * oy);
                        pose(1) += oy - (st * ox + ct * oy);
                    }
                    pose(2) += turn;
                    // (the heading's cosine and sine turned by the same small angle)
                    const double c0 = cl.aux(a + kCos, p), s0 = cl.aux(a + kSin, p);
                    cl.aux(a + kCos, p) = c0 * ct - s0 * st;
                    cl.aux(a + kSin, p) = s0 * ct + c0 * st;
                    // The stance's end is seen only as it comes (and through the roll's pace):
                    // its duration is roughened too, never below the time stood.
                    if (stance < kStanding && c_.stance_time_jitter_s > 0.0)
                        cl.aux(a + kStanceDur, p) = std::max(tau + 1e-3, stance + rough * c_.stance_time_jitter_s * gauss());
                }
                cl.x.block<6, 1>(o + 3, p).setZero();
                continue;
            }
            const double dur = cl.aux(a + kSwingDur, p);
            if (tau >= dur) {
                // Landing: at the landing drawn on lifting, or (landing_proposal) where the
                // frame gained load, weighted by prior / proposal.
                double lx = cl.aux(a + kLandX, p), ly = cl.aux(a + kLandY, p);
                const double th = cl.aux(a + kLandTh, p);
                if (eps > 0.0) {
                    // The gaining tiles not under the other foot, by the load they gained.
                    double ox[16], oy[16], ow[16];
                    int under[16], nu = 0;
                    const int no = sole_.points(c_, cl, p, 1 - foot, ox, oy, ow);
                    for (int i = 0; i < no; ++i) under[nu++] = g_.tile_at({ox[i], oy[i]});
                    double share[kMaxGains], total = 0.0;
                    for (int k = 0; k < fr.gain_count; ++k) {
                        const int t = fr.gain_tiles[static_cast<std::size_t>(k)];
                        const double prev = k ? fr.gain_cumulative(k - 1) : 0.0;
                        share[k] = std::find(under, under + nu, t) == under + nu ? fr.gain_cumulative(k) - prev : 0.0;
                        total += share[k];
                    }
                    if (total > 0.0) {
                        const double side = foot == 0 ? 1.0 : -1.0, c = std::cos(th), s = std::sin(th);
                        // The heel's centre of pressure from the midpoint, floor axes.
                        const double ha = kRegions[0].along * L, hl = side * kRegions[0].lateral * W;
                        const double hx = ha * c - hl * s, hy = ha * s + hl * c;
                        if (unif() < eps) {
                            double target = unif() * total;
                            int k = 0;
                            while (k < fr.gain_count - 1 && (share[k] == 0.0 || target >= share[k])) target -= share[k], ++k;
                            lx = fr.gain_x(k) - hx + ps * gauss();
                            ly = fr.gain_y(k) - hy + ps * gauss();
                        }
                        double q = 0.0;
                        for (int k = 0; k < fr.gain_count; ++k)
                            if (share[k] > 0.0) q += share[k] / total * gauss2(lx - (fr.gain_x(k) - hx), ly - (fr.gain_y(k) - hy), ps, ps);
                        const double prior = landing_density(cl, p, foot, lx, ly);
                        const double mix = (1.0 - eps) * prior + eps * q;
                        cl.correction(p) += std::log(std::max(prior, 1e-300) / std::max(mix, 1e-300));
                    }
                }
                beta |= static_cast<std::uint8_t>(bit);
                pose(0) = lx;
                pose(1) = ly;
                set_heading(cl, p, foot, wrap(th));
                if (beta & other) {
                    // The walker's heading: along this step less its sideways part; for a
                    // short step (turning) the new foot's heading less its toe-out.
                    const int ob = (1 - foot) * kFootRows;
                    const double side = foot == 0 ? 1.0 : -1.0;
                    const double vx = lx - cl.x(ob + 0, p), vy = ly - cl.x(ob + 1, p), d2 = vx * vx + vy * vy;
                    const double sw = c_.step_width_m;
                    if (d2 > c_.short_step_m * c_.short_step_m && d2 > 4.0 * sw * sw) {
                        set_walker_heading(cl, p, wrap(std::atan2(vy, vx) - std::atan2(side * sw, std::sqrt(d2 - sw * sw))));
                    } else {
                        set_walker_heading(cl, p, wrap(th - side * c_.toe_out_rad));  // turning: as the new foot points
                    }
                }
                cl.aux(a + kTau, p) = std::min(dt, tau - dur);
                cl.aux(a + kSeen, p) = 0.0;
                cl.aux(a + kStanceDur, p) =
                    unif() < c_.stand_share
                        ? kStanding
                        : std::max(c_.min_duration_share * c_.stance_time_s, c_.stance_time_s + c_.stance_time_sigma_s * gauss());
                cl.x.block<6, 1>(o + 3, p).setZero();
                continue;
            }
            // Swing: the minimum-jerk path from the lift-off to the landing.
            cl.aux(a + kTau, p) = tau;
            const double w = min_jerk(tau / dur);
            const double nx = cl.aux(a + kStartX, p) + w * (cl.aux(a + kLandX, p) - cl.aux(a + kStartX, p));
            const double ny = cl.aux(a + kStartY, p) + w * (cl.aux(a + kLandY, p) - cl.aux(a + kStartY, p));
            const double nt = cl.aux(a + kStartTh, p) + w * wrap(cl.aux(a + kLandTh, p) - cl.aux(a + kStartTh, p));
            cl.x(o + 6, p) = cl.x(o + 3, p);
            cl.x(o + 7, p) = cl.x(o + 4, p);
            cl.x(o + 8, p) = cl.x(o + 5, p);
            cl.x(o + 3, p) = (nx - pose(0)) * inv_dt;
            cl.x(o + 4, p) = (ny - pose(1)) * inv_dt;
            cl.x(o + 5, p) = wrap(nt - pose(2)) * inv_dt;
            pose(0) = nx;
            pose(1) = ny;
            pose(2) = wrap(nt);  // (no cosine and sine in the air: see kCos)
        }
    }
}

}  // namespace niw::track::sir_detail
