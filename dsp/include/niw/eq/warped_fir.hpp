// The run-time filter of every equaliser the designs produce (seed section 4): a FIR
// whose unit delays are the allpass D(z) = (z^-1 - lambda) / (1 - lambda z^-1) (Löllmann
// and Vary 2007; lambda = 0 is a plain FIR). Taps change at a control rate without clicks:
// every tap moves from where it is to its new value over a ramp, in short equal steps
// (kRampStepSamples), on the same allpass chain (no second filter, no state jump), so
// the output's sample-to-sample jump stays bounded by the signal's own. process()
// allocates nothing, flushes denormals, and gives the same samples whatever the block
// sizes.
//
// WarpedFir is one channel; WarpedFirBank runs many channels (one tile each) in lockstep,
// four channels per SSE vector, for the floor's 36 outputs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace niw::eq {

class WarpedFir {
public:
    // Room for up to max_taps taps (set_taps never allocates); the ramp lasts
    // ramp_samples (0: taps jump). Throws std::invalid_argument for |lambda| >= 1.
    WarpedFir(std::size_t max_taps, double lambda, std::size_t ramp_samples);

    // New taps (fewer than max_taps: the rest are 0), reached after the ramp. Throws
    // std::invalid_argument (too many, not finite) and keeps the old ones.
    void set_taps(std::span<const double> taps);
    // The taps at once, no ramp (set-up, or after a reset).
    void set_taps_now(std::span<const double> taps);
    // Clears the allpass chain (the taps stay).
    void reset();

    // Filters n samples (in == out allowed). A non-finite input sample is taken as 0 and
    // counted; the return value is the count in this call.
    std::size_t process(const float* in, float* out, std::size_t n) noexcept;

    double lambda() const { return lambda_; }
    std::size_t max_taps() const { return cur_.size(); }
    std::span<const double> target_taps() const { return target_; }
    bool ramping() const { return ramp_left_ > 0 || hold_ > 0; }

private:
    double lambda_;
    std::size_t ramp_len_;
    std::size_t ramp_left_ = 0;
    float hold_ = 0.0f;            // the samples left in the ramp when the current step began
    std::size_t phase_ = 0;        // samples into the current step
    std::vector<double> target_;   // where the taps go
    std::vector<float> tgf_;       // the same in float, as the filter runs them
    std::vector<float> step_;      // the ramp in progress: per sample, towards the target
    std::vector<float> cur_;       // the taps in use now
    std::vector<float> z_;         // s_k[n-1] for each point of the chain
    std::vector<float> a_, y_;     // one chunk of a chain point and of the output
};

// C channels of warped FIRs with one lambda, each channel with its own taps.
class WarpedFirBank {
public:
    WarpedFirBank(int channels, std::size_t max_taps, double lambda, std::size_t ramp_samples);
    ~WarpedFirBank();
    WarpedFirBank(const WarpedFirBank&) = delete;
    WarpedFirBank& operator=(const WarpedFirBank&) = delete;

    // A channel's new taps, ramped from where that channel's taps are (each channel has
    // its own ramp; the others carry on with theirs). A channel runs the arithmetic of a
    // WarpedFir with the same taps, so its samples are that filter's, to the bit. Throws
    // std::invalid_argument.
    void set_taps(int channel, std::span<const double> taps);
    // A channel's taps at once, no ramp.
    void set_taps_now(int channel, std::span<const double> taps);
    void reset();
    bool ramping() const;
    // in[c], out[c]: n samples of channel c (in[c] == out[c] allowed). Returns the
    // non-finite input samples taken as 0.
    std::size_t process(const float* const* in, float* const* out, std::size_t n) noexcept;
    int channels() const { return channels_; }

private:
    // A channel's new taps, reached over ramp_len samples (0: at once).
    void assign_taps(int channel, std::span<const double> taps, std::size_t ramp_len);
    struct Impl;
    Impl* impl_;
    int channels_;
};

// The chunk process() works in (any block size is split into these; results do not
// depend on it).
inline constexpr std::size_t kWarpedFirChunk = 128;

// A ramp moves the taps in steps of this many samples (a staircase, held in between), so
// a ramping pass costs what a steady one does; the steps fall on multiples of it counted
// from the filter's first sample (in Pd every block starts one, so a bank channel and a
// single filter step together). A 20 ms ramp at 48 kHz has 120 steps, each a 120th of
// the change: the jumps stay within the signal's own sample-to-sample steps (16-sample
// steps measured 1.06 times the steady filters' largest step, over the click test's
// bound of 1.05 in tests/unit/test_eq_filterbank.cpp).
inline constexpr std::size_t kRampStepSamples = 8;

}  // namespace niw::eq
