// The pavement simulator (dsp/include/niw/sim/pavement_slab.hpp, pavement_walk.hpp):
// reproducible recordings, bending-wave dispersion, a reverberant but decaying slab, walks
// that cross the boundary and pass beside the area, the nearest-tile rule; and, on its
// data, the localizer putting steps outside the area on the nearest edge line (seed 6.2),
// and the accuracy targets inside and outside the area on a generated walk.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "niw/sim/pavement_walk.hpp"
#include "pavement_taps.hpp"

using namespace niw::sim;

namespace {

const PavementArea kArea;
constexpr double kRate = 8000.0;

double energy(const std::vector<float>& x, double t0, double t1)
{
    double e = 0.0;
    for (std::size_t i = static_cast<std::size_t>(t0 * kRate) * 8; i < static_cast<std::size_t>(t1 * kRate) * 8; ++i) e += x[i] * x[i];
    return e;
}

Strike tap_at(double x, double y, double t = 0.2)
{
    Strike s;
    s.t_s = t;
    s.x_m = x;
    s.y_m = y;
    s.pulse = nominal_pulse(Shoe::hard);
    return s;
}

}  // namespace

TEST(PavementSim, SameSeedSameRecording)
{
    const auto sensors = seed_sensors(kArea);
    const PavementSlab slab({}, sensors, kRate);
    const Strike s = tap_at(1.0, 1.0);
    const std::vector<float> a = render(slab, std::span<const Strike>(&s, 1), 1.0, {}, 3, 0);
    const std::vector<float> b = render(slab, std::span<const Strike>(&s, 1), 1.0, {}, 3, 0);
    const std::vector<float> c = render(slab, std::span<const Strike>(&s, 1), 1.0, {}, 4, 0);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    WalkParams w;
    EXPECT_EQ(walk_steps(kArea, {}, w, 5).size(), 60u);
    const auto s1 = walk_steps(kArea, {}, w, 5), s2 = walk_steps(kArea, {}, w, 5);
    for (std::size_t i = 0; i < s1.size(); ++i) EXPECT_EQ(s1[i].x_m, s2[i].x_m);
}

TEST(PavementSim, BendingWavesAreDispersiveAndTheSlabRingsThenDecays)
{
    const auto sensors = seed_sensors(kArea);
    ASSERT_EQ(sensors.size(), 8u);
    for (const Point2& p : sensors) {
        // Just beyond the boundary or beside line 1, about 2 m from the centre.
        EXPECT_LT(p.y_m, kArea.tile_d());
        EXPECT_NEAR(std::hypot(p.x_m - 1.25, p.y_m - 1.5), 2.0, 1e-9);
        EXPECT_FALSE(kArea.inside(p.x_m, p.y_m));
    }
    const PavementSlab slab({}, sensors, kRate);
    EXPECT_GT(slab.modes(), 300u);
    // omega = k^2 sqrt(D / rho h): the phase speed grows as sqrt(f).
    EXPECT_NEAR(slab.phase_speed_m_s(800.0) / slab.phase_speed_m_s(200.0), 2.0, 1e-12);
    EXPECT_GT(slab.wavelength_m(200.0), 1.5);  // ~2 m: a few tiles
    EXPECT_LT(slab.wavelength_m(200.0), 2.5);
    const Strike s = tap_at(1.25, 1.5);
    const std::vector<float> x = render(slab, std::span<const Strike>(&s, 1), 2.0, NoiseParams{0.0}, 1, 0);
    EXPECT_EQ(energy(x, 0.0, 0.2), 0.0);  // nothing before the tap
    const double early = energy(x, 0.2, 0.3), late = energy(x, 0.6, 0.7), gone = energy(x, 1.8, 2.0);
    EXPECT_GT(late, 1e-4 * early);        // still ringing 0.4 s on: reverberant
    EXPECT_LT(late, 1e-1 * early);
    EXPECT_LT(gone, 1e-7 * early);        // and decayed (no click where a mode ends)
}

TEST(PavementSim, WalksCrossTheBoundaryAndPassBesideTheArea)
{
    WalkParams w;
    w.steps = 200;
    const auto steps = walk_steps(kArea, {}, w, 2);
    int beyond = 0, beside = 0, behind = 0, inside = 0;
    for (const StepTruth& s : steps) {
        EXPECT_EQ(s.inside, kArea.inside(s.x_m, s.y_m));
        int r, c;
        kArea.nearest_tile(s.x_m, s.y_m, r, c);
        EXPECT_EQ(s.row, r);
        EXPECT_EQ(s.col, c);
        beyond += s.y_m < 0;
        behind += s.y_m > kArea.depth_m;
        beside += (s.x_m < 0 || s.x_m > kArea.width_m) && s.y_m >= 0 && s.y_m <= kArea.depth_m;
        inside += s.inside;
    }
    EXPECT_GT(beyond, 10);
    EXPECT_GT(beside, 20);
    EXPECT_GT(behind, 10);
    EXPECT_GT(inside, 60);
    for (std::size_t i = 1; i < steps.size(); ++i) EXPECT_GT(steps[i].t_s - steps[i - 1].t_s, 0.4);
    int r, c;
    kArea.nearest_tile(-0.3, 0.7, r, c);
    EXPECT_EQ(r, 1);
    EXPECT_EQ(c, 0);
    kArea.nearest_tile(1.0, -0.2, r, c);
    EXPECT_EQ(r, 0);
    EXPECT_EQ(c, 1);
    kArea.nearest_tile(3.0, 3.5, r, c);
    EXPECT_EQ(r, 5);
    EXPECT_EQ(c, 3);
}

