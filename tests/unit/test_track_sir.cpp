// The SIR foot tracker of seed section 3 (dsp/include/niw/track/sir.hpp) on frames from
// the floor simulator: convergence, reproducibility, a standing walker, bad input, and no
// allocation per frame. With Table 3.2's values the faithful filter keeps standing feet
// but loses a walking one (its swing drift of 3 mm per step cannot carry a particle to the
// next footfall 1.3 m ahead) and does not reliably converge from a wide prior; its two
// DISABLED_ tests state those targets and the figures measured. The improvements of issue
// 4 (SirConfig::improved(), each switchable) are tested against the same walks: with the
// gait model, rolling sole and tile likelihood (improvements 9-13) the walk target is met
// (TrackSirImproved.WalkConverges) and so is the wide prior.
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

// SirConfig::improved() before the gait model (improvements 1-8: what niw track --improved
// sets as of this writing), for the tests of those switches.
SirConfig legacy_improved()
{
    SirConfig c = SirConfig::improved();
    const SirConfig f;
    c.particles = f.particles;
    c.gait_model = c.rolling_sole = c.tile_likelihood = c.label_groups = false;
    c.landing_proposal = 0.0;
    c.step_length_m = f.step_length_m;
    c.min_apart_m = 0.0;
    c.start_tile_n = 0.0;
    return c;
}

// RMS position error over the frames where a true foot carries at least `min_n` on the
// floor (that foot's error), from frame `from` on.
double contact_rms(const TrackRun& r, std::size_t from = 0, double min_n = 0.0)
{
    double se = 0.0;
    int n = 0;
    for (std::size_t k = from; k < r.est.size(); ++k)
        for (int f = 0; f < 2; ++f)
            if (r.truth[k][f].contact && r.truth[k][f].force_n >= min_n) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
    return std::sqrt(se / std::max(1, n));
}

// Frames with a true foot carrying >= 20 N where the estimate has the feet the wrong way
// round; with `after_landings`, only frames after that many footfalls on the floor since
// the walker last came onto it (the first one or two footfalls of a crossing cannot tell
// left from right: one foot, half of it beyond the edge, and nothing to step from).
int swapped_frames(const TrackRun& r, int after_landings = 0)
{
    int bad = 0, landings = 0, empty = 99;
    for (std::size_t k = 0; k < r.est.size(); ++k) {
        const auto& t = r.truth[k];
        if (!t[0].contact && !t[1].contact) {
            ++empty;
            continue;
        }
        if (empty > 5) landings = 0;
        empty = 0;
        for (int f = 0; f < 2; ++f) landings += t[f].contact && (k == 0 || !r.truth[k - 1][f].contact);
        if (landings <= after_landings) continue;
        if (!((t[0].contact && t[0].force_n >= 20.0) || (t[1].contact && t[1].force_n >= 20.0))) continue;
        const auto d = [&](int a, int b) { return std::hypot(r.est[k].feet[a].x_m - t[b].pose.x_m, r.est[k].feet[a].y_m - t[b].pose.y_m); };
        bad += d(0, 0) + d(1, 1) > d(0, 1) + d(1, 0);
    }
    return bad;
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
    // the MAP often is a particle whose lifted foot is anywhere. The seed's filter stays
    // as it is (the faithful defaults are draw for draw the seed's), so this stays
    // disabled; SirConfig::improved() meets the same bound:
    // TrackSirImproved.ConvergesFromAWidePriorOnStandingFeet.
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
    // The faithful filter and SirConfig::improved() alike.
    for (int k = 0; k < 2; ++k) {
        SirConfig c = k ? SirConfig::improved() : SirConfig{};
        if (k) c.particles = 500;
        FloorSimulator sim(kFloor, sim_params(FloorScript::stand, 2.0));
        SirTracker tracker(kFloor, c);
        std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
        for (long n = 0; n < 10; ++n) {
            sim.frame(n, frame);
            ASSERT_EQ(tracker.update(sim.time_s(n), frame), FrameStatus::ok) << k;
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
            EXPECT_EQ(tracker.estimate().feet[f].x_m, before.feet[f].x_m) << k;
            EXPECT_EQ(tracker.estimate().feet[f].y_m, before.feet[f].y_m) << k;
        }
        sim.frame(10, frame);
        EXPECT_EQ(tracker.update(sim.time_s(10), frame), FrameStatus::ok) << k;
        // Huge and negative readings: a frame, not a crash.
        std::vector<float> odd(frame.size(), -1e30f);
        odd[3] = 1e30f;
        EXPECT_EQ(tracker.update(sim.time_s(11), odd), FrameStatus::ok) << k;
        sim.frame(12, frame);
        EXPECT_EQ(tracker.update(sim.time_s(12), frame), FrameStatus::ok) << k;
        for (int f = 0; f < 2; ++f)
            EXPECT_TRUE(std::isfinite(tracker.estimate().feet[f].x_m) && std::isfinite(tracker.estimate().feet[f].y_m)) << k;
        // Nothing on the floor yet: waiting, no estimate.
        SirTracker idle(kFloor, c);
        std::vector<float> zero(static_cast<std::size_t>(kFloor.sensors()), 0.0f);
        EXPECT_EQ(idle.update(0.0, zero), FrameStatus::waiting);
        EXPECT_FALSE(idle.estimate().tracking);
    }
}

