// The SIR tracker's gait model, rolling sole and tile likelihood (improvements 9-12 of
// niw/track/sir.hpp): a walking cycle instead of the seed's drift, the centre of pressure
// rolling heel to toe over a stance, a Gaussian likelihood of each tile's force and moments
// with the two feet's loads solved per particle, and a data-driven proposal for landings.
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

namespace {

// The ziggurat of the standard normal's density f(x) = exp(-x^2 / 2) in 256 layers of equal
// area v: x_1 = r, x_{i+1} = f^-1(f(x_i) + v / x_i), x_256 = 0; x_0 = v / f(r) (the base
// strip with the tail).
struct Ziggurat {
    static constexpr int kLayers = 256;
    double x[kLayers + 1], f[kLayers + 1];
    Ziggurat()
    {
        constexpr double r = 3.6541528853610088, v = 0.00492867323399;
        const auto pdf = [](double t) { return std::exp(-0.5 * t * t); };
        x[0] = v / pdf(r);
        x[1] = r;
        for (int i = 2; i < kLayers; ++i) x[i] = std::sqrt(-2.0 * std::log(v / x[i - 1] + pdf(x[i - 1])));
        x[kLayers] = 0.0;
        for (int i = 0; i <= kLayers; ++i) f[i] = pdf(x[i]);
    }
};
const Ziggurat& ziggurat()
{
    static const Ziggurat z;
    return z;
}

}  // namespace

