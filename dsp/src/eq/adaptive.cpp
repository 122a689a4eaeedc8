// Load-adaptive gains and user presets (niw/eq/adaptive.hpp).
#include "niw/eq/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace niw::eq {

namespace {

std::vector<double> to_db(std::span<const double> gains)
{
    std::vector<double> db;
    for (double g : gains) {
        if (!std::isfinite(g) || !(g > 0)) throw std::invalid_argument("gains must be finite and > 0");
        db.push_back(20.0 * std::log10(g));
    }
    return db;
}

// The alignment's fine grid: this many points per band.
constexpr int kUp = 4;
// How far (in bands) a feature may move between two rows, as a share of the bands.
constexpr double kReach = 0.25;
// The cost of a step off the diagonal (dB), so flat stretches stay aligned one to one.
constexpr double kBendCost = 0.02;

// The row in dB at a fine position (linear between bands).
double fine(const std::vector<double>& db, double x)
{
    const double p = x / kUp;
    const std::size_t i = std::min(static_cast<std::size_t>(p), db.size() - 2);
    const double f = p - static_cast<double>(i);
    return (1.0 - f) * db[i] + f * db[i + 1];
}

}  // namespace

void LoadGainTable::align(std::size_t i)
{
    const std::vector<double>&A = db_[i], &B = db_[i + 1];
    Path& path = paths_[i];
    path.a.clear();
    path.b.clear();
    path.reach = 0.0;
    if (bands_ < 2) return;
    const int U = static_cast<int>(bands_ - 1) * kUp + 1;
    const int R = std::max(kUp, static_cast<int>(kReach * U));
    std::vector<double> a(static_cast<std::size_t>(U)), b(static_cast<std::size_t>(U));
    for (int u = 0; u < U; ++u) {
        a[static_cast<std::size_t>(u)] = fine(A, u);
        b[static_cast<std::size_t>(u)] = fine(B, u);
    }
    // Local cost: the levels' and the slopes' differences (the slope pairs a notch's
    // flanks even when the mode's depth changed with the load).
    auto slope = [&](const std::vector<double>& v, int u) {
        const int l = std::max(u - 1, 0), h = std::min(u + 1, U - 1);
        return (v[static_cast<std::size_t>(h)] - v[static_cast<std::size_t>(l)]) / (h - l) * kUp;
    };
    auto cost = [&](int u, int w) {
        return std::fabs(a[static_cast<std::size_t>(u)] - b[static_cast<std::size_t>(w)]) +
               std::fabs(slope(a, u) - slope(b, w));
    };
    const double inf = 1e300;
    const std::size_t W = static_cast<std::size_t>(U);
    std::vector<double> D(W * W, inf);
    std::vector<unsigned char> from(W * W, 0);  // 0 diagonal, 1 from (u-1, w), 2 from (u, w-1)
    for (int u = 0; u < U; ++u)
        for (int w = std::max(0, u - R); w <= std::min(U - 1, u + R); ++w) {
            const double c = cost(u, w);
            const std::size_t at = static_cast<std::size_t>(u) * W + static_cast<std::size_t>(w);
            if (u == 0 && w == 0) {
                D[at] = c;
                continue;
            }
            double best = inf;
            unsigned char how = 0;
            if (u > 0 && w > 0 && D[at - W - 1] < best) best = D[at - W - 1];
            if (u > 0 && D[at - W] + kBendCost < best) {
                best = D[at - W] + kBendCost;
                how = 1;
            }
            if (w > 0 && D[at - 1] + kBendCost < best) {
                best = D[at - 1] + kBendCost;
                how = 2;
            }
            D[at] = best + c;
            from[at] = how;
        }
    int u = U - 1, w = U - 1;
    while (true) {
        path.a.push_back(u);
        path.b.push_back(w);
        if (u == 0 && w == 0) break;
        const unsigned char how = from[static_cast<std::size_t>(u) * W + static_cast<std::size_t>(w)];
        if (how == 0) {
            --u;
            --w;
        } else if (how == 1) {
            --u;
        } else {
            --w;
        }
    }
    std::reverse(path.a.begin(), path.a.end());
    std::reverse(path.b.begin(), path.b.end());
    path.reach = 0.0;
    for (std::size_t j = 0; j < path.a.size(); ++j) path.reach = std::max(path.reach, std::fabs(path.a[j] - path.b[j]) / kUp);
}

double LoadGainTable::displacement(std::size_t i) const { return i < paths_.size() ? paths_[i].reach : 0.0; }

void LoadGainTable::add(double load_n, std::span<const double> gains)
{
    if (!std::isfinite(load_n) || load_n < 0) throw std::invalid_argument("a load must be a finite number of newtons >= 0");
    if (gains.empty()) throw std::invalid_argument("a table entry needs gains");
    if (!loads_.empty() && gains.size() != bands_)
        throw std::invalid_argument("expected " + std::to_string(bands_) + " gains, as in the table's first entry; got " +
                                    std::to_string(gains.size()));
    if (std::find(loads_.begin(), loads_.end(), load_n) != loads_.end())
        throw std::invalid_argument("that load is in the table already");
    std::vector<double> db = to_db(gains);
    const auto at = std::upper_bound(loads_.begin(), loads_.end(), load_n) - loads_.begin();
    loads_.insert(loads_.begin() + at, load_n);
    db_.insert(db_.begin() + at, std::move(db));
    bands_ = gains.size();
    // The pairs the new row belongs to are aligned afresh (message time: this allocates).
    if (loads_.size() > 1) paths_.insert(paths_.begin() + std::min<long>(at, static_cast<long>(paths_.size())), Path{});
    for (long i = std::max<long>(at - 1, 0); i <= at && i + 1 < static_cast<long>(loads_.size()); ++i)
        align(static_cast<std::size_t>(i));
}