TEST(TrackSir, DISABLED_WalkConverges)
{
    // Measured with Table 3.2's values: on the floor the feet are lost by the first
    // swing (errors of 0.5 to 1 m). The faithful filter cannot, so this stays disabled;
    // SirConfig::improved() meets the bound: TrackSirImproved.WalkConverges.
    const TrackRun r = run(sim_params(FloorScript::cross, 4.0), SirConfig{});
    double se = 0.0;
    int n = 0;
    for (std::size_t k = 20; k < r.est.size(); ++k)
        for (int f = 0; f < 2; ++f)
            if (r.truth[k][f].contact) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
    ASSERT_GT(n, 0);
    EXPECT_LT(std::sqrt(se / n), 0.10);
}

// --- the improvements (each switchable, off in the faithful defaults) -------

TEST(TrackSirImproved, SwitchesOffByDefaultAllOnInImproved)
{
    const SirConfig f;
    EXPECT_FALSE(f.gait_swing || f.log_weights || f.systematic_resampling || f.kinematic_limits);
    EXPECT_FALSE(f.gait_model || f.rolling_sole || f.tile_likelihood || f.label_groups);
    EXPECT_EQ(f.landing_proposal, 0.0);
    EXPECT_EQ(f.load_prior_sigma, 0.0);
    EXPECT_EQ(f.anneal_s, 0.0);
    EXPECT_EQ(f.min_apart_m, 0.0);
    EXPECT_EQ(f.start_tile_n, 0.0);
    const SirConfig i = SirConfig::improved();
    EXPECT_TRUE(i.gait_swing && i.log_weights && i.systematic_resampling && i.kinematic_limits && i.mean_estimate);
    EXPECT_TRUE(i.gait_model && i.rolling_sole && i.tile_likelihood && i.label_groups);
    EXPECT_GT(i.landing_proposal, 0.0);
    EXPECT_GT(i.load_prior_sigma, 0.0);
    EXPECT_EQ(f.likelihood_power, 1.0);
    EXPECT_EQ(f.reading_floor_n, 0.0);
    EXPECT_EQ(f.restart_after_s, 0.0);
    EXPECT_FALSE(f.mean_estimate);
    EXPECT_FALSE(f.footprint || f.exit_step);
    EXPECT_EQ(f.contact_stay, 0.0);
    EXPECT_TRUE(i.exit_step);
    EXPECT_FALSE(i.footprint);  // measured no better (niw/track/sir.hpp)
    EXPECT_EQ(i.particles, 5000);
    EXPECT_DOUBLE_EQ(i.delta, f.delta);
    EXPECT_EQ(niw::track::validate(i), nullptr);
    EXPECT_EQ(niw::track::validate(legacy_improved()), nullptr);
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
    bad.log_weights = false;  // the gait model keeps its weights as logarithms
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.gait_model = false;  // the landing proposal belongs to the gait model
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.tile_sigma_n = 0.0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.group_drop = 0.5;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.stance_time_s = -1.0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    bad = i;
    bad.swing_time_s = 0.0;
    EXPECT_THROW(SirTracker(kFloor, bad), std::invalid_argument);
}

