// The contact tracker (dsp/include/niw/floor/contacts.hpp) on the real floor simulator's
// walks, run through the data server's chain (FrameFilter, compute_features, tracker):
// one id per stance of each foot and never one for two, no swaps when feet pass close,
// positions at the exact pressure centroids; and on synthetic frames: dropouts, ids never
// reused, clear(), configure(), a foot on four tiles, no allocation per frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/contacts.hpp"
#include "niw/floor/features.hpp"
#include "niw/floor/filters.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "test_floor_walk.hpp"

using niw::floor::Contact;
using niw::floor::ContactConfig;
using niw::floor::ContactTracker;
using niw::floor::Features;
using niw::floor::FilterConfig;
using niw::floor::FrameFilter;
using niw::floor::Geometry;
using niw::floor::Point;
using niw::sim::FloorScript;
using niw::sim::FloorSimParams;
using niw::sim::FloorSimulator;
using niw::sim::FootTruth;

namespace {

const Geometry kFloor = niw::floor::niw_floor();

double dist(Point a, Point b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

// What the chain saw in one frame and what the simulator did.
struct Frame {
    std::vector<FootTruth> truth;
    std::vector<Contact> contacts;
};

// The data server's chain on a simulated run. `tamper` may change the features before the
// tracker sees them (a dropped frame).
std::vector<Frame> run_chain(const FloorSimParams& p, const ContactConfig& cc = {}, const FilterConfig& fc_in = {},
                             const std::function<void(long, Features&)>& tamper = {})
{
    FloorSimulator sim(kFloor, p);
    FilterConfig fc = fc_in;
    fc.rate_hz = p.rate_hz;
    FrameFilter filter(kFloor.sensors(), fc);
    Features features(kFloor);
    ContactTracker tracker(kFloor, cc);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    std::vector<Frame> out;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        filter.process(frame);
        niw::floor::compute_features(kFloor, frame, features);
        if (tamper) tamper(n, features);
        const auto live = tracker.update(features);
        out.push_back({std::vector<FootTruth>(sim.feet().begin(), sim.feet().end()),
                       std::vector<Contact>(live.begin(), live.end())});
    }
    return out;
}

FloorSimParams walk(FloorScript script, double seconds = 12.0, uint64_t seed = 1)
{
    FloorSimParams p;
    p.script = script;
    p.seconds = seconds;
    p.seed = seed;
    return p;  // the simulator's default sensor errors: noise, offsets, drift
}

// The median of three delays the chain by one frame: contacts at frame n are the feet of
// frame n - 1.
constexpr long kLag = 1;

// Each foot's stances: stance[n][k] is the index of foot k's stance under way in frame n
// (maximal runs of the simulator's contact flag), or -1.
std::vector<std::vector<int>> stances(const std::vector<Frame>& run, int& feet, std::vector<int>& count)
{
    feet = static_cast<int>(run.front().truth.size());
    count.assign(static_cast<std::size_t>(feet), 0);
    std::vector<std::vector<int>> s(run.size(), std::vector<int>(static_cast<std::size_t>(feet), -1));
    for (int k = 0; k < feet; ++k)
        for (std::size_t n = 0; n < run.size(); ++n) {
            if (!run[n].truth[static_cast<std::size_t>(k)].contact) continue;
            const bool starts = n == 0 || !run[n - 1].truth[static_cast<std::size_t>(k)].contact;
            if (starts) ++count[static_cast<std::size_t>(k)];
            s[n][static_cast<std::size_t>(k)] = count[static_cast<std::size_t>(k)] - 1;
        }
    return s;
}

// The verdict on a run: every contact belongs to the one foot (and stance) whose pressure
// centroid is nearest; each id to one stance, each stance to one id; every stance that
// carried `seen_n` was seen; while a foot stands fully on the floor with more than
// `position_n`, its contact is within `tol_m` of its exact pressure centroid.
struct Verdict {
    std::string failures;
    int stances_checked = 0;
    int ids = 0;
    long positions_checked = 0;
    double worst_position_m = 0.0;
};

Verdict judge(const std::vector<Frame>& run, const std::vector<long>& blanked = {}, double tol_m = 0.02,
              double position_n = 100.0, double seen_n = 100.0)
{
    Verdict v;
    std::ostringstream why;
    int feet = 0;
    std::vector<int> count;
    const auto stance = stances(run, feet, count);
    std::map<uint32_t, std::set<std::pair<int, int>>> id_stances;  // id -> (foot, stance)
    std::map<std::pair<int, int>, std::set<uint32_t>> stance_ids;
    std::map<std::pair<int, int>, double> stance_peak;
    int reported = 0;
    for (std::size_t n = 0; n < run.size(); ++n) {
        for (int k = 0; k < feet; ++k) {
            const int s = stance[n][static_cast<std::size_t>(k)];
            if (s >= 0) {
                double& peak = stance_peak[{k, s}];
                peak = std::max(peak, run[n].truth[static_cast<std::size_t>(k)].force_n);
            }
        }
        for (const Contact& c : run[n].contacts) {
            // The foot in stance (in frames n - 2 .. n, around the lag) nearest to it.
            int best_k = -1, best_s = -1;
            double best_d = 0.15;  // a contact farther than this from every foot is nobody's
            for (long m = static_cast<long>(n) - kLag - 1; m <= static_cast<long>(n); ++m) {
                if (m < 0) continue;
                for (int k = 0; k < feet; ++k) {
                    const int s = stance[static_cast<std::size_t>(m)][static_cast<std::size_t>(k)];
                    const FootTruth& t = run[static_cast<std::size_t>(m)].truth[static_cast<std::size_t>(k)];
                    if (s < 0 || !(t.force_n > 0.0)) continue;
                    const double d = dist(c.position, t.centroid);
                    if (d < best_d) {
                        best_d = d;
                        best_k = k;
                        best_s = s;
                    }
                }
            }
            if (best_k < 0) {
                if (reported++ < 10)
                    why << "frame " << n << ": contact " << c.id << " at (" << c.position.x_m << ", "
                        << c.position.y_m << ") force " << c.force_n << " is near no foot\n";
                continue;
            }
            id_stances[c.id].insert({best_k, best_s});
            stance_ids[{best_k, best_s}].insert(c.id);
        }
        // Positions, against the truth of the frame the chain's output stands for.
        if (static_cast<long>(n) < kLag + 1) continue;
        if (std::find(blanked.begin(), blanked.end(), static_cast<long>(n)) != blanked.end()) continue;
        const auto m = n - kLag;
        for (int k = 0; k < feet; ++k) {
            const auto K = static_cast<std::size_t>(k);
            bool steady = true;  // fully on the floor and loaded in frames m - 1 .. m + 1
            for (std::size_t q = m - 1; q <= std::min(m + 1, run.size() - 1); ++q) {
                const FootTruth& t = run[q].truth[K];
                steady = steady && t.contact && t.force_n > position_n && t.force_n >= 0.999 * t.body_force_n &&
                         stance[q][K] == stance[m][K];
            }
            if (!steady) continue;
            const FootTruth& t = run[m].truth[K];
            const auto ids = stance_ids.find({k, stance[m][K]});
            double d = HUGE_VAL;
            for (const Contact& c : run[n].contacts)
                if (ids != stance_ids.end() && ids->second.count(c.id)) d = std::min(d, dist(c.position, t.centroid));
            ++v.positions_checked;
            v.worst_position_m = std::max(v.worst_position_m, std::isfinite(d) ? d : 1.0);
            if (!(d <= tol_m) && reported++ < 10)
                why << "frame " << n << ": foot " << k << " stance " << stance[m][K] << " at (" << t.centroid.x_m
                    << ", " << t.centroid.y_m << ") force " << t.force_n << ": nearest of its contacts " << d
                    << " m away\n";
        }
    }
    for (const auto& [id, set] : id_stances)
        if (set.size() != 1) {
            why << "id " << id << " covers " << set.size() << " stances:";
            for (const auto& [k, s] : set) why << " foot " << k << " stance " << s;
            why << "\n";
        }
    for (const auto& [ks, peak] : stance_peak) {
        if (peak <= seen_n) continue;
        ++v.stances_checked;
        const auto it = stance_ids.find(ks);
        const std::size_t n_ids = it == stance_ids.end() ? 0 : it->second.size();
        if (n_ids != 1) {
            why << "foot " << ks.first << " stance " << ks.second << " (peak " << peak << " N) has " << n_ids
                << " ids:";
            if (it != stance_ids.end())
                for (uint32_t id : it->second) why << " " << id;
            why << "\n";
        }
    }
    v.ids = static_cast<int>(id_stances.size());
    v.failures = why.str();
    return v;
}

void expect_good(const std::vector<Frame>& run, const char* what, int min_stances)
{
    const Verdict v = judge(run);
    EXPECT_EQ(v.failures, "") << what;
    EXPECT_GE(v.stances_checked, min_stances) << what;
    EXPECT_GT(v.positions_checked, 100) << what;
    EXPECT_LE(v.worst_position_m, 0.02) << what;
}

}  // namespace

