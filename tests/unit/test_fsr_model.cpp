// The FSR + divider model (dsp/include/niw/fsr/fsr_model.hpp): shape and inverses.
#include <gtest/gtest.h>

#include <cmath>

#include "niw/fsr/fsr_model.hpp"

using niw::fsr::default_front_end;
using niw::fsr::DividerFrontEnd;

namespace {

// Log-spaced forces from 1 mN to 10 kN.
template <class F>
void for_forces(F f)
{
    for (double x = 1e-3; x <= 1e4; x *= 1.01) f(x);
}

}  // namespace

TEST(FsrModel, OpenBelowActuation)
{
    for (const auto& fsr : {niw::fsr::interlink_400(), niw::fsr::interlink_402()}) {
        EXPECT_EQ(fsr.resistance_ohm(0.0), fsr.r_open_ohm);
        EXPECT_EQ(fsr.resistance_ohm(0.99 * fsr.actuation_n), fsr.r_open_ohm);
        EXPECT_EQ(fsr.resistance_ohm(-5.0), fsr.r_open_ohm);
        EXPECT_EQ(fsr.resistance_ohm(std::nan("")), fsr.r_open_ohm);
        EXPECT_LT(fsr.resistance_ohm(fsr.actuation_n), fsr.r_open_ohm);
    }
}

TEST(FsrModel, ResistanceFallsWithForceTowardsSaturation)
{
    for (const auto& fsr : {niw::fsr::interlink_400(), niw::fsr::interlink_402()}) {
        double prev = fsr.resistance_ohm(fsr.actuation_n);
        for (double f = fsr.actuation_n * 1.01; f < 1e5; f *= 1.01) {
            const double r = fsr.resistance_ohm(f);
            EXPECT_LT(r, prev) << f;
            EXPECT_GT(r, fsr.r_sat_ohm) << f;
            prev = r;
        }
        EXPECT_NEAR(fsr.resistance_ohm(1e9), fsr.r_sat_ohm, 0.01 * fsr.r_sat_ohm);
    }
}

TEST(FsrModel, ForceInvertsResistance)
{
    for (const auto& fsr : {niw::fsr::interlink_400(), niw::fsr::interlink_402()})
        // (At exactly the actuation force the inverse gives 0, as documented.)
        for (double f = fsr.actuation_n * 1.001; f < 1e4; f *= 1.1)
            EXPECT_NEAR(fsr.force_n(fsr.resistance_ohm(f)), f, 1e-9 * f) << f;
}

TEST(FsrModel, Model400SaturatesEarlierThan402)
{
    // Seed section 5.1: the 400 reaches mechanical saturation much faster than the 402.
    // Measured as the force at which the reading is within 10 codes of its ceiling.
    auto near_ceiling = [](const DividerFrontEnd& fe) {
        const int ceiling = fe.adc_code(1e12);
        double f = fe.fsr.actuation_n;
        while (fe.adc_code(f) < ceiling - 10) f *= 1.01;
        return f;
    };
    EXPECT_LT(near_ceiling(default_front_end(0)), near_ceiling(default_front_end(1)));
}

TEST(DividerFrontEnd, CodeRisesMonotonicallyAndSaturatesBelowFullScale)
{
    for (int ch = 0; ch < 4; ++ch) {
        const DividerFrontEnd fe = default_front_end(ch);
        int prev = -1;
        double vprev = -1;
        for_forces([&](double f) {
            const double v = fe.pin_voltage(f);
            EXPECT_GE(v, vprev);
            EXPECT_LT(v, fe.vcc_v);
            const int c = fe.adc_code(f);
            EXPECT_GE(c, prev) << "channel " << ch << " force " << f;
            prev = c;
            vprev = v;
        });
        // The ceiling is the divider with the FSR at its saturation resistance.
        const double v_sat = fe.vcc_v * fe.r1_ohm / (fe.r1_ohm + fe.fsr.r_sat_ohm);
        EXPECT_EQ(fe.adc_code(1e12), static_cast<int>(std::floor(v_sat / fe.vref_v * 1024)));
        EXPECT_LT(fe.adc_code(1e12), 1023);
        EXPECT_LE(fe.adc_code(0.0), 1);  // an open FSR: the pin sits near ground
        // Loaded at all: well above the open reading just past actuation.
        EXPECT_GT(fe.adc_code(fe.fsr.actuation_n), 50);
    }
}

TEST(DividerFrontEnd, HeelIsInterlink400ToeIs402)
{
    EXPECT_EQ(default_front_end(0).fsr.k_ohm, niw::fsr::interlink_400().k_ohm);
    EXPECT_EQ(default_front_end(2).fsr.k_ohm, niw::fsr::interlink_400().k_ohm);
    EXPECT_EQ(default_front_end(1).fsr.k_ohm, niw::fsr::interlink_402().k_ohm);
    EXPECT_EQ(default_front_end(3).fsr.k_ohm, niw::fsr::interlink_402().k_ohm);
}

TEST(DividerFrontEnd, ForceForCodeInvertsAdcCodeWithinACode)
{
    for (int ch = 0; ch < 4; ++ch) {
        const DividerFrontEnd fe = default_front_end(ch);
        const int lo = fe.adc_code(fe.fsr.actuation_n), hi = fe.adc_code(1e12);
        // Every code the loaded sensor can produce maps to a force that reads it again.
        for (int c = lo; c <= hi; ++c)
            EXPECT_EQ(fe.adc_code(fe.force_for_code(c)), c) << "channel " << ch << " code " << c;
        // And a force read back lands in the same code.
        for_forces([&](double f) {
            if (f < fe.fsr.actuation_n) return;
            const int c = fe.adc_code(f);
            EXPECT_EQ(fe.adc_code(fe.force_for_code(c)), c) << f;
        });
    }
}

TEST(DividerFrontEnd, ForceForCodeIsMonotoneAndZeroWhenUnloaded)
{
    for (int ch = 0; ch < 4; ++ch) {
        const DividerFrontEnd fe = default_front_end(ch);
        EXPECT_EQ(fe.force_for_code(0), 0.0);
        EXPECT_EQ(fe.force_for_code(-3), 0.0);
        // Codes below the actuation reading cannot come from a loaded sensor.
        EXPECT_EQ(fe.force_for_code(fe.adc_code(0.0)), 0.0);
        double prev = 0;
        for (int c = 0; c <= 1023; ++c) {
            const double f = fe.force_for_code(c);
            EXPECT_GE(f, prev) << c;
            EXPECT_FALSE(std::isnan(f));
            prev = f;
        }
    }
}
