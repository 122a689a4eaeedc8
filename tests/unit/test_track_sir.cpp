// The SIR foot tracker of seed section 3 (dsp/include/niw/track/sir.hpp) on frames from
// the floor simulator: convergence, reproducibility, a standing walker, bad input, and no
// allocation per frame. With Table 3.2's values the faithful filter keeps standing feet
// but loses a walking one (its swing drift of 3 mm per step cannot carry a particle to the
// next footfall 1.3 m ahead) and does not reliably converge from a wide prior; the two
// DISABLED_ tests state those targets and the figures measured. The improvements of issue
// 4 (SirConfig::improved(), each switchable) are tested against the same walks; the walk
// target is not met by them either (its DISABLED_ test states the figure).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/track/sir.hpp"

using niw::sim::FloorScript;
using niw::sim::FloorSimParams;
using niw::sim::FloorSimulator;
using niw::track::FrameStatus;
using niw::track::SirConfig;
using niw::track::SirTracker;

namespace {

const niw::floor::Geometry kFloor = niw::floor::niw_floor();

FloorSimParams sim_params(FloorScript script, double seconds, double rate = 20.0)
{
    FloorSimParams p;
    p.script = script;
    p.seconds = seconds;
    p.rate_hz = rate;
    p.errors.noise_n = 0.57;  // the sum of 144 sensors: ~1% of 70 kg
    return p;
}

struct TrackRun {
    std::vector<niw::track::Estimate> est;
    std::vector<std::array<niw::sim::FootTruth, 2>> truth;
};

TrackRun run(const FloorSimParams& p, const SirConfig& c, const niw::track::InitialPose& init = {})
{
    FloorSimulator sim(kFloor, p);
    SirTracker tracker(kFloor, c, init);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    TrackRun r;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        const FrameStatus s = tracker.update(sim.time_s(n), frame);
        EXPECT_TRUE(s == FrameStatus::ok || s == FrameStatus::waiting) << niw::track::describe(s);
        r.est.push_back(tracker.estimate());
        r.truth.push_back({sim.feet()[0], sim.feet()[1]});
    }
    return r;
}

double foot_error(const niw::track::Estimate& e, const std::array<niw::sim::FootTruth, 2>& t, int f)
{
    return std::hypot(e.feet[f].x_m - t[f].pose.x_m, e.feet[f].y_m - t[f].pose.y_m);
}

}  // namespace

TEST(TrackSir, TableValuesAreTheDefaults)
{
    const SirConfig c;
    EXPECT_EQ(c.particles, 200);
    EXPECT_DOUBLE_EQ(c.initial_sigma_m, 0.04572);
    EXPECT_DOUBLE_EQ(c.stance_mean_m, 0.3048);
    EXPECT_DOUBLE_EQ(c.noise_sigma_m, 0.003048);
    EXPECT_DOUBLE_EQ(c.gamma, 0.9);
    EXPECT_DOUBLE_EQ(c.alpha, 0.55);
    EXPECT_DOUBLE_EQ(c.delta, 0.55);
    EXPECT_EQ(niw::track::validate(c), nullptr);
    SirConfig bad;
    bad.gamma = 1.0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    EXPECT_THROW(SirTracker(kFloor, bad), std::invalid_argument);
}

TEST(TrackSir, DISABLED_ConvergesFromAWidePriorOnStandingFeet)
{
    // Start 0.3 m off in each coordinate with a 0.3 m spread, 2000 particles: the target
    // is RMS < 0.10 m over the last two seconds. Measured with Table 3.2's dynamics
    // (seeds 1..5): 0.29, 0.27, 0.09, 0.08, 0.18 m. The contact feet move only by
    // roughening, and delta = 0.55 flips a contact in 45% of the particles each step, so
    // the MAP often is a particle whose lifted foot is anywhere. Disabled until the
    // improved filter (issue 4) makes it pass.
    SirConfig c;
    c.particles = 2000;
    c.initial_sigma_m = 0.3;
    c.roughen_sigma_m = 0.005;
    niw::track::InitialPose init;
    init.from_first_frame = false;
    init.x_m = 1.06;
    init.y_m = 1.21;
    const TrackRun r = run(sim_params(FloorScript::stand, 4.0), c, init);
    ASSERT_GT(r.est.size(), 70u);
    double se = 0.0, first = 0.0;
    int n = 0;
    for (int f = 0; f < 2; ++f) first += std::pow(foot_error(r.est[0], r.truth[0], f), 2) / 2.0;
    for (std::size_t k = 40; k < r.est.size(); ++k)
        for (int f = 0; f < 2; ++f) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
    std::printf("wide prior: first frame rms %.3f m, frames 40.. rms %.3f m\n", std::sqrt(first), std::sqrt(se / n));
    EXPECT_LT(std::sqrt(se / n), 0.10);
}

