// Step onsets and windows (niw/pavement/detector.hpp).
#include "niw/pavement/detector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace niw::pavement {

namespace {

// One-pole smoothing coefficient for a time constant of tau seconds.
double smoothing(double tau_s, double rate_hz) { return 1.0 - std::exp(-1.0 / (tau_s * rate_hz)); }

// Values this small are flushed to 0: a decaying filter state in digital silence would
// otherwise go denormal (slow on x86).
inline double flush(double x) { return std::fabs(x) < 1e-30 ? 0.0 : x; }

}  // namespace

const char* validate(const DetectorConfig& c, double rate_hz)
{
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return "sample rate must be > 0";
    if (c.window < 16 || c.window > (1 << 20)) return "window must be 16 to 1048576 samples";
    if (c.pre_trigger < 0 || c.pre_trigger >= c.window) return "pre-trigger must be 0 to window - 1 samples";
    if (!(c.highpass_hz >= 0.0) || !(c.highpass_hz < rate_hz / 2)) return "high-pass must be 0 to rate / 2";
    if (!(c.short_s > 0.0) || !(c.long_s > 0.0) || !std::isfinite(c.short_s) || !std::isfinite(c.long_s))
        return "envelope time constants must be > 0";
    if (!(c.floor_window_s * rate_hz >= 8.0) || !std::isfinite(c.floor_window_s))
        return "noise-floor window must be at least 8 samples";
    if (!(c.threshold_ratio >= 1.0) || !std::isfinite(c.threshold_ratio)) return "threshold ratio must be >= 1";
    if (!(c.rise_ratio >= 1.0) || !std::isfinite(c.rise_ratio)) return "rise ratio must be >= 1";
    if (!(c.min_energy >= 0.0) || !std::isfinite(c.min_energy)) return "minimum energy must be >= 0";
    if (!(c.refractory_s >= 0.0) || !std::isfinite(c.refractory_s)) return "refractory time must be >= 0";
    if (c.slots < 1 || c.slots > 64) return "slots must be 1 to 64";
    return nullptr;
}

StepDetector::StepDetector(int channels, double rate_hz, const DetectorConfig& c)
    : channels_(channels), rate_(rate_hz), cfg_(c), slot_count_(c.slots)
{
    if (channels < 1 || channels > 1024) throw std::invalid_argument("step detector: 1 to 1024 channels");
    if (const char* why = validate(c, rate_hz)) throw std::invalid_argument(std::string("step detector: ") + why);
    window_ = static_cast<std::size_t>(c.window);
    pre_ = static_cast<std::size_t>(c.pre_trigger);
    hp_a_ = std::exp(-2.0 * std::numbers::pi * c.highpass_hz / rate_hz);
    sta_a_ = smoothing(c.short_s, rate_hz);
    lta_a_ = smoothing(c.long_s, rate_hz);
    warmup_n_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(10.0 * c.short_s * rate_hz)));
    refractory_n_ = static_cast<std::uint64_t>(std::llround(c.refractory_s * rate_hz));
    sub_n_ = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(c.floor_window_s * rate_hz / 8.0)));
    hp_y_.assign(static_cast<std::size_t>(channels), 0.0);
    hp_x_.assign(static_cast<std::size_t>(channels), 0.0);
    ring_.assign(static_cast<std::size_t>(channels) * std::max<std::size_t>(pre_, 1), 0.0f);
    frame_.assign(static_cast<std::size_t>(channels), 0.0f);
    slots_ = std::make_unique<Slot[]>(static_cast<std::size_t>(slot_count_));
    for (int i = 0; i < slot_count_; ++i) slots_[i].data = std::make_unique<float[]>(window_ * static_cast<std::size_t>(channels));
    sub_min_ = std::numeric_limits<double>::infinity();
    std::fill(std::begin(mins_), std::end(mins_), 0.0);
}

void StepDetector::process(std::span<const float* const> channels, std::size_t frames)
{
    if (channels.size() != static_cast<std::size_t>(channels_))
        throw std::invalid_argument("step detector: wrong number of channels");
    for (std::size_t f = 0; f < frames; ++f) {
        for (int c = 0; c < channels_; ++c) frame_[static_cast<std::size_t>(c)] = channels[static_cast<std::size_t>(c)][f];
        sample(frame_.data());
    }
}