TEST(TrackSirImproved, EachSwitchAloneAndAllTogetherRunSeededAndFinite)
{
    const FloorSimParams p = sim_params(FloorScript::cross, 3.0);
    const SirConfig all = SirConfig::improved();
    for (int k = 0; k < 22; ++k) {
        SirConfig c = k == 8 ? all : SirConfig{};
        if (k == 9) c.footprint = true;
        if (k == 10) c = legacy_improved(), c.footprint = true, c.sole_samples = SirConfig::kMaxSoleSamples;
        if (k == 11) c.gait_swing = c.exit_step = true;
        if (k == 12) c.contact_stay = 0.8;
        if (k == 0) c.gait_swing = true;
        if (k == 1) c.log_weights = true;
        if (k == 2) c.systematic_resampling = true;
        if (k == 3) c.kinematic_limits = true;
        if (k == 4) c.likelihood_power = 50.0;
        if (k == 5) c.reading_floor_n = all.reading_floor_n;
        if (k == 6) c.mean_estimate = true;
        if (k == 7) c.restart_after_s = all.restart_after_s;
        // the gait model and its companions, alone (with the log weights it needs) and
        // each left out of improved()
        if (k == 13) c.gait_model = c.log_weights = true;
        if (k == 14) c.gait_model = c.rolling_sole = c.log_weights = true;  // (the sole needs the gait model)
        if (k == 15) c.tile_likelihood = true;
        if (k == 16) c.gait_model = c.tile_likelihood = c.rolling_sole = true, c.log_weights = true, c.load_prior_sigma = 0.3;
        if (k == 17) c = all, c.landing_proposal = 0.0;
        if (k == 18) c = all, c.label_groups = false, c.label_flip_per_s = 0.5;
        if (k == 19) c = all, c.rolling_sole = false;
        if (k == 20) c = all, c.tile_likelihood = false;
        if (k == 21) c = all, c.error_time_s = 0.05, c.stance_time_jitter_s = 0.0, c.systematic_resampling = false;
        if (k >= 8) c.particles = std::min(c.particles, 1000);
        ASSERT_EQ(niw::track::validate(c), nullptr) << k;
        if (k == 0) {  // the rolling sole alone has no stance phase or heading to roll by: refused
            SirConfig sole;
            sole.rolling_sole = true;
            EXPECT_NE(niw::track::validate(sole), nullptr);
        }
        const TrackRun a = run(p, c), b = run(p, c);
        ASSERT_EQ(a.est.size(), b.est.size());
        for (std::size_t n = 0; n < a.est.size(); ++n)
            for (int f = 0; f < 2; ++f) {
                ASSERT_TRUE(std::isfinite(a.est[n].feet[f].x_m) && std::isfinite(a.est[n].feet[f].y_m)) << k;
                ASSERT_TRUE(std::isfinite(a.est[n].feet[f].theta_rad)) << k;
                EXPECT_EQ(a.est[n].feet[f].x_m, b.est[n].feet[f].x_m) << k;
                EXPECT_EQ(a.est[n].feet[f].contact, b.est[n].feet[f].contact) << k;
            }
    }
}

