// What the SIR filter's parts share (niw/track/sir_parts.hpp): the cloud's storage, the
// frame as they read it (the readings, S's empty-sensor terms, the tiles' forces and moments,
// the landings' gaining tiles, the body weight) and the fast generator's ziggurat.
#include <algorithm>
#include <cmath>

#include "niw/track/sir.hpp"
#include "niw/track/sir_parts.hpp"
#include "sir_gait_detail.hpp"

namespace niw::track {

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

void FastRng::seed(std::uint64_t v)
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

double FastRng::normal_edge(int i, double x)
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

void SirCloud::allocate(int n, bool with_aux)
{
    x.setZero(18, n);
    x_scratch.setZero(18, n);
    beta.assign(static_cast<std::size_t>(n), 0);
    beta_scratch.assign(static_cast<std::size_t>(n), 0);
    w.setZero(n);
    expw.setZero(n);
    cumulative.setZero(n);
    aux.resize(0, 0);
    aux_scratch.resize(0, 0);
    group.clear();
    group_scratch.clear();
    correction.resize(0);
    if (with_aux) {
        aux.setZero(kAuxRows, n);
        aux_scratch.setZero(kAuxRows, n);
        group.assign(static_cast<std::size_t>(n), 0);
        group_scratch.assign(static_cast<std::size_t>(n), 0);
        correction.setZero(n);
    }
}

void SirFrame::allocate(const floor::Geometry& g, bool with_tiles)
{
    const int m = g.sensors();
    z.setZero(m);
    zero_term.setZero(m);
    sensor_pos.resize(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) sensor_pos[static_cast<std::size_t>(i)] = g.sensor_position(i);
    if (with_tiles) {
        tile_obs.setZero(5, g.tiles());
        tile_prev_f.setZero(g.tiles());
        gain_cumulative.setZero(g.tiles());
        gain_x.setZero(g.tiles());
        gain_y.setZero(g.tiles());
        gain_tiles.assign(static_cast<std::size_t>(g.tiles()), 0);
    }
}

void SirFrame::reset()
{
    have_prev_tiles = false;
    gain_count = 0;
    body_seen_n = 0.0;
    body_n_est = 0.0;
}

bool SirFrame::read(const SirConfig& c, std::span<const float> frame)
{
    double total = 0.0;
    for (std::size_t i = 0; i < frame.size(); ++i) {
        const double v = frame[i];
        if (!std::isfinite(v)) return false;
        total += v;
        z(static_cast<Eigen::Index>(i)) = v > c.reading_floor_n ? v : 0.0;
    }
    total_n = total;
    return true;
}

void SirFrame::prepare_similarity()
{
    // S's term for a sensor where H predicts nothing: 1 if nothing was read there (0/0).
    zero_sum = 0.0;
    for (Eigen::Index i = 0; i < z.size(); ++i) zero_sum += zero_term(i) = z(i) > 0.0 ? 0.0 : 1.0;
}

void SirFrame::prepare_tiles(const floor::Geometry& g, const SirConfig& c, std::span<const float> frame)
{
    const double span = g.pitch_m - 2.0 * g.inset_m;
    const double sf = c.tile_sigma_n, sm = c.tile_sigma_n * span / 2.0;
    double total_gain = 0.0;
    gain_count = 0;
    for (int r = 0; r < g.rows; ++r)
        for (int col = 0; col < g.cols; ++col) {
            const int t = g.tile_index(r, col);
            double f[4];
            for (int k = 0; k < 4; ++k) f[k] = frame[static_cast<std::size_t>(g.sensor_index(r, col, k >> 1, k & 1))];
            const double F = f[0] + f[1] + f[2] + f[3];
            const double mx = 0.5 * span * (f[1] + f[3] - f[0] - f[2]), my = 0.5 * span * (f[2] + f[3] - f[0] - f[1]);
            const double fp = std::max(F, 0.0);
            tile_obs(0, t) = F;
            tile_obs(1, t) = mx;
            tile_obs(2, t) = my;
            tile_obs(3, t) = 1.0 / (sf * sf + c.tile_kappa * c.tile_kappa * fp * fp);
            tile_obs(4, t) = 1.0 / (sm * sm + c.tile_model_m * c.tile_model_m * fp * fp);
            // Load gained since the last frame, where there is load: where a foot lands.
            const double gain = F - (have_prev_tiles ? tile_prev_f(t) : 0.0);
            if (F > c.gain_sigmas * sf && gain > c.gain_sigmas * sf && gain_count < sir_detail::kMaxGains) {
                gain_tiles[static_cast<std::size_t>(gain_count)] = t;
                gain_cumulative(gain_count) = total_gain += gain;
                ++gain_count;
            }
            tile_prev_f(t) = F;
        }
    // Each gaining tile's blob: the centre of pressure of it and its gaining neighbours.
    for (int k = 0; k < gain_count; ++k) {
        const int t = gain_tiles[static_cast<std::size_t>(k)], r = t / g.cols, col = t % g.cols;
        double f = 0.0, fx = 0.0, fy = 0.0;
        for (int j = 0; j < gain_count; ++j) {
            const int u = gain_tiles[static_cast<std::size_t>(j)], ur = u / g.cols, uc = u % g.cols;
            if (std::abs(ur - r) > 1 || std::abs(uc - col) > 1) continue;
            const floor::Point centre = g.tile_centre(ur, uc);
            const double F = tile_obs(0, u);
            f += F;
            fx += F * centre.x_m + tile_obs(1, u);
            fy += F * centre.y_m + tile_obs(2, u);
        }
        gain_x(k) = fx / f;
        gain_y(k) = fy / f;
    }
    have_prev_tiles = true;
    double total = 0.0;
    for (int t = 0; t < g.tiles(); ++t) total += tile_obs(0, t);
    body_seen_n = std::max(body_seen_n, total);
    // The body weight: given, or the mean force on the floor (over a stride of walking, or
    // standing, it is the body weight), followed over body_follow_s while the floor
    // carries half of the current estimate; a typical one until then.
    if (c.body_weight_n > 0.0) body_n_est = c.body_weight_n;
    else if (!(body_n_est > 0.0)) body_n_est = c.typical_body_n;
    else if (total > 0.5 * body_n_est) body_n_est += (total - body_n_est) * std::min(1.0, dt / c.body_follow_s);
    // The load prior's inverse variances (the tile likelihood): walking, standing.
    const double sd = c.load_prior_sigma * body_n_est, sd_stand = std::max(sd, c.standing_load_sigma * body_n_est);
    load_lam[0] = sd > 0.0 ? 1.0 / (sd * sd) : 0.0;
    load_lam[1] = sd > 0.0 ? 1.0 / (sd_stand * sd_stand) : 0.0;
    load_ref_n = c.load_cap * std::max(c.body_weight_n > 0.0 ? c.body_weight_n : body_seen_n, c.typical_body_n);
}

}  // namespace niw::track
