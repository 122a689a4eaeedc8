// The floor simulator (dsp/include/niw/sim/floor_walker.hpp): footprint integration,
// tile equilibrium, gait, the standing scripts' force profiles, sensor errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"

using niw::floor::Geometry;
using niw::floor::Point;
using niw::sim::FloorScript;
using niw::sim::FloorSimParams;
using niw::sim::FloorSimulator;
using niw::sim::Footprint;
using niw::sim::Pose;
using niw::sim::SoleRoll;

namespace {

const Geometry kFloor = niw::floor::niw_floor();

FloorSimParams clean_params(FloorScript script, double seconds = 10.0, double rate = 100.0)
{
    FloorSimParams p;
    p.script = script;
    p.seconds = seconds;
    p.rate_hz = rate;
    p.errors = {0.0, 0.0, 0.0};
    return p;
}

double weight(const FloorSimParams& p) { return p.walker.mass_kg * niw::sim::kGravity; }

double sum(std::span<const float> v)
{
    double s = 0.0;
    for (float x : v) s += x;
    return s;
}

// Total clean force per frame over a run.
std::vector<double> totals(FloorSimulator& sim)
{
    std::vector<float> frame(144);
    std::vector<double> out;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        out.push_back(sum(sim.clean()));
    }
    return out;
}

std::vector<Footprint::TileSum> press_alone(const Footprint& f, const Pose& pose, int side, double force,
                                            const SoleRoll& roll, Footprint::Load* load = nullptr)
{
    std::vector<Footprint::TileSum> tiles(static_cast<std::size_t>(kFloor.tiles()));
    const auto l = f.press(kFloor, pose, side, force, roll, tiles);
    if (load) *load = l;
    return tiles;
}

// Position along the foot's axis, from its midpoint.
double along(const Pose& p, Point c) { return (c.x_m - p.x_m) * std::cos(p.theta_rad) + (c.y_m - p.y_m) * std::sin(p.theta_rad); }

}  // namespace

// --- the footprint ------------------------------------------------------------------------

TEST(Footprint, SoleIsFootSized)
{
    const Footprint f;
    EXPECT_NEAR(f.length_m(), 0.26, 1e-12);
    EXPECT_NEAR(f.width_m(), 0.10, 1e-12);
    // An adult shoe sole touches 120-200 cm^2 of floor.
    EXPECT_GT(f.area_m2(), 0.012);
    EXPECT_LT(f.area_m2(), 0.020);
    EXPECT_GT(f.samples(), 500u);
}

// Anywhere on the floor, across tile edges and corners, the tiles together carry exactly
// the foot's force.
TEST(Footprint, PressConservesForceAcrossTiles)
{
    const Footprint f;
    int straddling = 0;
    for (int k = 0; k < 200; ++k) {
        const Pose pose{0.2 + 1.4 * std::fmod(k * 0.6180339887, 1.0), 0.2 + 1.4 * std::fmod(k * 0.41421356, 1.0),
                        0.1 * k};
        const SoleRoll roll = niw::sim::gait_roll(std::fmod(k * 0.137, 1.0));
        Footprint::Load load;
        const auto tiles = press_alone(f, pose, k % 2, 700.0, roll, &load);
        double total = 0.0;
        int loaded = 0;
        for (const auto& t : tiles) {
            total += t.force_n;
            loaded += t.force_n > 0.0;
        }
        straddling += loaded > 1;
        ASSERT_NEAR(total, 700.0, 1e-9) << k;
        ASSERT_NEAR(load.force_n, 700.0, 1e-9) << k;
        ASSERT_EQ(load.samples_on_floor, static_cast<int>(f.samples())) << k;
    }
    EXPECT_GT(straddling, 50);  // the poses did cross tile edges
}

