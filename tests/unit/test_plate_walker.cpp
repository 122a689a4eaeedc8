// The plate walker (dsp/include/niw/sim/plate_walker.hpp) and the scenario suite's scripts
// (scenario.hpp) for both walker models: loads that carry the body weight, centres of
// pressure under the soles, walkers that stay on the floor, variations within range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/sim/plate_walker.hpp"
#include "niw/sim/scenario.hpp"

using niw::sim::FloorScript;
using niw::sim::FloorSimParams;
using niw::sim::FloorSimulator;
using niw::sim::PlateWalker;
using niw::sim::WalkerModel;
using niw::sim::WalkerParams;

namespace {

const niw::floor::Geometry kFloor = niw::floor::niw_floor();
constexpr double kPi = std::numbers::pi;

// The scripts that start and stay on the floor.
const FloorScript kOnFloor[] = {FloorScript::stand,     FloorScript::one_foot,  FloorScript::crouch,
                                FloorScript::jump,      FloorScript::shift,     FloorScript::pivot,
                                FloorScript::slide,     FloorScript::tape,      FloorScript::arrow,
                                FloorScript::slider,    FloorScript::spin_90,   FloorScript::spin_180,
                                FloorScript::side_step, FloorScript::backward,  FloorScript::step_in_place,
                                FloorScript::anywhere,  FloorScript::random_walk};

PlateWalker plate(FloorScript s, const WalkerParams& p = {}, double seconds = 20.0, std::uint64_t seed = 1)
{
    return niw::sim::make_plate_walkers(s, p, kFloor, seconds, seed).front();
}

FloorSimParams varied(FloorScript s, WalkerModel m, std::uint64_t vary, double seconds)
{
    FloorSimParams p;
    p.script = s;
    p.model = m;
    p.seconds = seconds;
    p.rate_hz = 20.0;
    p.seed = vary;
    const auto v = niw::sim::draw_variation(vary, p.walker, kFloor);
    p.walker.mass_kg = v.mass_kg;
    p.walker.foot_length_m = v.foot_length_m;
    p.walker.foot_width_m = v.foot_length_m * 0.10 / 0.26;
    p.walker.step_length_m = v.step_length_m;
    p.walker.cadence_steps_per_min = v.cadence_steps_per_min;
    p.errors = {0.0, 0.0, 0.0, 0.0};
    return p;
}

}  // namespace

TEST(PlateWalker, FeetCarryTheBodysLoadAndItIntegratesToTheBodyWeight)
{
    const WalkerParams p;
    const double weight = p.mass_kg * niw::sim::kGravity, dt = 1e-3;
    for (FloorScript s : {FloorScript::cross, FloorScript::spin_180, FloorScript::step_in_place, FloorScript::side_step,
                          FloorScript::crouch, FloorScript::jump}) {
        SCOPED_TRACE(niw::sim::script_name(s));
        const PlateWalker w = plate(s, p, 30.0);
        double impulse = 0.0, peak = 0.0, low = 1e9;
        const double t0 = 2.0, t1 = 20.0;  // whole crouch (4.5 s) and jump (4 s) periods
        for (double t = t0 + dt / 2; t < t1; t += dt) {
            const auto st = w.state(t);
            const double f = st.feet[0].force_n + st.feet[1].force_n, body = w.body_force_n(t);
            // whenever a foot is down, the feet carry exactly what the body does
            if (st.feet[0].stance || st.feet[1].stance) {
                ASSERT_NEAR(f, body, 1e-9 * weight) << t;
            }
            impulse += f * dt;
            peak = std::max(peak, f);
            low = std::min(low, f);
        }
        EXPECT_NEAR(impulse / (t1 - t0), weight, 0.01 * weight);
        if (s == FloorScript::cross || s == FloorScript::jump || s == FloorScript::crouch) {
            EXPECT_GT(peak, 1.1 * weight);
        }
        if (s == FloorScript::jump) {
            EXPECT_EQ(low, 0.0);  // flight
        }
    }
}

TEST(PlateWalker, AWalkingFootLoadsWithADoubleHumpAndRollsHeelToToe)
{
    WalkerParams p;
    p.variation = 0.0;
    const PlateWalker w = plate(FloorScript::cross, p);
    const double weight = p.mass_kg * niw::sim::kGravity;
    // a stance in the middle of the first crossing
    const auto& segs = w.segments(0);
    const auto it = std::find_if(segs.begin(), segs.end(), [](const auto& s) { return s.step && s.start_s > 2.0; });
    ASSERT_NE(it, segs.end());
    std::vector<double> f, cop;
    for (int k = 1; k < 20; ++k) {
        const double t = it->start_s + k / 20.0 * (it->end_s - it->start_s);
        f.push_back(w.state(t).feet[0].force_n / weight);
        cop.push_back(w.state(t).feet[0].cop_along);
    }
    const double first = *std::max_element(f.begin(), f.begin() + 8), last = *std::max_element(f.begin() + 11, f.end());
    const double valley = *std::min_element(f.begin() + 7, f.begin() + 12);
    EXPECT_GT(first, 1.05);
    EXPECT_GT(last, 1.05);
    EXPECT_LT(valley, 0.92);
    EXPECT_TRUE(std::is_sorted(cop.begin(), cop.end()));
    EXPECT_LT(cop.front(), -0.25);  // near the heel
    EXPECT_GT(cop.back(), 0.05);    // ahead of the midpoint
}

