// The stance tracker (dsp/include/niw/track/stance.hpp) and the named configurations
// (tracker.hpp) on the floor simulator's scripts at reduced length: position error with
// contact and over all frames (before the second footfall with the nearer labelling, as
// docs/tracking.md scores it), wrong labels from the second footfall, contact state, no
// estimate off the floor while it carries load, the smoother against the causal estimate,
// bad input, reset, and no allocation per frame. The bounds are the figures measured
// (docs/tracking.md) with a margin, not the targets where those are not met.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/track/sir.hpp"
#include "niw/track/stance.hpp"

using niw::sim::FloorScript;
using niw::track::Estimate;
using niw::track::FrameStatus;
using niw::track::StanceTracker;

namespace {

const niw::floor::Geometry kFloor = niw::floor::niw_floor();

niw::sim::FloorSimParams params(FloorScript script, double seconds, double rate, std::uint64_t seed = 1)
{
    niw::sim::FloorSimParams p;
    p.script = script;
    p.seconds = seconds;
    p.rate_hz = rate;
    p.seed = seed;
    p.errors.noise_n = 0.57;
    return p;
}

struct Figures {
    double rms_contact = 0, rms_all = 0, smoothed_contact = 0, smoothed_all = 0, contact_state = 0;
    int wrong_labels = 0, outside = 0;
};

// Runs the tracker over a simulated walk; the smoothed estimates are matched to their frames.
Figures evaluate(const niw::sim::FloorSimParams& p, const niw::track::StanceConfig& c = {})
{
    niw::sim::FloorSimulator sim(kFloor, p);
    StanceTracker tracker(kFloor, c);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    const long n = sim.frame_count();
    std::vector<Estimate> causal(static_cast<std::size_t>(n)), smooth(static_cast<std::size_t>(n));
    std::vector<std::array<niw::sim::FootTruth, 2>> truth(static_cast<std::size_t>(n));
    std::vector<double> times(static_cast<std::size_t>(n));
    long next = 0;
    for (long k = 0; k < n; ++k) {
        sim.frame(k, frame);
        times[static_cast<std::size_t>(k)] = sim.time_s(k);
        const FrameStatus s = tracker.update(sim.time_s(k), frame);
        EXPECT_TRUE(s == FrameStatus::ok || s == FrameStatus::waiting) << niw::track::describe(s);
        causal[static_cast<std::size_t>(k)] = tracker.estimate();
        truth[static_cast<std::size_t>(k)] = {sim.feet()[0], sim.feet()[1]};
        Estimate e;
        double t = 0;
        if (tracker.smoothed(e, t))
            for (; next <= k && times[static_cast<std::size_t>(next)] <= t + 1e-9; ++next) smooth[static_cast<std::size_t>(next)] = e;
    }
    for (; next < n; ++next) {
        double t = 0;
        if (!tracker.smoothed_back(n - 1 - next, smooth[static_cast<std::size_t>(next)], t))
            smooth[static_cast<std::size_t>(next)] = causal[static_cast<std::size_t>(next)];
    }
    // Scored: frames with a true foot on the floor. Before the second footfall of each entry
    // (after a second of empty floor) with the nearer labelling, as cli/track_score.cpp.
    std::vector<char> early(static_cast<std::size_t>(n), 0);
    int falls = 0;
    double empty_since = -1e300;
    bool was_empty = true;
    for (long k = 0; k < n; ++k) {
        const auto& g = truth[static_cast<std::size_t>(k)];
        if (!g[0].contact && !g[1].contact) {
            if (!was_empty) empty_since = times[static_cast<std::size_t>(k)];
            was_empty = true;
            continue;
        }
        if (was_empty && (k == 0 || times[static_cast<std::size_t>(k)] - empty_since >= 1.0)) falls = 0;
        was_empty = false;
        for (int f = 0; f < 2; ++f) falls += g[f].contact && (k == 0 || !truth[static_cast<std::size_t>(k - 1)][f].contact);
        early[static_cast<std::size_t>(k)] = falls < 2;
    }
    Figures out;
    double se[2][2] = {}, cnt[2] = {}, ok = 0, frames = 0;
    for (long k = 0; k < n; ++k) {
        const auto& g = truth[static_cast<std::size_t>(k)];
        if (!g[0].contact && !g[1].contact) continue;
        ++frames;
        for (int which = 0; which < 2; ++which) {
            const Estimate& e = which == 0 ? causal[static_cast<std::size_t>(k)] : smooth[static_cast<std::size_t>(k)];
            const auto d2 = [&](int a, int b) {
                return std::pow(e.feet[a].x_m - g[b].pose.x_m, 2) + std::pow(e.feet[a].y_m - g[b].pose.y_m, 2);
            };
            const bool swap = d2(0, 1) + d2(1, 0) < d2(0, 0) + d2(1, 1);
            const bool before = early[static_cast<std::size_t>(k)];
            if (which == 0 && !before) out.wrong_labels += swap;
            for (int f = 0; f < 2; ++f) {
                const double d = d2(before && swap ? 1 - f : f, f);
                se[which][1] += d;
                if (g[f].contact) se[which][0] += d;
                if (which == 0) {
                    cnt[1] += 1, cnt[0] += g[f].contact;
                    ok += e.feet[f].contact == g[f].contact;
                    out.outside += e.feet[f].x_m < 0 || e.feet[f].y_m < 0 || e.feet[f].x_m > kFloor.width_m() ||
                                   e.feet[f].y_m > kFloor.depth_m();
                }
            }
        }
    }
    out.rms_contact = std::sqrt(se[0][0] / std::max(1.0, cnt[0]));
    out.rms_all = std::sqrt(se[0][1] / std::max(1.0, cnt[1]));
    out.smoothed_contact = std::sqrt(se[1][0] / std::max(1.0, cnt[0]));
    out.smoothed_all = std::sqrt(se[1][1] / std::max(1.0, cnt[1]));
    out.contact_state = ok / std::max(1.0, 2 * frames);
    return out;
}

struct Bound {
    FloorScript script;
    double rate;
    double contact_m, all_m, smoothed_all_m, contact_state;
    int wrong_labels;
};

}  // namespace

