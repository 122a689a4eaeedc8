// Responses, band grids and the deviation and delay figures (niw/eq/spectrum.hpp).
#include "niw/eq/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fft.hpp"
#include "niw/eq/warp.hpp"

namespace niw::eq {

Spectrum::Spectrum(std::span<const double> ir, double rate_hz, std::size_t min_fft) : rate_hz_(rate_hz)
{
    if (ir.empty()) throw std::invalid_argument("empty impulse response");
    n_ = 1;
    while (n_ < min_fft || n_ < 8 * ir.size()) n_ <<= 1;
    bins_ = detail::rfft(ir, n_);
}

std::complex<double> Spectrum::at(double omega) const
{
    // Fold onto [0, pi]: the response of a real filter is Hermitian.
    double w = std::fmod(std::fabs(omega), 2.0 * kPi);
    const bool conj = (omega < 0) != (w > kPi);
    if (w > kPi) w = 2.0 * kPi - w;
    const double pos = w / (2.0 * kPi) * static_cast<double>(n_);
    const std::size_t k = std::min(static_cast<std::size_t>(pos), bins_.size() - 2);
    const double f = pos - static_cast<double>(k);
    const std::complex<double> v = bins_[k] * (1.0 - f) + bins_[k + 1] * f;
    return conj ? std::conj(v) : v;
}

std::vector<double> log_grid_hz(double lo_hz, double hi_hz, int points)
{
    std::vector<double> f(static_cast<std::size_t>(points));
    for (int i = 0; i < points; ++i)
        f[static_cast<std::size_t>(i)] =
            points == 1 ? lo_hz : lo_hz * std::pow(hi_hz / lo_hz, static_cast<double>(i) / (points - 1));
    return f;
}

Deviation band_deviation(const std::function<std::complex<double>(double)>& response, double rate_hz, double lo_hz,
                         double hi_hz)
{
    Deviation d;
    d.max_db = -1e300;
    d.min_db = 1e300;
    double sum = 0.0;
    const auto grid = log_grid_hz(lo_hz, hi_hz, kBandGridPoints);
    for (double f : grid) {
        const double db = 20.0 * std::log10(std::max(std::abs(response(to_omega(f, rate_hz))), 1e-30));
        d.max_db = std::max(d.max_db, db);
        d.min_db = std::min(d.min_db, db);
        sum += db;
    }
    d.mean_db = sum / static_cast<double>(grid.size());
    return d;
}

double group_delay(const std::function<std::complex<double>(double)>& response, double omega)
{
    const double h = 1e-5;
    const std::complex<double> a = response(omega - h), b = response(omega + h);
    return -std::arg(b / a) / (2.0 * h);
}

BandDelay band_delay(const std::function<std::complex<double>(double)>& response, double rate_hz, double lo_hz,
                     double hi_hz)
{
    BandDelay d;
    d.max_samples = -1e300;
    double sum = 0.0;
    const auto grid = log_grid_hz(lo_hz, hi_hz, kBandGridPoints);
    for (double f : grid) {
        const double g = group_delay(response, to_omega(f, rate_hz));
        sum += g;
        d.max_samples = std::max(d.max_samples, g);
    }
    d.mean_samples = sum / static_cast<double>(grid.size());
    return d;
}

std::complex<double> fir_response(std::span<const double> taps, double omega)
{
    // Horner in z^-1.
    const std::complex<double> zi = std::polar(1.0, -omega);
    std::complex<double> acc = 0.0;
    for (std::size_t k = taps.size(); k-- > 0;) acc = acc * zi + taps[k];
    return acc;
}

std::complex<double> warped_fir_response(std::span<const double> taps, double lambda, double omega)
{
    const std::complex<double> d = allpass_response(omega, lambda);
    std::complex<double> acc = 0.0;
    for (std::size_t k = taps.size(); k-- > 0;) acc = acc * d + taps[k];
    return acc;
}

}  // namespace niw::eq
