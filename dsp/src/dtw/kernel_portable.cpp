// The portable SPRING kernels: plain scalar (one template per block) and SSE2 (two
// vectors of four templates), both within the project's -march=core2 baseline.
#include <bit>
#include <cstring>
#include <emmintrin.h>

#include "kernel.hpp"
#include "kernel_body.hpp"

namespace niw::dtw::kernel {

namespace {

struct Scalar {
    using F = float;
    using I = int32_t;
    using M = bool;
    static constexpr std::size_t W = 1;
    static F load(const float* p) { return *p; }
    static void store(float* p, F v) { *p = v; }
    static I loadi(const int32_t* p) { return *p; }
    static void storei(int32_t* p, I v) { *p = v; }
    static F set1(float v) { return v; }
    static I seti(int32_t v) { return v; }
    static F absmask() { return std::bit_cast<float>(0x7fffffffu); }
    static F add(F a, F b) { return a + b; }
    static F sub(F a, F b) { return a - b; }
    static F min(F a, F b) { return b < a ? b : a; }
    static F band(F a, F b) { return std::bit_cast<float>(std::bit_cast<uint32_t>(a) & std::bit_cast<uint32_t>(b)); }
    static M lt(F a, F b) { return a < b; }
    static M le(F a, F b) { return a <= b; }
    static F select(F a, F b, M m) { return m ? b : a; }
    static I selecti(I a, I b, M m) { return m ? b : a; }
    static M outside(I t, I s, I lo, I hi)
    {
        const auto age = static_cast<int32_t>(static_cast<uint32_t>(t) - static_cast<uint32_t>(s));
        return age < lo || age > hi;
    }
};

struct Sse2 {
    using F = __m128;
    using I = __m128;
    using M = __m128;
    static constexpr std::size_t W = 4;
    static F load(const float* p) { return _mm_loadu_ps(p); }
    static void store(float* p, F v) { _mm_storeu_ps(p, v); }
    static I loadi(const int32_t* p) { return _mm_castsi128_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))); }
    static void storei(int32_t* p, I v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm_castps_si128(v)); }
    static F set1(float v) { return _mm_set1_ps(v); }
    static I seti(int32_t v) { return _mm_castsi128_ps(_mm_set1_epi32(v)); }
    static F absmask() { return _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)); }
    static F add(F a, F b) { return _mm_add_ps(a, b); }
    static F sub(F a, F b) { return _mm_sub_ps(a, b); }
    static F min(F a, F b) { return _mm_min_ps(a, b); }
    static F band(F a, F b) { return _mm_and_ps(a, b); }
    static M lt(F a, F b) { return _mm_cmplt_ps(a, b); }
    static M le(F a, F b) { return _mm_cmple_ps(a, b); }
    static F select(F a, F b, M m) { return _mm_or_ps(_mm_and_ps(m, b), _mm_andnot_ps(m, a)); }
    static I selecti(I a, I b, M m) { return select(a, b, m); }
    static M outside(I t, I s, I lo, I hi)
    {
        const __m128i age = _mm_sub_epi32(_mm_castps_si128(t), _mm_castps_si128(s));
        return _mm_castsi128_ps(_mm_or_si128(_mm_cmpgt_epi32(_mm_castps_si128(lo), age),
                                             _mm_cmpgt_epi32(age, _mm_castps_si128(hi))));
    }
};

}  // namespace

const Kernels& scalar_kernels()
{
    static const Kernels k = make_kernels<Scalar, 1>();
    return k;
}

const Kernels& sse2_kernels()
{
    static const Kernels k = make_kernels<Sse2, 2>();
    return k;
}

}  // namespace niw::dtw::kernel
