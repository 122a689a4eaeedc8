#include "niw/dtw/normalise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace niw::dtw {

void validate(const StreamSettings& s)
{
    if (s.channels < 1 || s.channels > kMaxChannels)
        throw std::invalid_argument("channels must be 1 to " + std::to_string(kMaxChannels));
    if (s.normalisation == Normalisation::body_weight &&
        (!(s.standing_weight > 0) || !std::isfinite(s.standing_weight)))
        throw std::invalid_argument("body_weight normalisation needs a standing weight > 0");
    if (!(s.flat_std > 0) || !std::isfinite(s.flat_std))
        throw std::invalid_argument("flat_std must be > 0");
    if (s.z_window > kMaxTemplateLength)
        throw std::invalid_argument("z_window is over " + std::to_string(kMaxTemplateLength) + " samples");
}

double estimate_standing_weight(std::span<const float> still, double max_relative_std)
{
    double sum = 0, sumsq = 0;
    std::size_t n = 0;
    for (float v : still)
        if (std::isfinite(v)) {
            sum += v;
            ++n;
        }
    if (n < 2) throw std::invalid_argument("standing weight: fewer than 2 finite samples");
    const double mean = sum / static_cast<double>(n);
    for (float v : still)
        if (std::isfinite(v)) sumsq += (v - mean) * (v - mean);
    const double sd = std::sqrt(sumsq / static_cast<double>(n - 1));
    if (!(mean > 0)) throw std::invalid_argument("standing weight: the mean force is not positive");
    if (sd > max_relative_std * mean)
        throw std::invalid_argument("standing weight: the stretch is not still (standard deviation " +
                                    std::to_string(sd / mean * 100) + "% of the mean)");
    return mean;
}

StandingWeightEstimator::StandingWeightEstimator(std::size_t window, double max_relative_std)
    : ring_(std::max<std::size_t>(window, 2)), tol_(max_relative_std)
{
}

void StandingWeightEstimator::reset()
{
    pos_ = count_ = since_exact_ = 0;
    sum_ = sumsq_ = 0;
    have_ = false;
    weight_ = 0;
}

void StandingWeightEstimator::push(float x)
{
    if (!std::isfinite(x)) return;
    const std::size_t w = ring_.size();
    if (count_ == w) {
        const double old = ring_[pos_];
        sum_ -= old;
        sumsq_ -= old * old;
    } else {
        ++count_;
    }
    ring_[pos_] = x;
    sum_ += x;
    sumsq_ += static_cast<double>(x) * x;
    pos_ = (pos_ + 1) % w;
    if (++since_exact_ >= w) {
        since_exact_ = 0;
        sum_ = sumsq_ = 0;
        for (std::size_t i = 0; i < count_; ++i) {
            sum_ += ring_[i];
            sumsq_ += static_cast<double>(ring_[i]) * ring_[i];
        }
    }
    if (count_ < w) return;
    const double n = static_cast<double>(w);
    const double mean = sum_ / n;
    const double var = std::max(0.0, sumsq_ / n - mean * mean);
    if (mean > 0 && std::sqrt(var) <= tol_ * mean) {
        weight_ = mean;
        have_ = true;
    }
}

ZNormaliser::ZNormaliser(std::size_t channels, std::size_t window, double flat_std)
    : k_(channels), window_(std::max<std::size_t>(window, 1)), flat_(flat_std),
      ring_(window_ * channels), sum_(channels), sumsq_(channels)
{
}

void ZNormaliser::reset()
{
    std::fill(sum_.begin(), sum_.end(), 0.0);
    std::fill(sumsq_.begin(), sumsq_.end(), 0.0);
    pos_ = count_ = since_exact_ = 0;
}

void ZNormaliser::push(const float* x, float* out)
{
    float* slot = ring_.data() + pos_ * k_;
    for (std::size_t c = 0; c < k_; ++c) {
        if (count_ == window_) {
            sum_[c] -= slot[c];
            sumsq_[c] -= static_cast<double>(slot[c]) * slot[c];
        }
        slot[c] = x[c];
        sum_[c] += x[c];
        sumsq_[c] += static_cast<double>(x[c]) * x[c];
    }
    if (count_ < window_) ++count_;
    pos_ = (pos_ + 1) % window_;
    if (++since_exact_ >= window_) {
        since_exact_ = 0;
        for (std::size_t c = 0; c < k_; ++c) {
            double s = 0, q = 0;
            for (std::size_t i = 0; i < count_; ++i) {
                const double v = ring_[i * k_ + c];
                s += v;
                q += v * v;
            }
            sum_[c] = s;
            sumsq_[c] = q;
        }
    }
    const double n = static_cast<double>(count_);
    for (std::size_t c = 0; c < k_; ++c) {
        const double mean = sum_[c] / n;
        const double sd = std::sqrt(std::max(0.0, sumsq_[c] / n - mean * mean));
        out[c] = static_cast<float>((x[c] - mean) / std::max(sd, flat_));
    }
}

void z_normalise(std::span<float> values, std::size_t channels, double flat_std)
{
    const std::size_t n = channels ? values.size() / channels : 0;
    if (n == 0) return;
    for (std::size_t c = 0; c < channels; ++c) {
        double s = 0, q = 0;
        for (std::size_t i = 0; i < n; ++i) s += values[i * channels + c];
        const double mean = s / static_cast<double>(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double d = values[i * channels + c] - mean;
            q += d * d;
        }
        const double sd = std::max(std::sqrt(q / static_cast<double>(n)), flat_std);
        for (std::size_t i = 0; i < n; ++i)
            values[i * channels + c] = static_cast<float>((values[i * channels + c] - mean) / sd);
    }
}

}  // namespace niw::dtw
