// Shoe stream decoder throughput (dsp/include/niw/fsr/decoder.hpp), bytes per second on
// one core: clean binary (the firmware's stream), binary with 1% of bytes corrupted,
// binary pushed one byte at a time, and the legacy ASCII lines.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "niw/fsr/decoder.hpp"

namespace {

using Bytes = std::vector<uint8_t>;
constexpr std::size_t kFrames = 1 << 17;  // 1 MiB of binary frames

std::vector<std::array<uint16_t, 4>> walking_codes()
{
    // A slowly varying signal, like forces under a foot: the values do not matter to
    // the decoder's speed, but keep them realistic.
    std::mt19937 rng(1);
    std::vector<std::array<uint16_t, 4>> v(kFrames);
    int c[4] = {100, 300, 500, 700};
    for (auto& f : v)
        for (int ch = 0; ch < 4; ++ch) {
            c[ch] = std::clamp(c[ch] + static_cast<int>(rng() % 11) - 5, 0, 1023);
            f[static_cast<std::size_t>(ch)] = static_cast<uint16_t>(c[ch]);
        }
    return v;
}

Bytes binary_stream(double corruption)
{
    Bytes out;
    for (const auto& f : walking_codes())
        for (uint8_t ch = 0; ch < 4; ++ch) {
            out.push_back(niw_fsr_byte0(ch, f[ch]));
            out.push_back(niw_fsr_byte1(f[ch]));
        }
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> u(0, 1);
    for (auto& b : out)
        if (u(rng) < corruption) b ^= static_cast<uint8_t>(1u << (rng() % 8));
    return out;
}

Bytes ascii_stream()
{
    Bytes out;
    char line[32];
    for (const auto& f : walking_codes()) {
        std::snprintf(line, sizeof line, "%u %u %u %u\n", f[0], f[1], f[2], f[3]);
        for (const char* p = line; *p; ++p) out.push_back(static_cast<uint8_t>(*p));
    }
    return out;
}

void run_span(benchmark::State& state, const Bytes& bytes, niw::fsr::Protocol p)
{
    niw::fsr::StreamDecoder d(p);
    uint64_t sum = 0;
    for (auto _ : state) {
        d.push(std::span<const uint8_t>(bytes), [&](const niw::fsr::Frame& f) { sum += f.code[1]; });
        benchmark::DoNotOptimize(sum);
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
    state.counters["frames/s"] = benchmark::Counter(static_cast<double>(d.stats().frames), benchmark::Counter::kIsRate);
}

void BM_BinaryClean(benchmark::State& state)
{
    static const Bytes bytes = binary_stream(0.0);
    run_span(state, bytes, niw::fsr::Protocol::binary);
}

void BM_BinaryCorrupted1pc(benchmark::State& state)
{
    static const Bytes bytes = binary_stream(0.01);
    run_span(state, bytes, niw::fsr::Protocol::binary);
}

void BM_BinaryBytewise(benchmark::State& state)
{
    static const Bytes bytes = binary_stream(0.0);
    niw::fsr::StreamDecoder d;
    niw::fsr::Frame f;
    uint64_t sum = 0;
    for (auto _ : state) {
        for (uint8_t b : bytes)
            if (d.push(b, f)) sum += f.code[1];
        benchmark::DoNotOptimize(sum);
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(bytes.size()));
}

void BM_Ascii(benchmark::State& state)
{
    static const Bytes bytes = ascii_stream();
    run_span(state, bytes, niw::fsr::Protocol::ascii);
}

}  // namespace

BENCHMARK(BM_BinaryClean);
BENCHMARK(BM_BinaryCorrupted1pc);
BENCHMARK(BM_BinaryBytewise);
BENCHMARK(BM_Ascii);