// The frame's corner sensors, through each tile's equilibrium, give back the pressure
// centroid integrated over that tile, and their sum is the feet's force.
TEST(Footprint, SensorsByEquilibriumGiveTheIntegratedTileCentroids)
{
    FloorSimulator sim(kFloor, clean_params(FloorScript::cross, 6.0));
    std::vector<float> frame(144);
    int tiles_checked = 0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        double feet = 0.0;
        for (const auto& ft : sim.feet()) feet += ft.force_n;
        ASSERT_NEAR(sum(sim.clean()), feet, 1e-5 * std::max(1.0, feet)) << n;
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c) {
                const auto& ts = sim.tile_sums()[static_cast<std::size_t>(kFloor.tile_index(r, c))];
                if (ts.force_n < 1.0) continue;
                const auto load = niw::floor::tile_load(kFloor, r, c, sim.clean());
                ASSERT_NEAR(load.force_n, ts.force_n, 1e-5 * ts.force_n);
                ASSERT_NEAR(load.centroid.x_m, ts.moment_x / ts.force_n, 1e-5);
                ASSERT_NEAR(load.centroid.y_m, ts.moment_y / ts.force_n, 1e-5);
                ++tiles_checked;
            }
    }
    EXPECT_GT(tiles_checked, 300);
}

// A foot wholly on one tile: that tile's centroid from its four sensors is the foot's
// pressure centroid.
TEST(Footprint, FootOnOneTileIsSeenAtItsCentroid)
{
    FloorSimulator sim(kFloor, clean_params(FloorScript::stand, 2.0));
    std::vector<float> frame(144);
    for (long n = 0; n < sim.frame_count(); n += 7) {
        sim.frame(n, frame);
        const auto feet = sim.feet();
        const int tiles[2] = {kFloor.tile_index(3, 2), kFloor.tile_index(2, 2)};  // left, right
        for (int side = 0; side < 2; ++side) {
            const int r = tiles[side] / 6, c = tiles[side] % 6;
            const auto load = niw::floor::tile_load(kFloor, r, c, sim.clean());
            EXPECT_NEAR(load.force_n, feet[side].force_n, 1e-4);
            EXPECT_NEAR(load.centroid.x_m, feet[side].centroid.x_m, 1e-5);
            EXPECT_NEAR(load.centroid.y_m, feet[side].centroid.y_m, 1e-5);
        }
    }
}

// The 5 mm sampling agrees with a 1 mm one: on the centroid, and on how a foot across a
// tile edge is shared between the tiles.
TEST(Footprint, IntegrationConvergesWithTheGrid)
{
    const Footprint coarse, fine(0.26, 0.10, 0.001);
    const double edge = kFloor.pitch_m;
    for (double offset : {-0.10, -0.05, -0.01, 0.0, 0.02, 0.07}) {
        for (double s : {0.05, 0.3, 0.5, 0.8, 0.97}) {
            const Pose pose{edge + offset, 0.45, 0.3};
            const SoleRoll roll = niw::sim::gait_roll(s);
            Footprint::Load a, b;
            const auto ta = press_alone(coarse, pose, 0, 700.0, roll, &a);
            const auto tb = press_alone(fine, pose, 0, 700.0, roll, &b);
            EXPECT_NEAR(a.centroid.x_m, b.centroid.x_m, 0.002);
            EXPECT_NEAR(a.centroid.y_m, b.centroid.y_m, 0.002);
            for (std::size_t t = 0; t < ta.size(); ++t) EXPECT_NEAR(ta[t].force_n, tb[t].force_n, 0.015 * 700.0);
        }
    }
}

// During stance the centre of pressure runs from the heel to the toes.
TEST(Footprint, PressureRollsFromHeelToToe)
{
    const Footprint f;
    const Pose pose{0.9, 0.9, 0.4};
    double prev = -1.0;
    double first = 0.0, last = 0.0;
    for (int i = 0; i <= 100; ++i) {
        Footprint::Load load;
        press_alone(f, pose, 1, 500.0, niw::sim::gait_roll(i / 100.0), &load);
        const double u = along(pose, load.centroid);
        EXPECT_GE(u, prev - 1e-4) << i;
        prev = u;
        if (i == 0) first = u;
        last = u;
    }
    EXPECT_LT(first, -0.08);  // under the heel, near the back of a 0.26 m sole
    EXPECT_GT(last, 0.07);    // over the toes
    Footprint::Load standing;
    press_alone(f, pose, 1, 500.0, niw::sim::standing_roll(), &standing);
    EXPECT_NEAR(along(pose, standing.centroid), -0.13 + 0.41 * 0.26, 0.015);
}

// --- gait ---------------------------------------------------------------------------------

