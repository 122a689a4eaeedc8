// The SPRING column update (Sakurai, Faloutsos, Yamamuro, ICDE 2007), written once over a
// small vector-ops type so that the portable scalar and SSE2 builds and the AVX2 build
// (kernel_avx2.cpp, compiled for that target and chosen at run time) run the same
// operations in the same order: their results are identical bit for bit.
//
// A block holds B = G * V::W templates side by side ("lanes"), end-aligned to M rows:
// a template of length m < M occupies rows M-m..M-1 and the rows above it are star
// padding (local cost masked to 0), so every lane's last row is its own D(t, m).
// Cell recurrence (0-based row i; row -1 is the star row, D = 0, start = t):
//   m2 = min(D(t-1,i), D(t-1,i-1))      start of the smaller; the diagonal wins ties
//   D(t,i) = d(t,i) + min(D(t,i-1), m2)  the horizontal step wins ties
// with d(t,i) = sum over channels of |x_t,c - y_i,c|. Starts are the low 32 bits of the
// sample index; a path's age is t - start (wrapping arithmetic). With constraints, a cell
// whose age lies outside [lo_i, hi_i] is cut (D = inf).
// Internal to dsp/src/dtw: no types cross into other translation units.
#pragma once

#include <cstddef>
#include <cstdint>

namespace niw::dtw::kernel {

struct Column {
    const float* x;         // [k][B]   this sample, normalised for each lane
    const float* y;         // [M][k][B] the templates
    const float* mask;      // [M][B]   bits 0x7fffffff on template rows, 0 on padding
    const int32_t* lo;      // [M][B]   smallest allowed age (constrained kernels)
    const int32_t* hi;      // [M][B]   largest allowed age
    float* d;               // [M][B]   D(t-1, .) in, D(t, .) out
    int32_t* s;             // [M][B]   start positions, likewise
    std::size_t rows;       // M
    std::size_t channels;   // k
    int32_t t;              // low 32 bits of the sample index
};

using ColumnFn = void (*)(const Column&);

// The kernels one build provides: B lanes per block and the column function for each
// combination of masked (templates of unequal length in a block), constrained (warping
// or length limits) and mono (k = 1).
struct Kernels {
    std::size_t lanes;
    ColumnFn fn[2][2][2];   // [masked][constrained][mono]
};

const Kernels& scalar_kernels();
const Kernels& sse2_kernels();
const Kernels* avx2_kernels();   // nullptr when the CPU (or the compiler) lacks AVX2


}  // namespace niw::dtw::kernel
