// The filter-bank equaliser (FBE) of seed section 4, after Löllmann and Vary, "Uniform and
// warped low delay filter-banks for speech enhancement", Speech Communication 49(7-8),
// 2007. K subband gains W_i (band i centred on the warped frequency pi i / (K - 1), DC to
// Nyquist; M = 2 (K - 1) DFT channels) become ONE time-domain filter through the
// generalised DFT of the prototype h (a Hann window of M + 1 taps, h(M/2) = 1):
//
//   h_s(n) = h(n) / M * sum_{i=0}^{M-1} W_i exp(j 2 pi i (n - M/2) / M),   W_{M-i} = W_i,
//
// whose response is the gains interpolated between the band centres (all W_i = 1 gives
// a pure delay of M/2). Uniform: h_s is an ordinary FIR (warp 0). Warped: its unit delays
// are allpasses (niw/eq/warp.hpp), so the bands follow the warped axis (Bark-matched by
// default, Smith and Abel's formula). Low-delay: the FBE's linear-phase (in the warped
// domain) response |R| is replaced by a minimum-phase warped FIR of order p with the same
// magnitude: warped linear prediction of 1/|R|^2 by Levinson-Durbin gives A(z~) with
// sigma^2 / |A|^2 ~ 1/|R|^2, and the equaliser is A(z~) / sigma (minimum phase, so its
// delay is that of a few low-order sections rather than M/2 warped samples). Gains are
// linear amplitude factors.
#pragma once

#include <complex>
#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "niw/eq/warped_fir.hpp"

namespace niw::eq {

struct FbeConfig {
    int bands = 32;          // K gains, DC .. Nyquist
    double warp = 0.0;       // allpass coefficient; 0 = the uniform FBE
    bool low_delay = false;  // the minimum-phase version
    int order = 0;           // the low-delay predictor's order p; 0 = bands
    int prototype_span = 2;  // the prototype has span * M + 1 taps (1 or 2)
};

inline constexpr int kMaxBands = 257;
inline constexpr int kMaxLowDelayOrder = 512;

// bands 32, the Bark-matched warp for the rate, linear phase.
FbeConfig default_fbe_config(double rate_hz);
// Why a configuration is refused (bands out of 2..257, |warp| >= 1, order out of range),
// or nullptr.
const char* validate(const FbeConfig& config);

// The number of taps of the bank's time-domain filter: M + 1, or p + 1 for low delay.
std::size_t fbe_tap_count(const FbeConfig& config);
// Band centres in Hz, on the true axis (the warped centres pi i / (K-1) unwarped).
std::vector<double> band_centres_hz(const FbeConfig& config, double rate_hz);

// The bank's zero-phase response in the warped domain, R(w~) = sum_i W_i K_i(w~), at the
// warped frequency w~ (rad/sample). The full response at the true frequency w is
// exp(-j w~ M/2) R(w~(w)) for the linear-phase bank.
double fbe_zero_phase_response(const FbeConfig& config, std::span<const double> gains, double warped);

// The bank's time-domain filter for a set of gains (gains.size() == bands; finite, >= 0,
// not all 0): the GDFT taps h_s, or the low-delay minimum-phase taps. Throws
// std::invalid_argument with a one-line reason.
std::vector<double> fbe_taps(const FbeConfig& config, std::span<const double> gains);
// Why a gains list is refused, or "" when it is fine.
std::string check_gains(const FbeConfig& config, std::span<const double> gains);

// Least-squares gains whose bank response follows `target` (a positive magnitude, as a
// function of the true frequency in rad/sample), with relative (dB-like) error weighted
// by `weight` (>= 0, same argument), on a uniform grid of the warped axis.
std::vector<double> fit_gains(const FbeConfig& config, const std::function<double(double)>& target,
                              const std::function<double(double)>& weight);

// The run-time equaliser: one channel, gains set at message time (the taps are
// recomputed then, which may allocate), reached over a ramp without clicks; process()
// per block, allocation-free.
class FilterBankEqualiser {
public:
    // Unity gains. ramp_s: how long the taps take to reach new gains (default 20 ms).
    // Throws std::invalid_argument with validate()'s reason.
    FilterBankEqualiser(double rate_hz, const FbeConfig& config, double ramp_s = 0.02);

    // A new structure (bands, warp, low delay, order): the filter restarts (state
    // cleared); the gains stay when the band count does, else they become 1. Throws
    // std::invalid_argument and keeps the old structure when refused.
    void configure(const FbeConfig& config);
    // New gains (bands() of them, linear). Throws std::invalid_argument with a one-line
    // reason and keeps the previous gains and filter when refused.
    void set_gains(std::span<const double> gains);

    // See WarpedFir::process (returns the non-finite input samples taken as 0).
    std::size_t process(const float* in, float* out, std::size_t n) noexcept { return fir_.process(in, out, n); }
    void reset() { fir_.reset(); }

    const FbeConfig& config() const { return config_; }
    int bands() const { return config_.bands; }
    double rate_hz() const { return rate_hz_; }
    std::span<const double> gains() const { return gains_; }
    std::span<const double> taps() const { return taps_; }
    // The response of the filter the gains asked for, at omega (rad/sample).
    std::complex<double> response(double omega) const;

private:
    double rate_hz_;
    double ramp_s_;
    FbeConfig config_;
    std::vector<double> gains_, taps_;
    WarpedFir fir_;
};

// Many channels (the floor's tiles) of one bank structure, each with its own gains, run
// in lockstep four channels per SSE vector (WarpedFirBank). Channel c gives the samples a
// FilterBankEqualiser with the same gains gives, ramps included.
class FilterBankEqualiserBank {
public:
    // Unity gains on every channel. Throws std::invalid_argument (validate()'s reason, or
    // channels out of 1..kMaxChannels).
    FilterBankEqualiserBank(double rate_hz, const FbeConfig& config, int channels, double ramp_s = 0.02);
    static constexpr int kMaxChannels = 256;

    // As FilterBankEqualiser::configure, for every channel.
    void configure(const FbeConfig& config);
    // One channel's new gains (bands() of them, linear), ramped. Throws
    // std::invalid_argument and keeps that channel's gains and filter when refused.
    void set_gains(int channel, std::span<const double> gains);

    // in[c], out[c]: n samples of channel c. Returns the non-finite input samples taken as 0.
    std::size_t process(const float* const* in, float* const* out, std::size_t n) noexcept
    {
        return bank_->process(in, out, n);
    }
    void reset() { bank_->reset(); }

    int channels() const { return channels_; }
    const FbeConfig& config() const { return config_; }
    int bands() const { return config_.bands; }
    double rate_hz() const { return rate_hz_; }
    std::span<const double> gains(int channel) const { return gains_[static_cast<std::size_t>(channel)]; }
    std::size_t tap_count() const { return fbe_tap_count(config_); }
    bool ramping() const { return bank_->ramping(); }

private:
    double rate_hz_, ramp_s_;
    FbeConfig config_;
    int channels_;
    std::vector<std::vector<double>> gains_;
    std::unique_ptr<WarpedFirBank> bank_;
};

}  // namespace niw::eq