TEST(Gait, TwoStancesPerStrideCarryTheBodyWeightWithADoubleHump)
{
    for (double sf : {0.58, 0.62, 0.7}) {
        double integral = 0.0, peak1 = 0.0, peak2 = 0.0;
        const int n = 10000;
        for (int i = 0; i < n; ++i) {
            const double s = (i + 0.5) / n, f = niw::sim::gait_force_bw(s, sf);
            integral += f / n;
            (s < 0.5 ? peak1 : peak2) = std::max(s < 0.5 ? peak1 : peak2, f);
        }
        // 2 stances x (stance = sf x stride) x mean force = stride x body weight.
        EXPECT_NEAR(2.0 * sf * integral, 1.0, 1e-6);
        const double valley = niw::sim::gait_force_bw(0.5, sf);
        EXPECT_GT(peak1, valley + 0.2);
        EXPECT_NEAR(peak1, peak2, 1e-3);
        if (sf == 0.62) {
            EXPECT_NEAR(peak1, 1.08, 0.05);
            EXPECT_NEAR(valley, 0.74, 0.05);
        }
    }
}

struct Event {
    int foot;
    double t;
};

// Heel strikes (stance begins) and toe-offs from the truth of a run.
void stance_events(FloorSimulator& sim, std::vector<Event>& strikes, std::vector<Event>& offs)
{
    std::vector<float> frame(144);
    bool prev[2] = {false, false};
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        for (int f = 0; f < 2; ++f) {
            const bool st = sim.feet()[static_cast<std::size_t>(f)].stance;
            if (n > 0 && st && !prev[f]) strikes.push_back({f, sim.time_s(n)});
            if (n > 0 && !st && prev[f]) offs.push_back({f, sim.time_s(n)});
            prev[f] = st;
        }
    }
}

TEST(Gait, FeetAlternateWithDoubleSupportAndNoFlight)
{
    FloorSimParams p = clean_params(FloorScript::cross, 12.0, 1000.0);
    FloorSimulator sim(kFloor, p);
    std::vector<Event> strikes, offs;
    stance_events(sim, strikes, offs);
    ASSERT_GT(strikes.size(), 15u);
    const double step = 60.0 / p.walker.cadence_steps_per_min;
    for (std::size_t k = 1; k < strikes.size(); ++k) {
        EXPECT_NE(strikes[k].foot, strikes[k - 1].foot) << k;                 // left, right, left...
        EXPECT_NEAR(strikes[k].t - strikes[k - 1].t, step, 0.06 * step) << k;  // at the cadence
    }
    // Each stance lasts 62% of a stride (2 steps); the other foot lands before it lifts.
    for (const Event& off : offs) {
        auto on = std::find_if(strikes.rbegin(), strikes.rend(), [&](const Event& e) { return e.foot == off.foot && e.t < off.t; });
        if (on == strikes.rend()) continue;
        EXPECT_NEAR(off.t - on->t, 0.62 * 2 * step, 0.05 * step);
    }
    // Never both feet in the air while walking.
    std::vector<float> frame(144);
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        ASSERT_TRUE(sim.feet()[0].stance || sim.feet()[1].stance) << n;
    }
}

// A foot stays put while it is on the ground; contact is stance with part of the sole on
// the floor, so a stance beyond the floor's edge is no contact.
TEST(Gait, ContactFlagsFollowStanceOnTheFloor)
{
    FloorSimulator sim(kFloor, clean_params(FloorScript::cross, 12.0));
    std::vector<float> frame(144);
    Pose held[2];
    bool was[2] = {false, false};
    int contacts = 0, stance_off_floor = 0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        for (int f = 0; f < 2; ++f) {
            const auto& ft = sim.feet()[static_cast<std::size_t>(f)];
            if (ft.stance && was[f]) {
                EXPECT_EQ(ft.pose.x_m, held[f].x_m);
                EXPECT_EQ(ft.pose.y_m, held[f].y_m);
            }
            held[f] = ft.pose;
            was[f] = ft.stance;
            const bool far_off = ft.pose.x_m < -0.2 || ft.pose.x_m > kFloor.width_m() + 0.2;
            if (ft.contact) {
                ++contacts;
                EXPECT_TRUE(ft.stance);
                EXPECT_FALSE(far_off);
            }
            if (ft.stance && far_off) {
                ++stance_off_floor;
                EXPECT_FALSE(ft.contact);
                EXPECT_EQ(ft.force_n, 0.0);
            }
            if (!ft.stance) {
                EXPECT_EQ(ft.force_n, 0.0);
            }
        }
    }
    EXPECT_GT(contacts, 200);
    EXPECT_GT(stance_off_floor, 100);  // the turns beyond the edges
}

