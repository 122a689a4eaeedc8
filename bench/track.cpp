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

}  // namespace