TEST(TrackSir, StandingWalkerDoesNotDrift)
{
    const TrackRun r = run(sim_params(FloorScript::stand, 10.0), SirConfig{});
    const std::size_t a = 40, b = r.est.size() - 1;
    for (int f = 0; f < 2; ++f) {
        EXPECT_LT(foot_error(r.est[b], r.truth[b], f), 0.15) << "foot " << f;
        const double moved = std::hypot(r.est[b].feet[f].x_m - r.est[a].feet[f].x_m, r.est[b].feet[f].y_m - r.est[a].feet[f].y_m);
        EXPECT_LT(moved, 0.05) << "foot " << f << " drifted";
        // Left stays left of right (the walker faces +x: left at larger y).
    }
    EXPECT_GT(r.est[b].feet[0].y_m, r.est[b].feet[1].y_m);
    EXPECT_TRUE(r.est[b].feet[0].contact && r.est[b].feet[1].contact);
}

TEST(TrackSir, SeededRunsAreIdentical)
{
    const FloorSimParams p = sim_params(FloorScript::cross, 3.0);
    SirConfig c;
    c.seed = 7;
    const TrackRun a = run(p, c), b = run(p, c);
    c.seed = 8;
    const TrackRun other = run(p, c);
    ASSERT_EQ(a.est.size(), b.est.size());
    bool differs = false;
    for (std::size_t n = 0; n < a.est.size(); ++n)
        for (int f = 0; f < 2; ++f) {
            EXPECT_EQ(a.est[n].feet[f].x_m, b.est[n].feet[f].x_m);
            EXPECT_EQ(a.est[n].feet[f].y_m, b.est[n].feet[f].y_m);
            EXPECT_EQ(a.est[n].feet[f].theta_rad, b.est[n].feet[f].theta_rad);
            EXPECT_EQ(a.est[n].feet[f].contact, b.est[n].feet[f].contact);
            differs |= a.est[n].feet[f].x_m != other.est[n].feet[f].x_m;
        }
    EXPECT_TRUE(differs) << "another seed gives the same cloud";
}

TEST(TrackSir, BadFramesAreSkippedNotFatal)
{
    FloorSimulator sim(kFloor, sim_params(FloorScript::stand, 2.0));
    SirTracker tracker(kFloor);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    for (long n = 0; n < 10; ++n) {
        sim.frame(n, frame);
        ASSERT_EQ(tracker.update(sim.time_s(n), frame), FrameStatus::ok);
    }
    const niw::track::Estimate before = tracker.estimate();
    const std::span<const float> all(frame);
    EXPECT_EQ(tracker.update(1.0, all.first(143)), FrameStatus::bad_width);
    EXPECT_EQ(tracker.update(1.0, std::span<const float>{}), FrameStatus::bad_width);
    std::vector<float> wide(200, 1.0f);
    EXPECT_EQ(tracker.update(1.0, wide), FrameStatus::bad_width);
    std::vector<float> nan = frame;
    nan[17] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(tracker.update(1.0, nan), FrameStatus::not_finite);
    nan[17] = std::numeric_limits<float>::infinity();
    EXPECT_EQ(tracker.update(1.0, nan), FrameStatus::not_finite);
    EXPECT_EQ(tracker.update(std::numeric_limits<double>::quiet_NaN(), frame), FrameStatus::not_finite);
    EXPECT_EQ(tracker.update(0.2, frame), FrameStatus::time_backwards);   // earlier
    EXPECT_EQ(tracker.update(0.45, frame), FrameStatus::time_backwards);  // the same time
    for (int f = 0; f < 2; ++f) {
        EXPECT_EQ(tracker.estimate().feet[f].x_m, before.feet[f].x_m);
        EXPECT_EQ(tracker.estimate().feet[f].y_m, before.feet[f].y_m);
    }
    sim.frame(10, frame);
    EXPECT_EQ(tracker.update(sim.time_s(10), frame), FrameStatus::ok);
    // Nothing on the floor yet: waiting, no estimate.
    SirTracker idle(kFloor);
    std::vector<float> zero(static_cast<std::size_t>(kFloor.sensors()), 0.0f);
    EXPECT_EQ(idle.update(0.0, zero), FrameStatus::waiting);
    EXPECT_FALSE(idle.estimate().tracking);
}

