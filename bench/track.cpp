// Particle-updates per second of the SIR foot tracker (niw/track/sir.hpp): one update is
// one particle weighted (H and S), resampled, propagated and roughened for one frame.
// Frames of a simulated walk at 20 Hz with 1%-of-body-weight sensor noise; the faithful
// filter, the improved one (SirConfig::improved(): the gait model, rolling sole and tile
// likelihood), and improvements 1-8 alone (as niw track --improved sets them today).
// Measured on a shared 2-core machine (CPU time; README, "tracking the feet", has the
// before and after of the speed-ups): faithful 2.1-2.8 M/s, improved() 9.2-10.8 M/s at
// 1,000 and 10,000 particles over all the frames, 4.6-5.5 M/s over the frames it runs on
// (busy_updates_per_s; 10,000 particles: 1.8-2.0 ms such a frame, a fifth of a core at
// 100 Hz), improvements 1-8 3.7-4.4 M/s.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/track/sir.hpp"
#include "niw/track/stance.hpp"

namespace {

void BM_SirUpdate(benchmark::State& state)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    niw::sim::FloorSimParams p;
    p.rate_hz = 20.0;
    p.seconds = 10.0;
    p.errors.noise_n = 0.57;
    niw::sim::FloorSimulator sim(g, p);
    std::vector<std::vector<float>> frames;
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        frames.push_back(frame);
    }
    niw::track::SirConfig c = state.range(1) ? niw::track::SirConfig::improved() : niw::track::SirConfig{};
    if (state.range(1) == 2) {  // improvements 1-8: no gait model
        c.gait_model = c.rolling_sole = c.tile_likelihood = c.label_groups = false;
        c.landing_proposal = 0.0;
    }
    c.particles = static_cast<int>(state.range(0));
    niw::track::SirTracker tracker(g, c);
    double t = 0.0;
    std::size_t k = 0;
    std::int64_t busy = 0;  // frames the filter ran on (not waiting for a walker)
    for (auto _ : state) {
        // Time runs on across repetitions of the recording.
        busy += tracker.update(t, frames[k]) == niw::track::FrameStatus::ok;
        t += 0.05;
        k = (k + 1) % frames.size();
        benchmark::DoNotOptimize(tracker.estimate());
    }
    state.counters["particle_updates_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * c.particles, benchmark::Counter::kIsRate);
    // The improved filter restarts when the floor has been empty for 0.5 s and then waits
    // (next to no work) for the walker's next entry: about half of this recording's frames
    // (the cross walk turns round beyond the floor's edges). The updates of the frames it
    // ran on, per second of all the frames' time (the waiting frames' time is next to 0):
    state.counters["busy_updates_per_s"] =
        benchmark::Counter(static_cast<double>(busy) * c.particles, benchmark::Counter::kIsRate);
}
// Second argument: 0 the faithful filter, 1 SirConfig::improved(), 2 improvements 1-8.
BENCHMARK(BM_SirUpdate)->ArgNames({"particles", "improved"})->ArgsProduct({{200, 1000, 10000}, {0, 1, 2}});

// The stance tracker (niw/track/stance.hpp) beside the seed's filter in the same run, at
// 100 Hz on several scripts' frames: its work per frame is the contact extraction plus a
// few dozen labellings, not particles. Counters: frames per second of CPU time; its share
// of one core at 100 Hz (100 / frames_per_s); and the particle-updates per second the
// seed's filter would need for the same frames at 10,000 particles is 10,000 x 100 = 1 M
// per second of stream: compare busy frames_per_s / 100 with a tenth of a core.
std::vector<std::vector<float>> frames_of(niw::sim::FloorScript script, double rate_hz, double seconds)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    niw::sim::FloorSimParams p;
    p.script = script;
    p.rate_hz = rate_hz;
    p.seconds = seconds;
    p.errors.noise_n = 0.57;
    niw::sim::FloorSimulator sim(g, p);
    std::vector<std::vector<float>> frames;
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        frames.push_back(frame);
    }
    return frames;
}

void BM_Stance100Hz(benchmark::State& state)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    const auto script = static_cast<niw::sim::FloorScript>(state.range(0));
    const auto frames = frames_of(script, 100.0, 20.0);
    niw::track::StanceTracker tracker(g);
    double t = 0.0;
    std::size_t k = 0;
    std::int64_t busy = 0;
    niw::track::Estimate smoothed;
    for (auto _ : state) {
        busy += tracker.update(t, frames[k]) == niw::track::FrameStatus::ok;
        double ts = 0;
        benchmark::DoNotOptimize(tracker.smoothed(smoothed, ts));
        t += 0.01;
        k = (k + 1) % frames.size();
        benchmark::DoNotOptimize(tracker.estimate());
    }
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["busy_frames_per_s"] = benchmark::Counter(static_cast<double>(busy), benchmark::Counter::kIsRate);
    state.counters["hypotheses"] = tracker.config().hypotheses;
}
void BM_Seed100Hz(benchmark::State& state)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    const auto frames = frames_of(static_cast<niw::sim::FloorScript>(state.range(0)), 100.0, 20.0);
    niw::track::SirConfig c;
    c.particles = static_cast<int>(state.range(1));
    c.default_dt_s = 0.01;
    niw::track::SirTracker tracker(g, c);
    double t = 0.0;
    std::size_t k = 0;
    std::int64_t busy = 0;
    for (auto _ : state) {
        busy += tracker.update(t, frames[k]) == niw::track::FrameStatus::ok;
        t += 0.01;
        k = (k + 1) % frames.size();
        benchmark::DoNotOptimize(tracker.estimate());
    }
    state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["busy_updates_per_s"] =
        benchmark::Counter(static_cast<double>(busy) * c.particles, benchmark::Counter::kIsRate);
}
constexpr long kCross = static_cast<long>(niw::sim::FloorScript::cross);
constexpr long kTurn = static_cast<long>(niw::sim::FloorScript::turn);
constexpr long kStand = static_cast<long>(niw::sim::FloorScript::stand);
BENCHMARK(BM_Stance100Hz)->ArgNames({"script"})->Args({kCross})->Args({kTurn})->Args({kStand});
BENCHMARK(BM_Seed100Hz)->ArgNames({"script", "particles"})->Args({kCross, 200})->Args({kCross, 10000});

}  // namespace