TEST(PlateWalker, CentresOfPressureStayUnderItsSoles)
{
    for (FloorScript s : {FloorScript::cross, FloorScript::spin_90, FloorScript::jump, FloorScript::slide,
                          FloorScript::random_walk}) {
        SCOPED_TRACE(niw::sim::script_name(s));
        FloorSimParams p = varied(s, WalkerModel::plate, 7, 20.0);
        FloorSimulator sim(kFloor, p);
        const auto& sole = sim.plate_walkers()[0].sole();
        std::vector<float> frame(144);
        int loaded = 0;
        for (long n = 0; n < sim.frame_count(); ++n) {
            sim.frame(n, frame);
            for (int side = 0; side < 2; ++side) {
                const auto& f = sim.feet()[side];
                if (!(f.force_n > 1.0)) continue;
                ++loaded;
                const double dx = f.centroid.x_m - f.pose.x_m, dy = f.centroid.y_m - f.pose.y_m;
                const double c = std::cos(f.pose.theta_rad), sn = std::sin(f.pose.theta_rad);
                const double along = dx * c + dy * sn, left = -dx * sn + dy * c;
                ASSERT_TRUE(sole.covers(along, left)) << "frame " << n << " foot " << side << " at " << along << ", " << left;
            }
        }
        EXPECT_GT(loaded, sim.frame_count() / 4);
    }
}

TEST(Scenarios, BothWalkersStayOnTheFloorUnderEveryVariation)
{
    for (WalkerModel m : {WalkerModel::standard, WalkerModel::plate})
        for (FloorScript s : kOnFloor)
            for (std::uint64_t vary : {2u, 101u}) {
                SCOPED_TRACE(std::string(niw::sim::model_name(m)) + " " + niw::sim::script_name(s) + " vary " +
                             std::to_string(vary));
                // the random walk for its full 2 minutes once per model
                const double seconds = s == FloorScript::random_walk ? (vary == 2 ? 120.0 : 30.0) : 12.0;
                FloorSimulator sim(kFloor, varied(s, m, vary, seconds));
                std::vector<float> frame(144);
                for (long n = 0; n < sim.frame_count(); ++n) {
                    sim.frame(n, frame);
                    for (const auto& f : sim.feet()) {
                        if (!f.stance) continue;
                        // the whole load reaches the floor: no sample of a loaded sole is off it
                        ASSERT_NEAR(f.force_n, f.body_force_n, 1e-6 * (1.0 + f.body_force_n)) << "frame " << n;
                        ASSERT_TRUE(f.contact || f.body_force_n == 0.0) << "frame " << n;
                    }
                }
            }
}

TEST(Scenarios, TurnsOnTheSpotTurnTheFeetAndKeepThemNearTheirPlace)
{
    for (WalkerModel m : {WalkerModel::standard, WalkerModel::plate})
        for (auto [s, angle] : {std::pair{FloorScript::spin_90, kPi / 2}, std::pair{FloorScript::spin_180, kPi}}) {
            SCOPED_TRACE(std::string(niw::sim::model_name(m)) + " " + niw::sim::script_name(s));
            FloorSimParams p = varied(s, m, 1, 12.0);
            p.walker.variation = 0.0;
            FloorSimulator sim(kFloor, p);
            std::vector<float> frame(144);
            sim.frame(0, frame);
            const auto start = sim.feet();
            const double h0 = (start[0].pose.theta_rad + start[1].pose.theta_rad) / 2;
            const double x0 = (start[0].pose.x_m + start[1].pose.x_m) / 2, y0 = (start[0].pose.y_m + start[1].pose.y_m) / 2;
            // after the first turn, standing again (1.5 s stand + the turn's steps)
            double best = 1e9, moved = 0.0;
            for (long n = 0; n < sim.frame_count(); ++n) {
                sim.frame(n, frame);
                const auto f = sim.feet();
                moved = std::max(moved, std::hypot((f[0].pose.x_m + f[1].pose.x_m) / 2 - x0, (f[0].pose.y_m + f[1].pose.y_m) / 2 - y0));
                if (!(f[0].stance && f[1].stance)) continue;
                const double h = std::atan2(std::sin(f[0].pose.theta_rad) + std::sin(f[1].pose.theta_rad),
                                            std::cos(f[0].pose.theta_rad) + std::cos(f[1].pose.theta_rad));
                best = std::min(best, std::abs(std::remainder(h - h0 - angle, 2 * kPi)));
            }
            EXPECT_LT(best, 0.08);   // the full angle reached with both feet down
            EXPECT_LT(moved, 0.35);  // on the spot
        }
}