TEST(TrackSir, NoAllocationPerFrame)
{
    FloorSimulator sim(kFloor, sim_params(FloorScript::cross, 2.0));
    SirConfig c;
    c.particles = 500;
    SirTracker tracker(kFloor, c);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    sim.frame(0, frame);
    tracker.update(0.0, frame);
    std::vector<std::vector<float>> frames;
    for (long n = 1; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        frames.push_back(frame);
    }
    niw::test::AllocationCounter count;
    for (std::size_t n = 0; n < frames.size(); ++n) tracker.update(sim.time_s(static_cast<long>(n) + 1), frames[n]);
    EXPECT_EQ(count.allocations(), 0u);
}

TEST(TrackSir, DISABLED_WalkConverges)
{
    // Measured with Table 3.2's values: on the floor the feet are lost by the first
    // swing (errors of 0.5 to 1 m); kept as the target for the improved filter.
    const TrackRun r = run(sim_params(FloorScript::cross, 4.0), SirConfig{});
    double se = 0.0;
    int n = 0;
    for (std::size_t k = 20; k < r.est.size(); ++k)
        for (int f = 0; f < 2; ++f)
            if (r.truth[k][f].contact) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
    ASSERT_GT(n, 0);
    EXPECT_LT(std::sqrt(se / n), 0.10);
}

// --- the improvements of issue 4 (each switchable, off in the faithful defaults) -------

TEST(TrackSirImproved, SwitchesOffByDefaultAllOnInImproved)
{
    const SirConfig f;
    EXPECT_FALSE(f.gait_swing || f.log_weights || f.systematic_resampling || f.kinematic_limits);
    const SirConfig i = SirConfig::improved();
    EXPECT_TRUE(i.gait_swing && i.log_weights && i.systematic_resampling && i.kinematic_limits && i.mean_estimate);
    EXPECT_EQ(f.likelihood_power, 1.0);
    EXPECT_EQ(f.reading_floor_n, 0.0);
    EXPECT_EQ(f.restart_after_s, 0.0);
    EXPECT_FALSE(f.mean_estimate);
    EXPECT_FALSE(f.footprint || f.exit_step);
    EXPECT_EQ(f.contact_stay, 0.0);
    EXPECT_TRUE(i.exit_step);
    EXPECT_FALSE(i.footprint);  // measured no better (niw/track/sir.hpp)
    EXPECT_EQ(i.particles, f.particles);
    EXPECT_DOUBLE_EQ(i.delta, f.delta);
    EXPECT_EQ(niw::track::validate(i), nullptr);
    SirConfig bad = i;
    bad.ess_fraction = 0.0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.min_width_m = bad.max_width_m;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.sole_samples = 0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad.sole_samples = SirConfig::kMaxSoleSamples + 1;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.contact_stay = 1.5;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.swing_time_s = 0.0;
    EXPECT_THROW(SirTracker(kFloor, bad), std::invalid_argument);
}

TEST(TrackSirImproved, EachSwitchAloneAndAllTogetherRunSeededAndFinite)
{
    const FloorSimParams p = sim_params(FloorScript::cross, 3.0);
    const SirConfig all = SirConfig::improved();
    for (int k = 0; k < 13; ++k) {
        SirConfig c = k == 8 ? all : SirConfig{};
        if (k == 9) c.footprint = true;
        if (k == 10) c = all, c.footprint = true, c.sole_samples = SirConfig::kMaxSoleSamples;
        if (k == 11) c.gait_swing = c.exit_step = true;
        if (k == 12) c.contact_stay = 0.8;
        if (k == 0) c.gait_swing = true;
        if (k == 1) c.log_weights = true;
        if (k == 2) c.systematic_resampling = true;
        if (k == 3) c.kinematic_limits = true;
        if (k == 4) c.likelihood_power = all.likelihood_power;
        if (k == 5) c.reading_floor_n = all.reading_floor_n;
        if (k == 6) c.mean_estimate = true;
        if (k == 7) c.restart_after_s = all.restart_after_s;
        const TrackRun a = run(p, c), b = run(p, c);
        ASSERT_EQ(a.est.size(), b.est.size());
        for (std::size_t n = 0; n < a.est.size(); ++n)
            for (int f = 0; f < 2; ++f) {
                ASSERT_TRUE(std::isfinite(a.est[n].feet[f].x_m) && std::isfinite(a.est[n].feet[f].y_m)) << k;
                EXPECT_EQ(a.est[n].feet[f].x_m, b.est[n].feet[f].x_m) << k;
                EXPECT_EQ(a.est[n].feet[f].contact, b.est[n].feet[f].contact) << k;
            }
    }
}

