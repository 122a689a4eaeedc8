// The SIR filter's observation models (niw/track/sir_parts.hpp): the seed's similarity S
// (3.1.2) of the frame to H's prediction (3.1.1: one centroid per touched tile, or the
// extended footprint, or the rolling sole), and the tile likelihood (improvement 11): each
// tile's force and moments, the two feet's loads solved per particle; the rolling sole's
// geometry (improvement 10) they share with the gait motion.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sir_parts_impl.hpp"

namespace niw::track::sir_detail {

void Sole::prepare(const SirConfig& cfg)
{
    const double L = cfg.sole_length_m, W = cfg.sole_width_m;
    for (int foot = 0; foot < 2; ++foot) {
        const double side = foot == 0 ? 1.0 : -1.0;  // the lateral edge: left of a left foot
        for (int r = 0; r < 4; ++r) {
            centre_along[foot][r] = kRegions[r].along * L;
            centre_left[foot][r] = side * kRegions[r].lateral * W;
            half_along[r] = kRegions[r].sd_along * L;
            half_across[r] = kRegions[r].sd_across * W;
            for (int k = 0; k < 4; ++k) {
                along[foot][4 * r + k] = (kRegions[r].along + (k & 1 ? 1.0 : -1.0) * kRegions[r].sd_along) * L;
                left[foot][4 * r + k] = side * (kRegions[r].lateral + (k & 2 ? 1.0 : -1.0) * kRegions[r].sd_across) * W;
            }
        }
    }
}

int Sole::points(const SirConfig& cfg, const SirCloud& cl, int p, int foot, double* px, double* py, double* pw) const
{
    if (!(cl.beta[static_cast<std::size_t>(p)] & (1u << foot))) return 0;
    const int o = foot * kFootRows;
    const double cx = cl.x(o + 0, p), cy = cl.x(o + 1, p);
    if (!cfg.rolling_sole) {
        px[0] = cx, py[0] = cy, pw[0] = 1.0;
        return 1;
    }
    const double c = cl.aux(foot * SirCloud::kAuxFoot + kCos, p), sn = cl.aux(foot * SirCloud::kAuxFoot + kSin, p);
    const double tau = cl.aux(foot * SirCloud::kAuxFoot + kTau, p), stance = cl.aux(foot * SirCloud::kAuxFoot + kStanceDur, p);
    // (without the gait model the stance's duration is not drawn: the typical one)
    const double s = stance >= kStanding ? 2.0 : tau / (stance > 0.0 ? stance : cfg.stance_time_s);
    double w[6];
    roll_table().at(s, w);
    int n = 0;
    for (int r = 0; r < 4; ++r) {
        if (!(w[r] > 1e-4)) continue;
        for (int k = 0; k < 4; ++k) {
            const double a = along[foot][4 * r + k], l = left[foot][4 * r + k];
            px[n] = cx + a * c - l * sn;
            py[n] = cy + a * sn + l * c;
            pw[n] = 0.25 * w[r];
            ++n;
        }
    }
    return n;
}


bool Sole::on_floor(const floor::Geometry& g, const SirConfig& cfg, const SirCloud& cl, int p, int foot)
{
    const int o = foot * kFootRows;
    const double cx = cl.x(o + 0, p), cy = cl.x(o + 1, p), h = 0.5 * cfg.sole_length_m;
    const double c = cl.aux(foot * SirCloud::kAuxFoot + kCos, p) * h, s = cl.aux(foot * SirCloud::kAuxFoot + kSin, p) * h;
    // (floor::Geometry::tile_at(q) >= 0, inline)
    const double wx = g.width_m(), wy = g.depth_m();
    const auto in = [&](double x, double y) { return x >= 0.0 && y >= 0.0 && x <= wx && y <= wy; };
    return in(cx, cy) || in(cx + c, cy + s) || in(cx - c, cy - s);
}


double SimilarityObservation::score(const SirCloud& cl, const SirFrame& fr, int p) const
{
    const double body_n = fr.body_n;
    constexpr int kMaxTiles = 4 * SirConfig::kMaxSoleSamples;
    int tiles[kMaxTiles];
    floor::Point at[kMaxTiles];
    double load[kMaxTiles];  // the share of body_n on each tile
    int count = 0;
    const std::uint8_t beta = cl.beta[static_cast<std::size_t>(p)];
    if (c_.footprint) {
        // The sole of each foot in contact, sampled; per touched tile its load and centroid.
        const int ns = c_.sole_samples;
        double sx[kMaxTiles], sy[kMaxTiles];  // per tile: load-weighted coordinates
        int on_floor = 0;
        for (int foot = 0; foot < 2; ++foot) {
            if (!(beta & (1u << foot))) continue;
            const int o = foot * kFootRows;
            const double cx = cl.x(o + 0, p), cy = cl.x(o + 1, p), c = std::cos(cl.x(o + 2, p)), sn = std::sin(cl.x(o + 2, p));
            for (int i = 0; i < ns; ++i) {
                const double along = ((i + 0.5) / ns - 0.5) * c_.sole_length_m;
                for (int j = 0; j < 2; ++j) {
                    const double across = (j ? 0.25 : -0.25) * c_.sole_width_m;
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
    } else if (c_.rolling_sole) {
        // The rolling sole of each foot in contact: per touched tile its load and centroid,
        // body_n shared among the feet's weight on the floor.
        double sx[kMaxTiles], sy[kMaxTiles], on = 0.0;
        double px[16], py[16], pw[16];
        for (int foot = 0; foot < 2; ++foot) {
            const int n = sole_.points(c_, cl, p, foot, px, py, pw);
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
        const floor::Point u{cl.x(foot * kFootRows + 0, p), cl.x(foot * kFootRows + 1, p)};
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
    double sum = fr.zero_sum;
    if (count > 0) {
        for (int k = 0; k < count; ++k) {
            const double share = load[k];
            const int r = tiles[k] / g_.cols, c = tiles[k] % g_.cols;
            std::array<double, 4> f{};
            if (c_.corners == CornerModel::equilibrium) {
                f = floor::corner_forces(g_, r, c, share, at[k]);
            } else {
                double inv[4], total = 0.0;
                int exact = -1;
                for (int q = 0; q < 4; ++q) {
                    const floor::Point s = fr.sensor_pos[static_cast<std::size_t>(g_.sensor_index(r, c, q >> 1, q & 1))];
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
                const double pred = std::max(0.0, f[static_cast<std::size_t>(q)]), z = fr.z(i);
                const double hi = std::max(pred, z);
                sum += (hi > 0.0 ? std::min(pred, z) / hi : 1.0) - fr.zero_term(i);
            }
        }
    }
    return sum / static_cast<double>(fr.z.size());
}


double TileObservation::score(const SirCloud& cl, const SirFrame& fr, int p) const
{
    constexpr int kMaxTiles = 32;
    int tiles[kMaxTiles];
    double u[2][kMaxTiles][3];
    double frac[2] = {0.0, 0.0};
    int nt = 0;
    const double pitch = g_.pitch_m, inv = 1.0 / pitch, wx = g_.width_m(), wy = g_.depth_m();
    const int cols = g_.cols, rows = g_.rows;
    const std::uint8_t beta = cl.beta[static_cast<std::size_t>(p)];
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
        const double cx = cl.x(o + 0, p), cy = cl.x(o + 1, p);
        const double tau = cl.aux(foot * SirCloud::kAuxFoot + kTau, p), stance = cl.aux(foot * SirCloud::kAuxFoot + kStanceDur, p);
        standing[foot] = stance >= kStanding;
        const double s = phase[foot] = standing[foot] ? 2.0 : tau / (stance > 0.0 ? stance : c_.stance_time_s);
        load_phase[foot] = stance > 0.0 ? s : tau / stance;
        if (!c_.rolling_sole) {
            point(foot, 1.0, cx, cy);
            continue;
        }
        // The rolling sole (sole_points): each region's 2 x 2 points of a quarter of its
        // weight; a region wholly on one tile adds its weight at its centre (the same sums).
        const double c = cl.aux(foot * SirCloud::kAuxFoot + kCos, p), sn = cl.aux(foot * SirCloud::kAuxFoot + kSin, p);
        double w[6];
        roll_table().at(s, w, 0, 4);
        for (int r = 0; r < 4; ++r) {
            if (!(w[r] > 1e-4)) continue;
            const double qa = sole_.centre_along[foot][r], ql = sole_.centre_left[foot][r];
            const double qx = cx + qa * c - ql * sn, qy = cy + qa * sn + ql * c;
            // The region's points are within (ea, el) of its centre along and across the foot.
            const double ea = sole_.half_along[r], el = sole_.half_across[r];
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
                const double a = sole_.along[foot][4 * r + k], l = sole_.left[foot][4 * r + k];
                point(foot, pw, cx + a * c - l * sn, cy + a * sn + l * c);
            }
        }
    }
    // Q(a) = a' H a - 2 g' a: the change of the squared residuals of the touched tiles from
    // predicting nothing there.
    double H00 = 0.0, H01 = 0.0, H11 = 0.0, g0 = 0.0, g1 = 0.0;
    for (int k = 0; k < nt; ++k) {
        const int t = tiles[k];
        const double iF = fr.tile_obs(3, t), iM = fr.tile_obs(4, t);
        const double* a = u[0][k];
        const double* b = u[1][k];
        H00 += a[0] * a[0] * iF + (a[1] * a[1] + a[2] * a[2]) * iM;
        H11 += b[0] * b[0] * iF + (b[1] * b[1] + b[2] * b[2]) * iM;
        H01 += a[0] * b[0] * iF + (a[1] * b[1] + a[2] * b[2]) * iM;
        g0 += a[0] * fr.tile_obs(0, t) * iF + (a[1] * fr.tile_obs(1, t) + a[2] * fr.tile_obs(2, t)) * iM;
        g1 += b[0] * fr.tile_obs(0, t) * iF + (b[1] * fr.tile_obs(1, t) + b[2] * fr.tile_obs(2, t)) * iM;
    }
    // The box: a foot in stance on the floor carries at least min_load_n, and no foot more
    // than load_cap body weights (the largest load seen, at least typical_body_n).
    const double lo0 = frac[0] > 1e-6 ? c_.min_load_n : 0.0, lo1 = frac[1] > 1e-6 ? c_.min_load_n : 0.0;
    const double hi = std::max(fr.load_ref_n, std::max(lo0, lo1));
    // With load_prior_sigma: a stance foot's load (whole foot, on the floor or not) is
    // expected to follow the vertical force of gait over its stance, mu = BW f(s), +-
    // load_prior_sigma BW (standing: half the body weight, +- 0.3 BW): a prior added to Q.
    double mu[2] = {0.0, 0.0}, lam[2] = {0.0, 0.0};
    if (c_.load_prior_sigma > 0.0) {
        const double bw = fr.body_n_est;
        for (int foot = 0; foot < 2; ++foot) {
            if (!(beta & (1u << foot))) continue;
            // (the inverse variances from prepare_tiles; the stance phase as for the sole)
            if (standing[foot]) {
                mu[foot] = 0.5 * bw;
                lam[foot] = fr.load_lam[1];
            } else {
                mu[foot] = bw * gait_force_table().at(std::max(0.0, std::min(1.0, load_phase[foot])));  // (NaN: 1)
                lam[foot] = fr.load_lam[0];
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


}  // namespace niw::track::sir_detail
