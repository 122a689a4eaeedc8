// The pavement simulators' speed (docs/pavement-slabs.md; target: a 35-corner library
// and a ~40-step walk of one slab well under a minute on one core): the plate's grid step
// (node updates per second) and, once each, a whole library and tour of the
// plate slab (c8-plate-joint: 8 cm, 44.1 kHz, 8 sensors, 5600 nodes) and of the seed's
// modal slab, rendered as `niw sim pavement --slab NAME --library DIR -o WALK` does.
#include <benchmark/benchmark.h>

#include <vector>

#include "niw/sim/pavement_family.hpp"

namespace {

using namespace niw::sim;

void BM_PlateGridStep(benchmark::State& state)
{
    const SlabSpec& s = *find_slab("c8-plate-joint");
    PlateParams p = s.plate;
    p.max_hz = std::min(p.max_hz, 0.45 * s.rate_hz);
    PlateGrid g(p);
    g.push(1.0, 1.0, 100.0);
    for (auto _ : state) g.step();
    const double nodes = static_cast<double>(g.nx()) * g.ny();
    state.counters["node_updates_per_s"] = benchmark::Counter(nodes * state.iterations(), benchmark::Counter::kIsRate);
    state.counters["slab_s_per_s"] = benchmark::Counter(g.step_s() * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlateGridStep);

void library_and_tour(benchmark::State& state, const char* name)
{
    const SimulatedSlab slab(*find_slab(name));
    const PavementArea& a = slab.spec().area;
    std::vector<SimulatedSlab::Recording> recs;
    std::uint64_t stream = 1;
    for (const Tap& t : corner_taps(a, TapParams{}, 1)) recs.push_back({{t.strike}, 1.0, stream++, {}});
    const WalkParams w;
    const Tour tour = tour_walk(slab, w, TourParams{}, 1);
    recs.push_back({step_strikes(tour.steps, w, 1), tour.seconds, 0, tour.stretches});
    for (auto _ : state) benchmark::DoNotOptimize(slab.render(recs, NoiseParams{}, 1));
    state.counters["taps"] = static_cast<double>(recs.size() - 1);
    state.counters["steps"] = static_cast<double>(tour.steps.size());
}
BENCHMARK_CAPTURE(library_and_tour, c8_plate_joint, "c8-plate-joint")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(library_and_tour, c12_modal_seed, "c12-modal-seed")->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
