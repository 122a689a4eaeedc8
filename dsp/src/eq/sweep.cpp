// Exponential sweeps and their deconvolution (niw/eq/sweep.hpp).
#include "niw/eq/sweep.hpp"

#include <cmath>
#include <stdexcept>

#include "fft.hpp"
#include "niw/eq/spectrum.hpp"

namespace niw::eq {

namespace {

std::size_t sweep_samples(const SweepParams& p) { return static_cast<std::size_t>(std::llround(p.seconds * p.rate_hz)); }

}  // namespace

const char* validate(const SweepParams& p)
{
    if (!(p.rate_hz > 0) || !std::isfinite(p.rate_hz)) return "the sample rate must be positive";
    if (!(p.f1_hz > 0) || !(p.f2_hz > p.f1_hz) || !(p.f2_hz < p.rate_hz / 2))
        return "the sweep needs 0 < f1 < f2 < half the sample rate";
    if (!(p.seconds >= 0.1) || p.seconds > 600) return "the sweep lasts 0.1 to 600 s";
    if (!(p.fade_s >= 0) || p.fade_s * 2 > p.seconds) return "the fades must fit in the sweep";
    return nullptr;
}

std::vector<double> exp_sweep(const SweepParams& p)
{
    if (const char* why = validate(p)) throw std::invalid_argument(why);
    const std::size_t n = sweep_samples(p);
    const double R = std::log(p.f2_hz / p.f1_hz);
    const double T = p.seconds;
    const std::size_t fade = static_cast<std::size_t>(p.fade_s * p.rate_hz);
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) / p.rate_hz;
        double v = std::sin(2.0 * kPi * p.f1_hz * T / R * (std::exp(t * R / T) - 1.0));
        if (i < fade) v *= 0.5 - 0.5 * std::cos(kPi * static_cast<double>(i) / static_cast<double>(fade));
        if (n - 1 - i < fade) v *= 0.5 - 0.5 * std::cos(kPi * static_cast<double>(n - 1 - i) / static_cast<double>(fade));
        x[i] = v;
    }
    return x;
}

std::vector<double> inverse_sweep(const SweepParams& p)
{
    const std::vector<double> x = exp_sweep(p);
    const std::size_t n = x.size();
    const double R = std::log(p.f2_hz / p.f1_hz);
    std::vector<double> inv(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) / p.rate_hz;
        inv[i] = x[n - 1 - i] * std::exp(-t * R / p.seconds);
    }
    // Scale: |X(f) INV(f)| = 1 at the sweep's geometric middle frequency.
    const double f = std::sqrt(p.f1_hz * p.f2_hz);
    const double w = to_omega(f, p.rate_hz);
    std::complex<double> X = 0.0, I = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::complex<double> e = std::polar(1.0, -w * static_cast<double>(i));
        X += x[i] * e;
        I += inv[i] * e;
    }
    const double scale = 1.0 / std::abs(X * I);
    for (double& v : inv) v *= scale;
    return inv;
}

std::vector<double> deconvolve(std::span<const double> recorded, const SweepParams& p, std::size_t ir_samples)
{
    const std::vector<double> x = exp_sweep(p);
    if (recorded.size() < x.size()) throw std::invalid_argument("the recording is shorter than the sweep");
    for (double v : recorded)
        if (!std::isfinite(v)) throw std::invalid_argument("the recording holds a sample that is not a finite number");
    // Y / X, band-limited by a causal second-order Butterworth high-pass at f1 and
    // low-pass at f2 (a zero-phase window would put half of its kernel before t = 0,
    // where it is cut away with the harmonics): Farina's inverse filter made exactly flat.
    std::size_t n = 1;
    while (n < recorded.size() + x.size() + ir_samples) n <<= 1;
    auto Y = detail::rfft(recorded, n);
    const auto X = detail::rfft(x, n);
    double peak = 0.0;
    for (const auto& v : X) peak = std::max(peak, std::norm(v));
    const std::complex<double> j(0.0, 1.0);
    for (std::size_t k = 0; k < Y.size(); ++k) {
        const double hz = static_cast<double>(k) * p.rate_hz / static_cast<double>(n);
        const std::complex<double> sh = j * hz / p.f1_hz, sl = j * hz / p.f2_hz;
        const std::complex<double> w = sh * sh / (sh * sh + std::sqrt(2.0) * sh + 1.0) / (sl * sl + std::sqrt(2.0) * sl + 1.0);
        Y[k] = w * Y[k] * std::conj(X[k]) / ((std::norm(X[k]) + 1e-12 * peak) * static_cast<double>(n));
    }
    const std::vector<double> y = detail::irfft(Y, n);
    // Causal part only: harmonic distortion products land at negative times (the end).
    return std::vector<double>(y.begin(), y.begin() + static_cast<long>(ir_samples));
}

}  // namespace niw::eq
