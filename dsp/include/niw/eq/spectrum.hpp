// Frequency responses for the equaliser designs and their checks (seed section 4): a
// measured impulse response's response anywhere on the unit circle (a zero-padded FFT,
// interpolated), log-spaced band grids, and the in-band deviation and delay figures that
// `niw eq design` prints and the tests assert.
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

namespace niw::eq {

inline constexpr double kPi = 3.14159265358979323846;

// Hz <-> rad/sample.
inline double to_omega(double hz, double rate_hz) { return 2.0 * kPi * hz / rate_hz; }
inline double to_hz(double omega, double rate_hz) { return omega * rate_hz / (2.0 * kPi); }

class Spectrum {
public:
    // The response of `ir` at rate_hz, zero-padded to at least 8 times its length (and at
    // least min_fft points, a power of two) so that linear interpolation between bins is
    // accurate to well under 0.1 dB.
    Spectrum(std::span<const double> ir, double rate_hz, std::size_t min_fft = std::size_t{1} << 16);

    std::complex<double> at(double omega) const;
    double rate_hz() const { return rate_hz_; }
    // The FFT itself: bins()[k] at omega = 2 pi k / fft_size(), k = 0 .. fft_size() / 2.
    std::span<const std::complex<double>> bins() const { return bins_; }
    std::size_t fft_size() const { return n_; }

private:
    double rate_hz_;
    std::size_t n_;
    std::vector<std::complex<double>> bins_;
};

// `points` frequencies log-spaced from lo_hz to hi_hz inclusive.
std::vector<double> log_grid_hz(double lo_hz, double hi_hz, int points);

// The spread of a magnitude response over a band, in dB. The figure quoted everywhere
// is plus_minus(): half of max - min, i.e. the response lies within +-plus_minus() dB
// of the middle of its range.
struct Deviation {
    double max_db = 0.0;
    double min_db = 0.0;
    double mean_db = 0.0;  // mean over the log grid
    double peak_to_peak() const { return max_db - min_db; }
    double plus_minus() const { return 0.5 * (max_db - min_db); }
};

// The number of grid points the band checks use (log-spaced, 20-800 Hz: 6 per third of an
// octave and more).
inline constexpr int kBandGridPoints = 400;

// Deviation of |response| over [lo_hz, hi_hz] on a log grid of kBandGridPoints.
Deviation band_deviation(const std::function<std::complex<double>(double omega)>& response, double rate_hz,
                         double lo_hz, double hi_hz);

// Group delay (samples) of a response at omega, by a central phase difference.
double group_delay(const std::function<std::complex<double>(double omega)>& response, double omega);

// Mean and largest group delay (samples) over [lo_hz, hi_hz] on the same log grid.
struct BandDelay {
    double mean_samples = 0.0;
    double max_samples = 0.0;
};
BandDelay band_delay(const std::function<std::complex<double>(double omega)>& response, double rate_hz,
                     double lo_hz, double hi_hz);

// Responses of the filter forms the designs produce.
std::complex<double> fir_response(std::span<const double> taps, double omega);
// A FIR whose unit delays are allpasses D(z) (niw/eq/warp.hpp); lambda = 0 is fir_response.
std::complex<double> warped_fir_response(std::span<const double> taps, double lambda, double omega);

}  // namespace niw::eq
