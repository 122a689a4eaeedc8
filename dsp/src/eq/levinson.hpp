// Levinson recursions for the equaliser designs (internal to dsp/src/eq): the
// Levinson-Durbin recursion of linear prediction (autocorrelation -> minimum-phase
// predictor), and Levinson's solution of a symmetric positive-definite Toeplitz system
// (the normal equations of the least-squares FIR fits). Both O(n^2), in double.
#pragma once

#include <span>
#include <vector>

namespace niw::eq::detail {

// r[0..p] -> a[0..p] with a[0] = 1, the predictor A(z) = sum a_k z^-k minimising the
// prediction error; returns that error (r[0] times the product of 1 - k_i^2). A is
// minimum phase when r is a positive-definite autocorrelation. Throws
// std::invalid_argument when r[0] <= 0 or a reflection coefficient reaches 1.
double levinson_durbin(std::span<const double> r, std::vector<double>& a);

// Solves T x = b, T the symmetric Toeplitz matrix with first column t (t.size() ==
// b.size()). Throws std::invalid_argument when T is not positive definite.
std::vector<double> toeplitz_solve(std::span<const double> t, std::span<const double> b);

}  // namespace niw::eq::detail
