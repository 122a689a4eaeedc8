// The SPRING column kernel's body (see kernel.hpp), included by each kernel file after
// its target is set; it includes nothing itself, so no library code is compiled for a
// target other than the project's own.
#pragma once

namespace niw::dtw::kernel {

// V provides:
//   F (float lanes), I (int32 lanes), M (lane masks), W, load, store, set1, absmask,
//   add, sub, min, band (bitwise and), lt, le -> M, select(a, b, m) = m ? b : a on F,
//   selecti on I, loadi, storei, seti, outside(t, s, lo, hi) = (t - s) not in [lo, hi].
template <class V, std::size_t G, bool Masked, bool Constrained, bool Mono>
inline void column(const Column& a)
{
    using F = typename V::F;
    using I = typename V::I;
    using Mk = typename V::M;
    constexpr std::size_t W = V::W;
    constexpr std::size_t B = G * W;
    const std::size_t k = Mono ? 1 : a.channels;
    const F zero = V::set1(0.0f);
    const F inf = V::set1(__builtin_inff());
    const F absmask = V::absmask();
    const I tv = V::seti(a.t);
    F h[G], dg[G], x0[G];
    I sh[G], sd[G];
    float* const dbase = a.d;
    int32_t* const sbase = a.s;
    const float* const ybase = a.y;
    const float* const xbase = a.x;
    const std::size_t rows = a.rows;
    // The G vectors are independent chains (one per W templates): unrolled, they hide the
    // latency of the min-add recurrence along the template.
#pragma GCC unroll 8
    for (std::size_t g = 0; g < G; ++g) {
        h[g] = zero;
        sh[g] = tv;
        dg[g] = zero;
        sd[g] = tv;
        x0[g] = V::load(xbase + g * W);
    }
    for (std::size_t i = 0; i < rows; ++i) {
        float* drow = dbase + i * B;
        int32_t* srow = sbase + i * B;
        const float* yrow = ybase + i * k * B;
#pragma GCC unroll 8
        for (std::size_t g = 0; g < G; ++g) {
            const F v = V::load(drow + g * W);
            const I sv = V::loadi(srow + g * W);
            const Mk c1 = V::lt(v, dg[g]);
            const F m2 = V::min(v, dg[g]);
            const I s2 = V::selecti(sd[g], sv, c1);
            const Mk c2 = V::le(h[g], m2);
            const F best = V::min(m2, h[g]);
            const I s = V::selecti(s2, sh[g], c2);
            F cost;
            if constexpr (Mono) {
                cost = V::band(V::sub(x0[g], V::load(yrow + g * W)), absmask);
            } else {
                cost = V::band(V::sub(V::load(xbase + g * W), V::load(yrow + g * W)), absmask);
                for (std::size_t c = 1; c < k; ++c)
                    cost = V::add(cost, V::band(V::sub(V::load(xbase + c * B + g * W),
                                                       V::load(yrow + c * B + g * W)),
                                                absmask));
            }
            if constexpr (Masked) cost = V::band(cost, V::load(a.mask + i * B + g * W));
            F dn = V::add(best, cost);
            if constexpr (Constrained) {
                const Mk bad = V::outside(tv, s, V::loadi(a.lo + i * B + g * W),
                                         V::loadi(a.hi + i * B + g * W));
                dn = V::select(dn, inf, bad);
            }
            V::store(drow + g * W, dn);
            V::storei(srow + g * W, s);
            dg[g] = v;
            sd[g] = sv;
            h[g] = dn;
            sh[g] = s;
        }
    }
}

template <class V, std::size_t G>
inline Kernels make_kernels()
{
    Kernels k{};
    k.lanes = G * V::W;
    k.fn[0][0][0] = &column<V, G, false, false, false>;
    k.fn[0][0][1] = &column<V, G, false, false, true>;
    k.fn[0][1][0] = &column<V, G, false, true, false>;
    k.fn[0][1][1] = &column<V, G, false, true, true>;
    k.fn[1][0][0] = &column<V, G, true, false, false>;
    k.fn[1][0][1] = &column<V, G, true, false, true>;
    k.fn[1][1][0] = &column<V, G, true, true, false>;
    k.fn[1][1][1] = &column<V, G, true, true, true>;
    return k;
}

}  // namespace niw::dtw::kernel
