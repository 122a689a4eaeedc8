// Measuring a tile (seed section 4): the exponential sine sweep and its deconvolution
// into an impulse response by the inverse-filter method of Farina ("Simultaneous
// measurement of impulse response and distortion with a swept-sine technique", AES 108th
// convention, 2000). The sweep x(t) = sin(2 pi f1 T / R (e^{t R / T} - 1)), R = ln(f2/f1),
// spends equal time per octave; its inverse is x reversed in time with a -6 dB/octave
// envelope e^{-t R / T}, scaled so that sweep * inverse is a unit impulse at the
// sweep's last sample over f1..f2. deconvolve() applies that inverse with its residual
// ripple removed, i.e. divides the recording's spectrum by the sweep's, band-limited by a
// causal second-order Butterworth high-pass at f1 and low-pass at f2 (so the response
// stays causal; -0.02 dB two octaves inside either edge); harmonic distortion lands at
// negative times and is cut away with them.
#pragma once

#include <span>
#include <vector>

namespace niw::eq {

struct SweepParams {
    double rate_hz = 48000.0;
    double f1_hz = 10.0;
    double f2_hz = 2000.0;
    double seconds = 5.0;
    double fade_s = 0.01;  // half-Hann fade in and out
};

// Why parameters are refused (0 < f1 < f2 < rate/2, at least 0.1 s), or nullptr.
const char* validate(const SweepParams& p);

std::vector<double> exp_sweep(const SweepParams& p);
std::vector<double> inverse_sweep(const SweepParams& p);

// The impulse response (ir_samples long) of a system whose response to exp_sweep(p) was
// `recorded` (sampled at p.rate_hz from the sweep's first sample; longer than the sweep
// by the system's ring-down). Throws std::invalid_argument for bad parameters or a
// recording shorter than the sweep.
std::vector<double> deconvolve(std::span<const double> recorded, const SweepParams& p, std::size_t ir_samples);

}  // namespace niw::eq