TEST(TrackSirImproved, FootprintHoldsAStandingWalker)
{
    // The extended footprint (off in improved()) on its own and with the improvements:
    // standing feet stay put, with the bounds of the point-foot StandingWalkerDoesNotDrift
    // tests (0.15 m faithful, 0.10 m improved; drift under 0.05 m; labels kept).
    for (int k = 0; k < 2; ++k) {
        SirConfig c = k ? SirConfig::improved() : SirConfig{};
        c.footprint = true;
        const TrackRun r = run(sim_params(FloorScript::stand, 10.0), c);
        const std::size_t a = 40, b = r.est.size() - 1;
        for (int f = 0; f < 2; ++f) {
            const double e = foot_error(r.est[b], r.truth[b], f);
            std::printf("standing, footprint%s: foot %d error %.3f m\n", k ? " + improved" : "", f, e);
            EXPECT_LT(e, k ? 0.10 : 0.15) << k << " foot " << f;
            const double moved = std::hypot(r.est[b].feet[f].x_m - r.est[a].feet[f].x_m, r.est[b].feet[f].y_m - r.est[a].feet[f].y_m);
            EXPECT_LT(moved, 0.05) << k << " foot " << f << " drifted";
        }
        EXPECT_GT(r.est[b].feet[0].y_m, r.est[b].feet[1].y_m) << k;
    }
}

TEST(TrackSirImproved, ExitStepStopsOffTheFloor)
{
    // cross leaves the floor at ~2.5 s and stands off it until ~4.8 s: with the exit step
    // the feet end up beside each other past the edge, reported without contact, and the
    // error there beats the improvements without it (measured 0.351 vs 0.534 m).
    const FloorSimParams p = sim_params(FloorScript::cross, 4.5);
    SirConfig without = SirConfig::improved();
    without.exit_step = false;
    const TrackRun a = run(p, SirConfig::improved()), b = run(p, without);
    const auto rms = [](const TrackRun& r) {
        double se = 0.0;
        int n = 0;
        for (std::size_t k = 60; k < r.est.size(); ++k)
            for (int f = 0; f < 2; ++f) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
        return std::sqrt(se / std::max(1, n));
    };
    ASSERT_GT(a.est.size(), 80u);
    for (int f = 0; f < 2; ++f) EXPECT_FALSE(a.est.back().feet[f].contact) << f;
    std::printf("off the floor: exit step %.3f m, without %.3f m\n", rms(a), rms(b));
    EXPECT_LT(rms(a), rms(b));
}

TEST(TrackSirImproved, LogWeightsAloneHoldAStandingWalker)
{
    // Log-domain weights with the seed's resampling every frame: the same distribution of
    // draws, so a standing walker is held as well as by the faithful filter.
    SirConfig c;
    c.log_weights = true;
    const TrackRun r = run(sim_params(FloorScript::stand, 6.0), c);
    const std::size_t b = r.est.size() - 1;
    for (int f = 0; f < 2; ++f) EXPECT_LT(foot_error(r.est[b], r.truth[b], f), 0.15) << "foot " << f;
}

