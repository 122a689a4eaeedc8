// Frequency warping for the warped filter-bank equaliser (seed section 4; Löllmann and
// Vary 2007): every unit delay of a filter replaced by the first-order allpass
// D(z) = (z^-1 - lambda) / (1 - lambda z^-1), so that a filter designed on a uniform grid
// acts on the warped frequency axis. The Bark-matched coefficient is Smith and Abel's
// formula ("Bark and ERB bilinear transforms", IEEE TSAP 7(6), 1999, eq. 26).
#pragma once

#include <complex>

namespace niw::eq {

// lambda = 1.0674 sqrt(2/pi atan(0.06583 fs/1000)) - 0.1916 (fs in Hz). 0.766 at 48 kHz.
double bark_warp(double rate_hz);

// The warping coefficient that maps `hz` onto the warped frequency `warped_fraction` * pi
// (0 < warped_fraction < 1): a bank whose resolution is spent on a band below `hz` (the
// vibrotactile band) rather than on the ear's scale.
double warp_for(double rate_hz, double hz, double warped_fraction);

// Warped frequency (rad/sample) seen by a filter in the allpass domain at the true
// frequency omega (rad/sample): the negated phase of D(e^{j omega}).
double warp_frequency(double omega, double lambda);
// The inverse map (the same formula with -lambda).
double unwarp_frequency(double warped, double lambda);
// d(warped)/d(omega): how many times finer the warped bank resolves near omega.
double warp_slope(double omega, double lambda);

// D(e^{j omega}).
std::complex<double> allpass_response(double omega, double lambda);

// Why a coefficient is refused (|lambda| >= 1 makes the allpass unstable; not finite), or
// nullptr.
const char* validate_warp(double lambda);

}  // namespace niw::eq
