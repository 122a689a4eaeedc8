// FFTW plans and buffers (fft.hpp).
#include "fft.hpp"

#include "niw/io/fftw_lock.hpp"

#include <algorithm>
#include <new>

namespace niw::pavement::fft {

std::mutex& planner_mutex() { return niw::io::fftw_planner_mutex(); }

std::size_t good_size(std::size_t n)
{
    for (std::size_t m = std::max<std::size_t>(n, 1);; ++m) {
        std::size_t r = m;
        for (std::size_t p : {2u, 3u, 5u})
            while (r % p == 0) r /= p;
        if (r == 1) return m;
    }
}

Forward::Forward(std::size_t n) : n_(n)
{
    in_ = fftw_alloc_real(n);
    out_ = fftw_alloc_complex(n / 2 + 1);
    if (!in_ || !out_) {
        fftw_free(in_);
        fftw_free(out_);
        throw std::bad_alloc();
    }
    std::fill(in_, in_ + n, 0.0);
    std::lock_guard<std::mutex> lock(planner_mutex());
    plan_ = fftw_plan_dft_r2c_1d(static_cast<int>(n), in_, out_, FFTW_ESTIMATE);
}

Forward::~Forward()
{
    {
        std::lock_guard<std::mutex> lock(planner_mutex());
        fftw_destroy_plan(plan_);
    }
    fftw_free(in_);
    fftw_free(out_);
}

Inverse::Inverse(std::size_t n) : n_(n)
{
    in_ = fftw_alloc_complex(n / 2 + 1);
    out_ = fftw_alloc_real(n);
    if (!in_ || !out_) {
        fftw_free(in_);
        fftw_free(out_);
        throw std::bad_alloc();
    }
    std::fill(out_, out_ + n, 0.0);
    for (std::size_t k = 0; k <= n / 2; ++k) in_[k][0] = in_[k][1] = 0.0;
    std::lock_guard<std::mutex> lock(planner_mutex());
    plan_ = fftw_plan_dft_c2r_1d(static_cast<int>(n), in_, out_, FFTW_ESTIMATE);
}

Inverse::~Inverse()
{
    {
        std::lock_guard<std::mutex> lock(planner_mutex());
        fftw_destroy_plan(plan_);
    }
    fftw_free(in_);
    fftw_free(out_);
}

}  // namespace niw::pavement::fft