void LoadGainTable::gains_at(double load_n, std::span<double> out) const
{
    if (loads_.empty()) throw std::invalid_argument("the load table is empty");
    if (!std::isfinite(load_n)) throw std::invalid_argument("the load must be a finite number");
    if (out.size() != bands_) throw std::invalid_argument("wrong number of bands");
    const std::size_t n = loads_.size();
    std::size_t hi = static_cast<std::size_t>(std::upper_bound(loads_.begin(), loads_.end(), load_n) - loads_.begin());
    if (hi == 0 || n == 1) {
        for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, db_[0][b] / 20.0);
        return;
    }
    if (hi == n) {
        for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, db_[n - 1][b] / 20.0);
        return;
    }
    const std::size_t lo = hi - 1;
    const double t = (load_n - loads_[lo]) / (loads_[hi] - loads_[lo]);
    const Path& path = paths_[lo];
    const bool per_band =
        blend_ == Blend::per_band || (blend_ == Blend::automatic && displacement(lo) <= kMorphBands);
    if (per_band || path.a.size() < 2) {
        for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, ((1.0 - t) * db_[lo][b] + t * db_[hi][b]) / 20.0);
        return;
    }
    // Walk the path: each pair sits at (1 - t) a + t b with the level mixed the same way;
    // the positions ascend, so one pass reads every band off the polyline.
    const std::vector<double>&A = db_[lo], &B = db_[hi];
    auto x_at = [&](std::size_t j) { return (1.0 - t) * path.a[j] + t * path.b[j]; };
    auto v_at = [&](std::size_t j) { return (1.0 - t) * fine(A, path.a[j]) + t * fine(B, path.b[j]); };
    std::size_t j = 0;
    for (std::size_t band = 0; band < bands_; ++band) {
        const double x = static_cast<double>(band) * kUp;
        while (j + 2 < path.a.size() && x_at(j + 1) <= x) ++j;
        const double x0 = x_at(j), x1 = x_at(j + 1);
        double v;
        if (x1 > x0) {
            const double f = std::clamp((x - x0) / (x1 - x0), 0.0, 1.0);
            v = (1.0 - f) * v_at(j) + f * v_at(j + 1);
        } else {
            v = 0.5 * (v_at(j) + v_at(j + 1));
        }
        out[band] = std::pow(10.0, v / 20.0);
    }
}

void PresetTable::add(std::span<const double> params, std::span<const double> gains)
{
    if (params.empty() || gains.empty()) throw std::invalid_argument("a preset needs parameters and gains");
    if (!keys_.empty() && (params.size() != params_ || gains.size() != bands_))
        throw std::invalid_argument("expected " + std::to_string(params_) + " parameters and " + std::to_string(bands_) +
                                    " gains, as in the table's first preset");
    for (double v : params)
        if (!std::isfinite(v)) throw std::invalid_argument("user parameters must be finite numbers");
    std::vector<double> db = to_db(gains);
    params_ = params.size();
    bands_ = gains.size();
    keys_.emplace_back(params.begin(), params.end());
    db_.push_back(std::move(db));
    lo_.assign(params_, 1e300);
    hi_.assign(params_, -1e300);
    for (const auto& k : keys_)
        for (std::size_t i = 0; i < params_; ++i) {
            lo_[i] = std::min(lo_[i], k[i]);
            hi_[i] = std::max(hi_[i], k[i]);
        }
}

void PresetTable::preset_for(std::span<const double> params, std::span<double> out) const
{
    if (keys_.empty()) throw std::invalid_argument("the preset table is empty");
    if (params.size() != params_) throw std::invalid_argument("expected " + std::to_string(params_) + " user parameters");
    if (out.size() != bands_) throw std::invalid_argument("wrong number of bands");
    for (double v : params)
        if (!std::isfinite(v)) throw std::invalid_argument("user parameters must be finite numbers");
    for (std::size_t b = 0; b < bands_; ++b) out[b] = 0.0;
    double wsum = 0.0;
    for (std::size_t e = 0; e < keys_.size(); ++e) {
        double d2 = 0.0;
        for (std::size_t i = 0; i < params_; ++i) {
            const double range = hi_[i] - lo_[i];
            const double d = range > 0 ? (params[i] - keys_[e][i]) / range : 0.0;
            d2 += d * d;
        }
        if (d2 < 1e-24) {  // an exact match
            for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, db_[e][b] / 20.0);
            return;
        }
        const double w = 1.0 / d2;  // power 2: 1 / d^2
        wsum += w;
        for (std::size_t b = 0; b < bands_; ++b) out[b] += w * db_[e][b];
    }
    for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, out[b] / wsum / 20.0);
}

}  // namespace niw::eq
