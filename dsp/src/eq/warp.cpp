// Allpass frequency warping (niw/eq/warp.hpp).
#include "niw/eq/warp.hpp"

#include <cmath>
#include <numbers>

namespace niw::eq {

double bark_warp(double rate_hz)
{
    return 1.0674 * std::sqrt(2.0 / std::numbers::pi * std::atan(0.06583 * rate_hz / 1000.0)) - 0.1916;
}

double warp_frequency(double omega, double lambda)
{
    return omega + 2.0 * std::atan2(lambda * std::sin(omega), 1.0 - lambda * std::cos(omega));
}

double unwarp_frequency(double warped, double lambda) { return warp_frequency(warped, -lambda); }

double warp_slope(double omega, double lambda)
{
    return (1.0 - lambda * lambda) / (1.0 - 2.0 * lambda * std::cos(omega) + lambda * lambda);
}

double warp_for(double rate_hz, double hz, double warped_fraction)
{
    // warp_frequency grows with lambda at a fixed omega: bisection on (-1, 1).
    const double omega = 2.0 * std::numbers::pi * hz / rate_hz;
    const double target = warped_fraction * std::numbers::pi;
    double lo = -0.999, hi = 0.999;
    for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        (warp_frequency(omega, mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

std::complex<double> allpass_response(double omega, double lambda)
{
    const std::complex<double> zi = std::polar(1.0, -omega);
    return (zi - lambda) / (1.0 - lambda * zi);
}

const char* validate_warp(double lambda)
{
    if (!std::isfinite(lambda)) return "warp must be a finite number";
    if (std::fabs(lambda) >= 1.0) return "|warp| must be below 1 (the allpass is unstable at |warp| >= 1)";
    return nullptr;
}

}  // namespace niw::eq