TEST(TrackSirImproved, FootprintHoldsAStandingWalker)
{
    // The extended footprint (off in improved()) on its own and with the improvements 1-8:
    // standing feet stay put, with the bounds of the point-foot StandingWalkerDoesNotDrift
    // tests (0.15 m faithful, 0.10 m improved; drift under 0.05 m; labels kept).
    for (int k = 0; k < 2; ++k) {
        SirConfig c = k ? legacy_improved() : SirConfig{};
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
    // (improvements 1-8; the gait model has its own walking cycle) the feet end up beside
    // each other past the edge, reported without contact, and the error there beats those
    // improvements without it (measured 0.351 vs 0.534 m).
    const FloorSimParams p = sim_params(FloorScript::cross, 4.5);
    SirConfig without = legacy_improved();
    without.exit_step = false;
    const TrackRun a = run(p, legacy_improved()), b = run(p, without);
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
    // The gait model: off the floor the feet are reported without contact too.
    const TrackRun g = run(p, SirConfig::improved());
    for (int f = 0; f < 2; ++f) EXPECT_FALSE(g.est.back().feet[f].contact) << f;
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
    // Measured (sim seed 1, 10 s): all-frames average RMS 0.020 m with improvements 1-8,
    // 0.007 m with improved() (the faithful 0.076 m).
    for (int k = 0; k < 2; ++k)
        for (double rate : {20.0, 100.0}) {
            const TrackRun r = run(sim_params(FloorScript::stand, 10.0, rate), k ? SirConfig::improved() : legacy_improved());
            const std::size_t a = static_cast<std::size_t>(2.0 * rate), b = r.est.size() - 1;
            double se = 0.0;
            for (std::size_t n = a; n <= b; ++n)
                for (int f = 0; f < 2; ++f) se += std::pow(foot_error(r.est[n], r.truth[n], f), 2);
            std::printf("standing at %g Hz, %s: rms %.4f m\n", rate, k ? "improved()" : "improvements 1-8", std::sqrt(se / (2.0 * (b - a + 1))));
            for (int f = 0; f < 2; ++f) {
                EXPECT_LT(foot_error(r.est[b], r.truth[b], f), k ? 0.03 : 0.10) << k << " foot " << f;
                const double moved = std::hypot(r.est[b].feet[f].x_m - r.est[a].feet[f].x_m, r.est[b].feet[f].y_m - r.est[a].feet[f].y_m);
                EXPECT_LT(moved, k ? 0.02 : 0.05) << k << " foot " << f << " drifted";
            }
            EXPECT_GT(r.est[b].feet[0].y_m, r.est[b].feet[1].y_m);
            EXPECT_TRUE(r.est[b].feet[0].contact && r.est[b].feet[1].contact);
        }
}

TEST(TrackSirImproved, RestartsWhenTheWalkerComesBack)
{
    // cross walks off the floor (~2.3 s) and back in (~5.2 s) the other way; the faithful
    // cloud stays where the walker left, the improved one starts afresh heading in.
    for (int k = 0; k < 2; ++k) {
        const TrackRun r = run(sim_params(FloorScript::cross, 7.0), k ? SirConfig::improved() : legacy_improved());
        const std::size_t at = static_cast<std::size_t>(6.4 * 20);  // both feet down near x 0.6 and 1.2
        ASSERT_GT(r.est.size(), at);
        for (int f = 0; f < 2; ++f) EXPECT_LT(foot_error(r.est[at], r.truth[at], f), k ? 0.05 : 0.45) << k << " foot " << f;
    }
}

TEST(TrackSirImproved, BeatsTheFaithfulFilterOnAWalk)
{
    // The unit-test walk of TrackSir.DISABLED_WalkConverges (cross, 4 s, contact frames
    // from 1 s). Measured: improved() 0.003 m, improvements 1-8 0.143 m, faithful 0.968 m.
    const FloorSimParams p = sim_params(FloorScript::cross, 4.0);
    const double improved = contact_rms(run(p, SirConfig::improved()), 20), legacy = contact_rms(run(p, legacy_improved()), 20),
                 faithful = contact_rms(run(p, SirConfig{}), 20);
    std::printf("walk, contact frames: improved %.3f m, improvements 1-8 %.3f m, faithful %.3f m\n", improved, legacy, faithful);
    EXPECT_LT(legacy, 0.20);
    EXPECT_LT(legacy, faithful / 3.0);
    EXPECT_LT(improved, legacy / 3.0);
}

// Every filter (0 the old improvements, 1 with the footprint, 2 the improved, 3 the
// faithful) allocates nothing per frame.
TEST(TrackSir, NoAllocationPerFrame)
{
    for (int k = 0; k < 4; ++k) {
        FloorSimulator sim(kFloor, sim_params(FloorScript::cross, 2.0));
        SirConfig c = k == 3 ? SirConfig{} : k == 2 ? SirConfig::improved() : legacy_improved();
        c.particles = 500;
        c.footprint = k == 1;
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
        EXPECT_EQ(count.allocations(), 0u) << k;
    }
}

TEST(TrackSirImproved, WalkConverges)
{
    // The target of TrackSir.DISABLED_WalkConverges (cross, 4 s at 20 Hz, contact frames
    // from 1 s, RMS < 0.10 m) for SirConfig::improved(): measured 0.0035 m (0.139 m with
    // improvements 1-8 alone). At 100 Hz the same walk is printed, with a regression guard
    // only: which foot came onto the floor first is not seen until the second or third
    // footfall, and on this walk (tracker seed 1) the filter settles on the wrong answer
    // (0.50 m, labels swapped for the crossing; 0.15 m without error_time_s; over sim seeds
    // 1-6 x tracker seeds 1-3 the 100 Hz figures are in niw/track/sir.hpp).
    for (double rate : {20.0, 100.0}) {
        const TrackRun r = run(sim_params(FloorScript::cross, 4.0, rate), SirConfig::improved());
        const double e = contact_rms(r, static_cast<std::size_t>(rate));
        std::printf("walk at %g Hz, contact frames from 1 s: %.4f m\n", rate, e);
        EXPECT_LT(e, rate == 20.0 ? 0.10 : 0.70) << rate;
    }
}

TEST(TrackSirImproved, ConvergesFromAWidePriorOnStandingFeet)
{
    // The target of TrackSir.DISABLED_ConvergesFromAWidePriorOnStandingFeet (start 0.3 m off
    // in each coordinate with a 0.3 m spread; RMS < 0.10 m over the last two seconds) for
    // SirConfig::improved(), tracker seeds 1-5.
    SirConfig c = SirConfig::improved();
    c.initial_sigma_m = 0.3;
    niw::track::InitialPose init;
    init.from_first_frame = false;
    init.x_m = 1.06;
    init.y_m = 1.21;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        c.seed = seed;
        const TrackRun r = run(sim_params(FloorScript::stand, 4.0), c, init);
        ASSERT_GT(r.est.size(), 70u);
        double se = 0.0;
        int n = 0;
        for (std::size_t k = 40; k < r.est.size(); ++k)
            for (int f = 0; f < 2; ++f) se += std::pow(foot_error(r.est[k], r.truth[k], f), 2), ++n;
        std::printf("wide prior, tracker seed %llu: frames 40.. rms %.3f m\n", static_cast<unsigned long long>(seed), std::sqrt(se / n));
        EXPECT_LT(std::sqrt(se / n), 0.10) << seed;
    }
}

