// Shared helpers for the pavement tests: synthetic taps (noise plus a decaying burst whose
// pattern depends on the corner), footprint libraries written to a scratch folder, and a
// small detector configuration that keeps the tests fast.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "niw/pavement/library.hpp"
#include "niw/pavement/wav.hpp"

namespace niw::pavement::testing {

constexpr double kRate = 8000.0;

// Window 512 with 64 before the onset: what the tests need, at a fraction of the cost.
inline LibraryConfig small_config()
{
    LibraryConfig c;
    c.detector.window = 512;
    c.detector.pre_trigger = 64;
    c.max_lag_s = 0.002;
    return c;
}

// Interleaved: white noise of `noise` rms everywhere and, from frame `at`, a burst of
// amplitude `amp` decaying over ~20 ms, its waveform drawn from `seed` (one per channel).
inline std::vector<float> burst(int channels, int frames, int at, std::uint32_t seed, float amp = 0.5f, float noise = 1e-4f)
{
    std::mt19937 g(seed);
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::vector<float> x(static_cast<std::size_t>(channels * frames));
    std::mt19937 gn(seed ^ 0x9e3779b9u);
    for (float& v : x) v = noise * n(gn);
    for (int f = at; f < frames; ++f) {
        const float env = amp * std::exp(-static_cast<float>(f - at) / 160.0f);
        for (int c = 0; c < channels; ++c) x[static_cast<std::size_t>(f * channels + c)] += env * n(g);
    }
    return x;
}

struct TempDir {
    std::string path;
    TempDir()
    {
        char tmpl[] = "/tmp/niw-pavement-XXXXXX";
        path = mkdtemp(tmpl);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    std::string operator/(const std::string& name) const { return path + "/" + name; }
};

inline void write_text(const std::string& path, const std::string& text)
{
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
}

// A library of corners 0..rows-1 x 0..cols-1 (0.5 m apart) in `dir`, one WAV per corner
// (2000 frames, the tap at 800), `channels` channels; returns the CSV text written.
inline std::string write_library(const TempDir& dir, int rows, int cols, int channels = 2)
{
    std::string csv = "file,row,col,x,y\n";
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const std::string name = "c_" + std::to_string(r) + "_" + std::to_string(c) + ".wav";
            write_wav(dir / name, kRate, channels, burst(channels, 2000, 800, static_cast<std::uint32_t>(100 + 10 * r + c)));
            csv += name + "," + std::to_string(r) + "," + std::to_string(c) + "," + std::to_string(0.5 * c) + "," +
                   std::to_string(0.5 * r) + "\n";
        }
    write_text(dir / "footprints.csv", csv);
    return csv;
}

}  // namespace niw::pavement::testing
