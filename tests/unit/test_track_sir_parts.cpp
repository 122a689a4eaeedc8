// The SIR filter as parts (dsp/include/niw/track/sir_parts.hpp): the two named
// configurations name their parts, an ablation is one part swapped (a swapped estimator
// leaves the cloud draw for draw as it was, a swapped resampler or motion changes it and
// still tracks), parts that need others are refused in one line, and every assembly
// allocates nothing per frame.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "alloc_count.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/track/sir.hpp"

using niw::sim::FloorScript;
using niw::sim::FloorSimParams;
using niw::sim::FloorSimulator;
using niw::track::SirConfig;
using niw::track::SirParts;
using niw::track::SirTracker;

namespace {

const niw::floor::Geometry kFloor = niw::floor::niw_floor();

FloorSimParams params(FloorScript script, double seconds)
{
    FloorSimParams p;
    p.script = script;
    p.seconds = seconds;
    p.rate_hz = 20.0;
    p.errors.noise_n = 0.57;
    return p;
}

// RMS error over the frames with a true foot in contact, and the trackers' last clouds.
double run(const FloorSimParams& p, SirTracker& t)
{
    FloorSimulator sim(kFloor, p);
    std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
    double sum = 0.0;
    long n_scored = 0;
    for (long n = 0; n < sim.frame_count(); ++n) {
        sim.frame(n, frame);
        t.update(sim.time_s(n), frame);
        for (int f = 0; f < 2; ++f) {
            const auto& truth = sim.feet()[static_cast<std::size_t>(f)];
            if (!truth.contact || !t.estimate().tracking) continue;
            const auto& e = t.estimate().feet[static_cast<std::size_t>(f)];
            sum += std::pow(e.x_m - truth.pose.x_m, 2) + std::pow(e.y_m - truth.pose.y_m, 2);
            ++n_scored;
        }
    }
    return n_scored ? std::sqrt(sum / static_cast<double>(n_scored)) : NAN;
}

}  // namespace

TEST(TrackSirParts, NamedConfigurationsNameTheirParts)
{
    const SirParts seed = niw::track::parts_of(SirConfig{});
    EXPECT_EQ(seed.motion, SirParts::Motion::seed);
    EXPECT_EQ(seed.observation, SirParts::Observation::similarity);
    EXPECT_EQ(seed.resampler, SirParts::Resampler::multinomial);
    EXPECT_EQ(seed.estimator, SirParts::Estimator::map);
    const SirParts improved = niw::track::parts_of(SirConfig::improved());
    EXPECT_EQ(improved.motion, SirParts::Motion::gait);
    EXPECT_EQ(improved.observation, SirParts::Observation::tiles);
    EXPECT_EQ(improved.resampler, SirParts::Resampler::grouped);
    EXPECT_EQ(improved.estimator, SirParts::Estimator::groups);
    char buf[128];
    EXPECT_STREQ(niw::track::describe(improved, buf, sizeof buf), "motion=gait observation=tiles resampler=grouped estimator=groups");
}

TEST(TrackSirParts, ParseAndRefuse)
{
    SirParts p;
    const char* why = nullptr;
    EXPECT_TRUE(niw::track::parse_part("estimator=mean", p, why));
    EXPECT_EQ(p.estimator, SirParts::Estimator::mean);
    EXPECT_FALSE(niw::track::parse_part("estimator=median", p, why));
    EXPECT_NE(std::strstr(why, "estimator"), nullptr);
    EXPECT_FALSE(niw::track::parse_part("weights=log", p, why));
    EXPECT_NE(std::strstr(why, "not a part"), nullptr);
    EXPECT_FALSE(niw::track::parse_part("motion", p, why));
    EXPECT_EQ(p.estimator, SirParts::Estimator::mean);  // a refused assignment changes nothing
    // A part that needs another is refused, with why.
    SirParts groups = niw::track::parts_of(SirConfig{});
    groups.estimator = SirParts::Estimator::groups;
    ASSERT_NE(niw::track::validate(SirConfig{}, groups), nullptr);
    EXPECT_NE(std::strstr(niw::track::validate(SirConfig{}, groups), "gait"), nullptr);
    EXPECT_THROW(SirTracker(kFloor, SirConfig{}, groups), std::invalid_argument);
    SirParts seed_motion = niw::track::parts_of(SirConfig::improved());
    seed_motion.motion = SirParts::Motion::seed;
    EXPECT_THROW(SirTracker(kFloor, SirConfig::improved(), seed_motion), std::invalid_argument);  // its rolling sole
}