// Over whole strides the feet carry exactly the body weight; the sum of both feet swings
// above it in double support and below it in single support.
TEST(Gait, WalkingAveragesTheBodyWeight)
{
    const FloorSimParams p = clean_params(FloorScript::cross, 30.0);
    const auto walkers = niw::sim::make_walkers(p.script, p.walker, kFloor, p.seconds, 1);
    const auto& w = walkers.front();
    const double stride = 2 * 60.0 / p.walker.cadence_steps_per_min;
    double mean = 0.0, lo = 1e9, hi = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double f = w.body_force_n(2.0 + 20 * stride * (i + 0.5) / n);
        mean += f / n;
        lo = std::min(lo, f);
        hi = std::max(hi, f);
    }
    EXPECT_NEAR(mean, weight(p), 0.01 * weight(p));
    EXPECT_LT(lo, 0.85 * weight(p));
    EXPECT_GT(hi, 1.15 * weight(p));
}

// The walk crosses the floor: feet on tiles from one edge to the other, x increasing on
// the way out.
TEST(Gait, CrossingStraightCoversTheFloor)
{
    FloorSimulator sim(kFloor, clean_params(FloorScript::cross, 3.0));
    std::vector<float> frame(144);
    double min_x = 10, max_x = -10;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        for (const auto& ft : sim.feet())
            if (ft.force_n > 0) {
                min_x = std::min(min_x, ft.centroid.x_m);
                max_x = std::max(max_x, ft.centroid.x_m);
                EXPECT_NEAR(ft.centroid.y_m, kFloor.depth_m() / 2, 0.12);
            }
    }
    EXPECT_LT(min_x, 0.3);
    EXPECT_GT(max_x, 1.5);
}

TEST(Gait, DiagonalAndTurnScripts)
{
    {
        FloorSimulator sim(kFloor, clean_params(FloorScript::diagonal, 4.0));
        std::vector<float> frame(144);
        int seen = 0;
        for (long n = 0; n < sim.frame_count(); ++n) {
            sim.frame(n, frame);
            for (const auto& ft : sim.feet())
                if (ft.force_n > 50) {
                    EXPECT_NEAR(ft.centroid.x_m - ft.centroid.y_m, 0.0, 0.2);  // on the diagonal
                    ++seen;
                }
        }
        EXPECT_GT(seen, 100);
    }
    {
        // Turning round in the middle: the feet's headings go through half a turn there.
        FloorSimulator sim(kFloor, clean_params(FloorScript::turn, 6.0));
        std::vector<float> frame(144);
        double cos_min = 1.0, cos_max = -1.0;
        for (long n = 0; n < sim.frame_count(); ++n) {
            sim.frame(n, frame);
            for (const auto& ft : sim.feet())
                if (ft.contact && std::abs(ft.pose.x_m - kFloor.width_m() / 2) < 0.25) {
                    cos_min = std::min(cos_min, std::cos(ft.pose.theta_rad));
                    cos_max = std::max(cos_max, std::cos(ft.pose.theta_rad));
                }
        }
        EXPECT_GT(cos_max, 0.9);   // facing +x on the way in
        EXPECT_LT(cos_min, -0.9);  // facing -x on the way out
    }
}