// --- the simulator's walks ------------------------------------------------------------------

TEST(FloorContacts, OneIdPerStanceCrossing)
{
    expect_good(run_chain(walk(FloorScript::cross)), "cross", 10);
}

TEST(FloorContacts, OneIdPerStanceDiagonal)
{
    expect_good(run_chain(walk(FloorScript::diagonal)), "diagonal", 10);
}

TEST(FloorContacts, OneIdPerStanceTurningOnTheFloor)
{
    expect_good(run_chain(walk(FloorScript::turn)), "turn", 10);
}

TEST(FloorContacts, NoSwapsWhenTwoWalkersPass)
{
    expect_good(run_chain(walk(FloorScript::two_walkers)), "two-walkers", 20);
}

TEST(FloorContacts, OneIdPerStanceOverSeeds)
{
    for (uint64_t seed = 2; seed <= 6; ++seed) {
        for (FloorScript s : {FloorScript::cross, FloorScript::diagonal, FloorScript::turn, FloorScript::two_walkers}) {
            const std::string what = std::string(niw::sim::script_name(s)) + " seed " + std::to_string(seed);
            expect_good(run_chain(walk(s, 8.0, seed)), what.c_str(), 6);
        }
    }
}

TEST(FloorContacts, StandingFeetKeepTheirIds)
{
    for (double width : {0.20, 0.16, 0.12}) {
        FloorSimParams p = walk(FloorScript::stand, 8.0);
        p.walker.stance_width_m = width;
        const auto run = run_chain(p);
        const std::string what = "stance width " + std::to_string(width);
        expect_good(run, what.c_str(), 2);
        // Two ids for the whole run, one per foot.
        std::set<uint32_t> ids;
        for (const Frame& f : run)
            for (const Contact& c : f.contacts) ids.insert(c.id);
        EXPECT_EQ(ids.size(), 2u) << what;
        for (const Frame& f : run) ASSERT_EQ(f.contacts.size(), 2u) << what;
    }
}

