// The family of simulated pavements (dsp/include/niw/sim/pavement_family.hpp): the table's
// split and ranges, every slab built with its sensors on it, the tour walk's steps in
// every zone and on the slab, never inside a stretch, reproducible; scattered points.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>

#include "niw/sim/pavement_family.hpp"

using namespace niw::sim;

TEST(PavementFamily, TheTableSplitsBothSimulatorsOverBothRoles)
{
    const auto& f = slab_family();
    ASSERT_GE(f.size(), 10u);
    std::set<std::string> names, materials;
    std::map<std::string, int> role_model;
    double th_lo = 1, th_hi = 0, rate_lo = 1e9, rate_hi = 0;
    for (const SlabSpec& s : f) {
        EXPECT_TRUE(names.insert(s.name).second) << s.name;
        ASSERT_TRUE(s.role == "dev" || s.role == "heldout") << s.name;
        role_model[s.role + std::string(slab_model_name(s.model))]++;
        materials.insert(s.material);
        th_lo = std::min(th_lo, s.thickness_m()), th_hi = std::max(th_hi, s.thickness_m());
        rate_lo = std::min(rate_lo, s.rate_hz), rate_hi = std::max(rate_hi, s.rate_hz);
        EXPECT_GE(s.sensors, 4);
        EXPECT_LE(s.sensors, 8);
        EXPECT_EQ(find_slab(s.name), &s);
    }
    for (const char* k : {"devmodal", "devplate", "heldoutmodal", "heldoutplate"}) EXPECT_GE(role_model[k], 2) << k;
    EXPECT_LE(std::abs(role_model["devmodal"] + role_model["devplate"] - role_model["heldoutmodal"] - role_model["heldoutplate"]), 2);
    EXPECT_EQ(materials, (std::set<std::string>{"asphalt", "concrete", "wood"}));
    EXPECT_LE(th_lo, 0.06 + 1e-9);
    EXPECT_GE(th_hi, 0.25 - 1e-9);
    EXPECT_LE(rate_lo, 8000);
    EXPECT_GE(rate_hi, 48000);
    EXPECT_EQ(find_slab("no-such-slab"), nullptr);
}

TEST(PavementFamily, EverySlabTakesAToursStepsOnItInEveryZone)
{
    for (const SlabSpec& s : slab_family()) {
        const SimulatedSlab slab(s);  // throws if a sensor is off the slab
        for (const Point2& p : slab.sensor_points()) EXPECT_TRUE(slab.on_slab(p.x_m, p.y_m)) << s.name;
        const Tour t = tour_walk(slab, WalkParams{}, TourParams{}, 2);
        ASSERT_EQ(t.steps.size(), 40u) << s.name << ": steps off the slab dropped";
        std::set<std::string> zones;
        for (const StepTruth& st : t.steps) {
            zones.insert(std::string(step_zone(s.area, st.x_m, st.y_m)));
            EXPECT_TRUE(slab.on_slab(st.x_m, st.y_m));
            // At most 1 m out (plus the 3 cm placement scatter).
            const double dx = std::max({-st.x_m, 0.0, st.x_m - s.area.width_m}), dy = std::max({-st.y_m, 0.0, st.y_m - s.area.depth_m});
            EXPECT_LE(std::hypot(dx, dy), 1.15) << s.name;
            for (const auto& q : t.stretches) EXPECT_FALSE(st.t_s >= q.t0_s && st.t_s <= q.t1_s) << s.name;
            EXPECT_LT(st.t_s, t.seconds);
        }
        EXPECT_EQ(zones, (std::set<std::string>{"inside", "beyond", "behind", "beside"})) << s.name;
        bool silence = false, noise = false;
        for (const auto& q : t.stretches) (q.rms_m_s2 > 0 ? noise : silence) = true;
        EXPECT_TRUE(silence && noise) << s.name;
        const Tour again = tour_walk(slab, WalkParams{}, TourParams{}, 2);
        EXPECT_EQ(again.steps.back().x_m, t.steps.back().x_m);
        EXPECT_NE(tour_walk(slab, WalkParams{}, TourParams{}, 3).steps.back().x_m, t.steps.back().x_m);
    }
}

TEST(PavementFamily, ScatteredPointsLieInTheAreaAGapApart)
{
    const PavementArea a;
    const std::vector<Point2> p = scattered_points(a, 10, 0.5, 7);
    ASSERT_EQ(p.size(), 10u);
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_TRUE(a.inside(p[i].x_m, p[i].y_m));
        for (std::size_t j = i + 1; j < p.size(); ++j) EXPECT_GE(std::hypot(p[i].x_m - p[j].x_m, p[i].y_m - p[j].y_m), 0.5);
    }
    EXPECT_THROW(scattered_points(a, 200, 0.5, 7), std::invalid_argument);
}
