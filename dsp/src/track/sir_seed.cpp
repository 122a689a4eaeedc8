// The seed's parts of the SIR filter (niw/track/sir.hpp, Table 3.2): its motion model (the
// start around the first frame's centre of pressure, the hybrid dynamics 3.7-3.9 with the
// contact transitions of Figure 3.5, the postural priors), multinomial and systematic
// resampling (3.3) and the cloud's weighted mean (improvement 4).
#include <algorithm>
#include <cmath>

#include "sir_parts_impl.hpp"

namespace niw::track::sir_detail {

namespace {

// The walker's heading: the circular mean of the two feet's headings.
template <class M>
double walker_heading(const M& x, int p)
{
    return std::atan2(std::sin(x(2, p)) + std::sin(x(kFootRows + 2, p)), std::cos(x(2, p)) + std::cos(x(kFootRows + 2, p)));
}

}  // namespace

void SeedMotion::start(SirCloud& cl, SirFrame& fr, bool restarted)
{
    if (cl.has_aux()) cl.aux.setZero(), std::fill(cl.group.begin(), cl.group.end(), 0);
    double mx = init_.x_m, my = init_.y_m;
    if (init_.from_first_frame) {
        double f = 0.0, sx = 0.0, sy = 0.0;
        for (std::size_t i = 0; i < fr.sensor_pos.size(); ++i) {
            const double v = fr.z(static_cast<Eigen::Index>(i));  // negatives and readings under the floor as 0
            f += v;
            sx += v * fr.sensor_pos[i].x_m;
            sy += v * fr.sensor_pos[i].y_m;
        }
        if (f > 0.0) mx = sx / f, my = sy / f;
    }
    // After a restart (the floor was empty) the walker is taken to come in towards the
    // floor's centre.
    const double th = restarted ? std::atan2(g_.depth_m() / 2.0 - my, g_.width_m() / 2.0 - mx) : init_.theta_rad;
    const double half = init_.stance_m / 2.0;
    // Left is to the left of the heading: +half along the normal (-sin, cos).
    const double lx = -std::sin(th) * half, ly = std::cos(th) * half;
    SeedRng& rng = rng_.seed;
    for (int p = 0; p < c_.particles; ++p) {
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            const double side = foot == 0 ? 1.0 : -1.0;
            cl.x(o + 0, p) = mx + side * lx + c_.initial_sigma_m * rng.normal();
            cl.x(o + 1, p) = my + side * ly + c_.initial_sigma_m * rng.normal();
            cl.x(o + 2, p) = th + c_.initial_sigma_rad * rng.normal();
            for (int k = 3; k < kFootRows; ++k) cl.x(o + k, p) = 0.0;
        }
        cl.beta[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(std::min(3.0, std::floor(4.0 * rng.uniform())));
    }
}

double SeedMotion::log_prior(const SirCloud& cl, int p) const
{
    const auto& x = cl.x;
    const double dx = x(0, p) - x(kFootRows + 0, p), dy = x(1, p) - x(kFootRows + 1, p);
    const double width = std::hypot(dx, dy);
    const double angle = std::abs(wrap_angle(x(2, p) - x(kFootRows + 2, p)));
    const double zs = (width - c_.stance_mean_m) / c_.stance_sigma_m;
    const double za = (angle - c_.angle_mean_rad) / c_.angle_sigma_rad;
    double q = zs * zs + za * za;
    if (c_.kinematic_limits) {
        const double h = walker_heading(x, p);
        const double lateral = -std::sin(h) * dx + std::cos(h) * dy;  // left's offset to the left of right
        // (the squared distance outside the limits)
        const double o1 = std::max(0.0, width - c_.max_reach_m), o2 = std::max(0.0, c_.min_width_m - lateral),
                     o3 = std::max(0.0, lateral - c_.max_width_m);
        q += (o1 * o1 + o2 * o2 + o3 * o3) / (c_.limit_sigma_m * c_.limit_sigma_m);
        const double close = std::max(0.0, c_.min_apart_m - width);  // the soles overlap
        q += (close / c_.apart_sigma_m) * (close / c_.apart_sigma_m);
    }
    return -0.5 * q;
}

void SeedMotion::propagate(SirCloud& cl, const SirFrame& fr, double dt)
{
    const double s = std::sqrt(1.0 - c_.gamma * c_.gamma);
    const double along_gain = c_.gamma + s, across_gain = c_.gamma - s;
    const double a = c_.alpha;
    const double stay = c_.contact_stay > 0.0 ? c_.contact_stay : c_.delta;
    SeedRng& rng = rng_.seed;
    auto& x = cl.x;
    for (int p = 0; p < c_.particles; ++p) {
        const double heading = c_.gait_swing ? walker_heading(x, p) : 0.0;
        // Figure 3.5: no change with probability delta, else one foot's contact flips.
        std::uint8_t& beta = cl.beta[static_cast<std::size_t>(p)];
        const double u = rng.uniform();
        const std::uint8_t was = beta;
        if (u >= stay) beta ^= u < stay + (1.0 - stay) / 2.0 ? 1u : 2u;
        if (cl.has_aux())  // the time in each foot's contact state (for the rolling sole)
            for (int foot = 0; foot < 2; ++foot)
                cl.aux(foot * SirCloud::kAuxFoot, p) = ((was ^ beta) >> foot) & 1u ? 0.0 : cl.aux(foot * SirCloud::kAuxFoot, p) + dt;
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            auto pose = x.block<3, 1>(o, p);
            auto vel = x.block<3, 1>(o + 3, p);
            auto vel_prev = x.block<3, 1>(o + 6, p);
            if (beta & (1u << foot)) {  // 3.7-3.8 with beta_i = 0: the foot stays, at rest
                vel_prev = vel;
                vel.setZero();
            } else if (const bool other_on = c_.gait_swing && (beta & (2u >> foot)) &&
                                             g_.tile_at({x((1 - foot) * kFootRows, p), x((1 - foot) * kFootRows + 1, p)}) >= 0;
                       other_on || (c_.gait_swing && c_.exit_step && fr.empty_floor && (beta & (2u >> foot)))) {
                // Swing towards the landing one step ahead of the foot on the floor (off the
                // floor, with exit_step: beside it, the walker stopping).
                const int other = (1 - foot) * kFootRows;
                const double side = foot == 0 ? 1.0 : -1.0, ch = std::cos(heading), sh = std::sin(heading);
                const double ahead = other_on ? c_.step_length_m : 0.0;
                const double tx = x(other + 0, p) + ahead * ch - side * c_.step_width_m * sh;
                const double ty = x(other + 1, p) + ahead * sh + side * c_.step_width_m * ch;
                const Eigen::Vector3d wanted((tx - pose(0)) / c_.swing_time_s, (ty - pose(1)) / c_.swing_time_s,
                                             wrap_angle(heading - pose(2)) / c_.swing_time_s);
                vel_prev = vel;
                vel = a * vel + (1.0 - a) * wanted;
                pose(0) += vel(0) * dt + c_.swing_sigma_m * rng.normal();
                pose(1) += vel(1) * dt + c_.swing_sigma_m * rng.normal();
                pose(2) += vel(2) * dt + c_.noise_sigma_rad * rng.normal();
            } else {
                const Eigen::Vector3d eta(c_.noise_sigma_m * rng.normal(), c_.noise_sigma_m * rng.normal(), c_.noise_sigma_rad * rng.normal());
                Eigen::Vector3d step = vel * dt + eta;
                const double th = pose(2), c = std::cos(th), sn = std::sin(th);
                if (c_.literal_gamma) {
                    step(0) *= c * along_gain;
                    step(1) *= sn * across_gain;
                } else {
                    const double along = c * step(0) + sn * step(1), across = -sn * step(0) + c * step(1);
                    step(0) = along_gain * along * c - across_gain * across * sn;
                    step(1) = along_gain * along * sn + across_gain * across * c;
                }
                pose += step;
                const Eigen::Vector3d next = a * vel + (1.0 - a) * (vel_prev + eta / dt);
                vel_prev = vel;
                vel = next;
            }
            // Roughening (3.5) on the configuration of both feet.
            pose(0) += c_.roughen_sigma_m * rng.normal();
            pose(1) += c_.roughen_sigma_m * rng.normal();
            pose(2) += c_.roughen_sigma_rad * rng.normal();
        }
    }
}