TEST(FloorContacts, LiftedFootComesBackWithANewId)
{
    const auto run = run_chain(walk(FloorScript::one_foot, 13.0));
    const Verdict v = judge(run);
    EXPECT_EQ(v.failures, "");
    // Left: one stance all along; right: down, lifted, down, lifted, down.
    EXPECT_EQ(v.stances_checked, 4);
    EXPECT_EQ(v.ids, 4);
}

TEST(FloorContacts, TurningOnTheSpotOverMoreSeeds)
{
    // Turning on the spot, the feet share tiles: one lifts off while the other's toes
    // press its tile (see LiftingFootHandsItsTileToTheOtherFootsToes).
    for (uint64_t seed = 7; seed <= 30; ++seed) {
        const std::string what = "turn seed " + std::to_string(seed);
        expect_good(run_chain(walk(FloorScript::turn, 8.0, seed)), what.c_str(), 6);
    }
}

TEST(FloorContacts, LiftedFootOverSeeds)
{
    // A foot unloading slowly beside the other keeps its own tile to the end.
    for (uint64_t seed = 2; seed <= 10; ++seed) {
        const Verdict v = judge(run_chain(walk(FloorScript::one_foot, 13.0, seed)));
        EXPECT_EQ(v.failures, "") << "seed " << seed;
        EXPECT_EQ(v.stances_checked, 4) << "seed " << seed;
        EXPECT_EQ(v.ids, 4) << "seed " << seed;
    }
}

// --- synthetic frames -------------------------------------------------------------------------

namespace {

using niw::floor::testing::Foot;
using niw::floor::testing::Load;

// Features of feet pressed on the floor (exact equilibrium, no sensor errors).
struct Synth {
    std::vector<double> acc;
    std::vector<Load> scratch;
    std::vector<float> frame = std::vector<float>(static_cast<std::size_t>(kFloor.sensors()));
    Features features{kFloor};

