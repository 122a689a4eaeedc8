// WAV (and any libsndfile format) in and out for the pavement localizer: the
// footprint library, the recordings to analyse and the simulator's output. Samples are
// float, interleaved (frame f, channel c at f * channels + c).
#pragma once

#include <string>
#include <vector>

namespace niw::pavement {

struct Audio {
    double rate_hz = 0.0;
    int channels = 0;
    std::vector<float> samples;  // interleaved
    std::size_t frames() const { return channels > 0 ? samples.size() / static_cast<std::size_t>(channels) : 0; }
};

// Reads a sound file ("-": all of stdin); throws std::runtime_error "PATH: REASON" (libsndfile's reason).
Audio read_audio(const std::string& path);
// Only the header: rate and channel count (frames in `frames`).
Audio read_audio_info(const std::string& path, long long& frames);

// Writes a 32-bit float WAV. No PEAK chunk (it carries a time stamp): the same samples
// give the same bytes. Throws std::runtime_error "PATH: REASON".
void write_wav(const std::string& path, double rate_hz, int channels, const std::vector<float>& interleaved);

}  // namespace niw::pavement
