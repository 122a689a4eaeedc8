// The floor's equalisers at 48 kHz in 64-sample blocks (seed section 4): 36
// channels (one per tile) of the 32-band warped filter-bank equaliser (Bark-matched
// warp), linear-phase and low-delay, as one SIMD bank and as 36 single-channel
// equalisers (what 36 Pd objects would run); and zita-convolver (Debian
// libzita-convolver-dev, benchmark only) running a linear-phase FIR of the same frequency
// resolution on the same 36 channels. Counters: cpu_fraction = CPU seconds per second of
// audio on one core (the real-time fraction; the target is <= 0.05), and latency_ms =
// the delay each adds at low frequency (the block itself excluded: every one of them
// needs the same 64-sample period).
//
// Same resolution: the warped bank's finest band spacing (at DC) is fs / M * (1 - l) /
// (1 + l) = 102.6 Hz for M = 62, l = 0.766; its prototype spans 2M + 1 = 125 warped taps,
// i.e. 125 * (1 + l) / (1 - l) = 943 uniform taps there: the FIR has 1024 taps
// (latency 512 samples, linear phase), which zita-convolver runs as 16 partitions of 64
// in the caller's thread.
#include <benchmark/benchmark.h>
#include <sched.h>
#include <time.h>
#include <zita-convolver.h>

#include <cmath>
#include <random>
#include <vector>

#include "niw/eq/filterbank.hpp"
#include "niw/eq/warped_fir.hpp"

