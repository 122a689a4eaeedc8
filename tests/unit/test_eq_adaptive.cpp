// Adaptive gains (niw/eq/adaptive.hpp): a load table interpolates in dB between measured
// loads and holds at its ends; gains designed at the table's loads and interpolated for
// a load between them still flatten the simulated tile there; user presets by
// inverse-distance weighting over normalised parameters, exact on a known user; bad
// entries refused, the table unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "alloc_count.hpp"
#include "niw/eq/adaptive.hpp"
#include "niw/eq/compensation.hpp"
#include "niw/eq/filterbank.hpp"
#include "niw/sim/tile.hpp"

using namespace niw::eq;

TEST(EqAdaptive, LoadTableInterpolatesInDecibelsAndHoldsAtTheEnds)
{
    LoadGainTable t;
    t.add(500.0, std::vector<double>{0.5, 1.0});
    t.add(0.0, std::vector<double>{2.0, 1.0});
    std::vector<double> g(2);
    t.gains_at(250.0, g);
    EXPECT_NEAR(g[0], 1.0, 1e-12);  // halfway between +6 and -6 dB
    t.gains_at(-10.0, g);
    EXPECT_NEAR(g[0], 2.0, 1e-12);
    t.gains_at(900.0, g);
    EXPECT_NEAR(g[0], 0.5, 1e-12);
    niw::test::AllocationCounter count;
    t.gains_at(123.0, g);
    EXPECT_EQ(count.allocations(), 0u);
}

TEST(EqAdaptive, LoadTableRefusesBadEntries)
{
    LoadGainTable t;
    t.add(0.0, std::vector<double>{1.0, 1.0});
    EXPECT_THROW(t.add(100.0, std::vector<double>{1.0}), std::invalid_argument);
    EXPECT_THROW(t.add(-1.0, std::vector<double>{1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(t.add(0.0, std::vector<double>{1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(t.add(50.0, std::vector<double>{1.0, 0.0}), std::invalid_argument);
    EXPECT_EQ(t.size(), 1u);
}

TEST(EqAdaptive, InterpolatedGainsFlattenTheTileAtAnUnmeasuredLoad)
{
    // Table at 0, 250, ..., 1000 N; the tile at 375 N and 875 N gets interpolated gains.
    const DesignOptions o = [] {
        DesignOptions d = band_design_options(48000.0, 20.0, 800.0);
        d.method = Method::fbe_lowdelay;
        return d;
    }();
    LoadGainTable table;
    for (double load : {0.0, 250.0, 500.0, 750.0, 1000.0}) {
        const Spectrum s(niw::sim::tile_impulse_response(niw::sim::TileParams{}, load, 1.0), 48000.0);
        auto g = design_compensation(s, o).gains;
        for (double& v : g) v = std::max(v, 1e-6);
        table.add(load, g);
    }
    FbeConfig c = o.fbe;
    c.low_delay = true;
    FilterBankEqualiser eq(48000.0, c);
    for (double load : {375.0, 875.0}) {
        std::vector<double> g(table.bands());
        table.gains_at(load, g);
        eq.set_gains(g);
        const Spectrum s(niw::sim::tile_impulse_response(niw::sim::TileParams{}, load, 1.0), 48000.0);
        const Deviation before = band_deviation([&](double w) { return s.at(w); }, 48000.0, 20.0, 800.0);
        const Deviation after = band_deviation([&](double w) { return s.at(w) * eq.response(w); }, 48000.0, 20.0, 800.0);
        const Compensation own = design_compensation(s, o);
        const Figures f = evaluate(s, own, 20.0, 800.0);
        std::printf("load %4.0f N: interpolated gains +-%.2f dB (designed for this load: +-%.2f; none: +-%.2f)\n", load,
                    after.plus_minus(), f.after.plus_minus(), before.plus_minus());
        EXPECT_LT(after.plus_minus(), 2.5);
    }
}

TEST(EqAdaptive, PresetsInterpolateBetweenUsersAndAreExactOnAKnownOne)
{
    PresetTable t;
    // (mass kg, contact area m^2) -> two band gains.
    t.add(std::vector<double>{60.0, 0.020}, std::vector<double>{1.0, 2.0});
    t.add(std::vector<double>{90.0, 0.030}, std::vector<double>{4.0, 0.5});
    t.add(std::vector<double>{75.0, 0.040}, std::vector<double>{2.0, 1.0});
    std::vector<double> g(2);
    t.preset_for(std::vector<double>{90.0, 0.030}, g);
    EXPECT_DOUBLE_EQ(g[0], 4.0);
    // Midway between the first two in normalised units, farther from the third: between.
    t.preset_for(std::vector<double>{75.0, 0.025}, g);
    EXPECT_GT(g[0], 1.0);
    EXPECT_LT(g[0], 4.0);
    // Symmetric in the first two: their dB average weighs equally.
    PresetTable two;
    two.add(std::vector<double>{60.0, 0.02}, std::vector<double>{0.5});
    two.add(std::vector<double>{80.0, 0.04}, std::vector<double>{2.0});
    std::vector<double> h(1);
    two.preset_for(std::vector<double>{70.0, 0.03}, h);
    EXPECT_NEAR(h[0], 1.0, 1e-12);
    EXPECT_THROW(t.add(std::vector<double>{1.0}, std::vector<double>{1.0, 1.0}), std::invalid_argument);
    EXPECT_THROW(t.preset_for(std::vector<double>{1.0}, g), std::invalid_argument);
}

// The default blend picks, per pair of rows, the aligned morph where a feature moves by
// more than LoadGainTable::kMorphBands bands and the dB mix where it stays put: a -12 dB
// notch 6 bands wide moving 5 bands comes out halfway as one notch at the middle (the dB
// mix would give two half-deep ones); moving half a band, the blend is the dB mix's, to
// the bit.
TEST(EqAdaptive, TheDefaultBlendMorphsMovingNotchesAndMixesStillOnes)
{
    auto notch = [](double centre) {
        std::vector<double> g(64);
        for (std::size_t i = 0; i < g.size(); ++i) {
            const double d = (static_cast<double>(i) - centre) / 3.0;
            g[i] = std::pow(10.0, -12.0 * std::exp(-d * d) / 20.0);
        }
        return g;
    };
    auto halfway = [&](double a, double b, LoadGainTable::Blend blend, double& moved) {
        LoadGainTable t;
        t.set_blend(blend);
        t.add(0.0, notch(a));
        t.add(500.0, notch(b));
        moved = t.displacement(0);
        std::vector<double> out(64);
        t.gains_at(250.0, out);
        return out;
    };
    double moved = 0.0;
    const auto far = halfway(20.0, 25.0, LoadGainTable::Blend::automatic, moved);
    EXPECT_GT(moved, LoadGainTable::kMorphBands);
    double far_moved = 0.0;
    EXPECT_EQ(far, halfway(20.0, 25.0, LoadGainTable::Blend::aligned, far_moved));
    const auto deepest = std::min_element(far.begin(), far.end()) - far.begin();
    EXPECT_NEAR(static_cast<double>(deepest), 22.5, 1.0);
    EXPECT_LT(20 * std::log10(far[static_cast<std::size_t>(deepest)]), -10.0);
    const auto near = halfway(20.0, 20.5, LoadGainTable::Blend::automatic, moved);
    EXPECT_LE(moved, LoadGainTable::kMorphBands);
    double near_moved = 0.0;
    EXPECT_EQ(near, halfway(20.0, 20.5, LoadGainTable::Blend::per_band, near_moved));
}
