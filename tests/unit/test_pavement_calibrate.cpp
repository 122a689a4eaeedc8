// Self-calibration and positions on the simulated pavement (dsp/include/niw/pavement/
// calibrate.hpp, localizer.hpp): the calibration of a generated library (leave one corner
// out) finds a setting whose left-out corners land on their tiles, keeps what the caller
// fixed and is no worse by its own measure than the built-in defaults; interpolated
// positions of single steps beat the tile's centre; and a scattered library of six points
// with one tap each puts every step at its nearest point.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "niw/pavement/calibrate.hpp"
#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "pavement_taps.hpp"
#include "niw/sim/pavement_walk.hpp"

using namespace niw::sim;
namespace pv = niw::pavement;

namespace {

const PavementArea kArea;
constexpr double kRate = 8000.0;

Strike tap_at(double x, double y, double t, Shoe shoe = Shoe::hard)
{
    Strike s;
    s.t_s = t;
    s.x_m = x;
    s.y_m = y;
    s.pulse = nominal_pulse(shoe);
    return s;
}

const PavementSlab& slab()
{
    static const auto sensors = seed_sensors(kArea);
    static const PavementSlab s({}, sensors, kRate);
    return s;
}

std::shared_ptr<const pv::FootprintLibrary> grid_library()
{
    auto taps = niw::test::corner_recordings(kArea, slab());
    return pv::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
}

// A few candidates only: the search itself, at a fraction of the default grid's cost.
pv::CalibrationConfig small_search()
{
    pv::CalibrationConfig c;
    c.band_lo_hz = {20.0, 40.0};
    c.band_hi_hz = {200.0, 400.0};
    c.max_lag_s = {0.0025, 0.005};
    c.window_scale = {1.0};
    c.whiten_hz = {0.0};
    return c;
}

// One step's window (the detector's first) from a single strike.
std::vector<float> step_window(const pv::FootprintLibrary& lib, const Strike& s, std::uint64_t stream)
{
    const std::vector<float> x = render(slab(), std::span<const Strike>(&s, 1), s.t_s + 0.7, {}, 7, stream);
    pv::StepDetector det(8, kRate, lib.config().detector);
    det.process_interleaved(x);
    det.finish();
    const pv::StepWindow* w = det.front();
    return w ? std::vector<float>(w->samples.begin(), w->samples.end()) : std::vector<float>{};
}

}  // namespace

TEST(PavementCalibrate, ALibraryCalibratesItselfByLeavingCornersOut)
{
    const auto lib = grid_library();
    const pv::Calibration cal = pv::calibrate(lib, {}, {}, small_search());
    EXPECT_EQ(cal.corners.queries, 35);
    EXPECT_EQ(cal.takes.queries, 0);  // one take per corner
    EXPECT_GE(cal.corners.tile, 0.9);
    EXPECT_GE(cal.corners.line, 0.95);
    EXPECT_LT(cal.corners.median_error_m, 0.2);
    EXPECT_GT(cal.localizer.outside_below, 0.3);
    EXPECT_LT(cal.localizer.outside_below, 0.9);
    EXPECT_GE(cal.settings_tried, 6);
    ASSERT_NE(cal.calibrated, nullptr);
    EXPECT_EQ(cal.calibrated->window(), cal.library.detector.window);
    EXPECT_NE(cal.summary().find("cross-validated"), std::string::npos);
    // The defaults are one of the settings tried: the choice scores at least as well.
    pv::CalibrationConfig none = small_search();
    none.band_lo_hz = {40.0};
    none.band_hi_hz = {400.0};
    none.max_lag_s = {0.005};
    const pv::Calibration base = pv::calibrate(lib, {}, {}, none);
    EXPECT_EQ(base.localizer.band_lo_hz, 40.0);
    EXPECT_GE(cal.corners.objective, base.corners.objective - 1e-12);

    // What the caller fixes is kept.
    pv::LocalizerConfig mine;
    mine.band_lo_hz = 30.0, mine.band_hi_hz = 300.0;
    mine.estimator = pv::Estimator::mean_of_sensor_medians;
    mine.outside_below = 0.5;
    pv::CalibrationFixed fixed;
    fixed.band = fixed.estimator = fixed.outside = true;
    const pv::Calibration kept = pv::calibrate(lib, mine, fixed, small_search());
    EXPECT_EQ(kept.localizer.band_lo_hz, 30.0);
    EXPECT_EQ(kept.localizer.band_hi_hz, 300.0);
    EXPECT_EQ(kept.localizer.estimator, pv::Estimator::mean_of_sensor_medians);
    EXPECT_EQ(kept.localizer.outside_below, 0.5);
}