TEST(TrackSirImproved, StaysLockedThroughASensorDropout)
{
    // Half a second of frames missing (no update), and later 0.4 s of frames that read 0
    // (restart_after_s, 0.5 s, of nothing on the floor means the walker has gone): a
    // standing walker's feet are held; a walker crossing the floor is found again within
    // two frames of the frames coming back (it walked on meanwhile).
    for (int walk = 0; walk < 2; ++walk) {
        const FloorSimParams p = sim_params(walk ? FloorScript::cross : FloorScript::stand, walk ? 2.2 : 6.0);
        FloorSimulator sim(kFloor, p);
        SirTracker tracker(kFloor, SirConfig::improved());
        std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
        const long missing = walk ? 24 : 40, zeros = walk ? -100 : 80;
        double worst = 0.0;
        for (long n = 0; n < sim.frame_count(); ++n) {
            sim.frame(n, frame);
            if (n >= missing && n < missing + 10) continue;
            if (n >= zeros && n < zeros + 8) std::fill(frame.begin(), frame.end(), 0.0f);
            const FrameStatus st = tracker.update(sim.time_s(n), frame);
            if (n >= missing) {
                ASSERT_EQ(st, FrameStatus::ok) << n;
            }
            const bool after = n >= missing + 12 && (n < zeros || n >= zeros + 10);
            if (after)
                for (int f = 0; f < 2; ++f)
                    if (sim.feet()[f].contact && sim.feet()[f].force_n > 20.0)
                        worst = std::max(worst, foot_error(tracker.estimate(), {sim.feet()[0], sim.feet()[1]}, f));
        }
        std::printf("%s after dropouts: worst error in contact %.3f m\n", walk ? "walking" : "standing", worst);
        EXPECT_LT(worst, walk ? 0.10 : 0.05) << walk;
    }
}

TEST(TrackSirImproved, LabelsOnWalksAndTheTurn)
{
    // Sim seed 1 at 20 Hz, 10 s: from each crossing's third footfall on the floor the
    // labels are not the wrong way round on cross and diagonal in a typical run (the median
    // over tracker seeds 1-5); the turn (180 degrees on the spot in the middle of the floor)
    // is the hard case (figures printed; the bound is a regression guard). One run is one
    // draw of a chaotic process: any change to the arithmetic (one unit in the last place)
    // picks another. Measured over tracker seeds 1-30, runs with any such frame: cross 0,
    // diagonal 3 (10 before the ziggurat and the other speed-ups of the gait model changed
    // the draws; tracker seed 1 was one of the 20 clean runs then, is one of the 3 now).
    for (FloorScript s : {FloorScript::cross, FloorScript::diagonal, FloorScript::turn}) {
        const int seeds = s == FloorScript::turn ? 1 : 5;
        std::vector<int> bad;
        for (int seed = 1; seed <= seeds; ++seed) {
            SirConfig c = SirConfig::improved();
            c.seed = static_cast<std::uint64_t>(seed);
            const TrackRun r = run(sim_params(s, 10.0), c);
            bad.push_back(swapped_frames(r, 2));
            std::printf("%s, tracker seed %d: labels wrong in %d frames from each crossing's third footfall (%d in all); "
                        "contact rms (>= 20 N) %.3f m\n",
                        niw::sim::script_name(s), seed, bad.back(), swapped_frames(r), contact_rms(r, 0, 20.0));
        }
        std::sort(bad.begin(), bad.end());
        EXPECT_LE(bad[bad.size() / 2], s == FloorScript::turn ? 60 : 0) << niw::sim::script_name(s);
    }
}