TEST(Gait, TwoWalkersPassInOppositeDirections)
{
    FloorSimParams p = clean_params(FloorScript::two_walkers, 3.0);
    FloorSimulator sim(kFloor, p);
    ASSERT_EQ(sim.feet().size(), 4u);
    std::vector<float> frame(144);
    sim.frame(0, frame);
    const double a0 = sim.feet()[0].pose.x_m, b0 = sim.feet()[2].pose.x_m;
    int all_four = 0;
    double peak[2] = {0, 0};
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        const auto f = sim.feet();
        all_four += f[0].contact + f[1].contact > 0 && f[2].contact + f[3].contact > 0;
        peak[0] = std::max(peak[0], std::max(f[0].body_force_n, f[1].body_force_n));
        peak[1] = std::max(peak[1], std::max(f[2].body_force_n, f[3].body_force_n));
    }
    EXPECT_GT(sim.feet()[0].pose.x_m, a0 + 1.0);
    EXPECT_LT(sim.feet()[2].pose.x_m, b0 - 1.0);
    EXPECT_GT(all_four, 50);  // both on the floor together
    EXPECT_NEAR(peak[1] / peak[0], 0.8, 0.05);  // the second is lighter
}

// --- standing scripts ---------------------------------------------------------------------

TEST(Standing, QuietStandingCarriesExactlyTheWeightWithSway)
{
    const FloorSimParams p = clean_params(FloorScript::stand, 10.0);
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(144);
    double lo = 1e9, hi = -1e9;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        ASSERT_NEAR(sum(sim.clean()), weight(p), 1e-5 * weight(p));
        ASSERT_TRUE(sim.feet()[0].contact && sim.feet()[1].contact);
        const double share = sim.feet()[0].force_n / weight(p);
        EXPECT_NEAR(share, 0.5, 0.04);
        lo = std::min(lo, sim.feet()[0].centroid.x_m);
        hi = std::max(hi, sim.feet()[0].centroid.x_m);
    }
    EXPECT_GT(hi - lo, 0.003);  // it sways...
    EXPECT_LT(hi - lo, 0.04);   // ...by millimetres to a centimetre or two
}

TEST(Standing, OneFootLiftsTheRightFoot)
{
    const FloorSimParams p = clean_params(FloorScript::one_foot, 6.0);
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(144);
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        const double t = sim.time_s(n);
        const auto f = sim.feet();
        ASSERT_NEAR(sum(sim.clean()), weight(p), 1e-5 * weight(p)) << t;
        if (t < 0.9) {
            EXPECT_TRUE(f[1].contact);
            EXPECT_NEAR(f[0].force_n / weight(p), 0.5, 0.04);
        }
        if (t > 1.6 && t < 5.4) {
            EXPECT_FALSE(f[1].contact) << t;
            EXPECT_EQ(f[1].force_n, 0.0);
            EXPECT_NEAR(f[0].force_n, weight(p), 1e-6 * weight(p));
        }
        if (t > 5.6 && t < 5.9) {
            EXPECT_TRUE(f[1].contact) << t;
        }
    }
}

// Seed 2.1.5 / 2.2.2: crouching shows a dip then a rise in total force going down, and
// the mirror image coming up; nothing moves on average.
TEST(Standing, CrouchDipsThenRisesAndComesBack)
{
    using namespace niw::sim::timeline;
    const FloorSimParams p = clean_params(FloorScript::crouch, kCrouchPeriod, 1000.0);
    FloorSimulator sim(kFloor, p);
    const auto tot = totals(sim);
    const double bw = weight(p);
    auto at = [&](double t) { return tot[static_cast<std::size_t>(std::lround(t * 1000.0))]; };
    auto arg = [&](double a, double b, bool max) {
        std::size_t best = static_cast<std::size_t>(a * 1000);
        for (auto i = best; i < static_cast<std::size_t>(b * 1000); ++i)
            if (max ? tot[i] > tot[best] : tot[i] < tot[best]) best = i;
        return best / 1000.0;
    };
    EXPECT_NEAR(at(0.5), bw, 1e-4 * bw);
    const double down_end = kCrouchStart + kCrouchDescent, up = down_end + kCrouchHold;
    const double dip = arg(kCrouchStart, down_end, false), rise = arg(kCrouchStart, down_end, true);
    EXPECT_LT(dip, rise);
    EXPECT_LT(at(dip), 0.8 * bw);
    EXPECT_GT(at(rise), 1.2 * bw);
    EXPECT_NEAR(at(down_end + 0.3), bw, 1e-4 * bw);  // held down
    const double push = arg(up, up + kCrouchAscent, true), ease = arg(up, up + kCrouchAscent, false);
    EXPECT_LT(push, ease);
    EXPECT_GT(at(push), 1.15 * bw);
    EXPECT_LT(at(ease), 0.85 * bw);
    EXPECT_NEAR(at(kCrouchPeriod - 0.1), bw, 1e-4 * bw);
    double mean = 0.0;
    for (double f : tot) mean += f / static_cast<double>(tot.size());
    EXPECT_NEAR(mean, bw, 0.002 * bw);
}

