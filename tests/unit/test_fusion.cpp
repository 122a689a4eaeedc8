// dsp/fusion: one foot's Kalman filter over motion capture and the force tracker. On a
// simulated walk (niw sim floor's cross, 0.57 N noise) with the real SIR tracker
// (SirConfig::improved()) and simulated markers, 30% of the frames occluded at random:
// where markers are seen the fused error stays within 2 cm of mocap alone; where they are
// not it stays within the force tracker's. Sanity checks: markers below the floor, jumps
// (refused, then believed when they persist), force and markers that disagree; bad
// settings refused; nothing allocated per update.
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/fusion/foot_fusion.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/sim/mocap.hpp"
#include "niw/track/sir.hpp"

namespace fu = niw::fusion;

TEST(Fusion, OccludedMocapAndTheForceTracker)
{
    const niw::floor::Geometry g = niw::floor::niw_floor();
    niw::sim::FloorSimParams sp;
    sp.script = niw::sim::FloorScript::cross;
    sp.rate_hz = 100.0;
    sp.seconds = 10.0;
    sp.errors.noise_n = 0.57;
    sp.seed = 3;
    niw::sim::FloorSimulator sim(g, sp);
    niw::track::SirConfig tc = niw::track::SirConfig::improved();
    tc.default_dt_s = 0.01;
    niw::track::SirTracker tracker(g, tc);
    niw::sim::MocapRecorder rec;
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    std::vector<std::vector<niw::sim::FootTruth>> truth;
    std::vector<niw::track::Estimate> est;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        tracker.update(sim.time_s(n), frame);
        est.push_back(tracker.estimate());
        rec.add(sim.time_s(n), sim.feet().first(2));
        truth.emplace_back(sim.feet().begin(), sim.feet().begin() + 2);
    }
    niw::sim::MocapParams mp;
    mp.occlusion = 0.3;
    mp.seed = 11;
    const auto markers = rec.markers(mp);

    double seen_fused = 0, seen_mocap = 0, hid_fused = 0, hid_track = 0;
    long seen = 0, hidden = 0;
    for (int f = 0; f < 2; ++f) {
        fu::FootFusion fusion;
        for (std::size_t n = 0; n < markers.size(); ++n) {
            const double t = sim.time_s(static_cast<long>(n));
            const Eigen::Vector3d* heel = nullptr;
            const Eigen::Vector3d* toe = nullptr;
            Eigen::Vector3d h, o;
            for (const auto& m : markers[n]) {
                if (m.id == 2 * f + 1) h = {m.x_m, m.y_m, m.z_m}, heel = &h;
                if (m.id == 2 * f + 2) o = {m.x_m, m.y_m, m.z_m}, toe = &o;
            }
            if (heel || toe) fusion.markers(t, heel, toe);
            const auto& e = est[n].feet[static_cast<std::size_t>(f)];
            if (est[n].tracking) fusion.force(t, e.x_m, e.y_m, e.theta_rad, e.contact, truth[n][f].force_n);
            if (!fusion.last().initialised) continue;
            const auto& tr = truth[n][f].pose;
            const double ef = std::hypot(fusion.last().x_m - tr.x_m, fusion.last().y_m - tr.y_m);
            if (heel && toe) {
                const double em = std::hypot((h(0) + o(0)) / 2 - tr.x_m, (h(1) + o(1)) / 2 - tr.y_m);
                seen_fused += ef * ef, seen_mocap += em * em, ++seen;
            } else if (!heel && !toe && est[n].tracking) {
                const double et = std::hypot(e.x_m - tr.x_m, e.y_m - tr.y_m);
                hid_fused += ef * ef, hid_track += et * et, ++hidden;
            }
        }
        EXPECT_EQ(fusion.counters().jumps, 0) << "no jump in clean mocap";
        // most occlusions are a frame or two: the prediction from the markers carries them;
        // longer ones (markers older than marker_fresh_s) take the force tracker's estimate
        EXPECT_GT(fusion.counters().force_updates, 0) << "long occlusions used the force tracker";
    }
    ASSERT_GT(seen, 1000);
    ASSERT_GT(hidden, 300);
    const double rs_f = std::sqrt(seen_fused / seen), rs_m = std::sqrt(seen_mocap / seen);
    const double rh_f = std::sqrt(hid_fused / hidden), rh_t = std::sqrt(hid_track / hidden);
    std::printf("fusion: markers seen %ld foot-frames: fused %.4f m vs mocap alone %.4f m; occluded %ld: fused %.4f m vs "
                "force tracker %.4f m\n", seen, rs_f, rs_m, hidden, rh_f, rh_t);
    EXPECT_LE(rs_f, rs_m + 0.02);
    EXPECT_LE(rh_f, rh_t);
}