TEST(TrackSirImproved, StandingWalkerDoesNotDrift)
{
    // Measured (sim seed 1, 10 s): all-frames average RMS 0.020 m, the faithful 0.076 m.
    const TrackRun r = run(sim_params(FloorScript::stand, 10.0), SirConfig::improved());
    const std::size_t a = 40, b = r.est.size() - 1;
    for (int f = 0; f < 2; ++f) {
        EXPECT_LT(foot_error(r.est[b], r.truth[b], f), 0.10) << "foot " << f;
        const double moved = std::hypot(r.est[b].feet[f].x_m - r.est[a].feet[f].x_m, r.est[b].feet[f].y_m - r.est[a].feet[f].y_m);
        EXPECT_LT(moved, 0.05) << "foot " << f << " drifted";
    }
    EXPECT_GT(r.est[b].feet[0].y_m, r.est[b].feet[1].y_m);
    EXPECT_TRUE(r.est[b].feet[0].contact && r.est[b].feet[1].contact);
}

TEST(TrackSirImproved, RestartsWhenTheWalkerComesBack)
{
    // cross walks off the floor (~2.3 s) and back in (~5.2 s) the other way; the faithful
    // cloud stays where the walker left, the improved one starts afresh heading in.
    const TrackRun r = run(sim_params(FloorScript::cross, 7.0), SirConfig::improved());
    const std::size_t k = static_cast<std::size_t>(6.4 * 20);  // both feet down near x 0.6 and 1.2
    ASSERT_GT(r.est.size(), k);
    for (int f = 0; f < 2; ++f) EXPECT_LT(foot_error(r.est[k], r.truth[k], f), 0.45) << "foot " << f;
}

TEST(TrackSirImproved, BeatsTheFaithfulFilterOnAWalk)
{
    // The unit-test walk of DISABLED_WalkConverges (cross, 4 s, contact frames from 1 s).
    // Measured: improved 0.143 m (0.139 before the exit step; sim seeds 2..5 then: 0.145,
    // 0.192, 0.177, 0.207), faithful 0.968 m. Regression guards, not the target (0.10 m, still disabled below).
    const auto contact_rms = [](const TrackRun& r) {
        double se = 0.0;
        int n = 0;
        for (std::size_t k = 20; k < r.est.size(); ++k)
            for (int f = 0; f < 2; ++f)
                if (r.truth[k][f].contact) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
        return std::sqrt(se / std::max(1, n));
    };
    const FloorSimParams p = sim_params(FloorScript::cross, 4.0);
    const double improved = contact_rms(run(p, SirConfig::improved())), faithful = contact_rms(run(p, SirConfig{}));
    std::printf("walk, contact frames: improved %.3f m, faithful %.3f m\n", improved, faithful);
    EXPECT_LT(improved, 0.20);
    EXPECT_LT(improved, faithful / 3.0);
}

TEST(TrackSirImproved, NoAllocationPerFrame)
{
    for (int footprint = 0; footprint < 2; ++footprint) {
        FloorSimulator sim(kFloor, sim_params(FloorScript::cross, 2.0));
        SirConfig c = SirConfig::improved();
        c.particles = 500;
        c.footprint = footprint != 0;
        SirTracker tracker(kFloor, c);
        std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
        sim.frame(0, frame);
        tracker.update(0.0, frame);
        std::vector<std::vector<float>> frames;
        for (long n = 1; n < sim.frame_count(); ++n) {
            sim.frame(n, frame);
            frames.push_back(frame);
        }
        niw::test::AllocationCounter count;
        for (std::size_t n = 0; n < frames.size(); ++n) tracker.update(sim.time_s(static_cast<long>(n) + 1), frames[n]);
        EXPECT_EQ(count.allocations(), 0u) << "footprint " << footprint;
    }
}

TEST(TrackSirImproved, DISABLED_WalkConverges)
{
    // The same target as TrackSir.DISABLED_WalkConverges for SirConfig::improved(). Not
    // met yet: 0.139 m (sim seed 1; seeds 2..5: 0.145, 0.192, 0.177, 0.207 m; 1000
    // particles: 0.114 m). A foot in the air is seen by nothing (S ignores it), the
    // midpoint model cannot explain a foot half on a tile or half off the floor, and the
    // labels swap in 1/3 of the frames.
    const TrackRun r = run(sim_params(FloorScript::cross, 4.0), SirConfig::improved());
    double se = 0.0;
    int n = 0;
    for (std::size_t k = 20; k < r.est.size(); ++k)
        for (int f = 0; f < 2; ++f)
            if (r.truth[k][f].contact) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
    ASSERT_GT(n, 0);
    EXPECT_LT(std::sqrt(se / n), 0.10);
}
