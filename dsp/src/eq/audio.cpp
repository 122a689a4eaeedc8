// Mono sound files through libsndfile (niw/eq/audio.hpp).
#include "niw/eq/audio.hpp"

#include <sndfile.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace niw::eq {

namespace {

struct Closer {
    SNDFILE* f;
    ~Closer()
    {
        if (f) sf_close(f);
    }
};

}  // namespace

MonoAudio read_mono(const std::string& path)
{
    SF_INFO info{};
    Closer sf{path == "-" ? sf_open_fd(0, SFM_READ, &info, 0) : sf_open(path.c_str(), SFM_READ, &info)};
    if (!sf.f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    if (info.channels != 1)
        throw std::runtime_error(path + ": " + std::to_string(info.channels) + " channels; an impulse response is mono");
    if (info.samplerate < 1) throw std::runtime_error(path + ": no sample rate");
    if (info.frames > (sf_count_t{1} << 28)) throw std::runtime_error(path + ": too long");
    MonoAudio a;
    a.rate_hz = info.samplerate;
    std::vector<double> buf(65536);
    sf_count_t got;
    while ((got = sf_readf_double(sf.f, buf.data(), static_cast<sf_count_t>(buf.size()))) > 0)
        a.samples.insert(a.samples.end(), buf.begin(), buf.begin() + got);
    for (double v : a.samples)
        if (!std::isfinite(v)) throw std::runtime_error(path + ": a sample is not a finite number");
    return a;
}

void write_mono_wav(const std::string& path, double rate_hz, std::span<const double> samples)
{
    if (!(rate_hz >= 1) || rate_hz > 1e7) throw std::runtime_error(path + ": bad sample rate");
    SF_INFO info{};
    info.samplerate = static_cast<int>(std::lround(rate_hz));
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    Closer sf{sf_open(path.c_str(), SFM_WRITE, &info)};
    if (!sf.f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    // No PEAK chunk: it carries a time stamp, and the same samples should give the same bytes.
    sf_command(sf.f, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
    if (sf_writef_double(sf.f, samples.data(), static_cast<sf_count_t>(samples.size())) !=
        static_cast<sf_count_t>(samples.size()))
        throw std::runtime_error(path + ": " + sf_strerror(sf.f));
    if (sf_close(sf.f) != 0) {
        sf.f = nullptr;
        throw std::runtime_error(path + ": could not be written");
    }
    sf.f = nullptr;
}

std::string check_impulse_response(std::span<const double> samples)
{
    if (samples.empty()) return "the impulse response is empty";
    double peak = 0.0;
    for (double v : samples) {
        if (!std::isfinite(v)) return "the impulse response holds a sample that is not a finite number";
        peak = std::max(peak, std::fabs(v));
    }
    if (!(peak >= 1e-9)) return "the impulse response is silent (every sample is 0)";
    return "";
}

}  // namespace niw::eq
