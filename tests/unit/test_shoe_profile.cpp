// The shoe simulator's force profiles (dsp/include/niw/sim/shoe_profile.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "niw/fsr/fsr_model.hpp"
#include "niw/sim/shoe_profile.hpp"

using niw::sim::CsvProfile;
using niw::sim::GaitParams;
using niw::sim::PressProfile;
using niw::sim::ShoeForces;
using niw::sim::WalkingProfile;

namespace {

constexpr double kDt = 1e-3;

// Times at which a channel's force rises through `level`.
std::vector<double> onsets(const WalkingProfile& w, int ch, double level, double t_end)
{
    std::vector<double> out;
    double prev = w.forces(0)[ch];
    for (double t = kDt; t < t_end; t += kDt) {
        const double f = w.forces(t)[ch];
        if (prev < level && f >= level) out.push_back(t);
        prev = f;
    }
    return out;
}

}  // namespace

TEST(WalkingProfile, SameSeedSameForcesOtherSeedOtherSteps)
{
    GaitParams p;
    WalkingProfile a(p, 30), b(p, 30);
    p.seed = 2;
    WalkingProfile c(p, 30);
    int differ = 0;
    for (double t = 0; t < 30; t += 0.0137) {
        EXPECT_EQ(a.forces(t), b.forces(t));
        differ += a.forces(t) != c.forces(t);
    }
    EXPECT_GT(differ, 100);
}

TEST(WalkingProfile, ForcesAreFiniteNonNegativeAndInsoleSized)
{
    WalkingProfile w;
    double peak[4] = {};
    for (double t = 0; t < 60; t += kDt) {
        const ShoeForces f = w.forces(t);
        for (int ch = 0; ch < 4; ++ch) {
            ASSERT_TRUE(std::isfinite(f[ch]));
            ASSERT_GE(f[ch], 0.0);
            peak[ch] = std::max(peak[ch], f[ch]);
        }
    }
    // A few tens of newtons on each sensor for a 70 kg walker, and within the range the
    // calibration press covers.
    for (int ch = 0; ch < 4; ++ch) {
        EXPECT_GT(peak[ch], 15.0) << ch;
        EXPECT_LT(peak[ch], 60.0) << ch;
        EXPECT_LT(peak[ch], niw::sim::press_forces(ch, 60).back()) << ch;
    }
}

TEST(WalkingProfile, StepsAtTheCadenceAlternatingFeet)
{
    GaitParams p;
    p.cadence_steps_per_min = 110;
    WalkingProfile w(p, 70);
    const auto left = onsets(w, 0, 5.0, 60), right = onsets(w, 2, 5.0, 60);
    // 55 strides a minute, each foot once per stride (variation is a few percent).
    EXPECT_NEAR(static_cast<double>(left.size()), 55.0, 2.0);
    EXPECT_NEAR(static_cast<double>(right.size()), 55.0, 2.0);
    // Heel strikes alternate: between two left strikes there is exactly one right one.
    for (std::size_t i = 0; i + 1 < left.size(); ++i) {
        int between = 0;
        for (double r : right) between += r > left[i] && r < left[i + 1];
        EXPECT_EQ(between, 1) << "between left strikes at " << left[i] << " and " << left[i + 1];
    }
}

TEST(WalkingProfile, HeelStrikeThenRollToTheToe)
{
    WalkingProfile w;
    for (const auto& s : w.steps()) {
        if (s.strike_s < 0 || s.strike_s > 20) continue;
        // Peak times of heel and toe within this stance.
        double th = 0, tt = 0, fh = -1, ft = -1;
        for (double t = s.strike_s; t < s.strike_s + s.stance_s; t += kDt) {
            const ShoeForces f = w.forces(t);
            if (f[2 * s.foot] > fh) fh = f[2 * s.foot], th = t;
            if (f[2 * s.foot + 1] > ft) ft = f[2 * s.foot + 1], tt = t;
        }
        EXPECT_LT(th, tt);
        EXPECT_LT(th - s.strike_s, 0.3 * s.stance_s);
        EXPECT_GT(tt - s.strike_s, 0.6 * s.stance_s);
        // At heel strike the toe is still in the air; at toe off the heel is.
        EXPECT_EQ(w.forces(s.strike_s + 0.05 * s.stance_s)[2 * s.foot + 1], 0.0);
        EXPECT_EQ(w.forces(s.strike_s + 0.95 * s.stance_s)[2 * s.foot], 0.0);
    }
}