// A jump: push-off peak, flight with no force and no contact, a landing peak; the
// impulses balance (the mean force over the period is the weight).
TEST(Standing, JumpHasPushOffFlightAndLanding)
{
    using namespace niw::sim::timeline;
    const FloorSimParams p = clean_params(FloorScript::jump, kJumpPeriod, 1000.0);
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(144);
    const double bw = weight(p);
    std::vector<double> tot;
    double flight_start = -1, flight_end = -1, toes_ahead = 0.0;
    Pose rest;
    double rest_u = 0.0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        const double t = sim.time_s(n);
        const auto f = sim.feet();
        tot.push_back(sum(sim.clean()));
        if (n == 500) {
            rest = f[0].pose;
            rest_u = along(rest, f[0].centroid);
        }
        const bool air = !f[0].contact && !f[1].contact;
        if (air) {
            EXPECT_EQ(tot.back(), 0.0);
            if (flight_start < 0) flight_start = t;
            flight_end = t;
        }
        if (t > kJumpStart + kJumpPushOff - 0.1 && t < kJumpStart + kJumpPushOff - 0.02)
            toes_ahead = std::max(toes_ahead, along(rest, f[0].centroid) - rest_u);
    }
    ASSERT_GT(flight_start, 0);
    EXPECT_NEAR(flight_end - flight_start, kJumpFlight, 0.01);
    const auto k0 = static_cast<std::size_t>(flight_start * 1000), k1 = static_cast<std::size_t>(flight_end * 1000);
    const double push = *std::max_element(tot.begin(), tot.begin() + static_cast<long>(k0));
    const double land = *std::max_element(tot.begin() + static_cast<long>(k1), tot.end());
    const double dip = *std::min_element(tot.begin() + 1000, tot.begin() + 1400);
    EXPECT_GT(push, 2.0 * bw);
    EXPECT_LT(push, 3.0 * bw);
    EXPECT_GT(land, 2.0 * bw);
    EXPECT_LT(land, 4.0 * bw);
    EXPECT_LT(dip, 0.6 * bw);  // the countermovement unweights first
    EXPECT_GT(toes_ahead, 0.04);  // up on the toes before take-off
    double mean = 0.0;
    for (double f : tot) mean += f / static_cast<double>(tot.size());
    EXPECT_NEAR(mean, bw, 0.005 * bw);
}

// --- sensor errors, determinism, real-time safety ---------------------------------------

TEST(Sensors, NoiseHasTheGivenStandardDeviation)
{
    FloorSimParams p = clean_params(FloorScript::stand, 10.0);
    p.errors.noise_n = 0.5;
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(144);
    double s = 0.0, s2 = 0.0;
    long count = 0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        for (std::size_t i = 0; i < frame.size(); ++i) {
            if (sim.clean()[i] != 0.0f) continue;
            s += frame[i];
            s2 += frame[i] * frame[i];
            ++count;
        }
    }
    ASSERT_GT(count, 100000);
    const double mean = s / count, sd = std::sqrt(s2 / count - mean * mean);
    EXPECT_NEAR(mean, 0.0, 0.01);
    EXPECT_NEAR(sd, 0.5, 0.01);
}

