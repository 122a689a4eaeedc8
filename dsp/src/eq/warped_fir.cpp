// Warped FIR filters with click-free tap ramps (niw/eq/warped_fir.hpp).
//
// The chain: s_0 = x, s_k[n] = s_{k-1}[n-1] + lambda (s_k[n-1] - s_{k-1}[n]) (each stage
// the allpass D), y[n] = sum_k c_k(n) s_k[n]. It runs stage by stage over a chunk of
// samples rather than sample by sample: each stage's recursion is then independent of the
// next one's, so the processor overlaps them, and the per-sample arithmetic (hence the
// output) is the same for any chunking. With steady taps four stages share one pass over
// the chunk (fused_stages: the chunk is read and written once per four stages, and their
// four recursions overlap), with every operation and the order of the sums unchanged, so
// the output is bit for bit that of single stages. The bank does the same four channels
// per vector.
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

// The same N stages with ramping taps: stage j's tap at sample i is tg + df * pos[i],
// pos[i] the samples left in the ramp after sample i (0 once it has ended).
template <std::size_t N, class V, class C>
inline void fused_ramp_stages(std::size_t k, std::size_t K, std::size_t m, C lam, V* a, V* y, V* z, const V* tg,
                              const V* df, const V* pos, std::size_t stride, std::size_t g)
{
    V zz[N + 1], tt[N], dd[N];
#pragma GCC unroll 16
    for (std::size_t j = 0; j <= N; ++j) zz[j] = z[(k - 1 + j) * stride + g];
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) {
        tt[j] = tg[(k + j) * stride + g];
        dd[j] = df[(k + j) * stride + g];
    }
    for (std::size_t i = 0; i < m; ++i) {
        V x = a[i * stride + g];
        V acc = y[i * stride + g];
        const V p = pos[i * stride + g];
#pragma GCC unroll 16
        for (std::size_t j = 0; j < N; ++j) {
            const V v = zz[j] + lam * (zz[j + 1] - x);
            zz[j] = x;
            x = v;
            acc += (tt[j] + dd[j] * p) * v;
        }
        zz[N] = x;
        a[i * stride + g] = x;
        y[i * stride + g] = acc;
    }
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) z[(k - 1 + j) * stride + g] = zz[j];
    if (k + N - 1 == K - 1) z[(k + N - 1) * stride + g] = zz[N];
}

// Stages k0 .. K-1 of the chain, four at a time and the rest one by one, steady or ramping.
template <class V, class C>
inline void run_stages(std::size_t K, std::size_t m, C lam, V* a, V* y, V* z, const V* cur, const V* tg, const V* df,
                       const V* pos, bool ramp, std::size_t stride, std::size_t g)
{
    std::size_t k = 1;
    for (; k + kFused - 1 < K; k += kFused) {
        if (ramp) fused_ramp_stages<kFused, V, C>(k, K, m, lam, a, y, z, tg, df, pos, stride, g);
        else fused_stages<kFused, V, C>(k, K, m, lam, a, y, z, cur, stride, g);
    }
    for (; k < K; ++k) {
        if (ramp) fused_ramp_stages<1, V, C>(k, K, m, lam, a, y, z, tg, df, pos, stride, g);
        else fused_stages<1, V, C>(k, K, m, lam, a, y, z, cur, stride, g);
    }
    if (K == 1) z[g] = a[(m - 1) * stride + g];
}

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
    pos_.assign(kWarpedFirChunk, 0.0f);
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
    float* pos = pos_.data();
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
        const bool ramp = ramp_left_ > 0;
        if (ramp) {
            const float left = static_cast<float>(ramp_left_);
            for (std::size_t i = 0; i < m; ++i) pos[i] = std::max(left - static_cast<float>(i + 1), 0.0f);
            for (std::size_t i = 0; i < m; ++i) y[i] = (tgf_[0] + step_[0] * pos[i]) * a[i];
        } else {
            for (std::size_t i = 0; i < m; ++i) y[i] = cur_[0] * a[i];
        }
        run_stages<float, float>(K, m, lam, a, y, z, cur_.data(), tgf_.data(), step_.data(), pos, ramp, 1, 0);
        std::memcpy(out, y, m * sizeof(float));
        if (ramp) {
            ramp_left_ -= std::min(ramp_left_, m);
            const float left = static_cast<float>(ramp_left_);
            for (std::size_t k = 0; k < K; ++k) cur_[k] = tgf_[k] + step_[k] * left;
        }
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
    std::vector<v4sf> a, y, pos;          // [i * groups + g]
    std::vector<v4sf> left;               // [g]: each channel's samples left in its ramp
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
    d.pos.assign(kBankChunk * static_cast<std::size_t>(d.groups), zero);
    d.left.assign(static_cast<std::size_t>(d.groups), zero);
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
    for (const v4sf& v : impl_->left)
        for (int l = 0; l < 4; ++l)
            if (v[l] > 0) return true;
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
    v4sf* pos = d.pos.data();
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
        for (std::size_t g = 0; g < G; ++g) {
            const v4sf L = d.left[g];
            const bool ramp = L[0] > 0 || L[1] > 0 || L[2] > 0 || L[3] > 0;
            if (ramp) {
                for (std::size_t i = 0; i < m; ++i) {
                    const v4sf p = L - static_cast<float>(i + 1);
                    pos[i * G + g] = p > zero ? p : zero;
                }
                for (std::size_t i = 0; i < m; ++i) y[i * G + g] = (d.target[g] + d.step[g] * pos[i * G + g]) * a[i * G + g];
            } else {
                for (std::size_t i = 0; i < m; ++i) y[i * G + g] = d.cur[g] * a[i * G + g];
            }
            run_stages<v4sf, v4sf>(K, m, lamv, a, y, z, d.cur.data(), d.target.data(), d.step.data(), pos, ramp, G, g);
            if (ramp) {
                const v4sf next = L - static_cast<float>(m);
                d.left[g] = next > zero ? next : zero;
                const v4sf left = d.left[g];
                for (std::size_t k = 0; k < K; ++k) d.cur[k * G + g] = d.target[k * G + g] + d.step[k * G + g] * left;
            }
        }
        for (std::size_t c = 0; c < C; ++c)
            for (std::size_t i = 0; i < m; ++i) out[c][done + i] = y[i * G + c / 4][c % 4];
        done += m;
    }
    return bad;
}

}  // namespace niw::eq