    const Features& of(std::span<const Foot> feet)
    {
        niw::floor::testing::render(kFloor, feet, acc, scratch, frame);
        niw::floor::compute_features(kFloor, frame, features);
        return features;
    }
    const Features& empty() { return of({}); }
};

Foot foot_at(double x, double y, double force = 600.0)
{
    Foot f;
    f.mid = {x, y};
    f.force_n = force;
    return f;
}

}  // namespace

TEST(FloorContacts, OneFrameDropoutKeepsTheId)
{
    Synth s;
    ContactTracker t(kFloor, {});
    const Foot f[] = {foot_at(0.45, 0.45)};
    ASSERT_EQ(t.update(s.of(f)).size(), 1u);
    const uint32_t id = t.contacts()[0].id;
    for (int n = 0; n < 5; ++n) t.update(s.of(f));
    EXPECT_EQ(t.update(s.empty()).size(), 0u);
    const auto back = t.update(s.of(f));
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].id, id);
}

TEST(FloorContacts, DropoutUpToMaxMissingKeepsTheIdLongerGivesANewOne)
{
    for (int max_missing : {0, 1, 2, 5}) {
        ContactConfig cc;
        cc.max_missing_frames = max_missing;
        for (int gap = 1; gap <= max_missing + 1; ++gap) {
            Synth s;
            ContactTracker t(kFloor, cc);
            const Foot f[] = {foot_at(0.9, 0.8)};
            for (int n = 0; n < 3; ++n) t.update(s.of(f));
            const uint32_t id = t.contacts()[0].id;
            for (int n = 0; n < gap; ++n) EXPECT_EQ(t.update(s.empty()).size(), 0u);
            const auto back = t.update(s.of(f));
            ASSERT_EQ(back.size(), 1u);
            if (gap <= max_missing) {
                EXPECT_EQ(back[0].id, id) << "max " << max_missing << " gap " << gap;
            } else {
                EXPECT_GT(back[0].id, id) << "max " << max_missing << " gap " << gap;
            }
        }
    }
}

TEST(FloorContacts, DroppedFrameInTheChainKeepsEveryId)
{
    // The same walk with one frame blanked in the middle of a stance of each foot: the ids
    // after it are those before it.
    const FloorSimParams p = walk(FloorScript::cross, 6.0);
    const auto clean = run_chain(p);
    std::vector<long> blank;
    for (long n = 150; n < 550; n += 37) blank.push_back(n);
    const auto run = run_chain(p, {}, {}, [&](long n, Features& f) {
        if (std::find(blank.begin(), blank.end(), n) == blank.end()) return;
        for (auto& tl : f.tiles) tl.force_n = 0.0;
    });
    const Verdict v = judge(run, blank);
    EXPECT_EQ(v.failures, "");
    for (long n : blank) {
        EXPECT_EQ(run[static_cast<std::size_t>(n)].contacts.size(), 0u);
        const auto& a = clean[static_cast<std::size_t>(n + 1)].contacts;
        const auto& b = run[static_cast<std::size_t>(n + 1)].contacts;
        ASSERT_EQ(a.size(), b.size()) << "frame " << n + 1;
        for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].id, b[i].id) << "frame " << n + 1;
    }
}

TEST(FloorContacts, HoldMissingReportsTheGapAtTheLastPosition)
{
    ContactConfig cc;
    cc.hold_missing = true;
    Synth s;
    ContactTracker t(kFloor, cc);
    const Foot f[] = {foot_at(0.45, 0.45)};
    t.update(s.of(f));
    const Contact before = t.contacts()[0];
    for (int gap = 1; gap <= cc.max_missing_frames; ++gap) {
        const auto held = t.update(s.empty());
        ASSERT_EQ(held.size(), 1u);
        EXPECT_EQ(held[0].id, before.id);
        EXPECT_EQ(held[0].missing_frames, gap);
        EXPECT_EQ(held[0].force_n, 0.0);
        EXPECT_EQ(held[0].position.x_m, before.position.x_m);
    }
    EXPECT_EQ(t.update(s.empty()).size(), 0u);
}

