// Mono sound files for the equaliser (seed section 4): measured impulse responses in, the
// compensation's impulse response and sweeps out, through libsndfile (any format it
// reads; WAV written as 32-bit float).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace niw::eq {

struct MonoAudio {
    double rate_hz = 0.0;
    std::vector<double> samples;
};

// Reads a mono file ("-": stdin). Throws std::runtime_error "PATH: REASON" (missing or
// unreadable file, more than one channel, a non-finite sample).
MonoAudio read_mono(const std::string& path);

// Writes a mono 32-bit float WAV ("-": stdout is not supported). Throws std::runtime_error.
void write_mono_wav(const std::string& path, double rate_hz, std::span<const double> samples);

// Why a signal cannot be an impulse response ("" when it can): empty, silent (peak below
// 1e-9), or not finite.
std::string check_impulse_response(std::span<const double> samples);

}  // namespace niw::eq
