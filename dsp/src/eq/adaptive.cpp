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

}  // namespace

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
    for (std::size_t b = 0; b < bands_; ++b) out[b] = std::pow(10.0, ((1.0 - t) * db_[lo][b] + t * db_[hi][b]) / 20.0);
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