void SirTracker::FastRng::seed(std::uint64_t v)
{
    zx = ziggurat().x;
    zf = ziggurat().f;
    for (auto& w : s) {  // splitmix64
        std::uint64_t z = (v += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        w = z ^ (z >> 31);
    }
}

double SirTracker::FastRng::normal_edge(int i, double x)
{
    // (Marsaglia and Tsang's ziggurat, 2000, as rand_distr has it: layer 0 is the base strip,
    // x_0 = v / f(r) wide, with the tail beyond r = x_1 drawn by Marsaglia's 1964 method)
    for (;;) {
        if (i == 0) {
            const double r = zx[1];
            double tx, ty;
            do {
                tx = std::log((static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53) / r;
                ty = std::log((static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53);
            } while (-2.0 * ty < tx * tx);
            return x < 0.0 ? tx - r : r - tx;
        }
        if (zf[i + 1] + (zf[i] - zf[i + 1]) * uniform() < std::exp(-0.5 * x * x)) return x;
        const std::uint64_t bits = next();
        i = static_cast<int>(bits & 0xff);
        x = (static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0) * zx[i];
        if ((x < 0.0 ? -x : x) < zx[i + 1]) return x;
    }
}

void SirTracker::set_walker_heading(int p, double psi)
{
    aux_(kAuxHeading, p) = psi;
    sin_cos(psi, aux_(kAuxHeading + 2, p), aux_(kAuxHeading + 1, p));
}

void SirTracker::set_heading(int p, int foot, double theta)
{
    x_(foot * kFootRows + 2, p) = theta;
    sin_cos(theta, aux_(foot * kAuxFoot + kSin, p), aux_(foot * kAuxFoot + kCos, p));
}

int SirTracker::sole_points(int p, int foot, double* px, double* py, double* pw) const
{
    if (!(beta_[static_cast<std::size_t>(p)] & (1u << foot))) return 0;
    const int o = foot * kFootRows;
    const double cx = x_(o + 0, p), cy = x_(o + 1, p);
    if (!config_.rolling_sole) {
        px[0] = cx, py[0] = cy, pw[0] = 1.0;
        return 1;
    }
    const double c = aux_(foot * kAuxFoot + kCos, p), sn = aux_(foot * kAuxFoot + kSin, p);
    const double tau = aux_(foot * kAuxFoot + kTau, p), stance = aux_(foot * kAuxFoot + kStanceDur, p);
    // (without the gait model the stance's duration is not drawn: the typical one)
    const double s = stance >= kStanding ? 2.0 : tau / (stance > 0.0 ? stance : config_.stance_time_s);
    double w[6];
    roll_table().at(s, w);
    int n = 0;
    for (int r = 0; r < 4; ++r) {
        if (!(w[r] > 1e-4)) continue;
        for (int k = 0; k < 4; ++k) {
            const double a = sole_along_[foot][4 * r + k], l = sole_left_[foot][4 * r + k];
            px[n] = cx + a * c - l * sn;
            py[n] = cy + a * sn + l * c;
            pw[n] = 0.25 * w[r];
            ++n;
        }
    }
    return n;
}

bool SirTracker::on_floor(int p, int foot) const
{
    const int o = foot * kFootRows;
    const double cx = x_(o + 0, p), cy = x_(o + 1, p), h = 0.5 * config_.sole_length_m;
    const double c = aux_(foot * kAuxFoot + kCos, p) * h, s = aux_(foot * kAuxFoot + kSin, p) * h;
    // (floor::Geometry::tile_at(q) >= 0, inline)
    const double wx = g_.width_m(), wy = g_.depth_m();
    const auto in = [&](double x, double y) { return x >= 0.0 && y >= 0.0 && x <= wx && y <= wy; };
    return in(cx, cy) || in(cx + c, cy + s) || in(cx - c, cy - s);
}

void SirTracker::prepare_constants()
{
    inv_.stance_sigma = 1.0 / config_.stance_sigma_m;
    inv_.angle_sigma = 1.0 / config_.angle_sigma_rad;
    inv_.limit_var = 1.0 / (config_.limit_sigma_m * config_.limit_sigma_m);
    inv_.toe_out_sigma = config_.toe_out_sigma_rad > 0.0 ? 1.0 / config_.toe_out_sigma_rad : 0.0;
    inv_.stance_roughen_time = 1.0 / config_.stance_roughen_time_s;
    const double L = config_.sole_length_m, W = config_.sole_width_m;
    for (int foot = 0; foot < 2; ++foot) {
        const double side = foot == 0 ? 1.0 : -1.0;  // the lateral edge: left of a left foot
        for (int r = 0; r < 4; ++r) {
            sole_centre_along_[foot][r] = kRegions[r].along * L;
            sole_centre_left_[foot][r] = side * kRegions[r].lateral * W;
            sole_half_along_[r] = kRegions[r].sd_along * L;
            sole_half_across_[r] = kRegions[r].sd_across * W;
            for (int k = 0; k < 4; ++k) {
                sole_along_[foot][4 * r + k] = (kRegions[r].along + (k & 1 ? 1.0 : -1.0) * kRegions[r].sd_along) * L;
                sole_left_[foot][4 * r + k] = side * (kRegions[r].lateral + (k & 2 ? 1.0 : -1.0) * kRegions[r].sd_across) * W;
            }
        }
    }
}

void SirTracker::prepare_tiles(std::span<const float> frame)
{
    const double span = g_.pitch_m - 2.0 * g_.inset_m;
    const double sf = config_.tile_sigma_n, sm = config_.tile_sigma_n * span / 2.0;
    double total_gain = 0.0;
    gain_count_ = 0;
    for (int r = 0; r < g_.rows; ++r)
        for (int c = 0; c < g_.cols; ++c) {
            const int t = g_.tile_index(r, c);
            double f[4];
            for (int k = 0; k < 4; ++k) f[k] = frame[static_cast<std::size_t>(g_.sensor_index(r, c, k >> 1, k & 1))];
            const double F = f[0] + f[1] + f[2] + f[3];
            const double mx = 0.5 * span * (f[1] + f[3] - f[0] - f[2]), my = 0.5 * span * (f[2] + f[3] - f[0] - f[1]);
            const double fp = std::max(F, 0.0);
            tile_obs_(0, t) = F;
            tile_obs_(1, t) = mx;
            tile_obs_(2, t) = my;
            tile_obs_(3, t) = 1.0 / (sf * sf + config_.tile_kappa * config_.tile_kappa * fp * fp);
            tile_obs_(4, t) = 1.0 / (sm * sm + config_.tile_model_m * config_.tile_model_m * fp * fp);
            // Load gained since the last frame, where there is load: where a foot lands.
            const double gain = F - (have_prev_tiles_ ? tile_prev_f_(t) : 0.0);
            if (F > 4.0 * sf && gain > 4.0 * sf && gain_count_ < kMaxGains) {
                gain_tiles_[static_cast<std::size_t>(gain_count_)] = t;
                gain_cumulative_(gain_count_) = total_gain += gain;
                ++gain_count_;
            }
            tile_prev_f_(t) = F;
        }
    // Each gaining tile's blob: the centre of pressure of it and its gaining neighbours.
    for (int k = 0; k < gain_count_; ++k) {
        const int t = gain_tiles_[static_cast<std::size_t>(k)], r = t / g_.cols, c = t % g_.cols;
        double f = 0.0, fx = 0.0, fy = 0.0;
        for (int j = 0; j < gain_count_; ++j) {
            const int u = gain_tiles_[static_cast<std::size_t>(j)], ur = u / g_.cols, uc = u % g_.cols;
            if (std::abs(ur - r) > 1 || std::abs(uc - c) > 1) continue;
            const floor::Point centre = g_.tile_centre(ur, uc);
            const double F = tile_obs_(0, u);
            f += F;
            fx += F * centre.x_m + tile_obs_(1, u);
            fy += F * centre.y_m + tile_obs_(2, u);
        }
        gain_x_(k) = fx / f;
        gain_y_(k) = fy / f;
    }
    have_prev_tiles_ = true;
    double total = 0.0;
    for (int t = 0; t < g_.tiles(); ++t) total += tile_obs_(0, t);
    body_seen_n_ = std::max(body_seen_n_, total);
    // The body weight: given, or the mean force on the floor (over a stride of walking, or
    // standing, it is the body weight), followed over ~3 s while the floor carries half of
    // the current estimate; a typical one until then.
    if (config_.body_weight_n > 0.0) body_n_est_ = config_.body_weight_n;
    else if (!(body_n_est_ > 0.0)) body_n_est_ = config_.typical_body_n;
    else if (total > 0.5 * body_n_est_) body_n_est_ += (total - body_n_est_) * std::min(1.0, frame_dt_ / 3.0);
    // The load prior's inverse variances (tile_log_likelihood): walking, standing.
    const double sd = config_.load_prior_sigma * body_n_est_;
    load_lam_[0] = sd > 0.0 ? 1.0 / (sd * sd) : 0.0;
    load_lam_[1] = sd > 0.0 ? 1.0 / (std::max(sd, 0.3 * body_n_est_) * std::max(sd, 0.3 * body_n_est_)) : 0.0;
    load_ref_n_ = config_.load_cap * std::max(config_.body_weight_n > 0.0 ? config_.body_weight_n : body_seen_n_, config_.typical_body_n);
}

double SirTracker::tile_log_likelihood(int p)
{
    constexpr int kMaxTiles = 32;
    int tiles[kMaxTiles];
    double u[2][kMaxTiles][3];
    double frac[2] = {0.0, 0.0};
    int nt = 0;
    const double pitch = g_.pitch_m, inv = 1.0 / pitch, wx = g_.width_m(), wy = g_.depth_m();
    const int cols = g_.cols, rows = g_.rows;
    const std::uint8_t beta = beta_[static_cast<std::size_t>(p)];
    // Load w at (x, y) on tile (r, c), of foot `foot`: its share and moment arms.
    const auto add = [&](int foot, int r, int c, double w, double x, double y) {
        const int t = r * cols + c;
        int k = 0;
        while (k < nt && tiles[k] != t) ++k;
        if (k == nt) {
            tiles[nt] = t;
            for (int f = 0; f < 2; ++f) u[f][nt][0] = u[f][nt][1] = u[f][nt][2] = 0.0;
            ++nt;
        }
        u[foot][k][0] += w;
        u[foot][k][1] += w * (x - (c + 0.5) * pitch);
        u[foot][k][2] += w * (y - (r + 0.5) * pitch);
        frac[foot] += w;
    };
    const auto point = [&](int foot, double w, double x, double y) {
        // (floor::Geometry::tile_at and tile_centre, inline)
        if (!(x >= 0.0 && y >= 0.0 && x <= wx && y <= wy)) return;
        add(foot, std::min(rows - 1, static_cast<int>(y * inv)), std::min(cols - 1, static_cast<int>(x * inv)), w, x, y);
    };
    double phase[2] = {0.0, 0.0};  // of a foot in contact: its stance phase (2: standing)
    double load_phase[2] = {0.0, 0.0};  // the same for the load prior (no stance drawn: inf)
    bool standing[2] = {false, false};
    for (int foot = 0; foot < 2; ++foot) {
        if (!(beta & (1u << foot))) continue;
        const int o = foot * kFootRows;
        const double cx = x_(o + 0, p), cy = x_(o + 1, p);
        const double tau = aux_(foot * kAuxFoot + kTau, p), stance = aux_(foot * kAuxFoot + kStanceDur, p);
        standing[foot] = stance >= kStanding;
        const double s = phase[foot] = standing[foot] ? 2.0 : tau / (stance > 0.0 ? stance : config_.stance_time_s);
        load_phase[foot] = stance > 0.0 ? s : tau / stance;
        if (!config_.rolling_sole) {
            point(foot, 1.0, cx, cy);
            continue;
        }
        // The rolling sole (sole_points): each region's 2 x 2 points of a quarter of its
        // weight; a region wholly on one tile adds its weight at its centre (the same sums).
        const double c = aux_(foot * kAuxFoot + kCos, p), sn = aux_(foot * kAuxFoot + kSin, p);
        double w[6];
        roll_table().at(s, w, 0, 4);
        for (int r = 0; r < 4; ++r) {
            if (!(w[r] > 1e-4)) continue;
            const double qa = sole_centre_along_[foot][r], ql = sole_centre_left_[foot][r];
            const double qx = cx + qa * c - ql * sn, qy = cy + qa * sn + ql * c;
            // The region's points are within (ea, el) of its centre along and across the foot.
            const double ea = sole_half_along_[r], el = sole_half_across_[r];
            const double ex = std::abs(ea * c) + std::abs(el * sn), ey = std::abs(ea * sn) + std::abs(el * c);
            if (qx - ex >= 0.0 && qy - ey >= 0.0 && qx + ex <= wx && qy + ey <= wy) {
                const int c0 = std::min(cols - 1, static_cast<int>((qx - ex) * inv)), c1 = std::min(cols - 1, static_cast<int>((qx + ex) * inv));
                const int r0 = std::min(rows - 1, static_cast<int>((qy - ey) * inv)), r1 = std::min(rows - 1, static_cast<int>((qy + ey) * inv));
                if (c0 == c1 && r0 == r1) {
                    add(foot, r0, c0, w[r], qx, qy);
                    continue;
                }
            }
            const double pw = 0.25 * w[r];
            for (int k = 0; k < 4; ++k) {
                const double a = sole_along_[foot][4 * r + k], l = sole_left_[foot][4 * r + k];
                point(foot, pw, cx + a * c - l * sn, cy + a * sn + l * c);
            }
        }
    }
    // Q(a) = a' H a - 2 g' a: the change of the squared residuals of the touched tiles from
    // predicting nothing there.
    double H00 = 0.0, H01 = 0.0, H11 = 0.0, g0 = 0.0, g1 = 0.0;
    for (int k = 0; k < nt; ++k) {
        const int t = tiles[k];
        const double iF = tile_obs_(3, t), iM = tile_obs_(4, t);
        const double* a = u[0][k];
        const double* b = u[1][k];
        H00 += a[0] * a[0] * iF + (a[1] * a[1] + a[2] * a[2]) * iM;
        H11 += b[0] * b[0] * iF + (b[1] * b[1] + b[2] * b[2]) * iM;
        H01 += a[0] * b[0] * iF + (a[1] * b[1] + a[2] * b[2]) * iM;
        g0 += a[0] * tile_obs_(0, t) * iF + (a[1] * tile_obs_(1, t) + a[2] * tile_obs_(2, t)) * iM;
        g1 += b[0] * tile_obs_(0, t) * iF + (b[1] * tile_obs_(1, t) + b[2] * tile_obs_(2, t)) * iM;
    }
    // The box: a foot in stance on the floor carries at least min_load_n, and no foot more
    // than load_cap body weights (the largest load seen, at least typical_body_n).
    const double lo0 = frac[0] > 1e-6 ? config_.min_load_n : 0.0, lo1 = frac[1] > 1e-6 ? config_.min_load_n : 0.0;
    const double hi = std::max(load_ref_n_, std::max(lo0, lo1));
    // With load_prior_sigma: a stance foot's load (whole foot, on the floor or not) is
    // expected to follow the vertical force of gait over its stance, mu = BW f(s), +-
    // load_prior_sigma BW (standing: half the body weight, +- 0.3 BW): a prior added to Q.
    double mu[2] = {0.0, 0.0}, lam[2] = {0.0, 0.0};
    if (config_.load_prior_sigma > 0.0) {
        const double bw = body_n_est_;
        for (int foot = 0; foot < 2; ++foot) {
            if (!(beta & (1u << foot))) continue;
            // (the inverse variances from prepare_tiles; the stance phase as for the sole)
            if (standing[foot]) {
                mu[foot] = 0.5 * bw;
                lam[foot] = load_lam_[1];
            } else {
                mu[foot] = bw * gait_force_table().at(std::max(0.0, std::min(1.0, load_phase[foot])));  // (NaN: 1)
                lam[foot] = load_lam_[0];
            }
        }
        H00 += lam[0], H11 += lam[1];
        g0 += lam[0] * mu[0], g1 += lam[1] * mu[1];
        // (a foot off the floor still carries its load: the prior alone decides it)
        if (frac[0] == 0.0 && lam[0] > 0.0) frac[0] = 1e-9;
        if (frac[1] == 0.0 && lam[1] > 0.0) frac[1] = 1e-9;
    }
    const auto Q = [&](double a0, double a1) { return a0 * a0 * H00 + 2.0 * a0 * a1 * H01 + a1 * a1 * H11 - 2.0 * (g0 * a0 + g1 * a1); };
    double a0 = 0.0, a1 = 0.0;
    if (frac[0] > 0.0 && frac[1] > 0.0) {
        const double det = H00 * H11 - H01 * H01;
        bool inside = false;
        if (det > 1e-12 * H00 * H11) {
            const double inv_det = 1.0 / det;
            a0 = (H11 * g0 - H01 * g1) * inv_det;
            a1 = (H00 * g1 - H01 * g0) * inv_det;
            inside = a0 >= lo0 && a1 >= lo1 && a0 <= hi && a1 <= hi;
        }
        if (!inside) {
            // The minimum is on an edge of the box.
            double best = std::numeric_limits<double>::infinity();
            for (int e = 0; e < 4; ++e) {
                double b0, b1;
                if (e < 2) b0 = e == 0 ? lo0 : hi, b1 = std::clamp((g1 - H01 * b0) / H11, lo1, hi);
                else b1 = e == 2 ? lo1 : hi, b0 = std::clamp((g0 - H01 * b1) / H00, lo0, hi);
                const double q = Q(b0, b1);
                if (q < best) best = q, a0 = b0, a1 = b1;
            }
        }
    } else if (frac[0] > 0.0) {
        a0 = std::clamp(g0 / H00, lo0, hi);
    } else if (frac[1] > 0.0) {
        a1 = std::clamp(g1 / H11, lo1, hi);
    }
    return -0.5 * (Q(a0, a1) + lam[0] * mu[0] * mu[0] + lam[1] * mu[1] * mu[1]);
}

// log_prior with the gait model: the same priors, the kinematic limits across the heading
// the walker took at the last step (its cosine and sine kept with it), and the toe-out of the
// foot put down last; divisions by the config's sigmas as products (inv_).
}  // namespace niw::track