TEST(FloorContacts, IdsAreNeverReusedAndClearKeepsCounting)
{
    Synth s;
    ContactTracker t(kFloor, {});
    std::set<uint32_t> seen;
    uint32_t last = 0;
    for (int round = 0; round < 50; ++round) {
        const Foot f[] = {foot_at(0.2 + 0.3 * (round % 5), 0.5 + 0.3 * (round % 3)),
                          foot_at(1.6 - 0.3 * (round % 4), 1.5)};
        for (int n = 0; n < 3; ++n) t.update(s.of(f));
        ASSERT_EQ(t.contacts().size(), 2u) << "round " << round;
        for (const Contact& c : t.contacts()) {
            EXPECT_TRUE(seen.insert(c.id).second) << "id " << c.id << " again in round " << round;
            EXPECT_GT(c.id, last);
        }
        last = std::max(t.contacts()[0].id, t.contacts()[1].id);
        if (round % 2) {
            t.clear();
            EXPECT_EQ(t.contacts().size(), 0u);
            EXPECT_EQ(t.next_id(), last + 1);
        } else {
            for (int n = 0; n <= t.config().max_missing_frames; ++n) t.update(s.empty());
        }
    }
}

TEST(FloorContacts, IdsStayBelowTwoToThe24AndSkipLiveOnes)
{
    Synth s;
    ContactTracker t(kFloor, {});
    constexpr uint32_t kLimit = 1u << 24;
    // A chair leg that stays the whole run takes the first id.
    const Foot leg = foot_at(0.15, 0.15, 200.0);
    const Foot only_leg[] = {leg};
    t.update(s.of(only_leg));
    ASSERT_EQ(t.contacts().size(), 1u);
    const uint32_t leg_id = t.contacts()[0].id;
    EXPECT_EQ(leg_id, 1u);
    t.resume_ids(kLimit - 3);
    std::set<uint32_t> seen{leg_id};
    for (int n = 0; n < 8; ++n) {
        const Foot f[] = {leg, foot_at(3.5 * kFloor.pitch_m, 3.5 * kFloor.pitch_m)};
        const auto live = t.update(s.of(f));
        ASSERT_EQ(live.size(), 2u);
        for (const Contact& c : live) {
            EXPECT_LT(c.id, kLimit);
            EXPECT_GT(c.id, 0u);
        }
        const uint32_t id = live[0].id == leg_id ? live[1].id : live[0].id;
        EXPECT_TRUE(seen.insert(id).second) << "id " << id << " reused";
        EXPECT_NE(id, leg_id);
        for (int k = 0; k <= t.config().max_missing_frames; ++k) t.update(s.of(only_leg));
        ASSERT_EQ(t.contacts().size(), 1u);
        EXPECT_EQ(t.contacts()[0].id, leg_id);
    }
    EXPECT_THROW(t.resume_ids(0), std::invalid_argument);
    EXPECT_THROW(t.resume_ids(kLimit), std::invalid_argument);
}

TEST(FloorContacts, ConfigureRefusesBadValuesAndKeepsTheOld)
{
    ContactConfig good;
    good.gate_m = 0.3;
    good.max_missing_frames = 4;
    ContactTracker t(kFloor, good);
    const auto bad = [&](auto change) {
        ContactConfig c = good;
        change(c);
        EXPECT_NE(niw::floor::validate(c), nullptr);
        EXPECT_THROW(t.configure(c), std::invalid_argument);
        EXPECT_EQ(t.config().gate_m, 0.3);
        EXPECT_EQ(t.config().max_missing_frames, 4);
        EXPECT_THROW(ContactTracker(kFloor, c), std::invalid_argument);
    };
    bad([](ContactConfig& c) { c.tile_threshold_n = 0.0; });
    bad([](ContactConfig& c) { c.tile_threshold_n = NAN; });
    bad([](ContactConfig& c) { c.gate_m = -1.0; });
    bad([](ContactConfig& c) { c.gate_m = INFINITY; });
    bad([](ContactConfig& c) { c.max_missing_frames = -1; });
    bad([](ContactConfig& c) { c.foot_m = 0.0; });
    bad([](ContactConfig& c) { c.foot_radius_m = NAN; });
    ContactConfig other = good;
    other.gate_m = 0.5;
    EXPECT_NO_THROW(t.configure(other));
    EXPECT_EQ(t.config().gate_m, 0.5);
    Geometry broken;
    broken.pitch_m = 0.0;
    EXPECT_THROW(ContactTracker(broken, good), std::invalid_argument);
    Features wrong(broken);
    wrong.tiles.resize(10);
    EXPECT_THROW(t.update(wrong), std::invalid_argument);
}

