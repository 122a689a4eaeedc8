// The warped FIR bank's AVX pass (internal to dsp/src/eq; seed section 4): stages 1 ..
// K-1 of the chain for eight lanes from float g (two four-channel groups), as
// warped_fir_kernel.hpp's run_stages does for four.
#pragma once

#include <cstddef>

namespace niw::eq::detail {

// Whether the processor runs AVX (asked once, when a bank is made).
bool avx_available();
void stages_avx(std::size_t K, std::size_t m, float lam, float* a, float* y, float* z, const float* cur,
                const float* tg, const float* df, const float* hold, const std::size_t* seg_end, std::size_t segs,
                bool ramp, std::size_t stride, std::size_t g);

}  // namespace niw::eq::detail
