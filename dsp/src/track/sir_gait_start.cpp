// The SIR filter's gait parts beyond the walking cycle (niw/track/sir.hpp, improvements 9
// and 13): the start (and restart) from a frame, the label groups' resampler and the
// estimate from the heavier labelling.
#include <algorithm>
#include <cmath>

#include "sir_parts_impl.hpp"

namespace niw::track::sir_detail {

// The start: a foot at the load (a tile drawn by its force) up to start_stance_share of a
// stance after landing, the other a step behind about to lift off or already swinging, the
// walker heading for the floor's centre; or (start_stand_share, away from the edges) both
// feet standing on the load. Half the particles call the loaded foot left (label groups:
// exactly half, each half a group).
void GaitMotion::start(SirCloud& cl, SirFrame& fr, bool restarted)
{
    // The loaded tiles, by force (prepare_tiles has read the frame).
    (void)restarted;  // (the walker heads for the floor's centre at any start)
    double total = 0.0, sx = 0.0, sy = 0.0;
    int count = 0;
    for (int t = 0; t < g_.tiles(); ++t) {
        const double F = fr.tile_obs(0, t);
        if (!(F > c_.gain_sigmas * c_.tile_sigma_n)) continue;
        const floor::Point centre = g_.tile_centre(t / g_.cols, t % g_.cols);
        fr.gain_tiles[static_cast<std::size_t>(count)] = t;
        fr.gain_cumulative(count) = total += F;
        sx += F * centre.x_m + fr.tile_obs(1, t);
        sy += F * centre.y_m + fr.tile_obs(2, t);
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
    const double stand_share = edge > c_.start_edge_m ? c_.start_stand_share : 0.0;
    const double L = c_.sole_length_m, W = c_.sole_width_m;
    const auto draw_cop = [&](double& x, double& y) {
        if (given) {
            x = init_.x_m + c_.initial_sigma_m * gauss();
            y = init_.y_m + c_.initial_sigma_m * gauss();
            return;
        }
        if (count == 0) {
            x = cx, y = cy;
            return;
        }
        const double target = unif() * total;
        int k = 0;
        while (k < count - 1 && fr.gain_cumulative(k) <= target) ++k;
        const int t = fr.gain_tiles[static_cast<std::size_t>(k)];
        const floor::Point centre = g_.tile_centre(t / g_.cols, t % g_.cols);
        x = centre.x_m + fr.tile_obs(1, t) / fr.tile_obs(0, t), y = centre.y_m + fr.tile_obs(2, t) / fr.tile_obs(0, t);
    };
    const double spread = c_.start_spread_m;  // the load's centre is that of the part on the floor
    for (int p = 0; p < c_.particles; ++p) {
        given = !init_.from_first_frame && (p % 2 == 1 || from_frame == 0);
        const double psi = (given ? init_.theta_rad : psi_frame) + c_.entry_heading_sigma_rad * gauss();
        // the foot on the load: half the particles (label groups: exactly) call it left
        const int first = c_.label_groups ? (2 * p < c_.particles ? 0 : 1) : unif() < 0.5 ? 0 : 1;
        const int second = 1 - first;
        const double side = first == 0 ? 1.0 : -1.0;
        const bool stand = unif() < stand_share;
        const int o1 = first * kFootRows, o2 = second * kFootRows, a1 = first * SirCloud::kAuxFoot, a2 = second * SirCloud::kAuxFoot;
        cl.aux.col(p).setZero();
        cl.x.col(p).setZero();
        cl.beta[static_cast<std::size_t>(p)] = 3;
        double copx, copy;
        draw_cop(copx, copy);
        set_walker_heading(cl, p, psi);
        cl.group[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(first);
        const double th1 = psi + side * c_.toe_out_rad;
        // A foot landed up to 0.6 of a stance ago (its heel may have landed off the floor),
        // or a standing one; its centre of pressure from its midpoint.
        const double tau1 = c_.start_stance_share * c_.stance_time_s * unif();
        double off, lat;
        cop_offset(stand ? 2.0 : tau1 / c_.stance_time_s, L, W, off, lat);
        lat *= side;
        cl.x(o1 + 0, p) = copx - off * std::cos(th1) + lat * std::sin(th1) + spread * gauss();
        cl.x(o1 + 1, p) = copy - off * std::sin(th1) - lat * std::cos(th1) + spread * gauss();
        set_heading(cl, p, first, th1);
        const double th2 = psi - side * c_.toe_out_rad;
        if (stand) {
            double bx, by;
            draw_cop(bx, by);
            cl.x(o2 + 0, p) = bx - off * std::cos(th2) + spread * gauss();
            cl.x(o2 + 1, p) = by - off * std::sin(th2) + spread * gauss();
            cl.aux(a1 + kTau, p) = cl.aux(a2 + kTau, p) = 2.0 * c_.stance_time_s;
            cl.aux(a1 + kStanceDur, p) = cl.aux(a2 + kStanceDur, p) = kStanding;
        } else {
            // One step behind, about to lift off.
            const double along = c_.step_length_m + c_.step_length_sigma_m * gauss();
            const double across = side * c_.step_width_m + c_.step_width_sigma_m * gauss();
            cl.x(o2 + 0, p) = cl.x(o1 + 0, p) - along * std::cos(psi) + across * std::sin(psi);
            cl.x(o2 + 1, p) = cl.x(o1 + 1, p) - along * std::sin(psi) - across * std::cos(psi);
            cl.aux(a1 + kTau, p) = tau1;
            cl.aux(a1 + kStanceDur, p) = std::max(c_.min_duration_share * c_.stance_time_s, c_.stance_time_s + c_.stance_time_sigma_s * gauss());
            cl.aux(a2 + kStanceDur, p) = std::max(c_.min_duration_share * c_.stance_time_s, c_.stance_time_s + c_.stance_time_sigma_s * gauss());
            // It lifts about a double support (0.14 s) after the other foot landed.
            cl.aux(a2 + kTau, p) = cl.aux(a2 + kStanceDur, p) - c_.start_lift_s * unif() + tau1;
            if (cl.aux(a2 + kTau, p) >= cl.aux(a2 + kStanceDur, p)) {  // already in the air: swinging to its landing
                cl.beta[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(1u << first);
                cl.aux(a2 + kStartX, p) = cl.x(o2 + 0, p);
                cl.aux(a2 + kStartY, p) = cl.x(o2 + 1, p);
                cl.aux(a2 + kStartTh, p) = th2;
                cl.aux(a2 + kSwingDur, p) = c_.swing_duration_s;
                cl.aux(a2 + kTau, p) -= cl.aux(a2 + kStanceDur, p);
                set_heading(cl, p, second, th2);
                draw_landing(cl, p, second);
                continue;
            }
        }
        set_heading(cl, p, second, th2);
    }
}

// Systematic resampling within each label group, each keeping its share of the weight
// (w_ holds log weights, the largest 0); a group with less than group_drop of the weight
// is given up and the other one takes all the particles.
void GroupedResampler::resample(SirCloud& cl)
{
    const int n = cl.size();
    double mass[2] = {0.0, 0.0};
    int count[2] = {0, 0};
    for (int p = 0; p < n; ++p) {
        const int g = cl.group[static_cast<std::size_t>(p)];
        mass[g] += cl.expw(p);  // exp(cl.w(p)): w_ is normalised to its largest
        ++count[g];
    }
    const double total = mass[0] + mass[1];
    const bool alive[2] = {count[0] > 0 && mass[0] > c_.group_drop * total, count[1] > 0 && mass[1] > c_.group_drop * total};
    const int quota[2] = {alive[0] ? (alive[1] ? n / 2 : n) : 0, alive[1] ? (alive[0] ? n - n / 2 : n) : 0};
    // Both groups in one pass: group 0's copies from column 0 on, group 1's after them.
    double step[2] = {0.0, 0.0}, target[2] = {0.0, 0.0}, acc[2] = {0.0, 0.0};
    int out[2] = {0, quota[0]}, made[2] = {0, 0}, last[2] = {-1, -1};
    for (int g = 0; g < 2; ++g)
        if (quota[g] > 0) step[g] = mass[g] / quota[g], target[g] = rng_.fast.uniform() * step[g];
    for (int p = 0; p < n && (made[0] < quota[0] || made[1] < quota[1]); ++p) {
        const int g = cl.group[static_cast<std::size_t>(p)];
        if (made[g] >= quota[g]) continue;
        last[g] = p;
        acc[g] += cl.expw(p);
        while (made[g] < quota[g] && target[g] < acc[g]) {
            cl.copy_to_scratch(out[g]++, p);
            ++made[g];
            target[g] += step[g];
        }
    }
    for (int g = 0; g < 2; ++g)
        for (; made[g] < quota[g]; ++made[g]) cl.copy_to_scratch(out[g]++, last[g]);  // (rounding)
    cl.take_scratch();
    const double top = std::max(alive[0] ? mass[0] / quota[0] : 0.0, alive[1] ? mass[1] / quota[1] : 0.0);
    double lw[2];
    for (int g = 0; g < 2; ++g) lw[g] = quota[g] > 0 ? std::log(mass[g] / quota[g] / top) : 0.0;
    for (int p = 0; p < n; ++p) cl.w(p) = lw[cl.group[static_cast<std::size_t>(p)]];
}

void GroupEstimator::estimate(const SirCloud& cl, int best, double best_w, bool log_weights, Estimate& out)
{
    (void)log_weights;
    if (!std::isfinite(best_w)) return;  // (the MAP particle stays)
    // The particles whose labels agree with the best one's (its left foot nearer their left
    // than their right), and those that see the feet the other way round: the estimate is
    // the weighted mean of the heavier group, its labels as that group has them. With label
    // groups: the heavier label group's (both groups' sums in one pass).
    const auto agrees = [&](int p) {
        const auto d = [&](int a, int b) { return std::hypot(cl.x(a, p) - cl.x(b, best), cl.x(a + 1, p) - cl.x(b + 1, best)); };
        return d(0, 0) + d(kFootRows, kFootRows) <= d(0, kFootRows) + d(kFootRows, 0);
    };
    double mass[2] = {0.0, 0.0}, acc[2][2][5] = {};
    const auto add = [&](int g, int p) {
        const double v = cl.expw(p);
        mass[g] += v;
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            double* a = acc[g][foot];
            a[0] += v * cl.x(o + 0, p);
            a[1] += v * cl.x(o + 1, p);
            if ((cl.beta[static_cast<std::size_t>(p)] >> foot) & 1u) {
                a[2] += v * cl.aux(foot * SirCloud::kAuxFoot + kCos, p);
                a[3] += v * cl.aux(foot * SirCloud::kAuxFoot + kSin, p);
                if (Sole::on_floor(g_, c_, cl, p, foot)) a[4] += v;
            } else {  // (a foot in the air keeps no cosine and sine of its heading)
                double sn, cs;
                sin_cos(cl.x(o + 2, p), sn, cs);
                a[2] += v * cs;
                a[3] += v * sn;
            }
        }
    };
    int group = 0;
    if (c_.label_groups) {
        for (int p = 0; p < c_.particles; ++p) add(cl.group[static_cast<std::size_t>(p)], p);
        // The group reported last time keeps the estimate until the other weighs group_show_ratio
        // times as much (the labels do not flicker while the two readings are close).
        group = shown_group_ >= 0 ? shown_group_ : (mass[1] > mass[0] ? 1 : 0);
        if (mass[1 - group] > c_.group_show_ratio * mass[group] || mass[group] == 0.0) group = 1 - group;
        shown_group_ = group;
    } else {
        double same = 0.0, other = 0.0;
        for (int p = 0; p < c_.particles; ++p) (agrees(p) ? same : other) += cl.expw(p);
        const bool want = same >= other;
        for (int p = 0; p < c_.particles; ++p)
            if (agrees(p) == want) add(0, p);
    }
    const double sw = mass[group];
    for (int foot = 0; foot < 2; ++foot) {
        FootEstimate& e = out.feet[static_cast<std::size_t>(foot)];
        e.x_m = acc[group][foot][0] / sw;
        e.y_m = acc[group][foot][1] / sw;
        e.theta_rad = std::atan2(acc[group][foot][3], acc[group][foot][2]);
        e.contact = acc[group][foot][4] > 0.5 * sw;
    }
}

}  // namespace niw::track::sir_detail
