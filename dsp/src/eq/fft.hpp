// One-dimensional real FFTs for the equaliser designs (internal to dsp/src/eq), made and
// run at design time only. FFTW's planner is not thread-safe: plans are made under one
// lock; FFTW_ESTIMATE, so the same sizes give the same numbers on every run.
#pragma once

#include <complex>
#include <span>
#include <vector>

namespace niw::eq::detail {

// The n / 2 + 1 bins of the DFT of x zero-padded to n (unnormalised).
std::vector<std::complex<double>> rfft(std::span<const double> x, std::size_t n);
// x[j] = sum_k X[k] e^{2 pi i k j / n} over the Hermitian extension of the n / 2 + 1 bins
// (unnormalised).
std::vector<double> irfft(std::span<const std::complex<double>> bins, std::size_t n);
// Linear convolution of a and b by FFT.
std::vector<double> convolve(std::span<const double> a, std::span<const double> b);

}  // namespace niw::eq::detail
