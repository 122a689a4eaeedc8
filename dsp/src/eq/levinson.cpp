// Levinson recursions (levinson.hpp).
#include "levinson.hpp"

#include <cmath>
#include <stdexcept>

namespace niw::eq::detail {

double levinson_durbin(std::span<const double> r, std::vector<double>& a)
{
    const std::size_t p = r.size() - 1;
    if (r.empty() || !(r[0] > 0)) throw std::invalid_argument("linear prediction: zero energy");
    a.assign(p + 1, 0.0);
    a[0] = 1.0;
    std::vector<double> prev(p + 1, 0.0);
    double err = r[0];
    for (std::size_t i = 1; i <= p; ++i) {
        double acc = r[i];
        for (std::size_t j = 1; j < i; ++j) acc += a[j] * r[i - j];
        const double k = -acc / err;
        if (!(std::fabs(k) < 1.0)) throw std::invalid_argument("linear prediction: the autocorrelation is not positive definite");
        prev = a;
        for (std::size_t j = 1; j < i; ++j) a[j] = prev[j] + k * prev[i - j];
        a[i] = k;
        err *= 1.0 - k * k;
    }
    return err;
}

std::vector<double> toeplitz_solve(std::span<const double> t, std::span<const double> b)
{
    // Levinson's algorithm: forward vectors f (T_i f = e_1) grown with the solution x.
    const std::size_t n = t.size();
    if (n == 0 || b.size() != n) throw std::invalid_argument("toeplitz_solve: sizes");
    if (!(t[0] > 0)) throw std::invalid_argument("toeplitz_solve: not positive definite");
    std::vector<double> f(n, 0.0), x(n, 0.0), nf(n, 0.0);
    f[0] = 1.0 / t[0];
    x[0] = b[0] / t[0];
    for (std::size_t i = 1; i < n; ++i) {
        // The error of the grown forward vector [f; 0] in its last row.
        double ef = 0.0;
        for (std::size_t j = 0; j < i; ++j) ef += t[i - j] * f[j];
        const double denom = 1.0 - ef * ef;
        if (!(denom > 1e-300)) throw std::invalid_argument("toeplitz_solve: not positive definite");
        // Symmetric T: the backward vector is f reversed.
        for (std::size_t j = 0; j <= i; ++j) {
            const double fj = j < i ? f[j] : 0.0;
            const double bj = j > 0 ? f[i - j] : 0.0;
            nf[j] = (fj - ef * bj) / denom;
        }
        for (std::size_t j = 0; j <= i; ++j) f[j] = nf[j];
        double ex = 0.0;
        for (std::size_t j = 0; j < i; ++j) ex += t[i - j] * x[j];
        const double c = b[i] - ex;
        // The backward vector of size i+1 is f reversed.
        for (std::size_t j = 0; j <= i; ++j) x[j] += c * f[i - j];
    }
    for (double v : x)
        if (!std::isfinite(v)) throw std::invalid_argument("toeplitz_solve: not positive definite");
    return x;
}

}  // namespace niw::eq::detail
