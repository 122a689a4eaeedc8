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
#include <stdexcept>

#include "denormals.hpp"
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

// N stages k .. k+N-1 of the chain in one pass over the chunk, with steady taps: the
// chunk is read and written once instead of N times, and the N recursions overlap. Each
// stage's arithmetic, and the order of the additions into y, is that of N single passes,
// so the samples are the same to the bit. z[j] holds s_j[n-1]; z[k+N-1] is the next
// stage's starting point and is only written here when k+N-1 is the last stage.
// Four at a time measured best (6 and 8 run out of SSE registers).
constexpr std::size_t kFused = 4;

template <std::size_t N, class V, class C>
inline void fused_stages(std::size_t k, std::size_t K, std::size_t m, C lam, V* a, V* y, V* z, const V* cur,
                         std::size_t stride, std::size_t g)
{
    V zz[N + 1], cc[N];
#pragma GCC unroll 16
    for (std::size_t j = 0; j <= N; ++j) zz[j] = z[(k - 1 + j) * stride + g];
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) cc[j] = cur[(k + j) * stride + g];
    for (std::size_t i = 0; i < m; ++i) {
        V x = a[i * stride + g];
        V acc = y[i * stride + g];
#pragma GCC unroll 16
        for (std::size_t j = 0; j < N; ++j) {
            const V v = zz[j] + lam * (zz[j + 1] - x);
            zz[j] = x;
            x = v;
            acc += cc[j] * v;
        }
        zz[N] = x;
        a[i * stride + g] = x;
        y[i * stride + g] = acc;
    }
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) z[(k - 1 + j) * stride + g] = zz[j];
    if (k + N - 1 == K - 1) z[(k + N - 1) * stride + g] = zz[N];
}

// The same N stages with ramping taps, held over the ramp's steps: the chunk is split
// into segments (seg_end[s] is the sample after segment s) within which every tap is
// steady, stage j's tap in segment s being tg + df * hold[s] (hold: the samples left in
// the ramp when that step began; 0 once it has ended). Inside a segment the arithmetic is
// fused_stages', so a ramping pass costs what a steady one does.
template <std::size_t N, class V, class C>
inline void fused_ramp_stages(std::size_t k, std::size_t K, const std::size_t* seg_end, std::size_t segs, C lam, V* a,
                              V* y, V* z, const V* tg, const V* df, const V* hold, std::size_t stride, std::size_t g)
{
    V zz[N + 1], cc[N];
#pragma GCC unroll 16
    for (std::size_t j = 0; j <= N; ++j) zz[j] = z[(k - 1 + j) * stride + g];
    std::size_t i = 0;
    for (std::size_t s = 0; s < segs; ++s) {
        const V h = hold[s * stride + g];
#pragma GCC unroll 16
        for (std::size_t j = 0; j < N; ++j) cc[j] = tg[(k + j) * stride + g] + df[(k + j) * stride + g] * h;
        for (const std::size_t e = seg_end[s]; i < e; ++i) {
            V x = a[i * stride + g];
            V acc = y[i * stride + g];
#pragma GCC unroll 16
            for (std::size_t j = 0; j < N; ++j) {
                const V v = zz[j] + lam * (zz[j + 1] - x);
                zz[j] = x;
                x = v;
                acc += cc[j] * v;
            }
            zz[N] = x;
            a[i * stride + g] = x;
            y[i * stride + g] = acc;
        }
    }
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) z[(k - 1 + j) * stride + g] = zz[j];
    if (k + N - 1 == K - 1) z[(k + N - 1) * stride + g] = zz[N];
}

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

// Stages 1 .. K-1 of the chain, four at a time and the rest one by one, steady or ramping.
template <class V, class C>
inline void run_stages(std::size_t K, std::size_t m, C lam, V* a, V* y, V* z, const V* cur, const V* tg, const V* df,
                       const V* hold, const std::size_t* seg_end, std::size_t segs, bool ramp, std::size_t stride,
                       std::size_t g)
{
    std::size_t k = 1;
    for (; k + kFused - 1 < K; k += kFused) {
        if (ramp) fused_ramp_stages<kFused, V, C>(k, K, seg_end, segs, lam, a, y, z, tg, df, hold, stride, g);
        else fused_stages<kFused, V, C>(k, K, m, lam, a, y, z, cur, stride, g);
    }
    for (; k < K; ++k) {
        if (ramp) fused_ramp_stages<1, V, C>(k, K, seg_end, segs, lam, a, y, z, tg, df, hold, stride, g);
        else fused_stages<1, V, C>(k, K, m, lam, a, y, z, cur, stride, g);
    }
    if (K == 1) z[g] = a[(m - 1) * stride + g];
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
        run_stages<float, float>(K, m, lam, a, y, z, cur_.data(), tgf_.data(), step_.data(), holds, seg_end, segs, ramp,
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
        for (std::size_t g = 0; g < G; ++g) {
            const v4sf L = d.left[g], Hd = d.hold[g];
            const bool ramp = L[0] > 0 || L[1] > 0 || L[2] > 0 || L[3] > 0 || Hd[0] > 0 || Hd[1] > 0 || Hd[2] > 0 ||
                              Hd[3] > 0;
            if (ramp) {
                for (std::size_t s = 0; s < segs; ++s) {
                    const v4sf p = L - static_cast<float>(seg_start[s]);
                    const v4sf h = s == 0 && d.phase != 0 ? Hd : (p > zero ? p : zero);
                    holds[s * G + g] = h;
                    const v4sf c0 = d.target[g] + d.step[g] * h;
                    for (std::size_t i = seg_start[s]; i < seg_end[s]; ++i) y[i * G + g] = c0 * a[i * G + g];
                }
            } else {
                for (std::size_t i = 0; i < m; ++i) y[i * G + g] = d.cur[g] * a[i * G + g];
            }
            run_stages<v4sf, v4sf>(K, m, lamv, a, y, z, d.cur.data(), d.target.data(), d.step.data(), holds, seg_end,
                                   segs, ramp, G, g);
            if (ramp) {
                const v4sf next = L - static_cast<float>(m);
                d.left[g] = next > zero ? next : zero;
                const v4sf h = holds[(segs - 1) * G + g];
                d.hold[g] = h;
                for (std::size_t k = 0; k < K; ++k) d.cur[k * G + g] = d.target[k * G + g] + d.step[k * G + g] * h;
            }
        }
        for (std::size_t c = 0; c < C; ++c)
            for (std::size_t i = 0; i < m; ++i) out[c][done + i] = y[i * G + c / 4][c % 4];
        d.phase = (d.phase + m) % kRampStepSamples;
        done += m;
    }
    return bad;
}

}  // namespace niw::eq
