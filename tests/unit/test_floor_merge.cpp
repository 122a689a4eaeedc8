// The aggregator's merge of two data servers, each serving half of the floor's tiles
// (rows 0-2 and 3-5): on simulated walks along the boundary, whose right foot stands on
// both halves at every step, and on two walkers, the merged contacts are the whole floor's
// (one server's) contacts: the same number of ids, each in one stretch, positions within
// 1 mm; ids below 2^24; nothing allocated per frame. Turning on the spot on the boundary
// is reported, not required: a turning foot's toes that reach the other half's tiles
// later than young_s after it landed stay a contact of their own (the whole floor's
// tracker knows the foot's roll; the merger sees only the two servers' contacts).
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_count.hpp"
#include "niw/floor/features.hpp"
#include "niw/floor/filters.hpp"
#include "niw/floor/merge.hpp"
#include "niw/sim/floor_walker.hpp"

namespace fl = niw::floor;

namespace {

struct Server {
    Server(const fl::Geometry& geometry, int first_row, int last_row, uint32_t first_id)
        : g(geometry), filter(geometry.sensors(), fl::FilterConfig{}), features(geometry),
          tracker(geometry, fl::ContactConfig{}), row0(first_row), row1(last_row)
    {
        tracker.resume_ids(first_id);
        frame.resize(static_cast<std::size_t>(g.sensors()));
    }
    // Its own tiles' sensors only (the others read nothing), through the data server's chain.
    std::span<const fl::Contact> step(std::span<const float> full)
    {
        for (int i = 0; i < g.sensors(); ++i) {
            const int row = (i / (2 * g.cols)) / 2;
            frame[static_cast<std::size_t>(i)] = row >= row0 && row <= row1 ? full[static_cast<std::size_t>(i)] : 0.0f;
        }
        filter.process(frame);
        fl::compute_features(g, frame, features);
        return tracker.update(features);
    }
    fl::Geometry g;
    fl::FrameFilter filter;
    fl::Features features;
    fl::ContactTracker tracker;
    int row0, row1;
    std::vector<float> frame;
};

void compare(niw::sim::FloorScript script, std::uint64_t seed, std::optional<double> lane, bool strict)
{
    const fl::Geometry g = fl::niw_floor();
    niw::sim::FloorSimParams sp;
    sp.script = script;
    sp.seconds = 10.0;
    sp.seed = seed;
    sp.lane = lane;
    niw::sim::FloorSimulator sim(g, sp);
    Server whole(g, 0, 5, 1), a(g, 0, 2, 1), b(g, 3, 5, 1000000);
    fl::ContactMerger merger;
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    std::set<uint32_t> ids_whole, ids_merged;
    std::map<uint32_t, std::pair<long, long>> life;  // first, last frame
    std::map<uint32_t, long> frames_seen;
    double worst = 0.0;
    long compared = 0, straddling = 0;
    uint64_t allocations = 0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        const double t = sim.time_s(n);
        const auto w = whole.step(frame);
        const auto ca = a.step(frame);
        const auto cb = b.step(frame);
        niw::test::AllocationCounter count;
        merger.update(0, t, ca);
        merger.update(1, t, cb);
        const auto m = merger.merged(t);
        if (n > 10) allocations += count.allocations();
        for (const auto& c : w) ids_whole.insert(c.id);
        for (const auto& c : m) {
            ids_merged.insert(c.id);
            auto& l = life.try_emplace(c.id, n, n).first->second;
            l.second = n;
            ++frames_seen[c.id];
            EXPECT_LT(c.id, 16777216u);
        }
        for (const auto& c : w) {
            if (c.force_n < 200.0) continue;
            double best = 1e9;
            for (const auto& d : m) best = std::min(best, std::hypot(c.position.x_m - d.position.x_m, c.position.y_m - d.position.y_m));
            worst = std::max(worst, best);
            if (best > 0.001 && std::getenv("MERGE_DEBUG")) {
                std::printf("t %.2f whole %u (%.3f %.3f %.0f N):", t, c.id, c.position.x_m, c.position.y_m, c.force_n);
                for (const auto& d : m) std::printf(" m%u(%.3f %.3f %.0f)", d.id, d.position.x_m, d.position.y_m, d.force_n);
                for (const auto& d : ca) std::printf(" a%u(%.3f %.3f %.0f)", d.id, d.position.x_m, d.position.y_m, d.force_n);
                for (const auto& d : cb) std::printf(" b%u(%.3f %.3f %.0f)", d.id, d.position.x_m, d.position.y_m, d.force_n);
                std::printf("\n");
            }
            ++compared;
        }
        for (const auto& c : ca)
            for (const auto& d : cb)
                straddling += std::hypot(c.position.x_m - d.position.x_m, c.position.y_m - d.position.y_m) < 0.3;
    }
    long gaps = 0;
    for (const auto& [id, l] : life) gaps += (l.second - l.first + 1) - frames_seen[id] > 2;
    EXPECT_EQ(allocations, 0u);
    EXPECT_GT(compared, 300);
    if (strict) {
        EXPECT_EQ(ids_merged.size(), ids_whole.size()) << "one merged id per contact of the whole floor";
        EXPECT_EQ(gaps, 0) << "each id lives in one stretch";
        EXPECT_LT(worst, 0.001) << "merged at the whole floor's centroids";
    }
    std::printf("merge %s seed %llu: %zu ids (whole floor %zu), %ld foot-frames compared, worst %.2e m, %ld straddling\n",
                niw::sim::script_name(script), static_cast<unsigned long long>(seed), ids_merged.size(), ids_whole.size(),
                compared, worst, straddling);
}

}  // namespace

TEST(FloorMerge, TwoServersAreOneFloor)
{
    // the right foot 0.06 m right of the lane: across the rows' boundary at y = 0.9144
    for (std::uint64_t seed : {1, 2, 3}) compare(niw::sim::FloorScript::cross, seed, 0.96, true);
    compare(niw::sim::FloorScript::two_walkers, 1, std::nullopt, true);
    compare(niw::sim::FloorScript::turn, 2, 0.96, false);
}

TEST(FloorMerge, BadSettingsAndSources)
{
    fl::MergeConfig c;
    c.sources = 0;
    EXPECT_THROW(fl::ContactMerger{c}, std::invalid_argument);
    c = {};
    c.merge_m = -1;
    EXPECT_NE(fl::validate(c), nullptr);
    fl::ContactMerger m;
    EXPECT_THROW(m.update(2, 0.0, {}), std::out_of_range);
    // a server gone quiet: its contacts leave the merged set
    fl::Contact x;
    x.id = 5, x.position = {0.5, 0.5}, x.force_n = 300;
    m.update(0, 0.0, std::span<const fl::Contact>(&x, 1));
    EXPECT_EQ(m.merged(0.05).size(), 1u);
    EXPECT_EQ(m.merged(0.5).size(), 0u);
    // settings change live; the number of servers and contacts per server do not
    fl::MergeConfig live = m.config();
    live.stale_s = 1.0;
    m.configure(live);
    EXPECT_EQ(m.config().stale_s, 1.0);
    m.update(0, 0.6, std::span<const fl::Contact>(&x, 1));
    EXPECT_EQ(m.merged(1.5).size(), 1u);
    live.merge_m = 0;
    EXPECT_THROW(m.configure(live), std::invalid_argument);
    live = m.config();
    live.sources = 3;
    EXPECT_THROW(m.configure(live), std::invalid_argument);
    EXPECT_EQ(m.config().sources, 2);
    EXPECT_EQ(m.config().stale_s, 1.0);
}
