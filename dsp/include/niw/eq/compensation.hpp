// Static compensation of a tile's measured response (seed section 4), the four designs
// `niw eq design` offers, all scaled to 0 dB mean gain over the band (they correct the
// shape, not the level) and checked on the same log grid:
//
//   fir           a FIR of order N (seed: 14) fitted to the inverse of the tile's response
//                 over the band: regularised least squares after Kirkeby and Nelson
//                 ("Digital filter design for inversion problems in sound reproduction",
//                 JAES 47(7/8), 1999): minimise sum_k w_k |H C - e^{-j w d}|^2 + beta_k |C|^2
//                 with w_k per octave in band and 0 out of it, beta_k small in band (it caps
//                 the boost) and large out of it; the modelling delay d that fits best.
//   inverse       a FIR model of order N of the tile (least squares over the band, with the
//                 tile's bulk delay taken out), its zeros outside the unit circle reflected
//                 inside (same magnitude, minimum phase), and 1/model as an all-pole cascade.
//                 Refused when a pole would sit at radius > stable_radius (0.999 by default:
//                 a pole there rings with a time constant of 1000 samples, 21 ms at 48 kHz);
//                 that margin is what "stable" means here.
//   fbe           the filter-bank equaliser (niw/eq/filterbank.hpp) with least-squares
//                 subband gains for the regularised inverse magnitude; warp 0 is uniform.
//   fbe-lowdelay  the same gains through the minimum-phase low-delay bank.
#pragma once

#include <complex>
#include <span>
#include <string>
#include <vector>

#include "niw/eq/filterbank.hpp"
#include "niw/eq/sos.hpp"
#include "niw/eq/spectrum.hpp"

namespace niw::eq {

enum class Method { fir, inverse, fbe, fbe_lowdelay };
const char* method_name(Method m);
// "fir", "inverse", "fbe", "fbe-lowdelay"; false for anything else.
bool parse_method(const std::string& text, Method& m);

struct DesignOptions {
    Method method = Method::fbe_lowdelay;
    double lo_hz = 20.0, hi_hz = 800.0;  // the band (seed: the vibrotactile band)
    int order = 14;                      // fir and inverse: FIR order (order + 1 taps)
    double max_boost_db = 20.0;          // in-band regularisation: no more boost than this
    double out_of_band = 1e-2;           // fir: weight of the compensation's energy out of band
    double stable_radius = 0.999;        // inverse: largest pole radius accepted
    FbeConfig fbe;                       // fbe methods: bands, warp, low-delay order
};

// The defaults above with the Bark-matched 32-band bank for the rate (the core's
// default bank, default_fbe_config).
DesignOptions default_design_options(double rate_hz);
// What `niw eq design` uses by default: a bank matched to the band instead of the ear,
// 64 bands with the band's upper edge at 0.8 of the warped axis (warp_for; 0.9665 for
// 800 Hz at 48 kHz). Bark warping spends most of its bands above the vibrotactile band
// (4 of 32 below 800 Hz at 48 kHz) and cannot follow a tile's modes there.
inline constexpr int kBandDesignBands = 64;
inline constexpr double kBandWarpFraction = 0.8;
DesignOptions band_design_options(double rate_hz, double lo_hz, double hi_hz);
// Why the options are refused, or "".
std::string check_options(const DesignOptions& o, double rate_hz);

struct Compensation {
    Method method = Method::fir;
    double rate_hz = 0.0;
    double warp = 0.0;                 // the taps' allpass coefficient (0: plain FIR)
    std::vector<double> taps;          // fir, fbe, fbe-lowdelay
    SosFilter sos;                     // inverse
    std::vector<double> model;         // inverse: the tile's FIR model (before reflection)
    int reflected_zeros = 0;           // inverse
    FbeConfig fbe;                     // fbe methods
    std::vector<double> gains;         // fbe methods: the subband gains
    int modelling_delay = 0;           // fir: d (samples); inverse: the bulk delay taken out

    std::complex<double> response(double omega) const;
    // The compensation's own impulse response: the taps of a FIR; a recursive or warped
    // one until its tail is 120 dB under its energy (at most max_samples).
    std::vector<double> impulse_response(std::size_t max_samples) const;
};

// Throws std::invalid_argument with a one-line reason (bad options, a response with no
// energy in the band, an inverse that would be unstable).
Compensation design_compensation(const Spectrum& tile, const DesignOptions& options);

// The tile's geometric-mean magnitude over the band (the level the designs normalise to).
double band_level(const Spectrum& tile, double lo_hz, double hi_hz);

struct Figures {
    Deviation before;  // the tile alone (shape; level removed)
    Deviation after;   // tile times compensation
    // The added delay (samples): how much later the compensated tile's in-band response
    // arrives than the tile's own, as the lag of the peak of their cross-correlation
    // (both band-limited to the band with third-octave raised-cosine edges). A linear-
    // phase FIR of delay d adds d; a minimum-phase equaliser adds what it must.
    double added_delay = 0.0;
    BandDelay group;   // the compensation's group delay over the band, samples
};
Figures evaluate(const Spectrum& tile, const Compensation& c, double lo_hz, double hi_hz);

}  // namespace niw::eq
