// The SIR filter's walking cycle (niw/track/sir.hpp, improvement 9): the gait prior, the
// landings and swings, the propagation, the start from a frame and the estimate. The
// rolling sole and the tile likelihood are in sir_gait.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "niw/track/sir.hpp"
#include "niw/util/curves.hpp"
#include "sir_gait_detail.hpp"

namespace niw::track {

using namespace sir_detail;

double SirTracker::log_prior_gait(int p) const
{
    const double dx = x_(0, p) - x_(kFootRows + 0, p), dy = x_(1, p) - x_(kFootRows + 1, p);
    const double width = std::sqrt(dx * dx + dy * dy);
    const double angle = std::abs(wrap(x_(2, p) - x_(kFootRows + 2, p)));
    const double zs = (width - config_.stance_mean_m) * inv_.stance_sigma;
    const double za = (angle - config_.angle_mean_rad) * inv_.angle_sigma;
    double q = zs * zs + za * za;
    if (config_.kinematic_limits) {
        const double ch = aux_(kAuxHeading + 1, p), sh = aux_(kAuxHeading + 2, p);
        const double lateral = -sh * dx + ch * dy;  // left's offset to the left of right
        const double o1 = std::max(0.0, width - config_.max_reach_m), o2 = std::max(0.0, config_.min_width_m - lateral),
                     o3 = std::max(0.0, lateral - config_.max_width_m);
        q += (o1 * o1 + o2 * o2 + o3 * o3) * inv_.limit_var;
        const double close = std::max(0.0, config_.min_apart_m - width) * 100.0;  // the soles overlap (1 cm)
        q += close * close;
    }
    if (config_.toe_out_sigma_rad > 0.0) {
        // The foot put down last points along the walker's heading, turned out by
        // toe_out_rad (the one before may still point the way the walker turned from).
        const std::uint8_t beta = beta_[static_cast<std::size_t>(p)];
        const int last = beta == 3 ? (aux_(0, p) <= aux_(kAuxFoot, p) ? 0 : 1) : (beta & 1u ? 0 : 1);
        if (beta & (1u << last)) {
            const double d = wrap(x_(last * kFootRows + 2, p) - aux_(kAuxHeading, p) - (last ? -1.0 : 1.0) * config_.toe_out_rad) *
                             inv_.toe_out_sigma;
            q += d * d;
        }
    }
    return -0.5 * q;
}

// The walker's heading as `foot` lifts (its lift-off in the aux rows) and the other foot
// is down: along the step from the lifted foot to the other one less the step's sideways
// part; for a short step (turning) the other foot's heading less its toe-out.
double SirTracker::walker_heading_at_lift(int p, int foot) const
{
    const int ob = (1 - foot) * kFootRows, a = foot * kAuxFoot;
    const double side_b = foot == 0 ? -1.0 : 1.0;
    const double vx = x_(ob + 0, p) - aux_(a + kStartX, p), vy = x_(ob + 1, p) - aux_(a + kStartY, p);
    const double d2 = vx * vx + vy * vy, w = config_.step_width_m;
    if (d2 > 0.09 && d2 > 4.0 * w * w) return std::atan2(vy, vx) - std::atan2(side_b * w, std::sqrt(d2 - w * w));
    return x_(ob + 2, p) - side_b * config_.toe_out_rad;
}

// The prior of a landing, drawn as the foot lifts: a step ahead of the other foot, or a
// turning step beside it.
void SirTracker::draw_landing(int p, int foot)
{
    const int ob = (1 - foot) * kFootRows, a = foot * kAuxFoot;
    const double side = foot == 0 ? 1.0 : -1.0;
    const double psi = aux_(kAuxHeading, p);
    const double c = aux_(kAuxHeading + 1, p), s = aux_(kAuxHeading + 2, p);
    const bool turn = unif() < config_.turn_share;
    double along, across, th;
    if (!turn) {
        along = config_.step_length_m + config_.step_length_sigma_m * gauss();
        across = side * config_.step_width_m + config_.step_width_sigma_m * gauss();
        th = psi + side * config_.toe_out_rad + config_.step_heading_sigma_rad * gauss();
    } else {
        along = config_.turn_sigma_m * gauss();
        across = side * config_.step_width_m + config_.turn_sigma_m * gauss();
        th = psi + side * config_.toe_out_rad + config_.turn_heading_sigma_rad * gauss();
    }
    aux_(a + kLandX, p) = x_(ob + 0, p) + along * c - across * s;
    aux_(a + kLandY, p) = x_(ob + 1, p) + along * s + across * c;
    aux_(a + kLandTh, p) = th;
}

double SirTracker::landing_density(int p, int foot, double x, double y) const
{
    const int ob = (1 - foot) * kFootRows;
    const double side = foot == 0 ? 1.0 : -1.0;
    const double c = aux_(kAuxHeading + 1, p), s = aux_(kAuxHeading + 2, p);  // as the foot lifted
    const double dx = x - x_(ob + 0, p), dy = y - x_(ob + 1, p);
    const double along = c * dx + s * dy, across = -s * dx + c * dy;
    const double straight =
        gauss2(along - config_.step_length_m, across - side * config_.step_width_m, config_.step_length_sigma_m, config_.step_width_sigma_m);
    const double turn = gauss2(along, across - side * config_.step_width_m, config_.turn_sigma_m, config_.turn_sigma_m);
    return (1.0 - config_.turn_share) * straight + config_.turn_share * turn;
}

// A swing's duration from its prior, given that it has lasted tau.
double SirTracker::swing_duration_after(double tau)
{
    const double lo = std::max(0.3 * config_.swing_duration_s, tau);
    for (int k = 0; k < 8; ++k) {
        const double d = config_.swing_duration_s + config_.swing_duration_sigma_s * gauss();
        if (d > lo) return d;
    }
    return lo + config_.swing_duration_sigma_s * unif();
}

// After resampling: a foot in the air has been seen by nothing since it lifted, so its
// landing and the swing's duration (given the time it has flown) are drawn afresh from
// their prior; copies of one particle then fly to different landings.
void SirTracker::refresh_swings()
{
    for (int p = 0; p < config_.particles; ++p) {
        const std::uint8_t beta = beta_[static_cast<std::size_t>(p)];
        for (int foot = 0; foot < 2; ++foot) {
            if (beta & (1u << foot) || !(beta & (2u >> foot))) continue;  // in the air, the other down
            const int a = foot * kAuxFoot, o = foot * kFootRows;
            aux_(a + kSwingDur, p) = swing_duration_after(aux_(a + kTau, p));
            draw_landing(p, foot);
            const double w = min_jerk(aux_(a + kTau, p) / aux_(a + kSwingDur, p));
            x_(o + 0, p) = aux_(a + kStartX, p) + w * (aux_(a + kLandX, p) - aux_(a + kStartX, p));
            x_(o + 1, p) = aux_(a + kStartY, p) + w * (aux_(a + kLandY, p) - aux_(a + kStartY, p));
            // (a foot in the air keeps no cosine and sine of its heading: see kCos)
            x_(o + 2, p) = wrap(aux_(a + kStartTh, p) + w * wrap(aux_(a + kLandTh, p) - aux_(a + kStartTh, p)));
        }
    }
}

// Swaps which foot is called left in particle p (the feet stay where they are): the
// walker's heading follows from the new sides, a foot in the air gets a new landing.
void SirTracker::flip_labels(int p)
{
    for (int r = 0; r < kFootRows; ++r) std::swap(x_(r, p), x_(kFootRows + r, p));
    for (int r = 0; r < kAuxFoot; ++r) std::swap(aux_(r, p), aux_(kAuxFoot + r, p));
    std::uint8_t& beta = beta_[static_cast<std::size_t>(p)];
    beta = static_cast<std::uint8_t>(((beta & 1u) << 1) | ((beta >> 1) & 1u));
    // The walker's heading stays (it does not depend on the names); a foot in the air now
    // lands on its new side.
    for (int foot = 0; foot < 2; ++foot)
        if (!(beta & (1u << foot)) && (beta & (2u >> foot))) draw_landing(p, foot);
}

// Systematic resampling within each label group, each keeping its share of the weight
// (w_ holds log weights, the largest 0); a group with less than group_drop of the weight
// is given up and the other one takes all the particles.
void SirTracker::resample_grouped()
{
    const int n = config_.particles;
    double mass[2] = {0.0, 0.0};
    int count[2] = {0, 0};
    for (int p = 0; p < n; ++p) {
        const int g = group_[static_cast<std::size_t>(p)];
        mass[g] += expw_(p);  // exp(w_(p)): w_ is normalised to its largest
        ++count[g];
    }
    const double total = mass[0] + mass[1];
    const bool alive[2] = {count[0] > 0 && mass[0] > config_.group_drop * total, count[1] > 0 && mass[1] > config_.group_drop * total};
    const int quota[2] = {alive[0] ? (alive[1] ? n / 2 : n) : 0, alive[1] ? (alive[0] ? n - n / 2 : n) : 0};
    // Both groups in one pass: group 0's copies from column 0 on, group 1's after them.
    double step[2] = {0.0, 0.0}, target[2] = {0.0, 0.0}, acc[2] = {0.0, 0.0};
    int out[2] = {0, quota[0]}, made[2] = {0, 0}, last[2] = {-1, -1};
    for (int g = 0; g < 2; ++g)
        if (quota[g] > 0) step[g] = mass[g] / quota[g], target[g] = unif() * step[g];
    const auto copy = [&](int to, int from) {
        scratch_.col(to) = x_.col(from);
        beta_scratch_[static_cast<std::size_t>(to)] = beta_[static_cast<std::size_t>(from)];
        aux_scratch_.col(to) = aux_.col(from);
        group_scratch_[static_cast<std::size_t>(to)] = group_[static_cast<std::size_t>(from)];
    };
    for (int p = 0; p < n && (made[0] < quota[0] || made[1] < quota[1]); ++p) {
        const int g = group_[static_cast<std::size_t>(p)];
        if (made[g] >= quota[g]) continue;
        last[g] = p;
        acc[g] += expw_(p);
        while (made[g] < quota[g] && target[g] < acc[g]) {
            copy(out[g]++, p);
            ++made[g];
            target[g] += step[g];
        }
    }
    for (int g = 0; g < 2; ++g)
        for (; made[g] < quota[g]; ++made[g]) copy(out[g]++, last[g]);  // (rounding)
    x_.swap(scratch_);
    beta_.swap(beta_scratch_);
    aux_.swap(aux_scratch_);
    group_.swap(group_scratch_);
    const double top = std::max(alive[0] ? mass[0] / quota[0] : 0.0, alive[1] ? mass[1] / quota[1] : 0.0);
    double lw[2];
    for (int g = 0; g < 2; ++g) lw[g] = quota[g] > 0 ? std::log(mass[g] / quota[g] / top) : 0.0;
    for (int p = 0; p < n; ++p) w_(p) = lw[group_[static_cast<std::size_t>(p)]];
}

void SirTracker::propagate_gait(double dt)
{
    const double flip = 1.0 - std::exp(-config_.label_flip_per_s * dt);
    const double L = config_.sole_length_m, W = config_.sole_width_m;
    const double eps = gain_count_ > 0 && proposals_on_ ? config_.landing_proposal : 0.0;
    const double ps = config_.proposal_sigma_m;
    const double rough = std::sqrt(dt / 0.05);  // roughening per frame at 20 Hz, as a diffusion
    const double inv_dt = 1.0 / dt;
    for (int p = 0; p < config_.particles; ++p) {
        if (flip > 0.0 && unif() < flip) flip_labels(p);
        std::uint8_t& beta = beta_[static_cast<std::size_t>(p)];
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows, a = foot * kAuxFoot;
            const unsigned bit = 1u << foot, other = 1u << (1 - foot);
            const double tau = aux_(a + kTau, p) + dt;
            auto pose = x_.block<3, 1>(o, p);
            if (beta & bit) {
                const double stance = aux_(a + kStanceDur, p);
                bool lift = false;
                double left = 0.0;  // time since lifting
                if (beta & other) {
                    if (stance < kStanding) {
                        lift = tau >= stance;
                        left = std::min(dt, tau - stance);
                    } else {
                        lift = unif() < 1.0 - std::exp(-config_.stand_liftoff_per_s * dt);
                        left = dt * unif();
                    }
                }
                if (lift) {
                    beta &= static_cast<std::uint8_t>(~bit);
                    aux_(a + kStartX, p) = pose(0);
                    aux_(a + kStartY, p) = pose(1);
                    aux_(a + kStartTh, p) = pose(2);
                    aux_(a + kSwingDur, p) = std::max(0.3 * config_.swing_duration_s,
                                                      config_.swing_duration_s + config_.swing_duration_sigma_s * gauss());
                    aux_(a + kTau, p) = left;
                    set_walker_heading(p, walker_heading_at_lift(p, foot));
                    draw_landing(p, foot);
                } else {
                    // A stance foot does not move: the roughening shrinks as its frames
                    // accumulate (the kernel of a static parameter's filter).
                    aux_(a + kTau, p) = tau;
                    const double seen = aux_(a + kSeen, p) += dt;
                    const double k = rough / (1.0 + std::min(seen, 10.0) * inv_.stance_roughen_time);
                    pose(0) += k * config_.stance_roughen_m * gauss();
                    pose(1) += k * config_.stance_roughen_m * gauss();
                    const double turn = k * config_.stance_roughen_rad * gauss(), t2 = turn * turn;
                    // cos and sin of the small angle `turn`, by their series
                    const double ct = 1.0 - t2 * 0.5 * (1.0 - t2 * (1.0 / 12.0)), st = turn * (1.0 - t2 * (1.0 / 6.0) * (1.0 - t2 * 0.05));
                    if (config_.rolling_sole) {
                        // Turn about the foot's centre of pressure, which the frame pins down,
                        // not about its midpoint, which it does not (early in a stance the
                        // load is all on the heel).
                        double along, lateral;
                        cop_offset(stance < kStanding ? tau / stance : 2.0, L, W, along, lateral);
                        lateral *= foot == 0 ? 1.0 : -1.0;
                        // the offset rotated by `turn` (a small angle: its series)
                        const double c0 = aux_(a + kCos, p), s0 = aux_(a + kSin, p);
                        const double ox = along * c0 - lateral * s0, oy = along * s0 + lateral * c0;
                        pose(0) += ox - (ct * ox - st * oy);
                        pose(1) += oy - (st * ox + ct * oy);
                    }
                    pose(2) += turn;
                    // (the heading's cosine and sine turned by the same small angle)
                    const double c0 = aux_(a + kCos, p), s0 = aux_(a + kSin, p);
                    aux_(a + kCos, p) = c0 * ct - s0 * st;
                    aux_(a + kSin, p) = s0 * ct + c0 * st;
                    // The stance's end is seen only as it comes (and through the roll's pace):
                    // its duration is roughened too, never below the time stood.
                    if (stance < kStanding && config_.stance_time_jitter_s > 0.0)
                        aux_(a + kStanceDur, p) = std::max(tau + 1e-3, stance + rough * config_.stance_time_jitter_s * gauss());
                }
                x_.block<6, 1>(o + 3, p).setZero();
                continue;
            }
            const double dur = aux_(a + kSwingDur, p);
            if (tau >= dur) {
                // Landing: at the landing drawn on lifting, or (landing_proposal) where the
                // frame gained load, weighted by prior / proposal.
                double lx = aux_(a + kLandX, p), ly = aux_(a + kLandY, p);
                const double th = aux_(a + kLandTh, p);
                if (eps > 0.0) {
                    // The gaining tiles not under the other foot, by the load they gained.
                    double ox[16], oy[16], ow[16];
                    int under[16], nu = 0;
                    const int no = sole_points(p, 1 - foot, ox, oy, ow);
                    for (int i = 0; i < no; ++i) under[nu++] = g_.tile_at({ox[i], oy[i]});
                    double share[kMaxGains], total = 0.0;
                    for (int k = 0; k < gain_count_; ++k) {
                        const int t = gain_tiles_[static_cast<std::size_t>(k)];
                        const double prev = k ? gain_cumulative_(k - 1) : 0.0;
                        share[k] = std::find(under, under + nu, t) == under + nu ? gain_cumulative_(k) - prev : 0.0;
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
                            while (k < gain_count_ - 1 && (share[k] == 0.0 || target >= share[k])) target -= share[k], ++k;
                            lx = gain_x_(k) - hx + ps * gauss();
                            ly = gain_y_(k) - hy + ps * gauss();
                        }
                        double q = 0.0;
                        for (int k = 0; k < gain_count_; ++k)
                            if (share[k] > 0.0) q += share[k] / total * gauss2(lx - (gain_x_(k) - hx), ly - (gain_y_(k) - hy), ps, ps);
                        const double prior = landing_density(p, foot, lx, ly);
                        const double mix = (1.0 - eps) * prior + eps * q;
                        correction_(p) += std::log(std::max(prior, 1e-300) / std::max(mix, 1e-300));
                    }
                }
                beta |= static_cast<std::uint8_t>(bit);
                pose(0) = lx;
                pose(1) = ly;
                set_heading(p, foot, wrap(th));
                if (beta & other) {
                    // The walker's heading: along this step less its sideways part; for a
                    // short step (turning) the new foot's heading less its toe-out.
                    const int ob = (1 - foot) * kFootRows;
                    const double side = foot == 0 ? 1.0 : -1.0;
                    const double vx = lx - x_(ob + 0, p), vy = ly - x_(ob + 1, p), d2 = vx * vx + vy * vy;
                    const double sw = config_.step_width_m;
                    if (d2 > 0.09 && d2 > 4.0 * sw * sw) {
                        set_walker_heading(p, wrap(std::atan2(vy, vx) - std::atan2(side * sw, std::sqrt(d2 - sw * sw))));
                    } else {
                        set_walker_heading(p, wrap(th - side * config_.toe_out_rad));  // turning: as the new foot points
                    }
                }
                aux_(a + kTau, p) = std::min(dt, tau - dur);
                aux_(a + kSeen, p) = 0.0;
                aux_(a + kStanceDur, p) =
                    unif() < config_.stand_share
                        ? kStanding
                        : std::max(0.3 * config_.stance_time_s, config_.stance_time_s + config_.stance_time_sigma_s * gauss());
                x_.block<6, 1>(o + 3, p).setZero();
                continue;
            }
            // Swing: the minimum-jerk path from the lift-off to the landing.
            aux_(a + kTau, p) = tau;
            const double w = min_jerk(tau / dur);
            const double nx = aux_(a + kStartX, p) + w * (aux_(a + kLandX, p) - aux_(a + kStartX, p));
            const double ny = aux_(a + kStartY, p) + w * (aux_(a + kLandY, p) - aux_(a + kStartY, p));
            const double nt = aux_(a + kStartTh, p) + w * wrap(aux_(a + kLandTh, p) - aux_(a + kStartTh, p));
            x_(o + 6, p) = x_(o + 3, p);
            x_(o + 7, p) = x_(o + 4, p);
            x_(o + 8, p) = x_(o + 5, p);
            x_(o + 3, p) = (nx - pose(0)) * inv_dt;
            x_(o + 4, p) = (ny - pose(1)) * inv_dt;
            x_(o + 5, p) = wrap(nt - pose(2)) * inv_dt;
            pose(0) = nx;
            pose(1) = ny;
            pose(2) = wrap(nt);  // (no cosine and sine in the air: see kCos)
        }
    }
}