// Estimators draw nothing and change nothing: the seed's filter with its cloud's mean in
// place of the MAP particle has the same cloud, draw for draw, and a different estimate.
TEST(TrackSirParts, SwappedEstimatorKeepsTheCloud)
{
    SirConfig c;
    SirParts mean = niw::track::parts_of(c);
    mean.estimator = SirParts::Estimator::mean;
    SirTracker a(kFloor, c), b(kFloor, c, mean);
    run(params(FloorScript::stand, 2.0), a);
    run(params(FloorScript::stand, 2.0), b);
    ASSERT_EQ(a.particles().cols(), b.particles().cols());
    EXPECT_TRUE(a.particles() == b.particles());
    const auto &ea = a.estimate().feet[0], &eb = b.estimate().feet[0];
    EXPECT_NE(ea.x_m, eb.x_m);
    EXPECT_LT(std::hypot(ea.x_m - eb.x_m, ea.y_m - eb.y_m), 0.05);  // the mean of a cloud around the MAP
}

// The improved filter with one part swapped still tracks a crossing, and differs from it:
// each ablation is one part (its figures: docs/tracking.md).
TEST(TrackSirParts, AblationsOfTheImprovedFilterTrack)
{
    SirConfig c = SirConfig::improved();
    c.particles = 600;
    SirTracker whole(kFloor, c);
    const double base = run(params(FloorScript::cross, 4.0), whole);
    EXPECT_LT(base, 0.35);
    for (int k = 0; k < 3; ++k) {
        SirParts parts = niw::track::parts_of(c);
        if (k == 0) parts.resampler = SirParts::Resampler::systematic;
        if (k == 1) parts.estimator = SirParts::Estimator::map;
        if (k == 2) parts.observation = SirParts::Observation::similarity;
        SirTracker t(kFloor, c, parts);
        const double rms = run(params(FloorScript::cross, 4.0), t);
        EXPECT_TRUE(std::isfinite(rms)) << k;
        EXPECT_LT(rms, 0.6) << k;
        EXPECT_NE(rms, base) << k;
    }
}

TEST(TrackSirParts, NoAllocationPerFrameAnyAssembly)
{
    SirConfig improved = SirConfig::improved();
    improved.particles = 300;
    SirParts swaps[3] = {niw::track::parts_of(improved), niw::track::parts_of(improved), niw::track::parts_of(SirConfig{})};
    swaps[0].resampler = SirParts::Resampler::systematic;
    swaps[1].observation = SirParts::Observation::similarity;
    swaps[2].resampler = SirParts::Resampler::systematic;
    for (int k = 0; k < 3; ++k) {
        SirConfig c = k == 2 ? SirConfig{} : improved;
        if (k == 2) c.log_weights = true;
        SirTracker t(kFloor, c, swaps[k]);
        FloorSimulator sim(kFloor, params(FloorScript::cross, 2.0));
        std::vector<float> frame(static_cast<std::size_t>(kFloor.sensors()));
        std::vector<std::vector<float>> frames;
        for (long n = 0; n < sim.frame_count(); ++n) sim.frame(n, frame), frames.push_back(frame);
        t.update(sim.time_s(0), frames[0]);
        niw::test::AllocationCounter count;
        for (std::size_t n = 1; n < frames.size(); ++n) t.update(sim.time_s(static_cast<long>(n)), frames[n]);
        EXPECT_EQ(count.allocations(), 0u) << k;
    }
}