TEST(Fusion, SanityChecks)
{
    fu::FootFusion f;
    const Eigen::Vector3d heel(0.5, 0.5, 0.02), toe(0.7, 0.5, 0.02);
    ASSERT_TRUE(f.markers(0.0, &heel, &toe));
    EXPECT_NEAR(f.last().x_m, 0.6, 1e-9);
    EXPECT_NEAR(f.last().yaw_rad, 0.0, 1e-9);
    double t = 0.0;
    for (int k = 0; k < 20; ++k) f.markers(t += 0.01, &heel, &toe);
    // below the floor: refused, counted
    const Eigen::Vector3d sunk(0.5, 0.5, -0.2);
    EXPECT_FALSE(f.markers(t += 0.01, &sunk, nullptr));
    EXPECT_EQ(f.counters().below_floor, 1);
    // a jump of 0.5 m: refused, until it has persisted accept_after times
    const Eigen::Vector3d h2(1.0, 0.5, 0.02), t2(1.2, 0.5, 0.02);
    for (int k = 1; k < 5; ++k) EXPECT_FALSE(f.markers(t += 0.01, &h2, &t2)) << k;
    EXPECT_NEAR(f.last().x_m, 0.6, 1e-3) << "the estimate stayed";
    EXPECT_TRUE(f.markers(t += 0.01, &h2, &t2)) << "the fifth is believed";
    EXPECT_EQ(f.counters().jumps, 5);
    EXPECT_EQ(f.counters().resets, 1);
    EXPECT_NEAR(f.last().x_m, 1.1, 1e-9);
    // force and markers that disagree (both in contact, 0.4 m apart): counted, not used
    f.force(t += 0.005, 0.7, 0.5, 0.0, true, 400.0);
    EXPECT_EQ(f.counters().disagreements, 1);
    EXPECT_NEAR(f.last().x_m, 1.1, 1e-3);
    EXPECT_EQ(f.last().force_n, 400.0);
    // markers gone: the force estimate is used (and z goes to the floor)
    for (int k = 0; k < 100; ++k) f.force(t += 0.01, 1.15, 0.5, 0.0, true, 400.0);
    EXPECT_NEAR(f.last().x_m, 1.15, 0.01);
    EXPECT_NEAR(f.last().z_m, 0.0, 0.01);
    // markers back after a second unseen, far from where the force estimate carried the
    // filter: taken at once (nothing recent to call them a jump against)
    const Eigen::Vector3d h3(2.0, 0.5, 0.02), t3(2.2, 0.5, 0.02);
    EXPECT_TRUE(f.markers(t += 0.01, &h3, &t3));
    EXPECT_NEAR(f.last().x_m, 2.1, 1e-9);
    EXPECT_EQ(f.counters().resets, 2);
    // NaN markers are refused like ones below the floor
    const Eigen::Vector3d nan(NAN, 0.5, 0.02);
    EXPECT_FALSE(f.markers(t += 0.01, &nan, nullptr));

    fu::FusionConfig bad;
    bad.marker_sigma_m = 0.0;
    EXPECT_THROW(fu::FootFusion{bad}, std::invalid_argument);
    bad = {};
    bad.accept_after = 0;
    EXPECT_NE(fu::validate(bad), nullptr);
}

TEST(Fusion, NoAllocationPerUpdate)
{
    fu::FootFusion f;
    const Eigen::Vector3d heel(0.5, 0.5, 0.02), toe(0.7, 0.5, 0.02);
    f.markers(0.0, &heel, &toe);
    niw::test::AllocationCounter count;
    double t = 0.0;
    for (int k = 0; k < 1000; ++k) {
        if (k % 3) f.markers(t += 0.01, &heel, &toe);
        f.force(t += 0.001, 0.6, 0.5, 0.0, true, 300.0);
    }
    EXPECT_EQ(count.allocations(), 0u);
}
