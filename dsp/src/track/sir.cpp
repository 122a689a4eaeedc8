#include "niw/track/sir.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace niw::track {

namespace {

// Rows of one foot's block in the 18-row state: o + 0..2 pose, o + 3..5 velocity,
// o + 6..8 the velocity one step back; o = 9 for the right foot.
constexpr int kFootRows = 9;

double wrap_angle(double a)
{
    // (std::remainder returns a itself on [-pi, pi]: the quotient rounds to 0, half to even)
    if (a >= -std::numbers::pi && a <= std::numbers::pi) return a;
    return std::remainder(a, 2.0 * std::numbers::pi);
}

// The walker's heading: the circular mean of the two feet's headings.
template <class M>
double walker_heading(const M& x, int p)
{
    return std::atan2(std::sin(x(2, p)) + std::sin(x(kFootRows + 2, p)), std::cos(x(2, p)) + std::cos(x(kFootRows + 2, p)));
}

}  // namespace

SirTracker::SirTracker(const floor::Geometry& g, const SirConfig& c, const InitialPose& init)
    : g_(g), config_(c), init_(init)
{
    rng_.seed(c.seed);
    fast_.seed(c.seed);
    if (!g.valid()) throw std::invalid_argument("SirTracker: invalid floor geometry");
    if (const char* why = validate(c)) throw std::invalid_argument(std::string("SirTracker: ") + why);
    const int n = c.particles, m = g.sensors();
    x_.setZero(18, n);
    scratch_.setZero(18, n);
    beta_.assign(static_cast<std::size_t>(n), 0);
    beta_scratch_.assign(static_cast<std::size_t>(n), 0);
    w_.setZero(n);
    expw_.setZero(n);
    cumulative_.setZero(n);
    z_.setZero(m);
    zero_term_.setZero(m);
    sensor_pos_.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) sensor_pos_[static_cast<std::size_t>(i)] = g.sensor_position(i);
    if (uses_aux()) {
        aux_.setZero(kAuxRows, n);
        aux_scratch_.setZero(kAuxRows, n);
        group_.assign(static_cast<std::size_t>(n), 0);
        group_scratch_.assign(static_cast<std::size_t>(n), 0);
        correction_.setZero(n);
        tile_obs_.setZero(5, g.tiles());
        tile_prev_f_.setZero(g.tiles());
        gain_cumulative_.setZero(g.tiles());
        gain_x_.setZero(g.tiles());
        gain_y_.setZero(g.tiles());
        gain_tiles_.assign(static_cast<std::size_t>(g.tiles()), 0);
        prepare_constants();
    }
}

void SirTracker::reset()
{
    rng_.seed(config_.seed);
    fast_.seed(config_.seed);
    x_.setZero();
    std::fill(beta_.begin(), beta_.end(), 0);
    estimate_ = Estimate{};
    started_ = false;
    restarted_ = false;
    empty_s_ = 0.0;
    last_t_ = 0.0;
    if (uses_aux()) aux_.setZero(), correction_.setZero(), std::fill(group_.begin(), group_.end(), 0);
    have_prev_tiles_ = false;
    gain_count_ = 0;
    body_seen_n_ = 0.0;
    body_n_est_ = 0.0;
}

void SirTracker::initialise(std::span<const float> frame)
{
    if (config_.gait_model) {
        initialise_gait(frame);
        return;
    }
    if (uses_aux()) aux_.setZero(), std::fill(group_.begin(), group_.end(), 0);
    double mx = init_.x_m, my = init_.y_m;
    if (init_.from_first_frame) {
        double f = 0.0, sx = 0.0, sy = 0.0;
        for (std::size_t i = 0; i < frame.size(); ++i) {
            const double v = z_(static_cast<Eigen::Index>(i));  // negatives and readings under the floor as 0
            f += v;
            sx += v * sensor_pos_[i].x_m;
            sy += v * sensor_pos_[i].y_m;
        }
        if (f > 0.0) mx = sx / f, my = sy / f;
    }
    // After a restart (the floor was empty) the walker is taken to come in towards the
    // floor's centre.
    const double th = restarted_ ? std::atan2(g_.depth_m() / 2.0 - my, g_.width_m() / 2.0 - mx) : init_.theta_rad;
    const double half = init_.stance_m / 2.0;
    // Left is to the left of the heading: +half along the normal (-sin, cos).
    const double lx = -std::sin(th) * half, ly = std::cos(th) * half;
    for (int p = 0; p < config_.particles; ++p) {
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            const double side = foot == 0 ? 1.0 : -1.0;
            x_(o + 0, p) = mx + side * lx + config_.initial_sigma_m * rng_.normal();
            x_(o + 1, p) = my + side * ly + config_.initial_sigma_m * rng_.normal();
            x_(o + 2, p) = th + config_.initial_sigma_rad * rng_.normal();
            for (int k = 3; k < kFootRows; ++k) x_(o + k, p) = 0.0;
        }
        beta_[static_cast<std::size_t>(p)] = static_cast<std::uint8_t>(std::min(3.0, std::floor(4.0 * rng_.uniform())));
    }
}