namespace {

constexpr int kChannels = 36;
constexpr std::size_t kBlock = 64;
constexpr double kRate = 48000.0;

double cpu_now()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::vector<std::vector<float>> noise_blocks()
{
    std::mt19937 rng(1);
    std::normal_distribution<float> d(0.0f, 0.2f);
    std::vector<std::vector<float>> x(kChannels, std::vector<float>(kBlock));
    for (auto& c : x)
        for (float& v : c) v = d(rng);
    return x;
}

std::vector<double> gains_for(int channel, int bands)
{
    std::vector<double> g(static_cast<std::size_t>(bands));
    for (int i = 0; i < bands; ++i) g[static_cast<std::size_t>(i)] = std::pow(10.0, 6.0 * std::sin(0.3 * i + channel) / 20.0);
    return g;
}

void report(benchmark::State& state, double cpu_s, double latency_samples)
{
    const double audio_s = static_cast<double>(state.iterations()) * kBlock / kRate;
    state.counters["cpu_fraction"] = cpu_s / audio_s;
    state.counters["latency_ms"] = 1000.0 * latency_samples / kRate;
}

// The SIMD bank: all 36 channels in lockstep. Argument: 0 linear phase, 1 low delay,
// 2 linear phase with the short prototype (M + 1 taps: half the cost, coarser bands).
void BM_WarpedFbeBank36(benchmark::State& state)
{
    niw::eq::FbeConfig c = niw::eq::default_fbe_config(kRate);
    c.low_delay = state.range(0) == 1;
    if (state.range(0) == 2) c.prototype_span = 1;
    niw::eq::WarpedFirBank bank(kChannels, niw::eq::fbe_tap_count(c), c.warp, 960);
    for (int ch = 0; ch < kChannels; ++ch) bank.set_taps(ch, niw::eq::fbe_taps(c, gains_for(ch, c.bands)));
    auto x = noise_blocks();
    std::vector<std::vector<float>> y(kChannels, std::vector<float>(kBlock));
    std::vector<const float*> in;
    std::vector<float*> out;
    for (int ch = 0; ch < kChannels; ++ch) {
        in.push_back(x[static_cast<std::size_t>(ch)].data());
        out.push_back(y[static_cast<std::size_t>(ch)].data());
    }
    const double t0 = cpu_now();
    for (auto _ : state) {
        bank.process(in.data(), out.data(), kBlock);
        benchmark::DoNotOptimize(y[0][0]);
    }
    // Latency at DC: the linear-phase bank's centre tap, H warped samples, each
    // (1 + l) / (1 - l) samples long there; the low-delay bank's is its minimum phase.
    const double slope = (1 + c.warp) / (1 - c.warp);
    report(state, cpu_now() - t0, c.low_delay ? 0.0 : (niw::eq::fbe_tap_count(c) - 1) / 2 * slope);
}
BENCHMARK(BM_WarpedFbeBank36)->ArgName("kind")->Arg(0)->Arg(1)->Arg(2)->UseRealTime();

// The same bank with every channel's gains ramping all the time: each channel's taps are
// sent anew every 12 blocks (alternating between two designs; the 20 ms ramp restarts
// before it ends). The designs are made before the clock starts: what is timed is the filter's work while ramping (the taps' design is message
// time). Argument: 0 linear phase, 1 low delay.
void BM_WarpedFbeBank36Ramping(benchmark::State& state)
{
    niw::eq::FbeConfig c = niw::eq::default_fbe_config(kRate);
    c.low_delay = state.range(0) == 1;
    niw::eq::WarpedFirBank bank(kChannels, niw::eq::fbe_tap_count(c), c.warp, 960);
    std::vector<std::vector<double>> taps[2];
    for (int ch = 0; ch < kChannels; ++ch) {
        taps[0].push_back(niw::eq::fbe_taps(c, gains_for(ch, c.bands)));
        taps[1].push_back(niw::eq::fbe_taps(c, gains_for(ch + 7, c.bands)));
        bank.set_taps(ch, taps[0].back());
    }
    auto x = noise_blocks();
    std::vector<std::vector<float>> y(kChannels, std::vector<float>(kBlock));
    std::vector<const float*> in;
    std::vector<float*> out;
    for (int ch = 0; ch < kChannels; ++ch) {
        in.push_back(x[static_cast<std::size_t>(ch)].data());
        out.push_back(y[static_cast<std::size_t>(ch)].data());
    }
    // Every block every twelfth channel starts a new ramp (staggered): each
    // channel's ramp restarts every 12 blocks (768 samples), before its 960 end, so every
    // channel is always ramping.
    std::size_t block = 0;
    double cpu = 0.0;
    for (auto _ : state) {
        for (std::size_t ch = block % 12; ch < kChannels; ch += 12)
            bank.set_taps(static_cast<int>(ch), taps[(block / 12) % 2][ch]);
        const double t0 = cpu_now();
        bank.process(in.data(), out.data(), kBlock);
        cpu += cpu_now() - t0;
        benchmark::DoNotOptimize(y[0][0]);
        ++block;
    }
    const double slope = (1 + c.warp) / (1 - c.warp);
    report(state, cpu, c.low_delay ? 0.0 : (niw::eq::fbe_tap_count(c) - 1) / 2 * slope);
}
BENCHMARK(BM_WarpedFbeBank36Ramping)->ArgName("kind")->Arg(0)->Arg(1)->UseRealTime();

// 36 single-channel equalisers, block by block (the Pd objects' way).
void BM_WarpedFbeMono36(benchmark::State& state)
{
    niw::eq::FbeConfig c = niw::eq::default_fbe_config(kRate);
    c.low_delay = state.range(0) != 0;
    std::vector<niw::eq::FilterBankEqualiser> eqs;
    for (int ch = 0; ch < kChannels; ++ch) {
        eqs.emplace_back(kRate, c);
        eqs.back().set_gains(gains_for(ch, c.bands));
    }
    auto x = noise_blocks();
    std::vector<float> y(kBlock);
    const double t0 = cpu_now();
    for (auto _ : state) {
        for (int ch = 0; ch < kChannels; ++ch) eqs[static_cast<std::size_t>(ch)].process(x[static_cast<std::size_t>(ch)].data(), y.data(), kBlock);
        benchmark::DoNotOptimize(y[0]);
    }
    const double slope = (1 + c.warp) / (1 - c.warp);
    report(state, cpu_now() - t0, c.low_delay ? 0.0 : (niw::eq::fbe_tap_count(c) - 1) / 2 * slope);
}
BENCHMARK(BM_WarpedFbeMono36)->ArgName("low_delay")->Arg(0)->Arg(1)->UseRealTime();

// zita-convolver: 36 inputs, 36 outputs, one 1024-tap linear-phase FIR per channel
// (a windowed-sinc band-pass, 100 Hz - 8 kHz), partitions of one period.
void BM_ZitaLinearPhaseFir36(benchmark::State& state)
{
    const int taps = static_cast<int>(state.range(0));
    Convproc conv;
    if (conv.configure(kChannels, kChannels, static_cast<uint32_t>(taps), kBlock, kBlock, kBlock, 0.0f)) {
        state.SkipWithError("zita-convolver: configure failed");
        return;
    }
    std::vector<float> h(static_cast<std::size_t>(taps));
    const double c = (taps - 1) / 2.0;
    for (int n = 0; n < taps; ++n) {
        const double t = n - c;
        const double lp = [&](double f) { return t == 0 ? 2 * f / kRate : std::sin(2 * M_PI * f * t / kRate) / (M_PI * t); }(8000.0);
        const double hp = [&](double f) { return t == 0 ? 2 * f / kRate : std::sin(2 * M_PI * f * t / kRate) / (M_PI * t); }(100.0);
        h[static_cast<std::size_t>(n)] = static_cast<float>((lp - hp) * (0.5 - 0.5 * std::cos(2 * M_PI * (n + 1) / (taps + 1))));
    }
    for (int ch = 0; ch < kChannels; ++ch)
        conv.impdata_create(static_cast<uint32_t>(ch), static_cast<uint32_t>(ch), 1, h.data(), 0, taps);
    if (conv.start_process(0, SCHED_OTHER)) {
        state.SkipWithError("zita-convolver: start_process failed");
        return;
    }
    auto x = noise_blocks();
    const double t0 = cpu_now();
    for (auto _ : state) {
        for (int ch = 0; ch < kChannels; ++ch) {
            float* in = conv.inpdata(static_cast<uint32_t>(ch));
            for (std::size_t i = 0; i < kBlock; ++i) in[i] = x[static_cast<std::size_t>(ch)][i];
        }
        conv.process(true);
        benchmark::DoNotOptimize(conv.outdata(0)[0]);
    }
    const double cpu = cpu_now() - t0;
    conv.stop_process();
    while (!conv.check_stop()) sched_yield();
    conv.cleanup();
    report(state, cpu, c);
}
BENCHMARK(BM_ZitaLinearPhaseFir36)->ArgName("taps")->Arg(1024)->UseRealTime();

}  // namespace