TEST(Scenarios, VariationsStayInTheirRangesAndSpanThem)
{
    const niw::sim::VariationRanges r;
    const WalkerParams base;
    double lo[8], hi[8];
    std::fill(lo, lo + 8, 1e9);
    std::fill(hi, hi + 8, -1e9);
    for (std::uint64_t s = 0; s < 300; ++s) {
        const auto v = niw::sim::draw_variation(s, base, kFloor);
        const double noise_bw = v.noise_n * 12.0 / (v.mass_kg * niw::sim::kGravity);
        const double x[8] = {v.mass_kg, v.foot_length_m, v.step_length_m / base.step_length_m,
                             v.cadence_steps_per_min / base.cadence_steps_per_min, v.gain_error, noise_bw, v.offset_n, v.drift_n};
        const double a[8] = {r.mass_kg[0], r.foot_length_m[0], r.step_scale[0], r.cadence_scale[0], 0.0, r.noise_bw[0], r.offset_n[0], r.drift_n[0]};
        const double b[8] = {r.mass_kg[1], r.foot_length_m[1], r.step_scale[1], r.cadence_scale[1], r.gain_error, r.noise_bw[1], r.offset_n[1], r.drift_n[1]};
        for (int k = 0; k < 8; ++k) {
            ASSERT_GE(x[k], a[k] - 1e-12) << k;
            ASSERT_LE(x[k], b[k] + 1e-12) << k;
            lo[k] = std::min(lo[k], (x[k] - a[k]) / (b[k] - a[k]));
            hi[k] = std::max(hi[k], (x[k] - a[k]) / (b[k] - a[k]));
        }
        FloorSimParams p = varied(FloorScript::stand, WalkerModel::plate, s, 1.0);
        ASSERT_EQ(niw::sim::validate(p.walker), nullptr);
    }
    for (int k = 0; k < 8; ++k) {
        EXPECT_LT(lo[k], 0.05) << k;
        EXPECT_GT(hi[k], 0.95) << k;
    }
    EXPECT_NE(niw::sim::draw_variation(1, base, kFloor).mass_kg, niw::sim::draw_variation(2, base, kFloor).mass_kg);
}

TEST(Scenarios, GainErrorsScaleEachSensorWithinTheirBound)
{
    FloorSimParams p;
    p.script = FloorScript::stand;
    p.seconds = 0.1;
    p.errors = {0.0, 0.0, 0.0, 0.05};
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(144);
    sim.frame(0, frame);
    int off = 0;
    for (std::size_t i = 0; i < frame.size(); ++i) {
        const double c = sim.clean()[i];
        if (c < 1.0) continue;
        ASSERT_LE(std::abs(frame[i] / c - 1.0), 0.05 + 1e-6);
        off += std::abs(frame[i] / c - 1.0) > 0.005;
    }
    EXPECT_GT(off, 0);
}

TEST(Scenarios, NamesRoundTripAndBadParametersAreRefused)
{
    for (FloorScript s : {FloorScript::spin_90, FloorScript::spin_180, FloorScript::side_step, FloorScript::backward,
                          FloorScript::stop_and_stand, FloorScript::step_in_place, FloorScript::anywhere,
                          FloorScript::random_walk}) {
        FloorScript back = FloorScript::cross;
        ASSERT_TRUE(niw::sim::parse_script(niw::sim::script_name(s), back));
        EXPECT_EQ(back, s);
    }
    for (WalkerModel m : {WalkerModel::standard, WalkerModel::plate}) {
        WalkerModel back = WalkerModel::standard;
        ASSERT_TRUE(niw::sim::parse_model(niw::sim::model_name(m), back));
        EXPECT_EQ(back, m);
    }
    WalkerModel x;
    EXPECT_FALSE(niw::sim::parse_model("hopper", x));
    for (WalkerModel m : {WalkerModel::standard, WalkerModel::plate}) {
        auto refused = [m](auto change) {
            FloorSimParams p;
            p.model = m;
            change(p);
            EXPECT_THROW(FloorSimulator(kFloor, p), std::invalid_argument);
        };
        refused([](FloorSimParams& p) { p.walker.foot_length_m = 0.6; });
        refused([](FloorSimParams& p) { p.walker.foot_width_m = std::nan(""); });
        refused([](FloorSimParams& p) { p.errors.gain = -0.1; });
        refused([](FloorSimParams& p) {
            p.script = FloorScript::anywhere;
            p.at = niw::sim::Pose{0, std::nan(""), 0};
        });
    }
}

TEST(PlateWalker, FramesAllocateNothing)
{
    for (FloorScript s : {FloorScript::cross, FloorScript::two_walkers, FloorScript::jump, FloorScript::slide,
                          FloorScript::random_walk}) {
        FloorSimParams p = varied(s, WalkerModel::plate, 3, 10.0);
        FloorSimulator sim(kFloor, p);
        std::vector<float> frame(144);
        sim.frame(0, frame);
        niw::test::AllocationCounter count;
        for (long n = 0; n < sim.frame_count(); ++n) sim.frame(n, frame);
        EXPECT_EQ(count.allocations(), 0u) << niw::sim::script_name(s);
    }
}