double SirTracker::log_prior(int p) const
{
    // (the gait model's: log_prior_gait, sir_gait.cpp)
    const double dx = x_(0, p) - x_(kFootRows + 0, p), dy = x_(1, p) - x_(kFootRows + 1, p);
    const double width = std::hypot(dx, dy);
    const double angle = std::abs(wrap_angle(x_(2, p) - x_(kFootRows + 2, p)));
    const double zs = (width - config_.stance_mean_m) / config_.stance_sigma_m;
    const double za = (angle - config_.angle_mean_rad) / config_.angle_sigma_rad;
    double q = zs * zs + za * za;
    if (config_.kinematic_limits) {
        const double h = walker_heading(x_, p);
        const double lateral = -std::sin(h) * dx + std::cos(h) * dy;  // left's offset to the left of right
        // (the squared distance outside the limits)
        const double o1 = std::max(0.0, width - config_.max_reach_m), o2 = std::max(0.0, config_.min_width_m - lateral),
                     o3 = std::max(0.0, lateral - config_.max_width_m);
        q += (o1 * o1 + o2 * o2 + o3 * o3) / (config_.limit_sigma_m * config_.limit_sigma_m);
        const double close = std::max(0.0, config_.min_apart_m - width);  // the soles overlap
        q += (close / 0.01) * (close / 0.01);
    }
    return -0.5 * q;
}

double SirTracker::prior(int p) const { return std::exp(log_prior(p)); }

