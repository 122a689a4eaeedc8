// Streaming DTW throughput (dsp/include/niw/dtw/bank.hpp): cells (template samples
// updated) per second on one core for 1, 16 and 128 templates of 256 samples, per kernel;
// and the usual alternative, full DTW of the last 256 input samples against each template
// recomputed at every sample (as GRT and ml-lib's ml.dtw do), on the same templates.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "niw/dtw/bank.hpp"

namespace {

using namespace niw::dtw;
constexpr std::size_t kLength = 256;

std::vector<Template> templates(std::size_t n)
{
    std::mt19937 rng(1);
    std::normal_distribution<float> g(0, 1);
    std::vector<Template> ts;
    for (std::size_t j = 0; j < n; ++j) {
        Template t;
        t.name = "t";
        float v = 0;
        for (std::size_t i = 0; i < kLength; ++i) t.values.push_back(v += 0.1f * g(rng));
        t.options.threshold = 5.0;
        ts.push_back(t);
    }
    return ts;
}

std::vector<float> stream(std::size_t n)
{
    std::mt19937 rng(2);
    std::normal_distribution<float> g(0, 1);
    std::vector<float> x(n);
    float v = 0;
    for (auto& f : x) f = (v = 0.99f * v + 0.1f * g(rng));
    return x;
}

void bank(benchmark::State& state, Kernel kernel)
{
    if (kernel == Kernel::avx2 && !avx2_available()) {
        state.SkipWithError("no AVX2");
        return;
    }
    const auto n = static_cast<std::size_t>(state.range(0));
    TemplateBank b({}, kernel);
    b.set_templates(templates(n));
    const auto x = stream(1 << 14);
    std::size_t i = 0, matches = 0;
    for (auto _ : state) {
        matches += b.push(x[i]).size();
        i = (i + 1) & (x.size() - 1);
    }
    benchmark::DoNotOptimize(matches);
    state.counters["cells/s"] = benchmark::Counter(double(state.iterations()) * double(b.cells_per_sample()),
                                                   benchmark::Counter::kIsRate);
    state.counters["samples/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

// The alternative: at every sample, full DTW (both ends anchored) of the last kLength
// samples against each template, two rows, float as the bank.
void sliding_window(benchmark::State& state)
{
    const auto n = static_cast<std::size_t>(state.range(0));
    const auto ts = templates(n);
    const auto x = stream(1 << 14);
    std::vector<float> window(kLength, 0.0f), prev(kLength + 1), cur(kLength + 1);
    std::size_t i = 0, pos = 0;
    float sink = 0;
    const float inf = INFINITY;
    for (auto _ : state) {
        window[pos] = x[i];
        pos = (pos + 1) % kLength;
        i = (i + 1) & (x.size() - 1);
        for (const auto& t : ts) {
            std::fill(prev.begin(), prev.end(), inf);
            prev[0] = 0;
            for (std::size_t a = 0; a < kLength; ++a) {
                const float xa = window[(pos + a) % kLength];
                cur[0] = inf;
                for (std::size_t j = 1; j <= kLength; ++j)
                    cur[j] = std::min({prev[j], cur[j - 1], prev[j - 1]}) + std::fabs(xa - t.values[j - 1]);
                std::swap(prev, cur);
            }
            sink += prev[kLength];
        }
    }
    benchmark::DoNotOptimize(sink);
    state.counters["cells/s"] = benchmark::Counter(double(state.iterations()) * double(n * kLength * kLength),
                                                   benchmark::Counter::kIsRate);
    state.counters["samples/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK_CAPTURE(bank, scalar, Kernel::scalar)->Arg(1)->Arg(16)->Arg(128);
BENCHMARK_CAPTURE(bank, sse2, Kernel::sse2)->Arg(16)->Arg(128);
BENCHMARK_CAPTURE(bank, avx2, Kernel::avx2)->Arg(16)->Arg(128);
BENCHMARK_CAPTURE(bank, automatic, Kernel::automatic)->Arg(1)->Arg(16)->Arg(128);
BENCHMARK(sliding_window)->Arg(1)->Arg(16);
