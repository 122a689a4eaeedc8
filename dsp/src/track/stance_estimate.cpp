// The stance tracker's estimators (niw/track/stance.hpp): a foot's midpoint and heading
// from its stance's centre of pressure, a foot in the air between its stances, the causal
// estimate and the fixed-lag smoother over the frame ring.
#include <algorithm>
#include <cmath>

#include "niw/track/stance.hpp"
#include "niw/util/curves.hpp"

namespace niw::track {

namespace {

constexpr double kPi = 3.14159265358979323846;
double wrap(double a) { return std::remainder(a, 2 * kPi); }

}  // namespace

// A foot's midpoint and heading in stance s with its load centred at `cop`. A heel-to-toe
// roll anchors the midpoint a heel's offset ahead of where the load landed, along the roll;
// the smoother, which sees the whole roll, takes its middle; a flat foot's midpoint is its
// load's centre; a load that travels farther than a sole rolls is a sliding foot.
double StanceTracker::midpoint_heading(const Stance& s, const Hypothesis& h, bool smooth, floor::Point cop, double age_s,
                                       floor::Point& mid) const
{
    const double roll = s.roll_m;
    const double psi = h.psi_known ? h.psi : 0.0;
    if (!config_.heel_anchor || roll > config_.roll_max_m) {
        mid = cop;
        return psi;
    }
    const double dx = roll > 1e-9 ? (s.far.x_m - s.first.x_m) / roll : std::cos(psi);
    const double dy = roll > 1e-9 ? (s.far.y_m - s.first.y_m) / roll : std::sin(psi);
    const double w = curves::smoothstep(config_.roll_min_m, config_.roll_full_m, roll);
    floor::Point anchor{s.first.x_m + config_.heel_to_mid_m * dx, s.first.y_m + config_.heel_to_mid_m * dy};
    if (smooth && roll >= config_.smooth_roll_m)
        anchor = {(s.first.x_m + s.far.x_m) / 2, (s.first.y_m + s.far.y_m) / 2};
    // Before the roll shows, most landings are still a heel's: part of its offset along the
    // walker's heading (a flat landing, as in standing or turning, then errs by the rest).
    // Past the first few tenths of a second a foot still not rolling stands flat.
    const double settle = curves::smoothstep(0.15, 0.4, age_s);
    const double early = !h.psi_known || !config_.heel_anchor ? 0.0
                         : (1 - settle) * config_.landing_heel_share * config_.heel_to_mid_m + settle * config_.standing_offset_m;
    const floor::Point landing{cop.x_m + early * std::cos(psi), cop.y_m + early * std::sin(psi)};
    mid = {(1 - w) * landing.x_m + w * anchor.x_m, (1 - w) * landing.y_m + w * anchor.y_m};
    return w >= 0.5 || !h.psi_known ? std::atan2(dy, dx) : psi;
}

StanceTracker::FootState StanceTracker::foot_at(const Hypothesis& h, int foot, double t, const FrameRecord& r,
                                                bool smooth) const
{
    FootState out;
    double wsum = 0, best_force = -1;
    for (int i = 0; i < r.n; ++i) {
        const int k = r.slot[static_cast<std::size_t>(i)];
        if (h.foot[static_cast<std::size_t>(k)] != foot) continue;
        floor::Point m;
        const Stance& st = stances_[static_cast<std::size_t>(k)];
        const double th = midpoint_heading(st, h, smooth, r.cop[static_cast<std::size_t>(i)], smooth ? 1e9 : t - st.t_start, m);
        const double w = std::max(r.force[static_cast<std::size_t>(i)], 1e-6);
        out.p.x_m += w * m.x_m, out.p.y_m += w * m.y_m;
        wsum += w;
        if (w > best_force) best_force = w, out.theta = th;
    }
    if (wsum > 0) {
        out.p.x_m /= wsum, out.p.y_m /= wsum;
        out.contact = true;
        return out;
    }
    // In the air: from the stance it lifted from.
    const int prev = last_stance_of(h, foot, t, -1);
    if (prev < 0) {
        out.theta = NAN;  // never seen
        return out;
    }
    const Stance& p = stances_[static_cast<std::size_t>(prev)];
    floor::Point p0;
    const double th0 = midpoint_heading(p, h, smooth, p.cop, p.t_end - p.t_start, p0);
    out.p = p0, out.theta = th0;
    if (smooth) {  // the landing it made, if it is known by now
        const int next = next_stance_of(h, foot, p.t_end, last_t_);
        if (next >= 0) {
            const Stance& n = stances_[static_cast<std::size_t>(next)];
            floor::Point p1;
            const double th1 = midpoint_heading(n, h, true, n.first, 1e9, p1);
            const double u = curves::min_jerk((t - p.t_end) / std::max(n.t_start - p.t_end, 1e-6));
            out.p = {p0.x_m + u * (p1.x_m - p0.x_m), p0.y_m + u * (p1.y_m - p0.y_m)};
            out.theta = th0 + u * wrap(th1 - th0);
            return out;
        }
    }
    if (!config_.swing_prediction) return out;
    // Towards the mirror of the lift-off point about the foot in stance, along its heading.
    int other = -1;
    for (int i = 0; i < r.n; ++i) {
        const int k = r.slot[static_cast<std::size_t>(i)];
        if (h.foot[static_cast<std::size_t>(k)] == foot) continue;
        if (other < 0 || r.force[static_cast<std::size_t>(i)] > r.force[static_cast<std::size_t>(other)]) other = i;
    }
    // With the other foot's load gone too (the walker stepping off the floor's edge, a
    // hop), the step goes on about where that foot last stood, if it stood there while
    // this one lifted: holding the foot where it lifted would put it a stride behind.
    int other_slot = other >= 0 ? r.slot[static_cast<std::size_t>(other)] : -1;
    floor::Point other_cop{};
    if (other_slot >= 0) {
        other_cop = r.cop[static_cast<std::size_t>(other)];
    } else {
        other_slot = last_stance_of(h, 1 - foot, t, -1);
        if (other_slot < 0 || !(stances_[static_cast<std::size_t>(other_slot)].t_end > p.t_end) ||
            !(stances_[static_cast<std::size_t>(other_slot)].t_start < p.t_end))
            return out;
        other_cop = stances_[static_cast<std::size_t>(other_slot)].cop;
    }
    floor::Point q;
    const Stance& qs = stances_[static_cast<std::size_t>(other_slot)];
    const double thq = midpoint_heading(qs, h, smooth, other_cop, other >= 0 ? t - qs.t_start : qs.t_end - qs.t_start, q);
    const double ux = std::cos(thq), uy = std::sin(thq);
    const double along = (q.x_m - p0.x_m) * ux + (q.y_m - p0.y_m) * uy;
    const double reach = 2 * along * (strides_seen_ >= 2 ? stride_ratio_ : config_.swing_reach);
    const double swing = swings_seen_ >= 2 ? swing_mean_s_ : config_.swing_time_s;
    const double u = curves::min_jerk((t - p.t_end) / swing);
    out.p = {p0.x_m + u * reach * ux, p0.y_m + u * reach * uy};
    out.theta = th0 + u * wrap(thq - th0);
    return out;
}

void StanceTracker::fill(const Hypothesis& h, const FrameRecord& r, bool smooth, Estimate& out) const
{
    FootState f[2] = {foot_at(h, 0, r.t, r, smooth), foot_at(h, 1, r.t, r, smooth)};
    for (int k = 0; k < 2; ++k) {
        FootEstimate& e = out.feet[static_cast<std::size_t>(k)];
        const FootState& o = f[1 - k];
        if (std::isnan(f[k].theta)) {  // never seen: beside the other foot if it was, else where it was
            if (!std::isnan(o.theta)) {
                const double side = k == 0 ? 0.1 : -0.1;
                e.x_m = o.p.x_m - side * std::sin(o.theta), e.y_m = o.p.y_m + side * std::cos(o.theta);
                e.theta_rad = o.theta;
            }
            e.contact = false;
            continue;
        }
        e.x_m = f[k].p.x_m, e.y_m = f[k].p.y_m;
        e.theta_rad = wrap(f[k].theta);
        e.contact = f[k].contact;
    }
    out.likelihood = h.log_score;
    out.tracking = started_;
    clamp_to_floor(out);  // (the walker who has left is tracked to where they left)
}

// While the floor carries load the walker stands on it: no estimate beyond its edges.
void StanceTracker::clamp_to_floor(Estimate& e) const
{
    for (FootEstimate& f : e.feet) {
        f.x_m = std::clamp(f.x_m, 0.0, g_.width_m());
        f.y_m = std::clamp(f.y_m, 0.0, g_.depth_m());
    }
}

bool StanceTracker::smoothed(Estimate& out, double& t_s) const
{
    if (!started_ || frames_ == 0) return false;
    const long size = static_cast<long>(ring_.size());
    const long oldest = std::max(0L, frames_ - size);
    long k = frames_ - 1;
    while (k > oldest && ring_[static_cast<std::size_t>(k % size)].t > last_t_ - config_.lag_s + 1e-9) --k;
    const FrameRecord& r = ring_[static_cast<std::size_t>(k % size)];
    if (r.t > last_t_ - config_.lag_s + 1e-9) return false;  // not `lag` of frames yet
    out = estimate_;
    fill(hyp_[static_cast<std::size_t>(shown_)], r, true, out);
    t_s = r.t;
    return true;
}

bool StanceTracker::smoothed_back(long back, Estimate& out, double& t_s) const
{
    const long size = static_cast<long>(ring_.size());
    if (!started_ || back < 0 || back >= frames_ || back >= size) return false;
    const FrameRecord& r = ring_[static_cast<std::size_t>((frames_ - 1 - back) % size)];
    out = estimate_;
    fill(hyp_[static_cast<std::size_t>(shown_)], r, true, out);
    t_s = r.t;
    return true;
}

Estimate StanceTracker::hypothesis(int k) const
{
    Estimate e = estimate_;
    if (k < 0 || k >= n_hyp_ || frames_ == 0) return e;
    const long size = static_cast<long>(ring_.size());
    fill(hyp_[static_cast<std::size_t>(k)], ring_[static_cast<std::size_t>((frames_ - 1) % size)], false, e);
    return e;
}

}  // namespace niw::track