void MultinomialResampler::resample(SirCloud& cl)
{
    // Each new particle is an old one drawn by weight.
    const int n = cl.size();
    double total = 0.0;
    for (int p = 0; p < n; ++p) cl.cumulative(p) = (total += cl.w(p));
    const bool degenerate = !(total > 0.0) || !std::isfinite(total);
    SeedRng& rng = rng_.seed;
    for (int p = 0; p < n; ++p) {
        int k;
        if (degenerate) {
            k = std::min(n - 1, static_cast<int>(rng.uniform() * n));
        } else {
            const double target = rng.uniform() * total;
            k = static_cast<int>(std::upper_bound(cl.cumulative.data(), cl.cumulative.data() + n, target) - cl.cumulative.data());
            k = std::min(k, n - 1);
        }
        cl.copy_to_scratch(p, k);
    }
    cl.take_scratch();
}

void SystematicResampler::resample(SirCloud& cl)
{
    // cumulative holds the running sum of the normalised weights (the last is the total).
    const int n = cl.size();
    const double total = cl.cumulative(n - 1);
    const double step = total / n;
    double target = rng_.seed.uniform() * step;
    int k = 0;
    for (int p = 0; p < n; ++p, target += step) {
        while (k < n - 1 && cl.cumulative(k) <= target) ++k;
        cl.copy_to_scratch(p, k);
    }
    cl.take_scratch();
    cl.w.setConstant(c_.log_weights ? 0.0 : 1.0);
}

void MeanEstimator::estimate(const SirCloud& cl, int best, double best_w, bool log_weights, Estimate& out)
{
    (void)best;
    if (!(std::isfinite(best_w) && (log_weights || best_w > 0.0))) return;  // (the MAP particle stays)
    // The weighted mean of the cloud per foot (headings: circular), contact by weight.
    double sw = 0.0, acc[2][5] = {};
    for (int p = 0; p < c_.particles; ++p) {
        const double v = log_weights ? cl.expw(p) : cl.w(p) / best_w;
        sw += v;
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            acc[foot][0] += v * cl.x(o + 0, p);
            acc[foot][1] += v * cl.x(o + 1, p);
            acc[foot][2] += v * std::cos(cl.x(o + 2, p));
            acc[foot][3] += v * std::sin(cl.x(o + 2, p));
            const bool down = (cl.beta[static_cast<std::size_t>(p)] >> foot) & 1u;
            acc[foot][4] += down && (!c_.exit_step || g_.tile_at({cl.x(o + 0, p), cl.x(o + 1, p)}) >= 0) ? v : 0.0;
        }
    }
    for (int foot = 0; foot < 2; ++foot) {
        FootEstimate& e = out.feet[static_cast<std::size_t>(foot)];
        e.x_m = acc[foot][0] / sw;
        e.y_m = acc[foot][1] / sw;
        e.theta_rad = std::atan2(acc[foot][3], acc[foot][2]);
        e.contact = acc[foot][4] > 0.5 * sw;
    }
}

}  // namespace niw::track::sir_detail