TEST(FloorContacts, FootOnFourTilesIsOneContactAtItsCentroid)
{
    Synth s;
    // Corner of tiles (2,2), (2,3), (3,2), (3,3); headings that put the sole on all four.
    const double p = kFloor.pitch_m;
    for (double theta : {0.0, 0.5, 0.8, 1.57, 2.4}) {
        for (double cop : {-0.08, 0.0, 0.09}) {
            ContactTracker t(kFloor, {});
            Foot f = foot_at(3 * p + 0.01, 3 * p - 0.01, 700.0);
            f.theta = theta;
            f.cop_along_m = cop;
            const Foot feet[] = {f};
            std::vector<Load> loads;
            niw::floor::testing::foot_loads(f, loads);
            std::vector<niw::floor::testing::TileTruth> tiles;
            const Point truth = niw::floor::testing::foot_truth(kFloor, loads, tiles);
            int loaded = 0;
            for (const auto& tt : tiles) loaded += tt.force_n >= t.config().tile_threshold_n;
            double force = 0.0;
            int count = 0;
            const Point seen = niw::floor::testing::thresholded(tiles, t.config().tile_threshold_n, force, count);
            // It lands as a foot does: heel first, the pressure rolling forward within
            // 0.1 s. (Four tiles loaded in one frame by a sole already flat are as well two
            // feet side by side: see ContactConfig::birth_radius_m.)
            for (int n = 0; n <= 10; ++n) {
                Foot landing = f;
                landing.cop_along_m = -0.12 + (cop + 0.12) * n / 10.0;
                landing.force_n = f.force_n * (0.1 + 0.9 * n / 10.0);
                const Foot step[] = {landing};
                ASSERT_EQ(t.update(s.of(step)).size(), 1u) << "theta " << theta << " cop " << cop << " frame " << n;
            }
            for (int n = 0; n < 3; ++n) {
                const auto live = t.update(s.of(feet));
                ASSERT_EQ(live.size(), 1u) << "theta " << theta << " cop " << cop << " tiles " << loaded;
                EXPECT_EQ(live[0].tiles, count);
                EXPECT_NEAR(live[0].force_n, force, 0.01);
                EXPECT_NEAR(live[0].position.x_m, seen.x_m, 1e-4);
                EXPECT_NEAR(live[0].position.y_m, seen.y_m, 1e-4);
                EXPECT_LT(dist(live[0].position, truth), 0.01);
            }
            if (theta == 0.8) {
                EXPECT_EQ(loaded, 4) << "cop " << cop;
            }
        }
    }
}

namespace {

Foot point_at(double x, double y, double force)
{
    Foot f = foot_at(x, y, force);
    f.footprint = false;
    return f;
}

}  // namespace

TEST(FloorContacts, LiftingFootHandsItsTileToTheOtherFootsToes)
{
    // Turning on the spot: foot 0's toes on tile (3,2), foot 1 on tile (3,3) beside it.
    // Foot 0 lifts off while foot 1's toes press tile (3,2) too, so that tile never
    // unloads; once foot 0 is gone, the tile is foot 1's and foot 0's id is over.
    Synth s;
    ContactTracker t(kFloor, {});
    const Point toe0{0.78, 1.05}, heel1{1.00, 1.05}, toes1{0.88, 1.05};
    ASSERT_EQ(kFloor.tile_at(toe0), kFloor.tile_index(3, 2));
    ASSERT_EQ(kFloor.tile_at(toes1), kFloor.tile_index(3, 2));
    ASSERT_EQ(kFloor.tile_at(heel1), kFloor.tile_index(3, 3));
    for (int n = 0; n < 40; ++n) {
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, 600.0)};
        ASSERT_EQ(t.update(s.of(f)).size(), 1u);
    }
    const uint32_t id0 = t.contacts()[0].id;
    for (int n = 1; n <= 5; ++n) {
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, 600.0), point_at(heel1.x_m, heel1.y_m, 120.0 * n)};
        ASSERT_EQ(t.update(s.of(f)).size(), 2u) << "landing frame " << n;
    }
    uint32_t id1 = 0;
    for (const Contact& c : t.contacts())
        if (c.id != id0) id1 = c.id;
    ASSERT_NE(id1, 0u);
    for (int n = 1; n <= 12; ++n) {
        const double f0 = std::max(0.0, 600.0 * (1.0 - n / 8.0)), toes = std::min(8.0 * n, 80.0);
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, f0), point_at(heel1.x_m, heel1.y_m, 600.0),
                          point_at(toes1.x_m, toes1.y_m, toes)};
        const auto live = t.update(s.of(f));
        if (f0 > 0.0) {
            ASSERT_EQ(live.size(), 2u) << "frame " << n;
            continue;
        }
        ASSERT_EQ(live.size(), 1u) << "frame " << n << ": foot 0 has gone";
        EXPECT_EQ(live[0].id, id1) << "frame " << n;
        EXPECT_EQ(live[0].tiles, 2) << "frame " << n;
        EXPECT_NEAR(live[0].force_n, 600.0 + toes, 0.01);
        EXPECT_NEAR(live[0].position.x_m, (600.0 * heel1.x_m + toes * toes1.x_m) / (600.0 + toes), 1e-4);
        EXPECT_NEAR(live[0].position.y_m, heel1.y_m, 1e-4);
    }
}

