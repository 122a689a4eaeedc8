#include "niw/dtw/spring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace niw::dtw {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
}

std::size_t report_delay(std::size_t m) { return std::max<std::size_t>(4 * m, 64); }

bool constrained(const MatchOptions& o) { return o.max_stretch > 0 || o.max_length > 0; }

void age_bounds(const MatchOptions& o, std::size_t m, std::vector<int64_t>& lo, std::vector<int64_t>& hi)
{
    constexpr int64_t big = int64_t{1} << 30;
    lo.assign(m, 0);
    hi.assign(m, big);
    for (std::size_t i = 0; i < m; ++i) {
        const double p = static_cast<double>(i + 1);
        if (o.max_stretch > 0) {
            // n = age + 1 input samples for p template samples: p / R <= n <= R p
            lo[i] = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(p / o.max_stretch - 1e-9)) - 1);
            hi[i] = std::min<int64_t>(big, static_cast<int64_t>(std::floor(p * o.max_stretch + 1e-9)) - 1);
        }
        if (o.max_length > 0) hi[i] = std::min<int64_t>(hi[i], static_cast<int64_t>(o.max_length) - 1);
    }
}

SpringMatcher::SpringMatcher(const Template& t, const StreamSettings& settings)
    : tmpl_(t), settings_(settings), m_(t.length()), k_(t.channels)
{
    validate(t);
    validate(settings);
    if (t.channels != settings.channels)
        throw std::invalid_argument("template has " + std::to_string(t.channels) + " channels, the stream " +
                                    std::to_string(settings.channels));
    if (settings.normalisation == Normalisation::z_score) {
        z_normalise(tmpl_.values, k_, settings.flat_std);
        z_ = std::make_unique<ZNormaliser>(k_, settings.z_window ? settings.z_window : m_, settings.flat_std);
    }
    d_.assign(m_, kInf);
    s_.assign(m_, 0);
    x_.assign(k_, 0.0f);
    ring_.assign(report_delay(m_) * k_, 0.0f);
    ring_t_.assign(report_delay(m_), 0);
    age_bounds(t.options, m_, lo_, hi_);
}

void SpringMatcher::reset()
{
    std::fill(d_.begin(), d_.end(), kInf);
    if (z_) z_->reset();
    t_ = 0;
    skipped_ = 0;
    pending_ = false;
    slot_ = stored_ = 0;
}

void SpringMatcher::restart_after_match()
{
    // SPRING restarted at te + 1 over the buffered frames: exactly the paths that start
    // after the match, none lost.
    std::fill(d_.begin(), d_.end(), kInf);
    const std::size_t C = ring_t_.size();
    for (std::size_t j = stored_; j > 0; --j) {
        const std::size_t at = (slot_ + C - j) % C;
        if (ring_t_[at] > te_) column(ring_.data() + at * k_, ring_t_[at]);
    }
}

Match SpringMatcher::report()
{
    pending_ = false;
    restart_after_match();
    return Match{0, ts_, te_, dmin_};
}

std::optional<Match> SpringMatcher::flush()
{
    if (!pending_) return std::nullopt;
    return report();
}

void SpringMatcher::column(const float* x, int64_t t)
{
    const bool limits = constrained(tmpl_.options);
    // Row 0 of the star-padded matrix: D(t,0) = D(t-1,0) = 0, start t.
    float h = 0, diag = 0;
    int64_t sh = t, sdiag = t;
    for (std::size_t i = 0; i < m_; ++i) {
        const float up = d_[i];        // D(t-1, i)
        const int64_t sup = s_[i];
        float m2 = diag;
        int64_t s2 = sdiag;
        if (up < diag) {
            m2 = up;
            s2 = sup;
        }
        float best = m2;
        int64_t s = s2;
        if (h <= m2) {
            best = h;
            s = sh;
        }
        float cost = std::fabs(x[0] - tmpl_.values[i * k_]);
        for (std::size_t c = 1; c < k_; ++c) cost += std::fabs(x[c] - tmpl_.values[i * k_ + c]);
        float dn = best + cost;
        if (limits && (t - s < lo_[i] || t - s > hi_[i])) dn = kInf;
        d_[i] = dn;
        s_[i] = s;
        diag = up;
        sdiag = sup;
        h = dn;
        sh = s;
    }
}

std::optional<Match> SpringMatcher::push(std::span<const float> frame)
{
    if (frame.size() != k_)
        throw std::invalid_argument("frame has " + std::to_string(frame.size()) + " values, expected " +
                                    std::to_string(k_));
    const int64_t t = t_++;
    for (float v : frame)
        if (!std::isfinite(v)) {
            ++skipped_;
            return std::nullopt;
        }
    for (std::size_t c = 0; c < k_; ++c) {
        float v = frame[c];
        if (settings_.normalisation == Normalisation::body_weight && (settings_.weight_channels >> c & 1u))
            v = static_cast<float>(v / settings_.standing_weight);
        x_[c] = v;
    }
    if (z_) z_->push(x_.data(), x_.data());
    const std::size_t C = ring_t_.size();
    std::copy(x_.begin(), x_.end(), ring_.begin() + static_cast<std::ptrdiff_t>(slot_ * k_));
    ring_t_[slot_] = t;
    slot_ = (slot_ + 1) % C;
    stored_ = std::min(stored_ + 1, C);
    column(x_.data(), t);

    std::optional<Match> out;
    if (pending_) {
        bool beaten_possible = false;
        for (std::size_t i = 0; i < m_ && !beaten_possible; ++i)
            beaten_possible = d_[i] < dmin_ && s_[i] <= te_;
        if (!beaten_possible || t - te_ + 1 >= static_cast<int64_t>(C)) out = report();
    }
    const float dm = d_[m_ - 1];
    const int64_t n = t - s_[m_ - 1] + 1;
    if (dm <= tmpl_.options.threshold && n >= static_cast<int64_t>(tmpl_.options.min_length) &&
        (!pending_ || dm < dmin_)) {
        pending_ = true;
        dmin_ = dm;
        ts_ = s_[m_ - 1];
        te_ = t;
    }
    return out;
}

}  // namespace niw::dtw