double SirTracker::similarity(int p, double body_n) const
{
    constexpr int kMaxTiles = 4 * SirConfig::kMaxSoleSamples;
    int tiles[kMaxTiles];
    floor::Point at[kMaxTiles];
    double load[kMaxTiles];  // the share of body_n on each tile
    int count = 0;
    const std::uint8_t beta = beta_[static_cast<std::size_t>(p)];
    if (config_.footprint) {
        // The sole of each foot in contact, sampled; per touched tile its load and centroid.
        const int ns = config_.sole_samples;
        double sx[kMaxTiles], sy[kMaxTiles];  // per tile: load-weighted coordinates
        int on_floor = 0;
        for (int foot = 0; foot < 2; ++foot) {
            if (!(beta & (1u << foot))) continue;
            const int o = foot * kFootRows;
            const double cx = x_(o + 0, p), cy = x_(o + 1, p), c = std::cos(x_(o + 2, p)), sn = std::sin(x_(o + 2, p));
            for (int i = 0; i < ns; ++i) {
                const double along = ((i + 0.5) / ns - 0.5) * config_.sole_length_m;
                for (int j = 0; j < 2; ++j) {
                    const double across = (j ? 0.25 : -0.25) * config_.sole_width_m;
                    const floor::Point q{cx + along * c - across * sn, cy + along * sn + across * c};
                    const int tile = g_.tile_at(q);
                    if (tile < 0) continue;
                    ++on_floor;
                    int k = 0;
                    while (k < count && tiles[k] != tile) ++k;
                    if (k == count) tiles[count] = tile, load[count] = 0.0, sx[count] = sy[count] = 0.0, ++count;
                    load[k] += 1.0;
                    sx[k] += q.x_m;
                    sy[k] += q.y_m;
                }
            }
        }
        for (int k = 0; k < count; ++k) {
            at[k] = {sx[k] / load[k], sy[k] / load[k]};
            load[k] *= body_n / on_floor;
        }
    } else if (config_.rolling_sole) {
        // The rolling sole of each foot in contact: per touched tile its load and centroid,
        // body_n shared among the feet's weight on the floor.
        double sx[kMaxTiles], sy[kMaxTiles], on = 0.0;
        double px[16], py[16], pw[16];
        for (int foot = 0; foot < 2; ++foot) {
            const int n = sole_points(p, foot, px, py, pw);
            for (int i = 0; i < n; ++i) {
                const int tile = g_.tile_at({px[i], py[i]});
                if (tile < 0) continue;
                on += pw[i];
                int k = 0;
                while (k < count && tiles[k] != tile) ++k;
                if (k == count) tiles[count] = tile, load[count] = 0.0, sx[count] = sy[count] = 0.0, ++count;
                load[k] += pw[i];
                sx[k] += pw[i] * px[i];
                sy[k] += pw[i] * py[i];
            }
        }
        for (int k = 0; k < count; ++k) {
            at[k] = {sx[k] / load[k], sy[k] / load[k]};
            load[k] *= body_n / on;
        }
    } else {
    // H: one centroid per touched tile (two feet on one tile share it, at their mean).
    for (int foot = 0; foot < 2; ++foot) {
        if (!(beta & (1u << foot))) continue;
        const floor::Point u{x_(foot * kFootRows + 0, p), x_(foot * kFootRows + 1, p)};
        const int tile = g_.tile_at(u);
        if (tile < 0) continue;
        if (count == 1 && tiles[0] == tile) {
            at[0] = {(at[0].x_m + u.x_m) / 2.0, (at[0].y_m + u.y_m) / 2.0};
            continue;
        }
        tiles[count] = tile;
        at[count] = u;
        ++count;
    }
    for (int k = 0; k < count; ++k) load[k] = body_n / count;
    }
    double sum = zero_sum_;
    if (count > 0) {
        for (int k = 0; k < count; ++k) {
            const double share = load[k];
            const int r = tiles[k] / g_.cols, c = tiles[k] % g_.cols;
            std::array<double, 4> f{};
            if (config_.corners == CornerModel::equilibrium) {
                f = floor::corner_forces(g_, r, c, share, at[k]);
            } else {
                double inv[4], total = 0.0;
                int exact = -1;
                for (int q = 0; q < 4; ++q) {
                    const floor::Point s = sensor_pos_[static_cast<std::size_t>(g_.sensor_index(r, c, q >> 1, q & 1))];
                    const double d = std::hypot(at[k].x_m - s.x_m, at[k].y_m - s.y_m);
                    if (d == 0.0) exact = q;
                    inv[q] = d > 0.0 ? 1.0 / d : 0.0;
                    total += inv[q];
                }
                for (int q = 0; q < 4; ++q)
                    f[static_cast<std::size_t>(q)] = exact >= 0 ? (q == exact ? share : 0.0) : share * inv[q] / total;
            }
            for (int q = 0; q < 4; ++q) {
                const int i = g_.sensor_index(r, c, q >> 1, q & 1);
                const double pred = std::max(0.0, f[static_cast<std::size_t>(q)]), z = z_(i);
                const double hi = std::max(pred, z);
                sum += (hi > 0.0 ? std::min(pred, z) / hi : 1.0) - zero_term_(i);
            }
        }
    }
    return sum / static_cast<double>(z_.size());
}

