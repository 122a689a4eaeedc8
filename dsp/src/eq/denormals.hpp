// Flush-to-zero and denormals-are-zero for the duration of a process() call (internal to
// dsp/src/eq): a decaying allpass chain would otherwise run into subnormal floats, which
// are a hundred times slower on x86. The caller's MXCSR is restored on return.
#pragma once

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace niw::eq::detail {

class NoDenormals {
public:
#if defined(__SSE__)
    NoDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }
    ~NoDenormals() { _mm_setcsr(saved_); }

private:
    unsigned saved_;
#else
    NoDenormals() {}
#endif
};

}  // namespace niw::eq::detail
