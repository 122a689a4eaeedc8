// Localising one step by time reversal (niw/pavement/localizer.hpp; the speed
// target: at most 2 ms on one core for 8 channels, 35 footprints, 4096-sample windows):
// the simulated pavement's library (niw sim pavement's defaults, 8 kHz) and one step's
// window; the correlations (8 forward FFTs, 280 band-limited cross-spectra and reduced
// inverse FFTs, the peaks) and the four estimators. Also the detector's cost per block.
// bench/pavement_vs_scipy.sh runs this and bench/pavement_scipy.py (the same work in
// SciPy) and prints the ratio.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "niw/pavement/calibrate.hpp"
#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "niw/sim/pavement_walk.hpp"

namespace {

struct Scene {
    std::shared_ptr<const niw::pavement::FootprintLibrary> lib;
    std::vector<float> window;  // one step, planar
};

const Scene& scene()
{
    static const Scene s = [] {
        Scene sc;
        const double rate = 8000.0;
        const niw::sim::PavementArea area;
        const auto sensors = niw::sim::seed_sensors(area);
        const niw::sim::SlabParams slab_p;
        const niw::sim::PavementSlab slab(slab_p, sensors, rate);
        std::vector<niw::pavement::FootprintRecording> taps;
        std::uint64_t stream = 1;
        for (const niw::sim::Tap& t : niw::sim::corner_taps(area, {}, 1)) {
            niw::pavement::FootprintRecording r;
            r.file = "corner_" + std::to_string(t.row) + "_" + std::to_string(t.col);
            r.row = t.row, r.col = t.col;
            r.x_m = area.corner(t.row, t.col).x_m, r.y_m = area.corner(t.row, t.col).y_m;
            r.samples = niw::sim::render(slab, std::span<const niw::sim::Strike>(&t.strike, 1), 1.0, {}, 1, stream++);
            taps.push_back(std::move(r));
        }
        sc.lib = niw::pavement::FootprintLibrary::from_recordings(rate, 8, std::move(taps));
        niw::sim::Strike step;
        step.t_s = 0.3;
        step.x_m = 1.1;
        step.y_m = 0.8;
        step.pulse = niw::sim::nominal_pulse(niw::sim::Shoe::soft);
        const std::vector<float> rec = niw::sim::render(slab, std::span<const niw::sim::Strike>(&step, 1), 1.0, {}, 2, 0);
        niw::pavement::StepDetector det(8, rate, sc.lib->config().detector);
        det.process_interleaved(rec);
        det.finish();
        const niw::pavement::StepWindow* w = det.front();
        sc.window.assign(w->samples.begin(), w->samples.end());
        return sc;
    }();
    return s;
}

void BM_LocaliseStep(benchmark::State& state)
{
    const Scene& s = scene();
    niw::pavement::Localizer loc(s.lib);
    for (auto _ : state) {
        loc.correlate(s.window);
        for (niw::pavement::Estimator e : niw::pavement::kEstimators) benchmark::DoNotOptimize(loc.estimate(e));
    }
    state.counters["footprints"] = static_cast<double>(s.lib->footprints().size());
    state.counters["channels"] = s.lib->channels();
    state.counters["window"] = s.lib->window();
}
BENCHMARK(BM_LocaliseStep)->Unit(benchmark::kMicrosecond);

// The self-calibration of the same 35-corner library (every candidate setting, each corner
// left out; target: at most 10 s on one core), and one step located with what it chose.
void BM_Calibrate35Corners(benchmark::State& state)
{
    const Scene& s = scene();
    int tried = 0;
    for (auto _ : state) {
        const niw::pavement::Calibration c = niw::pavement::calibrate(s.lib, {});
        tried = c.settings_tried;
        benchmark::DoNotOptimize(c.corners.objective);
    }
    state.counters["settings"] = tried;
}
BENCHMARK(BM_Calibrate35Corners)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_LocaliseStepCalibrated(benchmark::State& state)
{
    const Scene& s = scene();
    const niw::pavement::Calibration c = niw::pavement::calibrate(s.lib, {});
    niw::pavement::Localizer loc(c.calibrated, c.localizer);
    // The step's window cut as the calibrated library's are.
    std::vector<float> w(static_cast<std::size_t>(c.calibrated->window()) * 8, 0.0f);
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(c.calibrated->window()), static_cast<std::size_t>(s.lib->window()));
    for (std::size_t ch = 0; ch < 8; ++ch)
        std::copy(s.window.begin() + static_cast<std::ptrdiff_t>(ch * static_cast<std::size_t>(s.lib->window())),
                  s.window.begin() + static_cast<std::ptrdiff_t>(ch * static_cast<std::size_t>(s.lib->window()) + n),
                  w.begin() + static_cast<std::ptrdiff_t>(ch * static_cast<std::size_t>(c.calibrated->window())));
    for (auto _ : state) benchmark::DoNotOptimize(loc.localise(w));
    state.counters["window"] = c.calibrated->window();
}
BENCHMARK(BM_LocaliseStepCalibrated)->Unit(benchmark::kMicrosecond);

// The detector on 64-sample blocks of 8 channels (a Pd block), walking noise.
void BM_DetectBlock(benchmark::State& state)
{
    niw::pavement::StepDetector det(8, 8000.0);
    std::vector<float> block(64 * 8);
    std::uint32_t x = 1;
    for (float& v : block) {
        x = x * 1664525u + 1013904223u;
        v = 1e-4f * (static_cast<float>(x >> 8) / 16777216.0f - 0.5f);
    }
    for (auto _ : state) det.process_interleaved(block);
    state.counters["blocks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DetectBlock);

}  // namespace