TEST(PavementCalibrate, ASensorThatTellsNothingIsWeighedDown)
{
    // Sensor 4 made useless: every tap's channel 4 is corner 0's, so it correlates alike
    // with every footprint. The calibration weighs each sensor by the share of left-out
    // corners it alone puts on a tile with the corner: that one must count far less.
    auto taps = niw::test::corner_recordings(kArea, slab());
    for (std::size_t k = 1; k < taps.size(); ++k)
        for (std::size_t f = 0; f * 8 < taps[k].samples.size(); ++f) taps[k].samples[f * 8 + 4] = taps[0].samples[f * 8 + 4];
    const auto lib = pv::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
    const pv::Calibration cal = pv::calibrate(lib, {}, {}, small_search());
    ASSERT_EQ(cal.localizer.sensor_weight.size(), 8u);
    double others = 1.0;
    for (int k = 0; k < 8; ++k)
        if (k != 4) others = std::min(others, cal.localizer.sensor_weight[static_cast<std::size_t>(k)]);
    // Chance: a tile picked blindly has the left-out corner about 1 time in 6 (ties here
    // fall on a tile near corner 0, a little more often).
    EXPECT_LT(cal.localizer.sensor_weight[4], 0.3);
    EXPECT_GT(others, 0.6);
    EXPECT_NE(cal.summary().find("sensors weighted"), std::string::npos);
    // Off, or weights given and fixed: the sensors' median, or the weights as given.
    pv::CalibrationConfig off = small_search();
    off.band_lo_hz = {40.0}, off.band_hi_hz = {400.0}, off.max_lag_s = {0.005};  // the defaults alone: cheaper
    pv::CalibrationConfig one = off;
    off.weigh_sensors = false;
    EXPECT_TRUE(pv::calibrate(lib, {}, {}, off).localizer.sensor_weight.empty());
    pv::LocalizerConfig mine;
    mine.sensor_weight = {1, 1, 1, 1, 0, 1, 1, 1};
    pv::CalibrationFixed fixed;
    fixed.sensor_weight = true;
    EXPECT_EQ(pv::calibrate(lib, mine, fixed, one).localizer.sensor_weight, mine.sensor_weight);
}

TEST(PavementCalibrate, InterpolatedPositionsBeatTheTileCentre)
{
    const auto lib = grid_library();
    pv::Localizer loc(lib);
    std::vector<double> err, centre;
    const Point2 at[] = {{0.2, 0.15}, {0.5, 0.4}, {1.0, 0.7}, {1.5, 1.1}, {2.2, 0.3}, {0.8, 1.6},
                         {1.9, 1.9}, {0.3, 2.3}, {1.2, 2.6}, {2.35, 2.8}, {0.7, 0.95}, {1.7, 0.55}};
    std::uint64_t stream = 100;
    for (const Point2& p : at) {
        const std::vector<float> w = step_window(*lib, tap_at(p.x_m, p.y_m, 0.3, Shoe::soft), stream++);
        ASSERT_FALSE(w.empty());
        const pv::StepEstimate e = loc.localise(w);
        const double x0 = e.col * kArea.tile_w(), y0 = e.row * kArea.tile_d();
        EXPECT_GE(e.x_m, x0 - 1e-9);
        EXPECT_LE(e.x_m, x0 + kArea.tile_w() + 1e-9);
        EXPECT_GE(e.y_m, y0 - 1e-9);
        EXPECT_LE(e.y_m, y0 + kArea.tile_d() + 1e-9);
        err.push_back(std::hypot(e.x_m - p.x_m, e.y_m - p.y_m));
        centre.push_back(std::hypot(e.centre_x_m - p.x_m, e.centre_y_m - p.y_m));
    }
    std::sort(err.begin(), err.end());
    std::sort(centre.begin(), centre.end());
    EXPECT_LT(err[err.size() / 2], centre[centre.size() / 2]);
    EXPECT_LT(err[err.size() / 2], 0.2);
}

TEST(PavementCalibrate, AScatteredLibraryPutsEveryStepAtItsNearestPoint)
{
    // Six points anywhere on the slab, one tap each; steps within 0.25 m of a point.
    const Point2 pts[] = {{0.1, 0.2}, {1.6, 0.1}, {0.6, 1.3}, {2.3, 1.5}, {1.2, 2.6}, {-0.5, 2.0}};
    std::vector<pv::FootprintRecording> taps;
    std::uint64_t stream = 1;
    for (const Point2& p : pts) {
        pv::FootprintRecording r;
        r.file = "point";
        r.row = r.col = -1;
        r.x_m = p.x_m, r.y_m = p.y_m;
        const Strike s = tap_at(p.x_m, p.y_m, 0.2);
        r.samples = render(slab(), std::span<const Strike>(&s, 1), 1.0, {}, 1, stream++);
        taps.push_back(std::move(r));
    }
    const auto lib = pv::FootprintLibrary::from_recordings(kRate, 8, std::move(taps));
    ASSERT_TRUE(lib->scattered());
    const pv::Calibration cal = pv::calibrate(lib, {}, {}, small_search());
    pv::Localizer loc(cal.calibrated, cal.localizer);
    int k = 0;
    for (const Point2& p : pts)
        for (double a : {0.0, 2.1, 4.2}) {
            const double r = 0.1 + 0.05 * (k++ % 3);
            const Point2 s{p.x_m + r * std::cos(a), p.y_m + r * std::sin(a)};
            const std::vector<float> w = step_window(*cal.calibrated, tap_at(s.x_m, s.y_m, 0.3, Shoe::soft), 200 + static_cast<std::uint64_t>(k));
            ASSERT_FALSE(w.empty());
            const pv::StepEstimate e = loc.localise(w);
            EXPECT_EQ(e.row, -1);
            EXPECT_EQ(e.point, &p - pts) << "step at " << s.x_m << ", " << s.y_m;
        }
}
