// libsndfile in and out (niw/pavement/wav.hpp).
#include "niw/pavement/wav.hpp"

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace niw::pavement {

namespace {

// A whole stream in memory, for libsndfile's virtual I/O (stdin is not seekable).
struct Memory {
    std::vector<unsigned char> bytes;
    sf_count_t at = 0;
};
sf_count_t mem_length(void* u) { return static_cast<sf_count_t>(static_cast<Memory*>(u)->bytes.size()); }
sf_count_t mem_seek(sf_count_t off, int whence, void* u)
{
    Memory& m = *static_cast<Memory*>(u);
    const sf_count_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? m.at : static_cast<sf_count_t>(m.bytes.size());
    m.at = std::clamp<sf_count_t>(base + off, 0, static_cast<sf_count_t>(m.bytes.size()));
    return m.at;
}
sf_count_t mem_read(void* ptr, sf_count_t count, void* u)
{
    Memory& m = *static_cast<Memory*>(u);
    const sf_count_t n = std::min(count, static_cast<sf_count_t>(m.bytes.size()) - m.at);
    std::memcpy(ptr, m.bytes.data() + m.at, static_cast<std::size_t>(n));
    m.at += n;
    return n;
}
sf_count_t mem_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t mem_tell(void* u) { return static_cast<Memory*>(u)->at; }

struct SndFile {
    SNDFILE* f = nullptr;
    ~SndFile()
    {
        if (f) sf_close(f);
    }
};

}  // namespace

Audio read_audio_info(const std::string& path, long long& frames)
{
    SF_INFO info{};
    SndFile sf{sf_open(path.c_str(), SFM_READ, &info)};
    if (!sf.f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    if (info.channels < 1 || info.samplerate < 1) throw std::runtime_error(path + ": no channels or no sample rate");
    Audio a;
    a.rate_hz = info.samplerate;
    a.channels = info.channels;
    frames = info.frames;
    return a;
}

Audio read_audio(const std::string& path)
{
    SF_INFO info{};
    Memory mem;
    SF_VIRTUAL_IO vio{mem_length, mem_seek, mem_read, mem_write, mem_tell};
    SndFile sf;
    if (path == "-") {
        unsigned char buf[65536];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0) mem.bytes.insert(mem.bytes.end(), buf, buf + n);
        sf.f = sf_open_virtual(&vio, SFM_READ, &info, &mem);
    } else {
        sf.f = sf_open(path.c_str(), SFM_READ, &info);
    }
    if (!sf.f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    if (info.channels < 1 || info.samplerate < 1) throw std::runtime_error(path + ": no channels or no sample rate");
    if (info.frames < 0 || info.frames > (1LL << 31) / info.channels)
        throw std::runtime_error(path + ": too long (" + std::to_string(info.frames) + " frames)");
    Audio a;
    a.rate_hz = info.samplerate;
    a.channels = info.channels;
    // Integer formats read as float in [-1, 1); float files as they are.
    sf_command(sf.f, SFC_SET_NORM_FLOAT, nullptr, SF_TRUE);
    a.samples.resize(static_cast<std::size_t>(info.frames) * static_cast<std::size_t>(info.channels));
    const sf_count_t got = sf_readf_float(sf.f, a.samples.data(), info.frames);
    if (got < 0) throw std::runtime_error(path + ": " + sf_strerror(sf.f));
    a.samples.resize(static_cast<std::size_t>(got) * static_cast<std::size_t>(info.channels));
    return a;
}

void write_wav(const std::string& path, double rate_hz, int channels, const std::vector<float>& interleaved)
{
    if (channels < 1 || !(rate_hz >= 1.0) || rate_hz > 1e7 || std::floor(rate_hz) != rate_hz)
        throw std::runtime_error(path + ": needs a whole sample rate and at least one channel");
    if (interleaved.size() % static_cast<std::size_t>(channels) != 0)
        throw std::runtime_error(path + ": samples are not whole frames");
    SF_INFO info{};
    info.samplerate = static_cast<int>(rate_hz);
    info.channels = channels;
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    SndFile sf{sf_open(path.c_str(), SFM_WRITE, &info)};
    if (!sf.f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    sf_command(sf.f, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
    const sf_count_t frames = static_cast<sf_count_t>(interleaved.size() / static_cast<std::size_t>(channels));
    if (sf_writef_float(sf.f, interleaved.data(), frames) != frames) throw std::runtime_error(path + ": " + sf_strerror(sf.f));
    if (sf_close(sf.f) != 0) {
        sf.f = nullptr;
        throw std::runtime_error(path + ": cannot finish writing");
    }
    sf.f = nullptr;
}

}  // namespace niw::pavement
