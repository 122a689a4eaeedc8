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
#include "../sim/gait_curves.hpp"

namespace niw::track {

namespace {

constexpr int kFootRows = 9;  // as in sir.cpp
// (kCos and kSin: of the heading of a foot in contact, kept by set_heading; a foot in the
// air has its heading only, the swing's path sets it every step)
enum AuxRow { kTau = 0, kStartX, kStartY, kStartTh, kLandX, kLandY, kLandTh, kSwingDur, kStanceDur, kSeen, kCos, kSin };
constexpr double kStanding = 1e9;
constexpr int kMaxGains = 64;  // gaining tiles considered by the landing proposal  // the stance duration of a standing foot
constexpr double kPi = std::numbers::pi;

// An angle in [-pi, pi] (quicker than std::remainder; the angles here are near that range).
double wrap(double a)
{
    if (a >= -kPi && a <= kPi) return a;
    return a - 2.0 * kPi * std::nearbyint(a * (0.5 / kPi));
}

// sin and cos of a heading a (a few pi at most; the reduction holds to |a| ~1e6): a reduced
// by the nearest multiple k of pi/2 (pi/2 in two parts, the first with 33 bits: k pi/2
// exact), then their Taylor series to the 15th and 16th power on [-pi/4, pi/4] (truncation
// below 1e-16), swapped by the quadrant: within 2.3e-16 of std::sin and std::cos (measured
// on 2e7 angles in [-25, 25] and at the quadrants' edges), with no call into libm.
void sin_cos(double a, double& s, double& c)
{
    constexpr double kPio2Hi = 1.57079632673412561417, kPio2Lo = 6.07710050650619224932e-11;
    const long k = static_cast<long>(a * (2.0 / kPi) + (a >= 0.0 ? 0.5 : -0.5));
    const double r = (a - static_cast<double>(k) * kPio2Hi) - static_cast<double>(k) * kPio2Lo;
    const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    // (the polynomials in r2 by Estrin's scheme: pairs, then pairs of pairs)
    const double ps = (-1.0 / 6 + r2 * (1.0 / 120)) + r4 * (-1.0 / 5040 + r2 * (1.0 / 362880)) +
                      r8 * ((-1.0 / 39916800 + r2 * (1.0 / 6227020800.0)) + r4 * (-1.0 / 1307674368000.0));
    const double pc = (-0.5 + r2 * (1.0 / 24)) + r4 * (-1.0 / 720 + r2 * (1.0 / 40320)) +
                      r8 * ((-1.0 / 3628800 + r2 * (1.0 / 479001600.0)) + r4 * (-1.0 / 87178291200.0 + r2 * (1.0 / 20922789888000.0)));
    const double sr = r + r * r2 * ps, cr = 1.0 + r2 * pc;
    const bool odd = k & 1;
    const double a0 = odd ? cr : sr, b0 = odd ? sr : cr;
    s = k & 2 ? -a0 : a0;
    c = (k + 1) & 2 ? -b0 : b0;
}

using gait_curves::min_jerk;
using gait_curves::smoothstep;

// The sole's pressure regions (heel, lateral midfoot, metatarsal heads, toes): centre along
// the foot (fraction of its length, heel -) and towards its lateral edge (fraction of its
// width), and spread along and across; after plantar pressure maps of walking (the
// centroids and spreads of the regions the floor simulator uses, clipped to the sole).
struct Region {
    double along, lateral, sd_along, sd_across;
};
constexpr Region kRegions[4] = {
    {-0.368, 0.007, 0.065, 0.153},
    {-0.079, 0.169, 0.090, 0.096},
    {0.211, -0.019, 0.059, 0.214},
    {0.407, -0.135, 0.038, 0.139},
};

// Weights of the regions at stance phase s (0 heel strike, 1 toe off): heel, foot flat,
// forefoot, push-off over the toes. Past the stance the foot stands (41% of its length).
void roll_weights(double s, double* w)
{
    const double a[4] = {1.0 - smoothstep(0.15, 0.55, s), 0.3 * smoothstep(0.05, 0.30, s) * (1.0 - smoothstep(0.45, 0.75, s)),
                         smoothstep(0.20, 0.55, s) * (1.0 - 0.55 * smoothstep(0.80, 1.0, s)), 0.9 * smoothstep(0.60, 0.98, s)};
    constexpr double stand[4] = {0.55, 0.10, 0.40, 0.08};
    const double b = smoothstep(1.0, 1.3, s);
    double sum = 0.0;
    for (int r = 0; r < 4; ++r) sum += w[r] = (1.0 - b) * a[r] + b * stand[r];
    for (int r = 0; r < 4; ++r) w[r] /= sum;
}

// roll_weights and the centre of pressure they give (fractions of the foot's length and
// width), tabulated over s in [0, 1.3] (past it the foot stands) and interpolated.
struct RollTable {
    static constexpr int kSteps = 1300;
    std::array<std::array<double, 6>, kSteps + 1> v{};
    RollTable()
    {
        for (int i = 0; i <= kSteps; ++i) {
            double w[4];
            roll_weights(1.3 * i / kSteps, w);
            auto& e = v[static_cast<std::size_t>(i)];
            for (int r = 0; r < 4; ++r) e[static_cast<std::size_t>(r)] = w[r], e[4] += w[r] * kRegions[r].along, e[5] += w[r] * kRegions[r].lateral;
        }
    }
    // out[k] for k in [k0, k1): the regions' weights 0-3, the centre of pressure 4-5
    void at(double s, double* out, int k0 = 0, int k1 = 6) const
    {
        const double x = std::clamp(s, 0.0, 1.3) * (kSteps / 1.3);
        const int i = std::min(kSteps - 1, static_cast<int>(x));
        const double f = x - i;
        const auto& a = v[static_cast<std::size_t>(i)];
        const auto& b = v[static_cast<std::size_t>(i) + 1];
        for (int k = k0; k < k1; ++k) out[k] = a[static_cast<std::size_t>(k)] + f * (b[static_cast<std::size_t>(k)] - a[static_cast<std::size_t>(k)]);
    }
};
const RollTable& roll_table()
{
    static const RollTable t;
    return t;
}

// The centre of pressure of a foot at stance phase s, from its midpoint: along the foot
// and towards its lateral edge (metres).
void cop_offset(double s, double length, double width, double& along, double& lateral)
{
    double e[6];
    roll_table().at(s, e, 4, 6);
    along = e[4] * length;
    lateral = e[5] * width;
}

// The vertical force of one foot over its stance (s 0 to 1), in body weights: the double
// hump of gait analysis (peaks ~1.1 at 22% and 78%, valley ~0.74), stance 62% of a stride.
double gait_force(double s)
{
    if (!(s >= 0.0 && s <= 1.0)) return 0.0;
    constexpr double a3 = 0.35, a = 1.0 / (2.0 * 0.62 * (2.0 / kPi) * (1.0 + a3 / 3.0));
    return a * (std::sin(kPi * s) + a3 * std::sin(3.0 * kPi * s));
}

// gait_force tabulated over [0, 1] (linear interpolation: within 1e-5 body weights).
struct GaitForceTable {
    static constexpr int kSteps = 1024;
    std::array<double, kSteps + 2> v{};
    GaitForceTable()
    {
        for (int i = 0; i <= kSteps; ++i) v[static_cast<std::size_t>(i)] = gait_force(static_cast<double>(i) / kSteps);
        v[kSteps + 1] = v[kSteps];
    }
    double at(double s) const  // s in [0, 1]
    {
        const double x = s * kSteps;
        const int i = static_cast<int>(x);
        const double f = x - i;
        return v[static_cast<std::size_t>(i)] + f * (v[static_cast<std::size_t>(i) + 1] - v[static_cast<std::size_t>(i)]);
    }
};
const GaitForceTable& gait_force_table()
{
    static const GaitForceTable t;
    return t;
}

double gauss2(double dx, double dy, double sx, double sy)
{
    const double a = dx / sx, b = dy / sy;
    return std::exp(-0.5 * (a * a + b * b)) / (2.0 * kPi * sx * sy);
}

}  // namespace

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