TEST(WalkingProfile, OneFootAlwaysDownAndSometimesBoth)
{
    WalkingProfile w;
    int both = 0;
    for (double t = 0; t < 60; t += kDt) {
        const ShoeForces f = w.forces(t);
        const bool l = f[0] + f[1] > 0, r = f[2] + f[3] > 0;
        ASSERT_TRUE(l || r) << t;
        both += l && r;
    }
    // Double support: stance 62% of a stride leaves about 24% of the time on both feet.
    EXPECT_NEAR(both * kDt / 60.0, 0.24, 0.05);
}

TEST(WalkingProfile, StepsVaryButAroundTheBodyWeightShare)
{
    GaitParams p;
    WalkingProfile w(p, 600);
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const auto& s : w.steps()) {
        sum += s.heel_peak_n;
        sum2 += s.heel_peak_n * s.heel_peak_n;
        ++n;
    }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    const double expected = p.heel_share * p.body_mass_kg * 9.80665;
    EXPECT_NEAR(mean, expected, 0.01 * expected);
    EXPECT_NEAR(sd / mean, p.variation, 0.01);
}

TEST(WalkingProfile, PeaksScaleWithBodyMass)
{
    GaitParams p;
    WalkingProfile a(p, 10);
    p.body_mass_kg *= 2;
    WalkingProfile b(p, 10);
    for (double t = 0; t < 10; t += 0.01)
        for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(b.forces(t)[ch], 2 * a.forces(t)[ch], 1e-9);
}

TEST(WalkingProfile, UnloadedAfterItsDuration)
{
    WalkingProfile w({}, 5);
    EXPECT_EQ(w.forces(10.0), ShoeForces{});
    EXPECT_EQ(w.forces(std::nan("")), ShoeForces{});
}

TEST(WalkingProfile, RejectsParametersOutsideAGait)
{
    auto bad = [](auto change) {
        GaitParams p;
        change(p);
        EXPECT_THROW(WalkingProfile(p, 10), std::invalid_argument);
    };
    bad([](GaitParams& p) { p.cadence_steps_per_min = 0; });
    bad([](GaitParams& p) { p.cadence_steps_per_min = std::nan(""); });
    bad([](GaitParams& p) { p.body_mass_kg = -70; });
    bad([](GaitParams& p) { p.body_mass_kg = INFINITY; });
    bad([](GaitParams& p) { p.stance_fraction = 0.3; });
    bad([](GaitParams& p) { p.variation = 0.5; });
    EXPECT_THROW(WalkingProfile({}, -1), std::invalid_argument);
}

TEST(CsvProfile, InterpolatesLinearlyAndHoldsAtTheEnds)
{
    const CsvProfile p = CsvProfile::parse("t,left_heel,left_toe,right_heel,right_toe\n"
                                           "0,0,10,20,30\n"
                                           "1,10,10,0,30\n"
                                           "3, 30 ,0,0,0\r\n");
    EXPECT_EQ(p.rows(), 3u);
    EXPECT_EQ(p.end_s(), 3.0);
    EXPECT_EQ(p.forces(-1), (ShoeForces{0, 10, 20, 30}));
    EXPECT_EQ(p.forces(0.5), (ShoeForces{5, 10, 10, 30}));
    EXPECT_EQ(p.forces(2), (ShoeForces{20, 5, 0, 15}));
    EXPECT_EQ(p.forces(9), (ShoeForces{30, 0, 0, 0}));
}

TEST(CsvProfile, HeaderIsOptional)
{
    const CsvProfile p = CsvProfile::parse("0,1,2,3,4\n2,3,4,5,6\n");
    EXPECT_EQ(p.forces(1), (ShoeForces{2, 3, 4, 5}));
}