TEST(FloorContacts, FootUnloadingBesideAnotherKeepsItsTile)
{
    // The same feet without the toes: foot 0 unloads slowly (a weight shift, then lifted)
    // beside foot 1. Its tile stays its own until it carries nothing.
    Synth s;
    ContactTracker t(kFloor, {});
    const Point toe0{0.78, 1.05}, heel1{1.00, 1.05};
    for (int n = 0; n < 40; ++n) {
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, 600.0)};
        t.update(s.of(f));
    }
    const uint32_t id0 = t.contacts()[0].id;
    for (int n = 1; n <= 5; ++n) {
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, 600.0), point_at(heel1.x_m, heel1.y_m, 120.0 * n)};
        t.update(s.of(f));
    }
    ASSERT_EQ(t.contacts().size(), 2u);
    for (int k = 1; k <= 61; ++k) {
        const double f0 = std::max(0.0, 605.0 - 10.0 * k);  // never at the threshold itself
        const Foot f[] = {point_at(toe0.x_m, toe0.y_m, f0), point_at(heel1.x_m, heel1.y_m, 1200.0 - f0)};
        const auto live = t.update(s.of(f));
        const bool on = f0 >= t.config().tile_threshold_n;
        ASSERT_EQ(live.size(), on ? 2u : 1u) << "foot 0 at " << f0 << " N";
        for (const Contact& c : live) {
            const bool is0 = c.id == id0;
            EXPECT_TRUE(on || !is0) << "foot 0 at " << f0 << " N";
            EXPECT_EQ(c.tiles, 1) << "foot 0 at " << f0 << " N";
            EXPECT_NEAR(c.position.x_m, is0 ? toe0.x_m : heel1.x_m, 1e-4) << "foot 0 at " << f0 << " N";
            EXPECT_NEAR(c.force_n, is0 ? f0 : 1200.0 - f0, 0.01) << "foot 0 at " << f0 << " N";
        }
    }
}

TEST(FloorContacts, UpdateAllocatesNothing)
{
    // A whole walk of two walkers, features precomputed; a tracker constructed, then fed.
    FloorSimParams p = walk(FloorScript::two_walkers, 6.0);
    FloorSimulator sim(kFloor, p);
    FrameFilter filter(kFloor.sensors(), {});
    std::vector<Features> frames;
    std::vector<float> frame(144);
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        filter.process(frame);
        frames.emplace_back(kFloor);
        niw::floor::compute_features(kFloor, frame, frames.back());
    }
    // Many contacts at once too: a point load on every other tile, on and off.
    Features many(kFloor);
    for (int r = 0; r < kFloor.rows; r += 2)
        for (int c = 0; c < kFloor.cols; c += 2) {
            auto& tl = many.tiles[static_cast<std::size_t>(kFloor.tile_index(r, c))];
            tl.force_n = 300.0;
            tl.centroid = kFloor.tile_centre(r, c);
        }
    Features none(kFloor);
    ContactTracker t(kFloor, {});
    std::size_t most = 0;
    niw::test::AllocationCounter count;
    for (int rep = 0; rep < 3; ++rep) {
        for (const Features& f : frames) most = std::max(most, t.update(f).size());
        for (int n = 0; n < 20; ++n) t.update(n % 2 ? none : many);
        t.clear();
    }
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_GE(most, 3u);
}