// Every script the simulator has (one walker), 8 s at 20 and 100 Hz, sim seed 3 (a seed the
// settings were not chosen on). Bounds: the figures measured (docs/tracking.md) + margin.
TEST(TrackStance, ScriptsWithinTheirMeasuredBounds)
{
    const Bound bounds[] = {
#include "test_track_stance_bounds.inc"
    };
    for (const Bound& b : bounds) {
        const Figures f = evaluate(params(b.script, 8.0, b.rate, 3));
        const char* name = niw::sim::script_name(b.script);
        EXPECT_LE(f.rms_contact, b.contact_m) << name << " " << b.rate;
        EXPECT_LE(f.rms_all, b.all_m) << name << " " << b.rate;
        EXPECT_LE(f.smoothed_all, b.smoothed_all_m) << name << " " << b.rate;
        EXPECT_GE(f.contact_state, b.contact_state) << name << " " << b.rate;
        EXPECT_LE(f.wrong_labels, b.wrong_labels) << name << " " << b.rate;
        EXPECT_EQ(f.outside, 0) << name << " " << b.rate << ": an estimate off the floor while it carries load";
    }
}

TEST(TrackStance, SmootherBeatsTheCausalEstimateOnWalks)
{
    for (FloorScript s : {FloorScript::cross, FloorScript::tape})
        for (double rate : {20.0, 100.0}) {
            const Figures f = evaluate(params(s, 8.0, rate, 4));
            EXPECT_LT(f.smoothed_all, f.rms_all) << niw::sim::script_name(s) << " " << rate;
        }
}

TEST(TrackStance, ResetReproducesTheRunAndBadFramesAreSkipped)
{
    niw::sim::FloorSimulator sim(kFloor, params(FloorScript::tape, 3.0, 20.0));
    StanceTracker tracker(kFloor);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    std::vector<Estimate> first;
    for (int pass = 0; pass < 2; ++pass) {
        tracker.reset();
        for (long k = 0; k < sim.frame_count(); ++k) {
            sim.frame(k, frame);
            tracker.update(sim.time_s(k), frame);
            if (pass == 0) {
                first.push_back(tracker.estimate());
                continue;
            }
            for (int f = 0; f < 2; ++f) {
                EXPECT_EQ(tracker.estimate().feet[f].x_m, first[static_cast<std::size_t>(k)].feet[f].x_m);
                EXPECT_EQ(tracker.estimate().feet[f].contact, first[static_cast<std::size_t>(k)].feet[f].contact);
            }
        }
    }
    const Estimate before = tracker.estimate();
    const double t = sim.time_s(sim.frame_count());
    EXPECT_EQ(tracker.update(t, std::span<const float>(frame).first(10)), FrameStatus::bad_width);
    frame[5] = NAN;
    EXPECT_EQ(tracker.update(t, frame), FrameStatus::not_finite);
    frame[5] = 0;
    EXPECT_EQ(tracker.update(t - 1.0, frame), FrameStatus::time_backwards);
    EXPECT_EQ(tracker.estimate().feet[0].x_m, before.feet[0].x_m);
    EXPECT_EQ(tracker.update(t, frame), FrameStatus::ok);
}

