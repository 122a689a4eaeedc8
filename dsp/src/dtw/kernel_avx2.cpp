// The AVX2 SPRING kernel (two vectors of eight templates per block), compiled for that
// target in this file only and used when the CPU has it (avx2_kernels()). The target is
// set after every library header is included, so nothing shared with other files is
// compiled for AVX2: only this file's own kernel.
#include <cstddef>
#include <cstdint>
#include <immintrin.h>

#include "kernel.hpp"

#if defined(__x86_64__) || defined(__i386__)
#define NIW_DTW_HAVE_AVX2 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

#include "kernel_body.hpp"

namespace niw::dtw::kernel {

namespace {

struct Avx2 {
    using F = __m256;
    using I = __m256;
    using M = __m256;
    static constexpr std::size_t W = 8;
    static F load(const float* p) { return _mm256_loadu_ps(p); }
    static void store(float* p, F v) { _mm256_storeu_ps(p, v); }
    static I loadi(const int32_t* p) { return _mm256_castsi256_ps(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p))); }
    static void storei(int32_t* p, I v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm256_castps_si256(v)); }
    static F set1(float v) { return _mm256_set1_ps(v); }
    static I seti(int32_t v) { return _mm256_castsi256_ps(_mm256_set1_epi32(v)); }
    static F absmask() { return _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)); }
    static F add(F a, F b) { return _mm256_add_ps(a, b); }
    static F sub(F a, F b) { return _mm256_sub_ps(a, b); }
    static F min(F a, F b) { return _mm256_min_ps(a, b); }
    static F band(F a, F b) { return _mm256_and_ps(a, b); }
    static M lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static M le(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
    static F select(F a, F b, M m) { return _mm256_blendv_ps(a, b, m); }
    static I selecti(I a, I b, M m) { return _mm256_blendv_ps(a, b, m); }
    static M outside(I t, I s, I lo, I hi)
    {
        const __m256i age = _mm256_sub_epi32(_mm256_castps_si256(t), _mm256_castps_si256(s));
        return _mm256_castsi256_ps(_mm256_or_si256(_mm256_cmpgt_epi32(_mm256_castps_si256(lo), age),
                                                   _mm256_cmpgt_epi32(age, _mm256_castps_si256(hi))));
    }
};

Kernels build_avx2() { return make_kernels<Avx2, 2>(); }

}  // namespace

}  // namespace niw::dtw::kernel

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

namespace niw::dtw::kernel {

const Kernels* avx2_kernels()
{
#ifdef NIW_DTW_HAVE_AVX2
    static const bool ok = __builtin_cpu_supports("avx2");
    if (!ok) return nullptr;  // before build_avx2(), which is itself AVX2 code
    static const Kernels k = build_avx2();
    return &k;
#else
    return nullptr;
#endif
}

}  // namespace niw::dtw::kernel
