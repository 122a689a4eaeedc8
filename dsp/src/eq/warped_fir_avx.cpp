// The warped FIR bank's chain two four-channel groups at a time in one AVX vector
// (niw/eq/warped_fir.hpp), compiled for AVX in this file only and used when the
// processor has it. The target is set after every header is included, so only this
// file's own pass is AVX code. No FMA: every lane does the multiplications and additions
// the SSE and scalar passes do, rounded the same, so a channel's samples stay the same.
#include <cstddef>

#include "warped_fir_avx.hpp"

#if defined(__x86_64__) || defined(__i386__)
#pragma GCC push_options
#pragma GCC target("avx")
#include "warped_fir_kernel.hpp"

namespace niw::eq::detail {

typedef float v8sf __attribute__((vector_size(32)));

void stages_avx(std::size_t K, std::size_t m, float lam, float* a, float* y, float* z, const float* cur,
                const float* tg, const float* df, const float* hold, const std::size_t* seg_end, std::size_t segs,
                bool ramp, std::size_t stride, std::size_t g)
{
    const v8sf l = {lam, lam, lam, lam, lam, lam, lam, lam};
    run_stages<v8sf, v8sf>(K, m, l, a, y, z, cur, tg, df, hold, seg_end, segs, ramp, stride, g);
}

}  // namespace niw::eq::detail
#pragma GCC pop_options

namespace niw::eq::detail {
bool avx_available() { return __builtin_cpu_supports("avx"); }
}  // namespace niw::eq::detail

#else
namespace niw::eq::detail {
void stages_avx(std::size_t, std::size_t, float, float*, float*, float*, const float*, const float*, const float*,
                const float*, const std::size_t*, std::size_t, bool, std::size_t, std::size_t)
{
}
bool avx_available() { return false; }
}  // namespace niw::eq::detail
#endif