TEST(PavementSim, StepsOutsideTheAreaLandOnTheNearestEdgeLine)
{
    // The footprint library from the simulator (a tap at each of the 35 corners), then
    // single steps just outside: beyond the boundary, beside the area, behind line 6.
    const auto sensors = seed_sensors(kArea);
    const PavementSlab slab({}, sensors, kRate);
    auto taps = niw::test::corner_recordings(kArea, slab);
    const auto lib = niw::pavement::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
    niw::pavement::Localizer loc(lib);
    const Point2 outside[] = {{0.3, -0.25}, {1.2, -0.3}, {2.2, -0.2}, {-0.25, 0.75}, {2.75, 1.25}, {-0.2, 2.25}, {1.0, 3.25}};
    for (const Point2& p : outside) {
        Strike s = tap_at(p.x_m, p.y_m, 0.3);
        s.pulse = nominal_pulse(Shoe::soft);
        const std::vector<float> x = render(slab, std::span<const Strike>(&s, 1), 1.2, {}, 7, 0);
        niw::pavement::StepDetector det(8, kRate, lib->config().detector);
        det.process_interleaved(x);
        det.finish();
        const niw::pavement::StepWindow* w = det.front();
        ASSERT_NE(w, nullptr);
        const niw::pavement::StepEstimate e = loc.localise(w->samples);
        int row, col;
        kArea.nearest_tile(p.x_m, p.y_m, row, col);
        EXPECT_EQ(e.row, row) << "step at " << p.x_m << ", " << p.y_m;
        if (p.y_m < 0) {
            EXPECT_EQ(e.level, 3) << "beyond the boundary: the highest level";
        }
    }
}

TEST(PavementSim, AWalkMeetsTheTargetsInsideAndOutsideTheArea)
{
    // The accuracy targets on a generated walk (library seed 1, walk seed 2: 150
    // steps towards, along and around the area, sensor noise 1e-3 m/s^2), scored as `niw
    // locate --truth` does: inside the line exact >= 90%, within one line all, the tile
    // exact >= 80%; outside (beside, behind, beyond) the nearest edge line >= 90%. Measured
    // (walk seeds 2-9, 1200 steps): inside 94.6% / 100% / 89.8%, outside 91.2% (87-95% per
    // walk; 82.5% before the outside band), every step beyond the boundary on line 1.
    const auto sensors = seed_sensors(kArea);
    const PavementSlab slab({}, sensors, kRate);
    auto taps = niw::test::corner_recordings(kArea, slab);
    const auto lib = niw::pavement::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
    WalkParams w;
    w.steps = 150;
    const std::vector<StepTruth> steps = walk_steps(kArea, {}, w, 2);
    const std::vector<Strike> strikes = step_strikes(steps, w, 2);
    const std::vector<float> rec = render(slab, strikes, steps.back().t_s + w.tail_s, {}, 2, 0);

    niw::pavement::LocalizerConfig off;
    off.outside_below = 0.0;
    niw::pavement::Localizer loc(lib), plain(lib, off);
    niw::pavement::StepDetector det(8, kRate, lib->config().detector);
    struct Found {
        double t;
        niw::pavement::StepEstimate e, plain;
    };
    std::vector<Found> found;
    const auto drain = [&] {
        while (const niw::pavement::StepWindow* win = det.front()) {
            Found f;
            f.t = static_cast<double>(win->onset) / kRate;
            f.e = loc.localise(win->samples);
            f.plain = plain.localise(win->samples);
            found.push_back(f);
            det.pop();
        }
    };
    for (std::size_t at = 0; at < rec.size(); at += 512 * 8) {
        det.process_interleaved(std::span<const float>(rec).subspan(at, std::min<std::size_t>(512 * 8, rec.size() - at)));
        drain();
    }
    det.finish();
    drain();

    int inside = 0, line = 0, within = 0, tile = 0, outside = 0, edge = 0, edge_plain = 0, beyond = 0, beyond_line1 = 0;
    std::vector<bool> used(found.size(), false);
    for (const StepTruth& s : steps) {
        const Found* m = nullptr;
        for (std::size_t j = 0; j < found.size() && !m; ++j)
            if (!used[j] && found[j].t >= s.t_s - 0.02 && found[j].t <= s.t_s + 0.10) used[j] = true, m = &found[j];
        ASSERT_NE(m, nullptr) << "step at " << s.t_s << " s not detected";
        const double dx = std::max({-s.x_m, 0.0, s.x_m - kArea.width_m}), dy = std::max({-s.y_m, 0.0, s.y_m - kArea.depth_m});
        if (s.inside) {
            ++inside;
            line += m->e.row == s.row;
            within += std::abs(m->e.row - s.row) <= 1;
            tile += m->e.row == s.row && m->e.col == s.col;
            EXPECT_FALSE(m->e.outside) << "inside step at " << s.x_m << ", " << s.y_m << " taken for outside";
            EXPECT_EQ(m->e.row, m->plain.row);  // inside, the outside band changes nothing
            EXPECT_EQ(m->e.col, m->plain.col);
        } else {
            ++outside;
            edge += m->e.row == s.row;
            edge_plain += m->plain.row == s.row;
            if (std::hypot(dx, dy) >= 0.5) {
                EXPECT_TRUE(m->e.outside) << "step at " << s.x_m << ", " << s.y_m;
            }
            if (m->e.outside) {
                EXPECT_TRUE(m->e.row == 0 || m->e.row == 5 || m->e.col == 0 || m->e.col == 3);
            }
            if (s.y_m < 0) {
                ++beyond;
                beyond_line1 += m->e.line == 1;
            }
        }
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), false), 0) << "false steps";
    ASSERT_GT(inside, 60);
    ASSERT_GT(outside, 60);
    ASSERT_GT(beyond, 10);
    EXPECT_GE(line, 0.9 * inside);
    EXPECT_EQ(within, inside);
    EXPECT_GE(tile, 0.8 * inside);
    EXPECT_GE(edge, 0.9 * outside) << edge << " of " << outside << " outside steps on the nearest edge line";
    EXPECT_GT(edge, edge_plain) << "the outside band must do better than the main band alone";
    EXPECT_EQ(beyond_line1, beyond);
    std::printf("walk seed 2: inside %d (line %d, within one %d, tile %d), outside %d (nearest edge line %d; %d without the outside band)\n",
                inside, line, within, tile, outside, edge, edge_plain);
}

