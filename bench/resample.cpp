// The band-limited resampler (niw/util/resample.hpp) on what it is for: a footprint
// library resampled as it loads. The example library's size (help/trloc-example: 35
// taps of 8 channels, 0.25 s at 8 kHz) taken to Pd's usual rates, and one tap of the
// simulator's full length (1 s) down from 48 kHz. White noise: the cost does not depend
// on the signal.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "niw/util/resample.hpp"

namespace {

std::vector<float> noise(std::size_t n)
{
    std::mt19937 g(1);
    std::normal_distribution<float> d(0.0f, 0.1f);
    std::vector<float> x(n);
    for (float& v : x) v = d(g);
    return x;
}

void BM_ExampleLibraryUp(benchmark::State& s)
{
    const double to = static_cast<double>(s.range(0));
    const std::vector<float> tap = noise(2000 * 8);
    for (auto _ : s)
        for (int k = 0; k < 35; ++k) benchmark::DoNotOptimize(niw::util::resample(tap, 8, 8000.0, to));
    s.SetLabel("35 taps x 8 channels, 0.25 s, 8 kHz ->");
}
BENCHMARK(BM_ExampleLibraryUp)->Arg(44100)->Arg(48000)->Unit(benchmark::kMillisecond);

void BM_TapDown(benchmark::State& s)
{
    const std::vector<float> tap = noise(48000 * 8);
    for (auto _ : s) benchmark::DoNotOptimize(niw::util::resample(tap, 8, 48000.0, 8000.0));
    s.SetLabel("1 tap x 8 channels, 1 s, 48 -> 8 kHz");
}
BENCHMARK(BM_TapDown)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