void SirTracker::initialise_gait(std::span<const float> frame)
{
    // The loaded tiles, by force (prepare_tiles has read the frame).
    (void)frame;
    double total = 0.0, sx = 0.0, sy = 0.0;
    int count = 0;
    for (int t = 0; t < g_.tiles(); ++t) {
        const double F = tile_obs_(0, t);
        if (!(F > 4.0 * config_.tile_sigma_n)) continue;
        const floor::Point centre = g_.tile_centre(t / g_.cols, t % g_.cols);
        gain_tiles_[static_cast<std::size_t>(count)] = t;
        gain_cumulative_(count) = total += F;
        sx += F * centre.x_m + tile_obs_(1, t);
        sy += F * centre.y_m + tile_obs_(2, t);
        ++count;
    }
    // (InitialPose::from_first_frame false: half the particles around the given pose,
    // initial_sigma_m wide, the others from the frame as usual)
    const int from_frame = count;
    const double cx = count ? sx / total : init_.x_m, cy = count ? sy / total : init_.y_m;
    const double ex = g_.width_m() / 2.0 - cx, ey = g_.depth_m() / 2.0 - cy;
    const double psi_frame = std::hypot(ex, ey) > 0.25 * g_.pitch_m * std::min(g_.rows, g_.cols) ? std::atan2(ey, ex) : init_.theta_rad;
    bool given = false;
    // Near an edge the walker is coming in (one foot down, stepping); inside, it may be
    // standing on both feet.
    const double edge = std::min(std::min(cx, g_.width_m() - cx), std::min(cy, g_.depth_m() - cy));
    const double stand_share = edge > 0.4 ? 0.3 : 0.0;
    const double L = config_.sole_length_m, W = config_.sole_width_m;
    const auto draw_cop = [&](double& x, double& y) {
        if (given) {
            x = init_.x_m + config_.initial_sigma_m * gauss();
            y = init_.y_m + config_.initial_sigma_m * gauss();
            return;
        }
        if (count == 0) {
            x = cx, y = cy;
            return;
        }
        const double target = unif() * total;
        int k = 0;
        while (k < count - 1 && gain_cumulative_(k) <= target) ++k;
        const int t = gain_tiles_[static_cast<std::size_t>(k)];
        const floor::Point centre = g_.tile_centre(t / g_.cols, t % g_.cols);
        x = centre.x_m + tile_obs_(1, t) / tile_obs_(0, t), y = centre.y_m + tile_obs_(2, t) / tile_obs_(0, t);
    };
    const double spread = 0.05;  // the load's centre is that of the part on the floor
    shown_group_ = -1;
    for (int p = 0; p < config_.particles; ++p) {
        given = !init_.from_first_frame && (p % 2 == 1 || from_frame == 0);
        const double psi = (given ? init_.theta_rad : psi_frame) + config_.entry_heading_sigma_rad * gauss();
        // the foot on the load: half the particles (label groups: exactly) call it left
        const int first = config_.label_groups ? (2 * p < config_.particles ? 0 : 1) : unif() < 0.5 ? 0 : 1;
        const int second = 1 - first;
        const double side = first == 0 ? 1.0 : -1.0;
        const bool stand = unif() < stand_share;
        const int o1 = first * kFootRows, o2 = second * kFootRows, a1 = first * kAuxFoot, a2 = second * kAuxFoot;
        aux_.col(p).setZero();
        x_.col(p).setZero();
        beta_[static_cast<std::size_t>(p)] = 3;
        double copx, copy;
        draw_cop(copx, copy);
        set_walker_heading(p, psi);
        group_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(first);
        const double th1 = psi + side * config_.toe_out_rad;
        // A foot landed up to 0.6 of a stance ago (its heel may have landed off the floor),
        // or a standing one; its centre of pressure from its midpoint.
        const double tau1 = 0.6 * config_.stance_time_s * unif();
        double off, lat;
        cop_offset(stand ? 2.0 : tau1 / config_.stance_time_s, L, W, off, lat);
        lat *= side;
        x_(o1 + 0, p) = copx - off * std::cos(th1) + lat * std::sin(th1) + spread * gauss();
        x_(o1 + 1, p) = copy - off * std::sin(th1) - lat * std::cos(th1) + spread * gauss();
        set_heading(p, first, th1);
        const double th2 = psi - side * config_.toe_out_rad;
        if (stand) {
            double bx, by;
            draw_cop(bx, by);
            x_(o2 + 0, p) = bx - off * std::cos(th2) + spread * gauss();
            x_(o2 + 1, p) = by - off * std::sin(th2) + spread * gauss();
            aux_(a1 + kTau, p) = aux_(a2 + kTau, p) = 2.0 * config_.stance_time_s;
            aux_(a1 + kStanceDur, p) = aux_(a2 + kStanceDur, p) = kStanding;
        } else {
            // One step behind, about to lift off.
            const double along = config_.step_length_m + config_.step_length_sigma_m * gauss();
            const double across = side * config_.step_width_m + config_.step_width_sigma_m * gauss();
            x_(o2 + 0, p) = x_(o1 + 0, p) - along * std::cos(psi) + across * std::sin(psi);
            x_(o2 + 1, p) = x_(o1 + 1, p) - along * std::sin(psi) - across * std::cos(psi);
            aux_(a1 + kTau, p) = tau1;
            aux_(a1 + kStanceDur, p) = std::max(0.3 * config_.stance_time_s, config_.stance_time_s + config_.stance_time_sigma_s * gauss());
            aux_(a2 + kStanceDur, p) = std::max(0.3 * config_.stance_time_s, config_.stance_time_s + config_.stance_time_sigma_s * gauss());
            // It lifts about a double support (0.14 s) after the other foot landed.
            aux_(a2 + kTau, p) = aux_(a2 + kStanceDur, p) - 0.25 * unif() + tau1;
            if (aux_(a2 + kTau, p) >= aux_(a2 + kStanceDur, p)) {  // already in the air: swinging to its landing
                beta_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(1u << first);
                aux_(a2 + kStartX, p) = x_(o2 + 0, p);
                aux_(a2 + kStartY, p) = x_(o2 + 1, p);
                aux_(a2 + kStartTh, p) = th2;
                aux_(a2 + kSwingDur, p) = config_.swing_duration_s;
                aux_(a2 + kTau, p) -= aux_(a2 + kStanceDur, p);
                set_heading(p, second, th2);
                draw_landing(p, second);
                continue;
            }
        }
        set_heading(p, second, th2);
    }
}

