// Second-order-section cascades (niw/eq/sos.hpp).
#include "niw/eq/sos.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "denormals.hpp"

namespace niw::eq {

std::complex<double> SosFilter::response(double omega) const
{
    const std::complex<double> zi = std::polar(1.0, -omega), zi2 = zi * zi;
    std::complex<double> h = gain;
    for (const Biquad& b : sections) h *= (b.b0 + b.b1 * zi + b.b2 * zi2) / (1.0 + b.a1 * zi + b.a2 * zi2);
    return h;
}

double SosFilter::max_pole_radius() const
{
    double r = 0.0;
    for (const Biquad& b : sections) {
        // Roots of z^2 + a1 z + a2.
        const std::complex<double> disc = std::sqrt(std::complex<double>(b.a1 * b.a1 - 4.0 * b.a2));
        r = std::max({r, std::abs((-b.a1 + disc) / 2.0), std::abs((-b.a1 - disc) / 2.0)});
    }
    return r;
}

SosCascade::SosCascade(std::size_t max_sections) : s_(max_sections), z1_(max_sections, 0.0), z2_(max_sections, 0.0) {}

void SosCascade::set(const SosFilter& f)
{
    if (f.sections.size() > s_.size()) throw std::invalid_argument("too many sections");
    if (!std::isfinite(f.gain)) throw std::invalid_argument("the gain must be finite");
    for (const Biquad& b : f.sections)
        if (!std::isfinite(b.b0 + b.b1 + b.b2 + b.a1 + b.a2)) throw std::invalid_argument("coefficients must be finite");
    if (f.max_pole_radius() >= 1.0) throw std::invalid_argument("a pole on or outside the unit circle: unstable");
    std::copy(f.sections.begin(), f.sections.end(), s_.begin());
    for (std::size_t i = f.sections.size(); i < used_; ++i) z1_[i] = z2_[i] = 0.0;
    used_ = f.sections.size();
    gain_ = f.gain;
}

void SosCascade::reset()
{
    std::fill(z1_.begin(), z1_.end(), 0.0);
    std::fill(z2_.begin(), z2_.end(), 0.0);
}

std::size_t SosCascade::process(const float* in, float* out, std::size_t n) noexcept
{
    detail::NoDenormals guard;
    std::size_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double x = in[i];
        if (!std::isfinite(x)) {
            x = 0.0;
            ++bad;
        }
        x *= gain_;
        for (std::size_t k = 0; k < used_; ++k) {
            const Biquad& b = s_[k];
            const double y = b.b0 * x + z1_[k];
            z1_[k] = b.b1 * x - b.a1 * y + z2_[k];
            z2_[k] = b.b2 * x - b.a2 * y;
            x = y;
        }
        out[i] = static_cast<float>(x);
    }
    return bad;
}

}  // namespace niw::eq
