// FFTW at design time (fft.hpp).
#include "fft.hpp"

#include "niw/io/fftw_lock.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace niw::eq::detail {

namespace {

std::mutex& planner() { return niw::io::fftw_planner_mutex(); }

struct Buffers {
    double* real = nullptr;
    fftw_complex* cplx = nullptr;
    fftw_plan plan = nullptr;
    Buffers(std::size_t n)
        : real(fftw_alloc_real(n)), cplx(fftw_alloc_complex(n / 2 + 1))
    {
        if (!real || !cplx) throw std::bad_alloc();
    }
    ~Buffers()
    {
        if (plan) {
            std::lock_guard<std::mutex> lock(planner());
            fftw_destroy_plan(plan);
        }
        fftw_free(real);
        fftw_free(cplx);
    }
};

}  // namespace

std::vector<std::complex<double>> rfft(std::span<const double> x, std::size_t n)
{
    if (x.size() > n) throw std::invalid_argument("rfft: input longer than the transform");
    Buffers b(n);
    {
        std::lock_guard<std::mutex> lock(planner());
        b.plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), b.real, b.cplx, FFTW_ESTIMATE);
    }
    std::fill(b.real, b.real + n, 0.0);
    std::copy(x.begin(), x.end(), b.real);
    fftw_execute(b.plan);
    std::vector<std::complex<double>> out(n / 2 + 1);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = {b.cplx[k][0], b.cplx[k][1]};
    return out;
}

std::vector<double> irfft(std::span<const std::complex<double>> bins, std::size_t n)
{
    if (bins.size() != n / 2 + 1) throw std::invalid_argument("irfft: n / 2 + 1 bins expected");
    Buffers b(n);
    {
        std::lock_guard<std::mutex> lock(planner());
        b.plan = fftw_plan_dft_c2r_1d(static_cast<int>(n), b.cplx, b.real, FFTW_ESTIMATE);
    }
    for (std::size_t k = 0; k < bins.size(); ++k) {
        b.cplx[k][0] = bins[k].real();
        b.cplx[k][1] = bins[k].imag();
    }
    fftw_execute(b.plan);
    return std::vector<double>(b.real, b.real + n);
}

std::vector<double> convolve(std::span<const double> a, std::span<const double> b)
{
    if (a.empty() || b.empty()) return {};
    const std::size_t len = a.size() + b.size() - 1;
    std::size_t n = 1;
    while (n < len) n <<= 1;
    auto fa = rfft(a, n);
    const auto fb = rfft(b, n);
    for (std::size_t k = 0; k < fa.size(); ++k) fa[k] *= fb[k] / static_cast<double>(n);
    auto y = irfft(fa, n);
    y.resize(len);
    return y;
}

}  // namespace niw::eq::detail
