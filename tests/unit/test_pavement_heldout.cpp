// A held-out slab of the simulated family (dsp/include/niw/sim/pavement_family.hpp:
// c10-modal-lobby, never used while the calibration was developed), located as `niw
// locate` does by default: the library calibrates itself (niw/pavement/calibrate.hpp),
// then the tour walk is located. Asserted: the inside targets (line exact >= 90%, within
// one line all, tile exact >= 80%), the interpolated position beating the tile centre,
// recall, no false steps (the tour has stretches of silence and noise). Outside the area
// this tour reaches 9 of 11 on the nearest edge line (target 90%: asserted only as a
// regression bound). It is the cheapest held-out slab that meets the inside targets;
// pooled over seeds 1-3, three of the six held-out slabs do not (docs/pavement.md has
// every slab's figures, misses included).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <vector>

#include "niw/pavement/calibrate.hpp"
#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/sim/pavement_family.hpp"

using namespace niw::sim;
namespace pv = niw::pavement;

TEST(PavementHeldout, ALobbySlabMeetsTheInsideTargetsCalibratedFromItsLibrary)
{
    const SlabSpec* spec = find_slab("c10-modal-lobby");
    ASSERT_NE(spec, nullptr);
    ASSERT_EQ(spec->role, "heldout");
    const SimulatedSlab slab(*spec);
    const PavementArea& area = spec->area;
    const int ch = static_cast<int>(slab.sensor_points().size());
    // As `niw sim pavement --slab c10-modal-lobby --seed 1` makes them: library and tour.
    std::vector<SimulatedSlab::Recording> recs;
    const std::vector<Tap> taps = corner_taps(area, {}, 1);
    std::uint64_t stream = 1;
    for (const Tap& t : taps) recs.push_back({{t.strike}, TapParams{}.seconds, stream++, {}});
    WalkParams w;
    w.steps = 40;
    TourParams tp;
    tp.steps = w.steps;
    const Tour tour = tour_walk(slab, w, tp, 1);
    recs.push_back({step_strikes(tour.steps, w, 1), tour.seconds, 0, tour.stretches});
    std::vector<std::vector<float>> rendered = slab.render(recs, NoiseParams{}, 1);
    std::vector<pv::FootprintRecording> lib_taps;
    for (std::size_t k = 0; k < taps.size(); ++k) {
        pv::FootprintRecording r;
        r.file = "corner";
        r.row = taps[k].row, r.col = taps[k].col;
        r.x_m = area.corner(r.row, r.col).x_m, r.y_m = area.corner(r.row, r.col).y_m;
        r.samples = std::move(rendered[k]);
        lib_taps.push_back(std::move(r));
    }
    const auto lib = pv::FootprintLibrary::from_recordings(spec->rate_hz, ch, std::move(lib_taps));
    const pv::Calibration cal = pv::calibrate(lib, {});
    std::printf("%s\n", cal.summary().c_str());
    pv::Localizer loc(cal.calibrated, cal.localizer);
    pv::StepDetector det(ch, spec->rate_hz, cal.calibrated->config().detector);
    const std::vector<float>& rec = rendered.back();
    struct Found {
        double t;
        pv::StepEstimate e;
    };
    std::vector<Found> found;
    const std::size_t block = 512 * static_cast<std::size_t>(ch);
    for (std::size_t at = 0; at < rec.size(); at += block) {
        det.process_interleaved(std::span<const float>(rec).subspan(at, std::min(block, rec.size() - at)));
        while (const pv::StepWindow* win = det.front()) {
            found.push_back({static_cast<double>(win->onset) / spec->rate_hz, loc.localise(win->samples)});
            det.pop();
        }
    }
    det.finish();
    while (const pv::StepWindow* win = det.front()) {
        found.push_back({static_cast<double>(win->onset) / spec->rate_hz, loc.localise(win->samples)});
        det.pop();
    }

    int inside = 0, line = 0, within = 0, tile = 0, matched = 0, out = 0, edge = 0;
    std::vector<double> err, centre;
    std::vector<bool> used(found.size(), false);
    for (const StepTruth& s : tour.steps) {
        const Found* m = nullptr;
        for (std::size_t j = 0; j < found.size() && !m; ++j)
            if (!used[j] && found[j].t >= s.t_s - 0.02 && found[j].t <= s.t_s + 0.10) used[j] = true, m = &found[j];
        if (!m) continue;
        ++matched;
        const std::string_view zone = step_zone(area, s.x_m, s.y_m);
        if (zone == "beyond" || zone == "behind") ++out, edge += m->e.row == s.row;
        if (!s.inside) continue;
        ++inside;
        line += m->e.row == s.row;
        within += std::abs(m->e.row - s.row) <= 1;
        tile += m->e.row == s.row && m->e.col == s.col;
        err.push_back(std::hypot(m->e.x_m - s.x_m, m->e.y_m - s.y_m));
        centre.push_back(std::hypot(m->e.centre_x_m - s.x_m, m->e.centre_y_m - s.y_m));
    }
    std::sort(err.begin(), err.end());
    std::sort(centre.begin(), centre.end());
    std::printf("c10-modal-lobby: %d inside: line %d, within one %d, tile %d; position median %.1f cm (centre %.1f cm); "
                "beyond or behind %d, on the nearest edge line %d\n",
                inside, line, within, tile, 100 * err[err.size() / 2], 100 * centre[centre.size() / 2], out, edge);
    EXPECT_EQ(matched, static_cast<int>(tour.steps.size())) << "recall";
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "false steps";
    ASSERT_GE(inside, 15);
    EXPECT_GE(line, 0.9 * inside);
    EXPECT_EQ(within, inside);
    EXPECT_GE(tile, 0.8 * inside);
    EXPECT_LT(err[err.size() / 2], centre[centre.size() / 2]);
    // Beyond and behind the area: 9 of 11 on the nearest edge line on this tour (the
    // target, 90%, is not met here; pooled over seeds 1-3 the slab reaches 91.7%,
    // docs/pavement.md). A regression bound at what is reached, not the target.
    EXPECT_GE(out, 10);
    EXPECT_GE(edge, out - 2);
}
