#include "niw/floor/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace niw::floor {

namespace {

// Below this a decaying low-pass state is flushed to 0: denormal floats are slow on x86.
constexpr float kFlush = 1e-20f;

}  // namespace

FrameFilter::FrameFilter(int sensors, const FilterConfig& config) : config_(config)
{
    if (sensors <= 0) throw std::invalid_argument("a frame filter needs at least one sensor");
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    const auto n = static_cast<std::size_t>(sensors);
    offsets_.assign(n, 0.0f);
    unloaded_frames_.assign(n, 0);
    history_.assign(n * kMaxMedianWindow, 0.0f);
    lowpass_.assign(n, 0.0f);
    last_out_.assign(n, 0.0f);
    last_in_.assign(n, std::numeric_limits<float>::quiet_NaN());
    tare_pending_.assign(n, 0);
    restart_pending_.assign(n, 0);
    window_ = config.median_window;
    derive();
}

void FrameFilter::derive()
{
    const double dt = 1.0 / config_.rate_hz;
    rezero_after_frames_ = static_cast<uint32_t>(
        std::min(std::ceil(config_.rezero_after_s * config_.rate_hz - 1e-9), 4e9));
    rezero_alpha_ = config_.rezero_tau_s > 0.0 ? static_cast<float>(-std::expm1(-dt / config_.rezero_tau_s)) : 1.0f;
    lowpass_alpha_ = config_.lowpass_hz > 0.0
                         ? static_cast<float>(-std::expm1(-2.0 * std::numbers::pi * config_.lowpass_hz * dt))
                         : 1.0f;
}

void FrameFilter::configure(const FilterConfig& config)
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    config_ = config;
    derive();
    if (config.median_window != window_) {
        // The ring's order depends on the window; restart it from each sensor's latest
        // reading rather than mixing old slots into the new window.
        window_ = config.median_window;
        history_pos_ = 0;
        for (int i = 0; i < sensors(); ++i)
            if (!std::isnan(last_in_[static_cast<std::size_t>(i)])) prime(i, last_in_[static_cast<std::size_t>(i)]);
    }
}

void FrameFilter::rezero() { std::fill(tare_pending_.begin(), tare_pending_.end(), uint8_t{1}); }

void FrameFilter::prime(int sensor, float value)
{
    float* h = history_.data() + static_cast<std::size_t>(sensor) * kMaxMedianWindow;
    std::fill(h, h + window_, value);
}

float FrameFilter::median(int sensor) const
{
    const float* h = history_.data() + static_cast<std::size_t>(sensor) * kMaxMedianWindow;
    if (window_ == 3) return std::max(std::min(h[0], h[1]), std::min(std::max(h[0], h[1]), h[2]));
    float v[kMaxMedianWindow];
    // Insertion sort: the window is short and this needs no allocation.
    for (int k = 0; k < window_; ++k) {
        const float x = h[k];
        int j = k;
        for (; j > 0 && v[j - 1] > x; --j) v[j] = v[j - 1];
        v[j] = x;
    }
    return v[window_ / 2];
}

void FrameFilter::process(std::span<float> frame)
{
    if (frame.size() != offsets_.size())
        throw std::invalid_argument("frame of " + std::to_string(frame.size()) + " values, expected " +
                                    std::to_string(offsets_.size()));
    const bool offsets_on = config_.remove_offsets;
    const float band = static_cast<float>(config_.rezero_below_n);
    const float gate = static_cast<float>(config_.gate_n);
    const float a_lp = lowpass_alpha_;
    const int n = sensors();
    for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        float x = frame[k];
        float* h = history_.data() + k * kMaxMedianWindow;
        if (!std::isfinite(x) || std::fabs(x) > kMaxReadingN) {
            if (std::isfinite(x)) ++out_of_range_;
            else ++nonfinite_;
            // A dropped reading repeats the last one in the median window (so the window
            // stays in step with the other sensors'); nothing else moves.
            if (!std::isnan(last_in_[k])) h[history_pos_] = last_in_[k];
            frame[k] = last_out_[k];
            continue;
        }
        if (std::isnan(last_in_[k])) prime(i, x);
        last_in_[k] = x;
        h[history_pos_] = x;
        float m = window_ == 1 ? x : median(i);

        if (tare_pending_[k]) {
            // A tare means "this reading is zero": the window, offset and low-pass all
            // start from it, so no transient follows.
            tare_pending_[k] = 0;
            prime(i, x);
            m = x;
            offsets_[k] = x;
            unloaded_frames_[k] = 0;
            lowpass_[k] = 0.0f;
        }

        float y = m;
        if (offsets_on) {
            float d = m - offsets_[k];
            if (std::fabs(d) <= band) {
                if (unloaded_frames_[k] < rezero_after_frames_) ++unloaded_frames_[k];
            } else {
                unloaded_frames_[k] = 0;
            }
            if (unloaded_frames_[k] >= rezero_after_frames_ && std::fabs(d) <= band) {
                offsets_[k] += rezero_alpha_ * d;
                d = m - offsets_[k];
            }
            y = d;
        }
        // The state follows the input even while the low-pass is off (alpha 1), so that
        // switching it on starts from the present value; after restart() it starts there.
        if (restart_pending_[k]) restart_pending_[k] = 0, lowpass_[k] = y;
        float lp = lowpass_[k] + a_lp * (y - lowpass_[k]);
        if (std::fabs(lp) < kFlush) lp = 0.0f;
        lowpass_[k] = lp;
        y = lp;
        if (std::fabs(y) < gate) y = 0.0f;
        frame[k] = y;
        last_out_[k] = y;
    }
    if (++history_pos_ >= window_) history_pos_ = 0;
}

void FrameFilter::restart()
{
    std::fill(last_in_.begin(), last_in_.end(), std::numeric_limits<float>::quiet_NaN());
    std::fill(last_out_.begin(), last_out_.end(), 0.0f);
    std::fill(restart_pending_.begin(), restart_pending_.end(), uint8_t{1});
}

}  // namespace niw::floor