void SirTracker::estimate_gait(int best)
{
    // The particles whose labels agree with the best one's (its left foot nearer their left
    // than their right), and those that see the feet the other way round: the estimate is
    // the weighted mean of the heavier group, its labels as that group has them. With label
    // groups: the heavier label group's (both groups' sums in one pass).
    const auto agrees = [&](int p) {
        const auto d = [&](int a, int b) { return std::hypot(x_(a, p) - x_(b, best), x_(a + 1, p) - x_(b + 1, best)); };
        return d(0, 0) + d(kFootRows, kFootRows) <= d(0, kFootRows) + d(kFootRows, 0);
    };
    double mass[2] = {0.0, 0.0}, acc[2][2][5] = {};
    const auto add = [&](int g, int p) {
        const double v = expw_(p);
        mass[g] += v;
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            double* a = acc[g][foot];
            a[0] += v * x_(o + 0, p);
            a[1] += v * x_(o + 1, p);
            if ((beta_[static_cast<std::size_t>(p)] >> foot) & 1u) {
                a[2] += v * aux_(foot * kAuxFoot + kCos, p);
                a[3] += v * aux_(foot * kAuxFoot + kSin, p);
                if (on_floor(p, foot)) a[4] += v;
            } else {  // (a foot in the air keeps no cosine and sine of its heading)
                double sn, cs;
                sin_cos(x_(o + 2, p), sn, cs);
                a[2] += v * cs;
                a[3] += v * sn;
            }
        }
    };
    int group = 0;
    if (config_.label_groups) {
        for (int p = 0; p < config_.particles; ++p) add(group_[static_cast<std::size_t>(p)], p);
        // The group reported last time keeps the estimate until the other weighs 4 times
        // as much (the labels do not flicker while the two readings are close).
        group = shown_group_ >= 0 ? shown_group_ : (mass[1] > mass[0] ? 1 : 0);
        if (mass[1 - group] > 4.0 * mass[group] || mass[group] == 0.0) group = 1 - group;
        shown_group_ = group;
    } else {
        double same = 0.0, other = 0.0;
        for (int p = 0; p < config_.particles; ++p) (agrees(p) ? same : other) += expw_(p);
        const bool want = same >= other;
        for (int p = 0; p < config_.particles; ++p)
            if (agrees(p) == want) add(0, p);
    }
    const double sw = mass[group];
    for (int foot = 0; foot < 2; ++foot) {
        FootEstimate& e = estimate_.feet[static_cast<std::size_t>(foot)];
        e.x_m = acc[group][foot][0] / sw;
        e.y_m = acc[group][foot][1] / sw;
        e.theta_rad = std::atan2(acc[group][foot][3], acc[group][foot][2]);
        e.contact = acc[group][foot][4] > 0.5 * sw;
    }
}

}  // namespace niw::track