void StepDetector::process_interleaved(std::span<const float> x)
{
    const std::size_t ch = static_cast<std::size_t>(channels_);
    if (x.size() % ch != 0) throw std::invalid_argument("step detector: input is not whole frames");
    for (std::size_t f = 0; f < x.size(); f += ch) {
        std::copy(x.begin() + static_cast<std::ptrdiff_t>(f), x.begin() + static_cast<std::ptrdiff_t>(f + ch), frame_.begin());
        sample(frame_.data());
    }
}

void StepDetector::sample(const float* in)
{
    const std::size_t ch = static_cast<std::size_t>(channels_);
    // Clean copy (non-finite -> 0), DC-blocked energy.
    double e = 0.0;
    const std::size_t ring_at = pre_ > 0 ? static_cast<std::size_t>(n_ % pre_) : 0;
    for (std::size_t c = 0; c < ch; ++c) {
        float v = in[c];
        if (!std::isfinite(v)) {
            v = 0.0f;
            nonfinite_.fetch_add(1, std::memory_order_relaxed);
        }
        frame_[c] = v;
        const double y = flush(hp_a_ * (hp_y_[c] + v - hp_x_[c]));
        hp_x_[c] = v;
        hp_y_[c] = y;
        e += y * y;
    }
    // Warm-up: the envelopes start at the mean energy of the first warmup_n_ samples, not
    // at 0 or at one sample's energy: a minimum taken while they settle would put the
    // noise floor far below the noise. Nothing triggers before.
    // After digital silence as long as a warm-up, the signal that comes back starts afresh.
    silent_run_ = e <= cfg_.min_energy ? silent_run_ + 1 : 0;
    if (silent_run_ >= warmup_n_) {
        warm_start_ = n_ + 1;
        primed_ = false;
        warm_sum_ = 0.0;
        mins_count_ = 0;
        sub_min_ = std::numeric_limits<double>::infinity();
        sub_pos_ = 0;
    }
    if (!primed_ && n_ - warm_start_ < warmup_n_ && silent_run_ == 0) {
        warm_sum_ += e;
        if (n_ - warm_start_ + 1 == warmup_n_) sta_ = lta_ = warm_sum_ / static_cast<double>(warmup_n_);
        if (pre_ > 0)
            for (std::size_t c = 0; c < ch; ++c) ring_[c * pre_ + ring_at] = frame_[c];
        ++n_;
        return;
    }
    sta_ = flush(sta_ + sta_a_ * (e - sta_));

    // Noise floor: the minimum of the STA over the last 8 sub-windows and this one.
    sub_min_ = std::min(sub_min_, sta_);
    double fl = sub_min_;
    for (int i = 0; i < mins_count_; ++i) fl = std::min(fl, mins_[i]);
    floor_ = fl;
    if (++sub_pos_ >= sub_n_) {
        mins_[mins_next_] = sub_min_;
        mins_next_ = (mins_next_ + 1) % 8;
        mins_count_ = std::min(mins_count_ + 1, 8);
        sub_min_ = std::numeric_limits<double>::infinity();
        sub_pos_ = 0;
    }

    const bool armed = !any_onset_ || n_ - last_onset_ >= refractory_n_;
    if (armed && sta_ > std::max(cfg_.threshold_ratio * floor_, cfg_.min_energy) && sta_ > cfg_.rise_ratio * lta_) trigger();
    lta_ = flush(lta_ + lta_a_ * (sta_ - lta_));

    // This sample into the windows being filled and into the pre-trigger ring.
    for (int i = 0; i < slot_count_; ++i) {
        Slot& s = slots_[i];
        if (s.state.load(std::memory_order_relaxed) != kFilling) continue;
        float* d = s.data.get();
        const std::size_t p = static_cast<std::size_t>(s.pos);
        const bool cut = s.pos >= s.cut;
        for (std::size_t c = 0; c < ch; ++c) d[c * window_ + p] = cut ? 0.0f : frame_[c];
        if (static_cast<std::size_t>(++s.pos) == window_) complete(s);
    }
    if (pre_ > 0)
        for (std::size_t c = 0; c < ch; ++c) ring_[c * pre_ + ring_at] = frame_[c];
    ++n_;
}

