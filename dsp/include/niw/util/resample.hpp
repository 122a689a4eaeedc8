// Band-limited sample-rate conversion of whole recordings (any ratio) for what is built
// at message time or on a worker thread, never per block: a footprint library recorded at
// another rate than the one it is used at (seed section 6's taps; docs/formats.md). Each
// output sample is the input convolved with a Kaiser-windowed sinc whose cutoff sits just
// below the lower of the two Nyquist frequencies, read from a finely sampled table.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace niw::util {

struct ResampleConfig {
    // The cutoff as a fraction of the lower rate's Nyquist frequency: the passband is flat
    // to about 0.8 of it and the stopband starts just below it (transition ~0.2 wide with
    // the defaults below).
    double cutoff = 0.9;
    // Zero crossings of the sinc on each side: the kernel's half-length in periods of the
    // cutoff. With the Kaiser window below, the transition band is about
    // (A - 8) / (2.285 * 2 * zero_crossings) * cutoff wide (A the stopband attenuation, dB).
    int zero_crossings = 32;
    // Kaiser window's beta: 10 gives about 100 dB of stopband attenuation.
    double kaiser_beta = 10.0;
    // Kernel table points per zero crossing; linear interpolation between them errs by
    // about (pi / oversample)^2 / 8 of the peak (-106 dB at 512).
    int oversample = 512;
};

// nullptr if usable, else why not (one line).
const char* validate(const ResampleConfig& c);

// Frames out for `frames` in: frames x to / from, rounded to the nearest.
std::size_t resampled_frames(std::size_t frames, double from_hz, double to_hz);

// `interleaved` (frame f, channel c at f * channels + c) from from_hz to to_hz; channels
// stay separate. Output frame n is the band-limited input at time n / to_hz (no delay;
// zeros assumed before the first and after the last frame). The same rate returns a
// copy. Throws std::invalid_argument (one line) on a rate that is not finite and > 0, a
// channel count < 1, samples that are not whole frames or an invalid configuration.
std::vector<float> resample(std::span<const float> interleaved, int channels, double from_hz, double to_hz,
                            const ResampleConfig& c = {});

}  // namespace niw::util