TEST(CsvProfile, RejectsMalformedInputNamingTheLine)
{
    auto message = [](const char* text) {
        try {
            (void)CsvProfile::parse(text);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(message("t,a,b,c,d\n0,1,2,3\n").find("line 2"), std::string::npos);
    EXPECT_NE(message("t,a,b,c,d\n0,1,2,3,x\n").find("not a number"), std::string::npos);
    EXPECT_NE(message("0,1,2,3,4\n1,1,-2,3,4\n").find("negative"), std::string::npos);
    EXPECT_NE(message("0,1,2,3,4\n0,1,2,3,4\n").find("increase"), std::string::npos);
    EXPECT_NE(message("0,1,2,3,4\n1,nan,2,3,4\n").find("line 2"), std::string::npos);
    EXPECT_NE(message("0,1,2,3,4\n1,inf,2,3,4\n").find("finite"), std::string::npos);
    EXPECT_NE(message("t,a,b,c,d\n").find("no data"), std::string::npos);
    EXPECT_NE(message("").find("no data"), std::string::npos);
    EXPECT_NE(message("0,1,2,3,4,5\n").find("5 columns"), std::string::npos);
}

TEST(CsvProfile, LoadNamesTheFile)
{
    EXPECT_THROW((void)CsvProfile::load("/nonexistent/profile.csv"), std::invalid_argument);
    const std::string path = ::testing::TempDir() + "niw_profile_test.csv";
    {
        std::ofstream f(path);
        f << "t,left_heel,left_toe,right_heel,right_toe\n0,1,2,3,4\n1,1,2,3\n";
    }
    try {
        (void)CsvProfile::load(path);
        FAIL() << "accepted a short row";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(path + ": line 3"), std::string::npos) << e.what();
    }
    std::remove(path.c_str());
}

TEST(PressProfile, ForcesLogSpacedFromActuationToNearSaturation)
{
    for (int ch = 0; ch < 4; ++ch) {
        const auto f = niw::sim::press_forces(ch, 60);
        ASSERT_EQ(f.size(), 60u);
        const auto fe = niw::fsr::default_front_end(ch);
        EXPECT_DOUBLE_EQ(f.front(), fe.fsr.actuation_n);
        const double ratio = f[1] / f[0];
        for (std::size_t k = 1; k < f.size(); ++k) EXPECT_NEAR(f[k] / f[k - 1], ratio, 1e-9);
        EXPECT_GE(fe.adc_code(f.back()), fe.adc_code(1e12) - 10);
        EXPECT_LT(fe.adc_code(f[f.size() - 2]), fe.adc_code(1e12) - 10 + 1);
        // Dense enough for a calibration: log-force interpolated linearly in code between
        // neighbouring points reads back within one code of every code in between.
        for (std::size_t k = 1; k < f.size(); ++k) {
            const int c0 = fe.adc_code(f[k - 1]), c1 = fe.adc_code(f[k]);
            for (int c = c0 + 1; c < c1; ++c) {
                const double a = static_cast<double>(c - c0) / (c1 - c0);
                const double fi = std::exp(std::log(f[k - 1]) + a * (std::log(f[k]) - std::log(f[k - 1])));
                EXPECT_LE(std::abs(fe.adc_code(fi) - c), 1) << "channel " << ch << " code " << c;
            }
        }
    }
    EXPECT_THROW(niw::sim::press_forces(4, 60), std::invalid_argument);
    EXPECT_THROW(niw::sim::press_forces(0, 1), std::invalid_argument);
}

TEST(PressProfile, OneChannelAtATimeInStaircaseOrder)
{
    const PressProfile p(5, 0.01, 0.1);
    EXPECT_EQ(p.forces(0.05), ShoeForces{});
    EXPECT_EQ(p.segment(0.05).channel, -1);
    EXPECT_NEAR(p.end_s(), 0.1 + 4 * 5 * 0.01, 1e-12);
    for (int ch = 0; ch < 4; ++ch)
        for (int k = 0; k < 5; ++k) {
            const double t = 0.1 + (ch * 5 + k + 0.5) * 0.01;
            const auto s = p.segment(t);
            EXPECT_EQ(s.channel, ch);
            EXPECT_EQ(s.index, k);
            ShoeForces expected{};
            expected[ch] = p.sweep(ch)[k];
            EXPECT_EQ(p.forces(t), expected);
        }
    EXPECT_EQ(p.forces(p.end_s() + 0.001), ShoeForces{});
}