TEST(TrackStance, NoAllocationPerFrame)
{
    for (double rate : {20.0, 100.0}) {
        niw::sim::FloorSimulator sim(kFloor, params(FloorScript::turn, 6.0, rate));
        StanceTracker tracker(kFloor);
        std::vector<std::vector<float>> frames;
        std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
        for (long k = 0; k < sim.frame_count(); ++k) {
            sim.frame(k, frame);
            frames.push_back(frame);
        }
        Estimate e;
        double ts = 0;
        niw::test::AllocationCounter count;
        for (std::size_t k = 0; k < frames.size(); ++k) {
            tracker.update(sim.time_s(static_cast<long>(k)), frames[k]);
            tracker.smoothed(e, ts);
        }
        EXPECT_EQ(count.allocations(), 0u) << rate;
    }
}

// The named configurations: "seed" is the seed's filter exactly (the same feet, draw for
// draw, as a SirTracker with Table 3.2's values), "stance" the stance tracker.
TEST(TrackStance, NamedConfigurations)
{
    niw::track::TrackerOptions o;
    o.rate_hz = 20.0;
    auto seed = niw::track::make_tracker(niw::track::TrackerKind::seed, kFloor, o);
    niw::track::SirConfig c;
    c.default_dt_s = 0.05;
    niw::track::SirTracker direct(kFloor, c);
    niw::sim::FloorSimulator sim(kFloor, params(FloorScript::cross, 2.0, 20.0));
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    for (long k = 0; k < sim.frame_count(); ++k) {
        sim.frame(k, frame);
        seed->update(sim.time_s(k), frame);
        direct.update(sim.time_s(k), frame);
        for (int f = 0; f < 2; ++f) EXPECT_EQ(seed->estimate().feet[f].x_m, direct.estimate().feet[f].x_m);
    }
    auto stance = niw::track::make_tracker(niw::track::TrackerKind::stance, kFloor, o);
    EXPECT_NE(dynamic_cast<StanceTracker*>(stance.get()), nullptr);
    EXPECT_DOUBLE_EQ(stance->lag_s(), 0.5);
    niw::track::TrackerKind k;
    EXPECT_TRUE(niw::track::parse_tracker("improved", k));
    EXPECT_EQ(k, niw::track::TrackerKind::improved);
    EXPECT_FALSE(niw::track::parse_tracker("bogus", k));
    niw::track::StanceConfig bad;
    bad.lag_s = 3.0;
    EXPECT_NE(niw::track::validate(bad), nullptr);
    EXPECT_THROW(StanceTracker(kFloor, bad), std::invalid_argument);
}

// Not a test: prints the figures of every script at 20 and 100 Hz as the bounds file wants
// them (run with --gtest_also_run_disabled_tests --gtest_filter=*PrintFigures).
TEST(TrackStance, DISABLED_PrintFigures)
{
    for (int s = 0; s <= static_cast<int>(FloorScript::slider); ++s) {
        const auto script = static_cast<FloorScript>(s);
        if (script == FloorScript::two_walkers) continue;
        for (double rate : {20.0, 100.0}) {
            const Figures f = evaluate(params(script, 8.0, rate, 3));
            std::printf("%s %g: contact %.3f all %.3f smoothed %.3f / %.3f state %.3f wrong %d outside %d\n",
                        niw::sim::script_name(script), rate, f.rms_contact, f.rms_all, f.smoothed_contact, f.smoothed_all,
                        f.contact_state, f.wrong_labels, f.outside);
        }
    }
}