void SirTracker::propagate(double dt)
{
    const double s = std::sqrt(1.0 - config_.gamma * config_.gamma);
    const double along_gain = config_.gamma + s, across_gain = config_.gamma - s;
    const double a = config_.alpha;
    const double stay = config_.contact_stay > 0.0 ? config_.contact_stay : config_.delta;
    for (int p = 0; p < config_.particles; ++p) {
        const double heading = config_.gait_swing ? walker_heading(x_, p) : 0.0;
        // Figure 3.5: no change with probability delta, else one foot's contact flips.
        std::uint8_t& beta = beta_[static_cast<std::size_t>(p)];
        const double u = rng_.uniform();
        const std::uint8_t was = beta;
        if (u >= stay) beta ^= u < stay + (1.0 - stay) / 2.0 ? 1u : 2u;
        if (uses_aux())  // the time in each foot's contact state (for the rolling sole)
            for (int foot = 0; foot < 2; ++foot)
                aux_(foot * kAuxFoot, p) = ((was ^ beta) >> foot) & 1u ? 0.0 : aux_(foot * kAuxFoot, p) + dt;
        for (int foot = 0; foot < 2; ++foot) {
            const int o = foot * kFootRows;
            auto pose = x_.block<3, 1>(o, p);
            auto vel = x_.block<3, 1>(o + 3, p);
            auto vel_prev = x_.block<3, 1>(o + 6, p);
            if (beta & (1u << foot)) {  // 3.7-3.8 with beta_i = 0: the foot stays, at rest
                vel_prev = vel;
                vel.setZero();
            } else if (const bool other_on = config_.gait_swing && (beta & (2u >> foot)) &&
                                             g_.tile_at({x_((1 - foot) * kFootRows, p), x_((1 - foot) * kFootRows + 1, p)}) >= 0;
                       other_on || (config_.gait_swing && config_.exit_step && empty_floor_ && (beta & (2u >> foot)))) {
                // Swing towards the landing one step ahead of the foot on the floor (off the
                // floor, with exit_step: beside it, the walker stopping).
                const int other = (1 - foot) * kFootRows;
                const double side = foot == 0 ? 1.0 : -1.0, ch = std::cos(heading), sh = std::sin(heading);
                const double ahead = other_on ? config_.step_length_m : 0.0;
                const double tx = x_(other + 0, p) + ahead * ch - side * config_.step_width_m * sh;
                const double ty = x_(other + 1, p) + ahead * sh + side * config_.step_width_m * ch;
                const Eigen::Vector3d wanted((tx - pose(0)) / config_.swing_time_s, (ty - pose(1)) / config_.swing_time_s,
                                             wrap_angle(heading - pose(2)) / config_.swing_time_s);
                vel_prev = vel;
                vel = a * vel + (1.0 - a) * wanted;
                pose(0) += vel(0) * dt + config_.swing_sigma_m * rng_.normal();
                pose(1) += vel(1) * dt + config_.swing_sigma_m * rng_.normal();
                pose(2) += vel(2) * dt + config_.noise_sigma_rad * rng_.normal();
            } else {
                const Eigen::Vector3d eta(config_.noise_sigma_m * rng_.normal(), config_.noise_sigma_m * rng_.normal(),
                                          config_.noise_sigma_rad * rng_.normal());
                Eigen::Vector3d step = vel * dt + eta;
                const double th = pose(2), c = std::cos(th), sn = std::sin(th);
                if (config_.literal_gamma) {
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
            pose(0) += config_.roughen_sigma_m * rng_.normal();
            pose(1) += config_.roughen_sigma_m * rng_.normal();
            pose(2) += config_.roughen_sigma_rad * rng_.normal();
        }
    }
}

void SirTracker::resample()
{
    // Multinomial resampling (3.3): each new particle is an old one drawn by weight.
    const int n = config_.particles;
    double total = 0.0;
    for (int p = 0; p < n; ++p) cumulative_(p) = (total += w_(p));
    const bool degenerate = !(total > 0.0) || !std::isfinite(total);
    for (int p = 0; p < n; ++p) {
        int k;
        if (degenerate) {
            k = std::min(n - 1, static_cast<int>(rng_.uniform() * n));
        } else {
            const double target = rng_.uniform() * total;
            k = static_cast<int>(std::upper_bound(cumulative_.data(), cumulative_.data() + n, target) - cumulative_.data());
            k = std::min(k, n - 1);
        }
        scratch_.col(p) = x_.col(k);
        beta_scratch_[static_cast<std::size_t>(p)] = beta_[static_cast<std::size_t>(k)];
        if (aux_.size()) aux_scratch_.col(p) = aux_.col(k), group_scratch_[static_cast<std::size_t>(p)] = group_[static_cast<std::size_t>(k)];
    }
    x_.swap(scratch_);
    beta_.swap(beta_scratch_);
    if (aux_.size()) aux_.swap(aux_scratch_), group_.swap(group_scratch_);
}

void SirTracker::resample_systematic()
{
    // cumulative_ holds the running sum of the normalised weights (the last is the total).
    const int n = config_.particles;
    const double total = cumulative_(n - 1);
    const double step = total / n;
    double target = rng_.uniform() * step;
    int k = 0;
    for (int p = 0; p < n; ++p, target += step) {
        while (k < n - 1 && cumulative_(k) <= target) ++k;
        scratch_.col(p) = x_.col(k);
        beta_scratch_[static_cast<std::size_t>(p)] = beta_[static_cast<std::size_t>(k)];
        if (aux_.size()) aux_scratch_.col(p) = aux_.col(k), group_scratch_[static_cast<std::size_t>(p)] = group_[static_cast<std::size_t>(k)];
    }
    x_.swap(scratch_);
    beta_.swap(beta_scratch_);
    if (aux_.size()) aux_.swap(aux_scratch_), group_.swap(group_scratch_);
    w_.setConstant(config_.log_weights ? 0.0 : 1.0);
}

FrameStatus SirTracker::update(double t_s, std::span<const float> frame)
{
    if (frame.size() != static_cast<std::size_t>(g_.sensors())) return FrameStatus::bad_width;
    if (!std::isfinite(t_s)) return FrameStatus::not_finite;
    double total = 0.0;
    for (std::size_t i = 0; i < frame.size(); ++i) {
        const double v = frame[i];
        if (!std::isfinite(v)) return FrameStatus::not_finite;
        total += v;
        z_(static_cast<Eigen::Index>(i)) = v > config_.reading_floor_n ? v : 0.0;
    }
    if ((started_ || restarted_) && !(t_s > last_t_)) return FrameStatus::time_backwards;
    const bool tiles = config_.tile_likelihood || config_.gait_model;
    frame_dt_ = started_ ? t_s - last_t_ : config_.default_dt_s;
    if (tiles) prepare_tiles(frame);
    // The walker is on the floor: start_force_n in all, or (gait model, start_tile_n > 0)
    // that much on one tile: a walker's first toes.
    bool loaded = total >= config_.start_force_n;
    if (config_.gait_model && config_.start_tile_n > 0.0)
        for (int t = 0; t < g_.tiles() && !loaded; ++t) loaded = tile_obs_(0, t) >= config_.start_tile_n;
    if (started_ && config_.restart_after_s > 0.0) {
        empty_s_ = !loaded ? empty_s_ + (t_s - last_t_) : 0.0;
        if (empty_s_ >= config_.restart_after_s) {  // the walker has left: start afresh
            started_ = false;
            restarted_ = true;
            empty_s_ = 0.0;
        }
    }
    if (!started_ && restarted_) last_t_ = t_s;
    const double dt = started_ ? t_s - last_t_ : config_.default_dt_s;
    if (uses_aux()) correction_.setZero();
    if (!started_) {
        if (!loaded) return FrameStatus::waiting;
        initialise(frame);
        w_.setConstant(config_.log_weights ? 0.0 : 1.0);
        started_ = true;
        since_start_s_ = 0.0;
    } else {
        since_start_s_ += dt;
        empty_floor_ = !loaded;
        if (config_.gait_model) {
            // A long gap (missing frames) is walked through in steps of at most
            // 1.5 default_dt_s, the frame's landing proposal in the last one only.
            const int steps = std::max(1, static_cast<int>(std::ceil(dt / (1.5 * config_.default_dt_s))));
            for (int k = 0; k < steps; ++k) {
                proposals_on_ = k == steps - 1;
                propagate_gait(dt / steps);
            }
        } else {
            propagate(dt);
        }
    }
    last_t_ = t_s;
    const double body_n = config_.body_weight_n > 0.0 ? config_.body_weight_n : std::max(0.0, total);
    // S's term for a sensor where H predicts nothing: 1 if nothing was read there (0/0).
    zero_sum_ = 0.0;
    for (Eigen::Index i = 0; i < z_.size(); ++i) zero_sum_ += zero_term_(i) = z_(i) > 0.0 ? 0.0 : 1.0;

    int best = 0;
    double best_w = -1.0, best_s = 0.0;
    const bool keep = config_.systematic_resampling;  // weights accumulate between resamplings
    best_w = -std::numeric_limits<double>::infinity();
    // With the gait model the likelihood is tempered for anneal_s after a (re)start, rising
    // linearly from a tenth: the cloud stays wide while the first frames come in.
    double power = config_.tile_likelihood ? config_.tile_power : config_.likelihood_power;
    if (config_.gait_model && config_.anneal_s > 0.0) power *= std::min(1.0, 0.1 + 0.9 * since_start_s_ / config_.anneal_s);
    // The model's errors are alike from one frame to the next: frames closer than
    // error_time_s count for their share of it (the same evidence per second at any rate).
    if (config_.gait_model && config_.error_time_s > 0.0) power *= std::min(1.0, frame_dt_ / config_.error_time_s);
    // A frame that reads (next to) nothing tells nothing with the gait model: the walker is
    // off the floor or the sensors dropped out; the walking cycle goes on unweighed.
    if (config_.gait_model && !loaded) power = 0.0;
    for (int p = 0; p < config_.particles; ++p) {
        if (config_.tile_likelihood) {
            // The tile likelihood is a logarithm already (S of the MAP particle below).
            const double l = tile_log_likelihood(p);
            if (config_.log_weights)
                w_(p) = (keep ? w_(p) : 0.0) + correction_(p) + (config_.gait_model ? log_prior_gait(p) : log_prior(p)) + power * l;
            else
                w_(p) = (keep ? w_(p) : 1.0) * prior(p) * std::exp(power * l);
            if (w_(p) > best_w) best_w = w_(p), best = p;
            continue;
        }
        const double s = similarity(p, body_n);
        if (config_.log_weights)
            w_(p) = (keep ? w_(p) : 0.0) + (uses_aux() ? correction_(p) : 0.0) + (config_.gait_model ? log_prior_gait(p) : log_prior(p)) +
                   config_.likelihood_power * std::log(std::max(s, std::numeric_limits<double>::min()));
        else
            w_(p) = (keep ? w_(p) : 1.0) * prior(p) * (config_.likelihood_power == 1.0 ? s : std::pow(s, config_.likelihood_power));  // 3.2
        if (w_(p) > best_w) best_w = w_(p), best = p, best_s = s;
    }
    // With log weights, each particle's weight relative to the largest, once (the estimate,
    // the effective sample size and the resampling use it).
    const bool usable = std::isfinite(best_w) && (config_.log_weights || best_w > 0.0);
    if (config_.log_weights)
        for (int p = 0; p < config_.particles; ++p) expw_(p) = usable ? std::exp(w_(p) - best_w) : 1.0;
    for (int foot = 0; foot < 2; ++foot) {
        FootEstimate& e = estimate_.feet[static_cast<std::size_t>(foot)];
        const int o = foot * kFootRows;
        e.x_m = x_(o + 0, best);
        e.y_m = x_(o + 1, best);
        e.theta_rad = wrap_angle(x_(o + 2, best));
        e.contact = (beta_[static_cast<std::size_t>(best)] >> foot) & 1u;
    }
    if (config_.tile_likelihood) best_s = similarity(best, body_n);
    if (config_.gait_model && config_.mean_estimate && std::isfinite(best_w)) {
        estimate_gait(best);
    } else if (config_.mean_estimate && std::isfinite(best_w) && (config_.log_weights || best_w > 0.0)) {
        // The weighted mean of the cloud per foot (headings: circular), contact by weight.
        double sw = 0.0, acc[2][5] = {};
        for (int p = 0; p < config_.particles; ++p) {
            const double v = config_.log_weights ? expw_(p) : w_(p) / best_w;
            sw += v;
            for (int foot = 0; foot < 2; ++foot) {
                const int o = foot * kFootRows;
                acc[foot][0] += v * x_(o + 0, p);
                acc[foot][1] += v * x_(o + 1, p);
                acc[foot][2] += v * std::cos(x_(o + 2, p));
                acc[foot][3] += v * std::sin(x_(o + 2, p));
                const bool down = (beta_[static_cast<std::size_t>(p)] >> foot) & 1u;
                acc[foot][4] += down && (!config_.exit_step || g_.tile_at({x_(o + 0, p), x_(o + 1, p)}) >= 0) ? v : 0.0;
            }
        }
        for (int foot = 0; foot < 2; ++foot) {
            FootEstimate& e = estimate_.feet[static_cast<std::size_t>(foot)];
            e.x_m = acc[foot][0] / sw;
            e.y_m = acc[foot][1] / sw;
            e.theta_rad = std::atan2(acc[foot][3], acc[foot][2]);
            e.contact = acc[foot][4] > 0.5 * sw;
        }
    }
    estimate_.likelihood = best_s;
    estimate_.tracking = true;
    if (!config_.log_weights && !keep) {
        resample();
        return FrameStatus::ok;
    }
    // Normalise to the largest weight, then resample (systematically when the effective
    // sample size is low, or the seed's way every frame).
    const int n = config_.particles;
    double sum = 0.0, squares = 0.0;
    for (int p = 0; p < n; ++p) {
        double v = 1.0;
        if (usable) v = config_.log_weights ? expw_(p) : w_(p) / best_w;
        if (config_.log_weights) w_(p) = usable ? w_(p) - best_w : 0.0;
        else w_(p) = v;
        sum += v;
        squares += v * v;
        cumulative_(p) = sum;
    }
    if (!keep) {
        for (int p = 0; p < n; ++p) w_(p) = config_.log_weights ? expw_(p) : w_(p);
        resample();
    } else if (sum * sum < config_.ess_fraction * n * squares) {
        if (config_.gait_model && config_.label_groups) resample_grouped();
        else resample_systematic();
        if (config_.gait_model) refresh_swings();
    }
    return FrameStatus::ok;
}

}  // namespace niw::track