TEST(PavementSim, AWeakStepInsideKeepsItsTileUnlessAnEdgeTileIsBestWithTheLowBand)
{
    // The outside rule's guard (LocalizerConfig::outside_needs_edge): with the threshold at
    // 1, every step counts as weak; soft steps at interior tiles' centres must keep the
    // main band's tile (not be sent to the edge), steps 0.5-1 m beyond the boundary must
    // still be outside on line 1. Without the guard the interior steps all go to the edge.
    const auto sensors = seed_sensors(kArea);
    const PavementSlab slab({}, sensors, kRate);
    auto taps = niw::test::corner_recordings(kArea, slab);
    const auto lib = niw::pavement::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
    niw::pavement::LocalizerConfig weak, unguarded, plain;
    weak.outside_below = unguarded.outside_below = 1.0;
    unguarded.outside_needs_edge = false;
    plain.outside_below = 0.0;
    niw::pavement::Localizer loc(lib, weak), loc_unguarded(lib, unguarded), loc_plain(lib, plain);
    const auto window = [&](double x, double y, std::uint64_t seed) {
        Strike s = tap_at(x, y, 0.3);
        s.pulse = nominal_pulse(Shoe::soft);
        const std::vector<float> rec = render(slab, std::span<const Strike>(&s, 1), 1.2, {}, seed, 0);
        niw::pavement::StepDetector det(8, kRate, lib->config().detector);
        det.process_interleaved(rec);
        det.finish();
        const niw::pavement::StepWindow* w = det.front();
        return w ? std::vector<float>(w->samples.begin(), w->samples.end()) : std::vector<float>{};
    };
    int kept = 0, interior = 0;
    for (int row = 1; row + 1 < kArea.lines; ++row)
        for (int col = 1; col + 1 < kArea.cols; ++col) {
            const Point2 a = kArea.corner(row, col), b = kArea.corner(row + 1, col + 1);
            const std::vector<float> w = window(0.5 * (a.x_m + b.x_m) + 0.05, 0.5 * (a.y_m + b.y_m) - 0.04, 10 + row * 10 + col);
            ASSERT_FALSE(w.empty());
            ++interior;
            const niw::pavement::StepEstimate e = loc.localise(w), u = loc_unguarded.localise(w), p = loc_plain.localise(w);
            EXPECT_TRUE(u.outside);
            EXPECT_TRUE(u.row == 0 || u.row == kArea.lines - 1 || u.col == 0 || u.col == kArea.cols - 1);
            if (!e.outside) {
                ++kept;
                EXPECT_EQ(e.row, p.row);
                EXPECT_EQ(e.col, p.col);
            }
        }
    ASSERT_GE(interior, 6);
    EXPECT_GE(kept, interior - 1) << kept << " of " << interior << " interior steps kept inside";
    for (const Point2& p : {Point2{0.4, -0.5}, Point2{1.3, -0.7}, Point2{2.1, -1.0}, Point2{1.6, -0.55}}) {
        const std::vector<float> w = window(p.x_m, p.y_m, 40);
        ASSERT_FALSE(w.empty());
        const niw::pavement::StepEstimate e = loc.localise(w);
        EXPECT_TRUE(e.outside) << "step at " << p.x_m << ", " << p.y_m;
        EXPECT_EQ(e.row, 0) << "step at " << p.x_m << ", " << p.y_m;
    }
}
