// The warped FIR's inner passes (niw/eq/warped_fir.hpp; seed section 4), included by
// dsp/src/eq/warped_fir.cpp and, compiled for AVX, by warped_fir_avx.cpp. It includes
// nothing itself, so no library code is compiled for a target other than the project's.
// V is the lane type (float, or a GCC vector of floats); every array is float, a
// sample's (or stage's) lanes `stride` floats apart, this call's lanes from float `g`:
// the bank's four-channel groups, two at a time in one AVX vector, are then read where
// they lie. Every lane does the same operations in the same order whatever V is, so a
// channel's samples do not depend on the vector width.
#pragma once

namespace niw::eq::detail {
namespace {

template <class V>
inline V ld(const float* p)
{
    V v;
    __builtin_memcpy(&v, p, sizeof(V));
    return v;
}
template <class V>
inline void st(float* p, V v)
{
    __builtin_memcpy(p, &v, sizeof(V));
}

// One sample through N stages: the sample at *a in, each stage's output (the warped delay
// line's next tap) weighed by its tap into *y; the stage states zz move one sample on.
template <std::size_t N, class V, class C>
__attribute__((always_inline)) inline void chain_sample(V* zz, const V* cc, C lam, float* a, float* y)
{
    V x = ld<V>(a);
    V acc = ld<V>(y);
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) {
        const V v = zz[j] + lam * (zz[j + 1] - x);
        zz[j] = x;
        x = v;
        acc += cc[j] * v;
    }
    zz[N] = x;
    st(a, x);
    st(y, acc);
}

// N stages k .. k+N-1 of the chain in one pass over the chunk, with steady taps: the
// chunk is read and written once instead of N times, and the N recursions overlap. Each
// stage's arithmetic, and the order of the additions into y, is that of N single passes,
// so the samples are the same to the bit. z[j] holds s_j[n-1]; z[k+N-1] is the next
// stage's starting point and is only written here when k+N-1 is the last stage.
// Four at a time measured best (6 and 8 run out of SSE registers).
constexpr std::size_t kFused = 4;

template <std::size_t N, class V, class C>
inline void fused_stages(std::size_t k, std::size_t K, std::size_t m, C lam, float* a, float* y, float* z,
                         const float* cur, std::size_t stride, std::size_t g)
{
    V zz[N + 1], cc[N];
#pragma GCC unroll 16
    for (std::size_t j = 0; j <= N; ++j) zz[j] = ld<V>(z + (k - 1 + j) * stride + g);
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) cc[j] = ld<V>(cur + (k + j) * stride + g);
    for (std::size_t i = 0; i < m; ++i) chain_sample<N>(zz, cc, lam, a + i * stride + g, y + i * stride + g);
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) st(z + (k - 1 + j) * stride + g, zz[j]);
    if (k + N - 1 == K - 1) st(z + (k + N - 1) * stride + g, zz[N]);
}

// The same N stages with ramping taps, held over the ramp's steps: the chunk is split
// into segments (seg_end[s] is the sample after segment s) within which every tap is
// steady, stage j's tap in segment s being tg + df * hold[s] (hold: the samples left in
// the ramp when that step began; 0 once it has ended). Inside a segment the arithmetic is
// fused_stages', so a ramping pass costs what a steady one does.
template <std::size_t N, class V, class C>
inline void fused_ramp_stages(std::size_t k, std::size_t K, const std::size_t* seg_end, std::size_t segs, C lam,
                              float* a, float* y, float* z, const float* tg, const float* df, const float* hold,
                              std::size_t stride, std::size_t g)
{
    V zz[N + 1], cc[N];
#pragma GCC unroll 16
    for (std::size_t j = 0; j <= N; ++j) zz[j] = ld<V>(z + (k - 1 + j) * stride + g);
    std::size_t i = 0;
    for (std::size_t s = 0; s < segs; ++s) {
        const V h = ld<V>(hold + s * stride + g);
#pragma GCC unroll 16
        for (std::size_t j = 0; j < N; ++j) cc[j] = ld<V>(tg + (k + j) * stride + g) + ld<V>(df + (k + j) * stride + g) * h;
        for (const std::size_t e = seg_end[s]; i < e; ++i) chain_sample<N>(zz, cc, lam, a + i * stride + g, y + i * stride + g);
    }
#pragma GCC unroll 16
    for (std::size_t j = 0; j < N; ++j) st(z + (k - 1 + j) * stride + g, zz[j]);
    if (k + N - 1 == K - 1) st(z + (k + N - 1) * stride + g, zz[N]);
}

// Stages 1 .. K-1 of the chain, four at a time and the rest one by one, steady or ramping.
template <class V, class C>
inline void run_stages(std::size_t K, std::size_t m, C lam, float* a, float* y, float* z, const float* cur,
                       const float* tg, const float* df, const float* hold, const std::size_t* seg_end, std::size_t segs,
                       bool ramp, std::size_t stride, std::size_t g)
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
    if (K == 1) st(z + g, ld<V>(a + (m - 1) * stride + g));
}

}  // namespace
}  // namespace niw::eq::detail
