// Warped FIR filters with click-free tap ramps (niw/eq/warped_fir.hpp).
//
// The chain: s_0 = x, s_k[n] = s_{k-1}[n-1] + lambda (s_k[n-1] - s_{k-1}[n]) (each stage
// the allpass D), y[n] = sum_k c_k(n) s_k[n]. It runs stage by stage over a chunk of
// samples rather than sample by sample: each stage's recursion is then independent of the
// next one's, so the processor overlaps them, and the per-sample arithmetic (hence the
// output) is the same for any chunking. With steady taps four stages share one pass over
// the chunk (fused_stages: the chunk is read and written once per four stages, and their
// four recursions overlap), with every operation and the order of the sums unchanged, so
// the output is bit for bit that of single stages. Ramping taps are held over each step of
// the ramp, so a ramping chunk is a few steady segments through the same fused pass. The
// bank does the same four channels per vector.
#include "niw/eq/warped_fir.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "denormals.hpp"
#include "warped_fir_avx.hpp"
#include "warped_fir_kernel.hpp"
#include "niw/eq/warp.hpp"

namespace niw::eq {

namespace {

void check_taps(std::span<const double> taps, std::size_t max_taps)
{
    if (taps.size() > max_taps)
        throw std::invalid_argument("too many taps: " + std::to_string(taps.size()) + " (room for " +
                                    std::to_string(max_taps) + ")");
    for (double t : taps)
        if (!std::isfinite(t)) throw std::invalid_argument("taps must be finite numbers");
}

// A ramp's step per sample from the tap in use now to its target; the tap `left` samples
// before the ramp's end is target + step * left (exactly the target at its end). One
// channel and the bank compute both the same way (in float), so a bank channel gives the
// samples a single filter gives, to the bit, ramps included.
inline float ramp_step(float now, float target, double len) { return static_cast<float>((now - target) / len); }

// The ramp's segments in a chunk of m samples starting `phase` samples into a step:
// seg_start[s] / seg_end[s]; a segment ends where a step does. Returns the count.
inline std::size_t ramp_segments(std::size_t phase, std::size_t m, std::size_t* seg_start, std::size_t* seg_end)
{
    std::size_t s = 0;
    for (std::size_t i = 0; i < m; ++s) {
        seg_start[s] = i;
        i = std::min(m, i + kRampStepSamples - (phase + i) % kRampStepSamples);
        seg_end[s] = i;
    }
    return s;
}

// The most segments a chunk of `chunk` samples splits into (a partial step at each end).
constexpr std::size_t max_segments(std::size_t chunk) { return chunk / kRampStepSamples + 2; }

}  // namespace

WarpedFir::WarpedFir(std::size_t max_taps, double lambda, std::size_t ramp_samples)
    : lambda_(lambda), ramp_len_(ramp_samples)
{
    if (const char* why = validate_warp(lambda)) throw std::invalid_argument(why);
    if (max_taps < 1) throw std::invalid_argument("a filter needs at least one tap");
    target_.assign(max_taps, 0.0);
    tgf_.assign(max_taps, 0.0f);
    step_.assign(max_taps, 0.0f);
    cur_.assign(max_taps, 0.0f);
    z_.assign(max_taps, 0.0f);
    a_.assign(kWarpedFirChunk, 0.0f);
    y_.assign(kWarpedFirChunk, 0.0f);
}

void WarpedFir::reset() { std::fill(z_.begin(), z_.end(), 0.0f); }

void WarpedFir::set_taps_now(std::span<const double> taps)
{
    check_taps(taps, target_.size());
    std::fill(target_.begin(), target_.end(), 0.0);
    std::copy(taps.begin(), taps.end(), target_.begin());
    for (std::size_t k = 0; k < cur_.size(); ++k) cur_[k] = tgf_[k] = static_cast<float>(target_[k]);
    std::fill(step_.begin(), step_.end(), 0.0f);
    ramp_left_ = 0;
    hold_ = 0.0f;
}

void WarpedFir::set_taps(std::span<const double> taps)
{
    check_taps(taps, target_.size());
    if (ramp_len_ == 0) {
        set_taps_now(taps);
        return;
    }
    // The ramp starts from the taps in use now (mid-ramp too).
    for (std::size_t k = 0; k < target_.size(); ++k) {
        target_[k] = k < taps.size() ? taps[k] : 0.0;
        tgf_[k] = static_cast<float>(target_[k]);
        step_[k] = ramp_step(cur_[k], tgf_[k], static_cast<double>(ramp_len_));
    }
    ramp_left_ = ramp_len_;
    hold_ = static_cast<float>(ramp_len_);  // tgf_ + step_ * hold_ is the taps in use now
}

std::size_t WarpedFir::process(const float* in, float* out, std::size_t n) noexcept
{
    detail::NoDenormals guard;
    std::size_t bad = 0;
    const float lam = static_cast<float>(lambda_);
    const std::size_t K = cur_.size();
    float* a = a_.data();
    float* y = y_.data();
    float* z = z_.data();
    constexpr std::size_t S = max_segments(kWarpedFirChunk);
    std::size_t seg_start[S], seg_end[S];
    float holds[S];
    while (n > 0) {
        const std::size_t m = std::min(n, kWarpedFirChunk);
        for (std::size_t i = 0; i < m; ++i) {
            float x = in[i];
            if (!std::isfinite(x)) {
                x = 0.0f;
                ++bad;
            }
            a[i] = x;
        }
        const bool ramp = ramping();
        std::size_t segs = 0;
        if (ramp) {
            segs = ramp_segments(phase_, m, seg_start, seg_end);
            const float left = static_cast<float>(ramp_left_);
            for (std::size_t s = 0; s < segs; ++s) {
                holds[s] = s == 0 && phase_ != 0 ? hold_ : std::max(left - static_cast<float>(seg_start[s]), 0.0f);
                const float c0 = tgf_[0] + step_[0] * holds[s];
                for (std::size_t i = seg_start[s]; i < seg_end[s]; ++i) y[i] = c0 * a[i];
            }
        } else {
            for (std::size_t i = 0; i < m; ++i) y[i] = cur_[0] * a[i];
        }
        detail::run_stages<float, float>(K, m, lam, a, y, z, cur_.data(), tgf_.data(), step_.data(), holds, seg_end, segs, ramp,
                                 1, 0);
        std::memcpy(out, y, m * sizeof(float));
        if (ramp) {
            ramp_left_ -= std::min(ramp_left_, m);
            hold_ = holds[segs - 1];
            for (std::size_t k = 0; k < K; ++k) cur_[k] = tgf_[k] + step_[k] * hold_;
        }
        phase_ = (phase_ + m) % kRampStepSamples;
        in += m;
        out += m;
        n -= m;
    }
    return bad;
}

// ---- the bank: four channels per vector -------------------------------------------

typedef float v4sf __attribute__((vector_size(16)));

// The bank's chunk: small enough that a chunk of chain and output for 36 channels stays in
// the L1 cache (2 x 32 x 9 vectors = 9 KB).
constexpr std::size_t kBankChunk = 32;

struct WarpedFirBank::Impl {
    int groups;
    std::size_t taps;
    float lambda;
    std::size_t ramp_len;
    std::vector<v4sf> target, step, cur;  // [k * groups + g]
    std::vector<v4sf> z;                  // [k * groups + g]
    std::vector<v4sf> a, y;               // [i * groups + g]
    std::vector<v4sf> holds;              // [segment * groups + g]: one chunk's held positions
    std::vector<v4sf> left;               // [g]: each channel's samples left in its ramp
    std::vector<v4sf> hold;               // [g]: the samples left when the current step began
    std::size_t phase = 0;                // samples into the current step (all channels)
    std::unique_ptr<bool[]> ramping;      // [g]: this chunk, the group ramps
    bool wide = false;                    // two groups per AVX vector
};

WarpedFirBank::WarpedFirBank(int channels, std::size_t max_taps, double lambda, std::size_t ramp_samples)
    : impl_(nullptr), channels_(channels)
{
    if (const char* why = validate_warp(lambda)) throw std::invalid_argument(why);
    if (channels < 1 || max_taps < 1) throw std::invalid_argument("a bank needs a channel and a tap");
    impl_ = new Impl;
    Impl& d = *impl_;
    d.groups = (channels + 3) / 4;
    d.taps = max_taps;
    d.lambda = static_cast<float>(lambda);
    d.ramp_len = ramp_samples;
    const std::size_t kg = max_taps * static_cast<std::size_t>(d.groups);
    const v4sf zero = {0, 0, 0, 0};
    d.target.assign(kg, zero);
    d.step.assign(kg, zero);
    d.cur.assign(kg, zero);
    d.z.assign(kg, zero);
    d.a.assign(kBankChunk * static_cast<std::size_t>(d.groups), zero);
    d.y.assign(kBankChunk * static_cast<std::size_t>(d.groups), zero);
    d.holds.assign(max_segments(kBankChunk) * static_cast<std::size_t>(d.groups), zero);
    d.left.assign(static_cast<std::size_t>(d.groups), zero);
    d.hold.assign(static_cast<std::size_t>(d.groups), zero);
    d.ramping = std::make_unique<bool[]>(static_cast<std::size_t>(d.groups));
    d.wide = detail::avx_available();
}

WarpedFirBank::~WarpedFirBank() { delete impl_; }

void WarpedFirBank::reset()
{
    const v4sf zero = {0, 0, 0, 0};
    std::fill(impl_->z.begin(), impl_->z.end(), zero);
}

void WarpedFirBank::assign_taps(int channel, std::span<const double> taps, std::size_t ramp_len)
{
    Impl& d = *impl_;
    if (channel < 0 || channel >= channels_) throw std::invalid_argument("no such channel");
    check_taps(taps, d.taps);
    const std::size_t G = static_cast<std::size_t>(d.groups);
    const std::size_t g = static_cast<std::size_t>(channel) / 4, l = static_cast<std::size_t>(channel) % 4;
    for (std::size_t k = 0; k < d.taps; ++k) {
        const float t = static_cast<float>(k < taps.size() ? taps[k] : 0.0);
        d.target[k * G + g][l] = t;
        if (ramp_len) {
            d.step[k * G + g][l] = ramp_step(d.cur[k * G + g][l], t, static_cast<double>(ramp_len));
        } else {
            d.step[k * G + g][l] = 0.0f;
            d.cur[k * G + g][l] = t;
        }
    }
    d.left[g][l] = static_cast<float>(ramp_len);
    d.hold[g][l] = static_cast<float>(ramp_len);
}

void WarpedFirBank::set_taps(int channel, std::span<const double> taps)
{
    assign_taps(channel, taps, impl_->ramp_len);
}

void WarpedFirBank::set_taps_now(int channel, std::span<const double> taps)
{
    assign_taps(channel, taps, 0);
}

bool WarpedFirBank::ramping() const
{
    for (std::size_t g = 0; g < impl_->left.size(); ++g)
        for (int l = 0; l < 4; ++l)
            if (impl_->left[g][l] > 0 || impl_->hold[g][l] > 0) return true;
    return false;
}

std::size_t WarpedFirBank::process(const float* const* in, float* const* out, std::size_t n) noexcept
{
    detail::NoDenormals guard;
    Impl& d = *impl_;
    const std::size_t G = static_cast<std::size_t>(d.groups);
    const std::size_t K = d.taps;
    const std::size_t C = static_cast<std::size_t>(channels_);
    const float lam = d.lambda;
    const v4sf lamv = {lam, lam, lam, lam};
    const v4sf zero = {0, 0, 0, 0};
    std::size_t bad = 0, done = 0;
    v4sf* a = d.a.data();
    v4sf* y = d.y.data();
    v4sf* z = d.z.data();
    v4sf* holds = d.holds.data();
    bool* ramp = d.ramping.get();
    std::size_t seg_start[max_segments(kBankChunk)], seg_end[max_segments(kBankChunk)];
    while (done < n) {
        const std::size_t m = std::min(n - done, kBankChunk);
        // Every input of the chunk is read before any output is written (Pd may hand a
        // channel's output the memory of another's input).
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t c = 0; c < G * 4; ++c) {
                float x = c < C ? in[c][done + i] : 0.0f;
                if (!std::isfinite(x)) {
                    x = 0.0f;
                    ++bad;
                }
                a[i * G + c / 4][c % 4] = x;
            }
        const std::size_t segs = ramp_segments(d.phase, m, seg_start, seg_end);
        // Each group's held ramp positions (0 on a group that is not ramping) and the
        // first tap's share of the output.
        for (std::size_t g = 0; g < G; ++g) {
            const v4sf L = d.left[g], Hd = d.hold[g];
            ramp[g] = L[0] > 0 || L[1] > 0 || L[2] > 0 || L[3] > 0 || Hd[0] > 0 || Hd[1] > 0 || Hd[2] > 0 || Hd[3] > 0;
            for (std::size_t s = 0; s < segs; ++s) {
                const v4sf p = L - static_cast<float>(seg_start[s]);
                holds[s * G + g] = s == 0 && d.phase != 0 ? Hd : (p > zero ? p : zero);
            }
            if (ramp[g]) {
                for (std::size_t s = 0; s < segs; ++s) {
                    const v4sf c0 = d.target[g] + d.step[g] * holds[s * G + g];
                    for (std::size_t i = seg_start[s]; i < seg_end[s]; ++i) y[i * G + g] = c0 * a[i * G + g];
                }
            } else {
                for (std::size_t i = 0; i < m; ++i) y[i * G + g] = d.cur[g] * a[i * G + g];
            }
        }
        // The chain, two groups per AVX vector where the processor has it. A group that
        // is not ramping beside one that is runs the ramping pass with its taps held at
        // their targets (its positions are 0): the same taps, the same samples.
        float* af = reinterpret_cast<float*>(a);
        float* yf = reinterpret_cast<float*>(y);
        float* zf = reinterpret_cast<float*>(z);
        const float* cf = reinterpret_cast<const float*>(d.cur.data());
        const float* tf = reinterpret_cast<const float*>(d.target.data());
        const float* sf = reinterpret_cast<const float*>(d.step.data());
        const float* hf = reinterpret_cast<const float*>(holds);
        for (std::size_t g = 0; g < G;) {
            if (d.wide && g + 1 < G) {
                detail::stages_avx(K, m, lam, af, yf, zf, cf, tf, sf, hf, seg_end, segs, ramp[g] || ramp[g + 1], 4 * G,
                                   4 * g);
                g += 2;
            } else {
                detail::run_stages<v4sf, v4sf>(K, m, lamv, af, yf, zf, cf, tf, sf, hf, seg_end, segs, ramp[g], 4 * G,
                                               4 * g);
                g += 1;
            }
        }
        for (std::size_t g = 0; g < G; ++g) {
            if (!ramp[g]) continue;
            const v4sf next = d.left[g] - static_cast<float>(m);
            d.left[g] = next > zero ? next : zero;
            const v4sf h = holds[(segs - 1) * G + g];
            d.hold[g] = h;
            for (std::size_t k = 0; k < K; ++k) d.cur[k * G + g] = d.target[k * G + g] + d.step[k * G + g] * h;
        }
        for (std::size_t c = 0; c < C; ++c)
            for (std::size_t i = 0; i < m; ++i) out[c][done + i] = y[i * G + c / 4][c % 4];
        d.phase = (d.phase + m) % kRampStepSamples;
        done += m;
    }
    return bad;
}

}  // namespace niw::eq
