// The data server's per-frame chain on the NIW floor (dsp/include/niw/floor/): FrameFilter
// (median of 3, re-zero, gate), compute_features and ContactTracker::update, in frames per
// second on one core. The frames are precomputed from the floor simulator (sensor noise,
// offsets and drift): one walker crossing, and two walkers passing each other.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <vector>

#include "niw/floor/contacts.hpp"
#include "niw/floor/features.hpp"
#include "niw/floor/filters.hpp"
#include "niw/sim/floor_walker.hpp"

namespace {

std::vector<std::vector<float>> simulated(niw::sim::FloorScript script)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    niw::sim::FloorSimParams p;
    p.script = script;
    p.seconds = 20.0;
    niw::sim::FloorSimulator sim(g, p);
    std::vector<std::vector<float>> frames(static_cast<std::size_t>(sim.frame_count()),
                                           std::vector<float>(static_cast<std::size_t>(g.sensors())));
    for (long n = 0; n < sim.frame_count(); ++n) sim.frame(n, frames[static_cast<std::size_t>(n)]);
    return frames;
}

void run_chain(benchmark::State& state, const std::vector<std::vector<float>>& frames)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    niw::floor::FrameFilter filter(g.sensors(), {});
    niw::floor::Features features(g);
    niw::floor::ContactTracker tracker(g, {});
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    std::size_t n = 0, contacts = 0;
    for (auto _ : state) {
        frame = frames[n];  // the filter works in place; same size, so no allocation
        if (++n == frames.size()) n = 0;
        filter.process(frame);
        niw::floor::compute_features(g, frame, features);
        contacts += tracker.update(features).size();
        benchmark::DoNotOptimize(contacts);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
    state.counters["contacts/frame"] =
        static_cast<double>(contacts) / static_cast<double>(std::max<int64_t>(1, state.iterations()));
}

void BM_FloorChainCrossing(benchmark::State& state)
{
    static const auto frames = simulated(niw::sim::FloorScript::cross);
    run_chain(state, frames);
}

void BM_FloorChainTwoWalkers(benchmark::State& state)
{
    static const auto frames = simulated(niw::sim::FloorScript::two_walkers);
    run_chain(state, frames);
}

}  // namespace

BENCHMARK(BM_FloorChainCrossing);
BENCHMARK(BM_FloorChainTwoWalkers);