void StepDetector::trigger()
{
    any_onset_ = true;
    last_onset_ = n_;
    onsets_.fetch_add(1, std::memory_order_relaxed);
    // The windows still filling end here, less a guard of a quarter of the pre-trigger
    // (the new step arrived a little before it was detected).
    if (cfg_.cut_at_next_onset) {
        const int guard = static_cast<int>(pre_ / 4);
        for (int i = 0; i < slot_count_; ++i) {
            Slot& s = slots_[i];
            if (s.state.load(std::memory_order_relaxed) != kFilling || s.cut < s.pos) continue;
            s.cut = std::max(static_cast<int>(pre_) + 1, s.pos - guard);
            s.cut = std::min(s.cut, s.pos);
            for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c)
                std::fill(s.data.get() + c * window_ + static_cast<std::size_t>(s.cut), s.data.get() + c * window_ + static_cast<std::size_t>(s.pos), 0.0f);
        }
    }
    Slot* free_slot = nullptr;
    for (int i = 0; i < slot_count_ && !free_slot; ++i)
        if (slots_[i].state.load(std::memory_order_acquire) == kFree) free_slot = &slots_[i];
    if (!free_slot) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        return;
    }
    Slot& s = *free_slot;
    s.info.onset = n_;
    s.info.sequence = next_sequence_++;
    s.pos = 0;
    s.cut = static_cast<int>(window_);
    // The pre-trigger: the last pre_ samples (zeros before the first).
    float* d = s.data.get();
    for (std::size_t k = 0; k < pre_; ++k) {
        const std::uint64_t age = pre_ - k;  // samples before this one
        for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c)
            d[c * window_ + k] = age <= n_ ? ring_[c * pre_ + static_cast<std::size_t>((n_ - age) % pre_)] : 0.0f;
    }
    s.pos = static_cast<int>(pre_);
    s.state.store(kFilling, std::memory_order_relaxed);
}

void StepDetector::complete(Slot& s)
{
    s.info.valid = std::min(s.cut, static_cast<int>(window_));
    s.info.samples = std::span<const float>(s.data.get(), window_ * static_cast<std::size_t>(channels_));
    s.state.store(kReady, std::memory_order_release);
}

void StepDetector::prime(double noise_energy)
{
    if (n_ != 0 || !(noise_energy >= 0.0) || !std::isfinite(noise_energy)) return;
    sta_ = lta_ = floor_ = noise_energy;
    std::fill(std::begin(mins_), std::end(mins_), noise_energy);
    mins_count_ = 8;
    primed_ = true;
}

void StepDetector::finish()
{
    for (int i = 0; i < slot_count_; ++i) {
        Slot& s = slots_[i];
        if (s.state.load(std::memory_order_relaxed) != kFilling) continue;
        for (std::size_t c = 0; c < static_cast<std::size_t>(channels_); ++c)
            std::fill(s.data.get() + c * window_ + static_cast<std::size_t>(s.pos), s.data.get() + (c + 1) * window_, 0.0f);
        s.cut = std::min(s.cut, s.pos);
        s.pos = static_cast<int>(window_);
        complete(s);
    }
}

const StepWindow* StepDetector::front()
{
    for (int i = 0; i < slot_count_; ++i) {
        Slot& s = slots_[i];
        if (s.state.load(std::memory_order_acquire) == kReady && s.info.sequence == consumer_sequence_) return &s.info;
    }
    return nullptr;
}

void StepDetector::pop()
{
    for (int i = 0; i < slot_count_; ++i) {
        Slot& s = slots_[i];
        if (s.state.load(std::memory_order_acquire) == kReady && s.info.sequence == consumer_sequence_) {
            ++consumer_sequence_;
            s.state.store(kFree, std::memory_order_release);
            return;
        }
    }
}

}  // namespace niw::pavement
