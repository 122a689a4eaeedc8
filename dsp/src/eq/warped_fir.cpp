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

// The tap at ramp position j (1 .. len) of a ramp from target + diff to target:
// exactly target at j = len.
inline double ramp_tap(double target, double diff, std::size_t left_after)
{
    return target + diff * static_cast<double>(left_after);
}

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

}  // namespace

WarpedFir::WarpedFir(std::size_t max_taps, double lambda, std::size_t ramp_samples)
    : lambda_(lambda), ramp_len_(ramp_samples)
{
    if (const char* why = validate_warp(lambda)) throw std::invalid_argument(why);
    if (max_taps < 1) throw std::invalid_argument("a filter needs at least one tap");
    target_.assign(max_taps, 0.0);
    diff_.assign(max_taps, 0.0);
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
    for (std::size_t k = 0; k < cur_.size(); ++k) cur_[k] = static_cast<float>(target_[k]);
    std::fill(diff_.begin(), diff_.end(), 0.0);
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
        const double now = cur_[k];
        const double next = k < taps.size() ? taps[k] : 0.0;
        target_[k] = next;
        diff_[k] = (now - next) / static_cast<double>(ramp_len_);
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
    while (n > 0) {
        std::size_t m = std::min(n, kWarpedFirChunk);
        // A chunk either lies wholly inside the ramp or wholly after it.
        if (ramp_left_ > 0) m = std::min(m, ramp_left_);
        for (std::size_t i = 0; i < m; ++i) {
            float x = in[i];
            if (!std::isfinite(x)) {
                x = 0.0f;
                ++bad;
            }
            a[i] = x;
        }
        const bool ramp = ramp_left_ > 0;
        auto tap = [&](std::size_t k, std::size_t i) -> float {
            return ramp ? static_cast<float>(ramp_tap(target_[k], diff_[k], ramp_left_ - i - 1)) : cur_[k];
        };
        for (std::size_t i = 0; i < m; ++i) y[i] = tap(0, i) * a[i];
        std::size_t k0 = 1;
        if (!ramp)
            for (; k0 + kFused - 1 < K; k0 += kFused) fused_stages<kFused, float, float>(k0, K, m, lam, a, y, z, cur_.data(), 1, 0);
        for (std::size_t k = k0; k < K; ++k) {
            float prev_in = z[k - 1];
            float prev = z[k];
            if (ramp) {
                for (std::size_t i = 0; i < m; ++i) {
                    const float v = prev_in + lam * (prev - a[i]);
                    prev_in = a[i];
                    a[i] = v;
                    prev = v;
                    y[i] += tap(k, i) * v;
                }
            } else {
                const float c = cur_[k];
                for (std::size_t i = 0; i < m; ++i) {
                    const float v = prev_in + lam * (prev - a[i]);
                    prev_in = a[i];
                    a[i] = v;
                    prev = v;
                    y[i] += c * v;
                }
            }
            z[k - 1] = prev_in;
            if (k == K - 1) z[k] = prev;
        }
        if (K == 1) z[0] = a[m - 1];
        std::memcpy(out, y, m * sizeof(float));
        if (ramp) {
            ramp_left_ -= m;
            for (std::size_t k = 0; k < cur_.size(); ++k)
                cur_[k] = static_cast<float>(ramp_tap(target_[k], diff_[k], ramp_left_));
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
    std::size_t ramp_len, ramp_left = 0;
    std::vector<v4sf> target, diff, cur;  // [k * groups + g]
    std::vector<v4sf> z;                  // [k * groups + g]
    std::vector<v4sf> a, y;               // [i * groups + g]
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
    d.diff.assign(kg, zero);
    d.cur.assign(kg, zero);
    d.z.assign(kg, zero);
    d.a.assign(kBankChunk * static_cast<std::size_t>(d.groups), zero);
    d.y.assign(kBankChunk * static_cast<std::size_t>(d.groups), zero);
}

WarpedFirBank::~WarpedFirBank() { delete impl_; }

void WarpedFirBank::reset()
{
    const v4sf zero = {0, 0, 0, 0};
    std::fill(impl_->z.begin(), impl_->z.end(), zero);
}

void WarpedFirBank::set_taps(int channel, std::span<const double> taps)
{
    Impl& d = *impl_;
    if (channel < 0 || channel >= channels_) throw std::invalid_argument("no such channel");
    check_taps(taps, d.taps);
    const std::size_t G = static_cast<std::size_t>(d.groups);
    const std::size_t g = static_cast<std::size_t>(channel) / 4, l = static_cast<std::size_t>(channel) % 4;
    const double len = static_cast<double>(std::max<std::size_t>(d.ramp_len, 1));
    for (std::size_t k = 0; k < d.taps; ++k) {
        for (std::size_t gg = 0; gg < G; ++gg)
            for (std::size_t ll = 0; ll < 4; ++ll) {
                v4sf& t = d.target[k * G + gg];
                const float now = d.cur[k * G + gg][ll];
                if (gg == g && ll == l) t[ll] = static_cast<float>(k < taps.size() ? taps[k] : 0.0);
                d.diff[k * G + gg][ll] = d.ramp_len ? static_cast<float>((now - t[ll]) / len) : 0.0f;
                if (!d.ramp_len) d.cur[k * G + gg][ll] = t[ll];
            }
    }
    d.ramp_left = d.ramp_len;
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
    std::size_t bad = 0, done = 0;
    v4sf* a = d.a.data();
    v4sf* y = d.y.data();
    v4sf* z = d.z.data();
    while (done < n) {
        std::size_t m = std::min(n - done, kBankChunk);
        if (d.ramp_left > 0) m = std::min(m, d.ramp_left);
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t c = 0; c < G * 4; ++c) {
                float x = c < C ? in[c][done + i] : 0.0f;
                if (!std::isfinite(x)) {
                    x = 0.0f;
                    ++bad;
                }
                a[i * G + c / 4][c % 4] = x;
            }
        const bool ramp = d.ramp_left > 0;
        const float left = static_cast<float>(d.ramp_left);
        // Stage 0 is the input itself; each later stage runs its recursion and adds its
        // tap's share to the output in the same pass (the same sums, in the same order,
        // as stage-by-stage).
        for (std::size_t g = 0; g < G; ++g) {
            const v4sf t = d.target[g], df = d.diff[g], c = d.cur[g];
            for (std::size_t i = 0; i < m; ++i)
                y[i * G + g] = (ramp ? t + df * (left - static_cast<float>(i + 1)) : c) * a[i * G + g];
        }
        std::size_t k0 = 1;
        if (!ramp)
            for (; k0 + kFused - 1 < K; k0 += kFused)
                for (std::size_t g = 0; g < G; ++g) fused_stages<kFused, v4sf, v4sf>(k0, K, m, lamv, a, y, z, d.cur.data(), G, g);
        for (std::size_t k = k0; k < K; ++k) {
            for (std::size_t g = 0; g < G; ++g) {
                v4sf prev_in = z[(k - 1) * G + g];
                v4sf prev = z[k * G + g];
                const v4sf t = d.target[k * G + g], df = d.diff[k * G + g], c = d.cur[k * G + g];
                if (ramp) {
                    for (std::size_t i = 0; i < m; ++i) {
                        v4sf& ai = a[i * G + g];
                        const v4sf v = prev_in + lam * (prev - ai);
                        prev_in = ai;
                        ai = v;
                        prev = v;
                        y[i * G + g] += (t + df * (left - static_cast<float>(i + 1))) * v;
                    }
                } else {
                    for (std::size_t i = 0; i < m; ++i) {
                        v4sf& ai = a[i * G + g];
                        const v4sf v = prev_in + lam * (prev - ai);
                        prev_in = ai;
                        ai = v;
                        prev = v;
                        y[i * G + g] += c * v;
                    }
                }
                z[(k - 1) * G + g] = prev_in;
                if (k == K - 1) z[k * G + g] = prev;
            }
        }
        if (K == 1)
            for (std::size_t g = 0; g < G; ++g) z[g] = a[(m - 1) * G + g];
        for (std::size_t c = 0; c < C; ++c)
            for (std::size_t i = 0; i < m; ++i) out[c][done + i] = y[i * G + c / 4][c % 4];
        if (ramp) {
            d.ramp_left -= m;
            for (std::size_t k = 0; k < K * G; ++k) d.cur[k] = d.target[k] + d.diff[k] * static_cast<float>(d.ramp_left);
        }
        done += m;
    }
    return bad;
}

}  // namespace niw::eq