TEST(Sensors, OffsetsAreFixedAndSpreadDriftStartsAtZeroAndStaysBounded)
{
    FloorSimParams p = clean_params(FloorScript::cross, 200.0, 1.0);
    p.errors.offset_n = 2.0;
    FloorSimulator a(kFloor, p);
    std::vector<float> f0(144), f1(144);
    a.frame(0, f0);
    for (float v : a.clean()) ASSERT_EQ(v, 0.0f);  // nobody on the floor yet
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t i = 0; i < 144; ++i) {
        EXPECT_LE(std::abs(f0[i]), 2.0f);
        lo = std::min(lo, f0[i]);
        hi = std::max(hi, f0[i]);
    }
    EXPECT_GT(hi - lo, 3.0f);
    int loaded = 0;
    for (long n = 1; n < 200; ++n) {
        a.frame(n, f1);
        for (std::size_t i = 0; i < 144; ++i) {
            if (a.clean()[i] == 0.0f) {
                ASSERT_EQ(f1[i], f0[i]);  // the same offset frame after frame
            } else {
                ++loaded;
            }
        }
    }
    EXPECT_GT(loaded, 100);

    p.errors = {0.0, 0.0, 1.0};
    FloorSimulator b(kFloor, p);
    b.frame(0, f0);
    for (float v : f0) EXPECT_EQ(v, 0.0f);
    double moved = 0.0;
    for (long n = 1; n < 200; n += 10) {
        b.frame(n, f1);
        for (std::size_t i = 0; i < 144; ++i) {
            const double d = f1[i] - b.clean()[i];
            EXPECT_LE(std::abs(d), 2.0 + 1e-6);  // a sinusoid of amplitude <= 1 from its start
            moved = std::max(moved, std::abs(d));
        }
    }
    EXPECT_GT(moved, 0.5);
}

TEST(Sensors, SameSeedSameFramesInAnyOrderOtherSeedOtherFrames)
{
    FloorSimParams p;
    p.seconds = 5;
    FloorSimulator a(kFloor, p), b(kFloor, p);
    p.seed = 2;
    FloorSimulator c(kFloor, p);
    std::vector<float> fa(144), fb(144), fc(144);
    int differ = 0;
    for (long n = 0; n < 500; ++n) {
        a.frame(n, fa);
        b.frame(499 - n, fb);  // b goes backwards...
        b.frame(n, fb);        // ...and is asked again
        c.frame(n, fc);
        ASSERT_EQ(fa, fb) << n;
        differ += fa != fc;
    }
    EXPECT_EQ(differ, 500);
}

TEST(Sensors, FramesAllocateNothing)
{
    for (FloorScript s : {FloorScript::cross, FloorScript::two_walkers, FloorScript::jump}) {
        FloorSimParams p;
        p.script = s;
        FloorSimulator sim(kFloor, p);
        std::vector<float> frame(144);
        sim.frame(0, frame);
        niw::test::AllocationCounter count;
        for (long n = 0; n < sim.frame_count(); ++n) sim.frame(n, frame);
        EXPECT_EQ(count.allocations(), 0u) << niw::sim::script_name(s);
    }
}

TEST(Scripts, NamesRoundTripAndBadParametersAreRefused)
{
    for (FloorScript s : {FloorScript::cross, FloorScript::diagonal, FloorScript::turn, FloorScript::stand,
                          FloorScript::one_foot, FloorScript::crouch, FloorScript::jump, FloorScript::two_walkers}) {
        FloorScript back = FloorScript::cross;
        ASSERT_TRUE(niw::sim::parse_script(niw::sim::script_name(s), back));
        EXPECT_EQ(back, s);
    }
    FloorScript x;
    EXPECT_FALSE(niw::sim::parse_script("moonwalk", x));

    auto refused = [](auto change) {
        FloorSimParams p;
        change(p);
        EXPECT_THROW(FloorSimulator(kFloor, p), std::invalid_argument);
    };
    refused([](FloorSimParams& p) { p.rate_hz = 0; });
    refused([](FloorSimParams& p) { p.rate_hz = std::nan(""); });
    refused([](FloorSimParams& p) { p.seconds = -1; });
    refused([](FloorSimParams& p) { p.walker.mass_kg = std::numeric_limits<double>::infinity(); });
    refused([](FloorSimParams& p) { p.walker.cadence_steps_per_min = 0; });
    refused([](FloorSimParams& p) { p.walker.step_length_m = 3; });
    refused([](FloorSimParams& p) { p.errors.noise_n = -1; });
    refused([](FloorSimParams& p) { p.lane = std::nan(""); });
    refused([](FloorSimParams& p) {
        p.script = FloorScript::stand;
        p.at = Pose{std::nan(""), 0, 0};
    });
    FloorSimParams p;
    FloorSimulator sim(kFloor, p);
    std::vector<float> short_frame(10);
    EXPECT_THROW(sim.frame(0, short_frame), std::invalid_argument);
}
