// FFTW for the pavement localizer: aligned buffers, one-dimensional real transforms with
// their own buffers, and the one lock that serialises FFTW's planner (the planner is not
// thread-safe; fftw_execute on distinct plans is). Plans use FFTW_ESTIMATE: the same sizes
// give the same plan on every run, so the CLI and the Pd object compute the same numbers.
#pragma once

#include <fftw3.h>

#include <complex>
#include <cstddef>
#include <mutex>

namespace niw::pavement::fft {

std::mutex& planner_mutex();

// Smallest n' >= n whose only prime factors are 2, 3 and 5 (FFTW's fast sizes).
std::size_t good_size(std::size_t n);

// r2c of size n: load in(), run(), read out() (n / 2 + 1 bins, unnormalised).
class Forward {
public:
    explicit Forward(std::size_t n);
    ~Forward();
    Forward(const Forward&) = delete;
    Forward& operator=(const Forward&) = delete;
    double* in() { return in_; }
    std::complex<double>* out() { return reinterpret_cast<std::complex<double>*>(out_); }
    void run() { fftw_execute(plan_); }
    std::size_t size() const { return n_; }

private:
    std::size_t n_;
    double* in_;
    fftw_complex* out_;
    fftw_plan plan_;
};

// c2r of size n: load in() (n / 2 + 1 bins; run() destroys them), run(), read out():
// out[j] = sum_k in[k] e^{2 pi i k j / n} over the Hermitian-extended spectrum.
class Inverse {
public:
    explicit Inverse(std::size_t n);
    ~Inverse();
    Inverse(const Inverse&) = delete;
    Inverse& operator=(const Inverse&) = delete;
    std::complex<double>* in() { return reinterpret_cast<std::complex<double>*>(in_); }
    const double* out() const { return out_; }
    void run() { fftw_execute(plan_); }
    std::size_t size() const { return n_; }

private:
    std::size_t n_;
    fftw_complex* in_;
    double* out_;
    fftw_plan plan_;
};

}  // namespace niw::pavement::fft
