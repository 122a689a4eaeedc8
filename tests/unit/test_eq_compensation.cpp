// Static compensation and the designed equalisers (niw/eq/compensation.hpp) on the
// simulated tile (niw/sim/tile.hpp) at every load of the table, and on the cabinet
// responses Debian's guitarix-common ships: the corrected magnitude over 20-800 Hz (target
// +-1.5 dB for the simulated tile), every designed inverse stable, an inverse that would
// be unstable refused with its reason, the low-delay equaliser's added delay (<= 2 ms at
// 48 kHz), and the impulse response written for a design.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "niw/eq/audio.hpp"
#include "niw/eq/compensation.hpp"
#include "niw/sim/tile.hpp"

using namespace niw::eq;

namespace {

// The loads of the adaptive table the tests and `niw eq design` examples use.
const double kLoads[] = {0.0, 250.0, 500.0, 750.0, 1000.0};

Spectrum tile_at(double load)
{
    const auto ir = niw::sim::tile_impulse_response(niw::sim::TileParams{}, load, 1.0);
    return Spectrum(ir, 48000.0);
}

DesignOptions options(Method m)
{
    DesignOptions o = band_design_options(48000.0, 20.0, 800.0);
    o.method = m;
    return o;
}

// Roots of the warped FIR's polynomial in the warped domain (all inside the unit circle
// when the low-delay filter is minimum phase).
double largest_root(const std::vector<double>& a)
{
    const int n = static_cast<int>(a.size()) - 1;
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) C(0, j) = -a[static_cast<std::size_t>(j + 1)] / a[0];
    for (int i = 1; i < n; ++i) C(i, i - 1) = 1.0;
    return Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

TEST(EqCompensation, LowDelayFbeFlattensTheSimulatedTileAtEveryLoad)
{
    for (double load : kLoads) {
        const Spectrum s = tile_at(load);
        const Compensation c = design_compensation(s, options(Method::fbe_lowdelay));
        const Figures f = evaluate(s, c, 20.0, 800.0);
        std::printf("load %6.0f N  fbe-lowdelay: before +-%.2f dB, after +-%.2f dB, added delay %.3f ms\n", load,
                    f.before.plus_minus(), f.after.plus_minus(), 1000 * f.added_delay / 48000.0);
        EXPECT_LE(f.after.plus_minus(), 1.5) << "load " << load;
        EXPECT_LE(f.added_delay / 48000.0, 0.002) << "load " << load;
    }
}

TEST(EqCompensation, EveryMethodOnTheSimulatedTileReportsItsFigures)
{
    // The figures of the four methods at the defaults (printed for the README); the
    // linear-phase bank is as flat as the low-delay one, the 14th-order FIRs cannot
    // follow 20-800 Hz at 48 kHz (15 taps span 0.3 ms).
    for (double load : {0.0, 500.0, 1000.0}) {
        const Spectrum s = tile_at(load);
        for (Method m : {Method::fir, Method::inverse, Method::fbe, Method::fbe_lowdelay}) {
            const Compensation c = design_compensation(s, options(m));
            const Figures f = evaluate(s, c, 20.0, 800.0);
            std::printf("load %6.0f N  %-13s before +-%.2f  after +-%.2f dB  added delay %.3f ms\n", load, method_name(m),
                        f.before.plus_minus(), f.after.plus_minus(), 1000 * f.added_delay / 48000.0);
            EXPECT_TRUE(std::isfinite(f.after.plus_minus()));
            if (m == Method::fbe) {
                EXPECT_LE(f.after.plus_minus(), 1.5);
            }
        }
    }
}

TEST(EqCompensation, EveryDesignedInverseIsStable)
{
    for (double load : kLoads) {
        const Spectrum s = tile_at(load);
        const Compensation inv = design_compensation(s, options(Method::inverse));
        EXPECT_LT(inv.sos.max_pole_radius(), 0.999) << "load " << load;
        // The low-delay equaliser: minimum phase in the warped domain, so its zeros and
        // its inverse's poles lie inside the unit circle.
        const Compensation ld = design_compensation(s, options(Method::fbe_lowdelay));
        EXPECT_LT(largest_root(ld.taps), 1.0) << "load " << load;
        // The impulse responses decay: their last samples are negligible.
        for (const Compensation* c : {&inv, &ld}) {
            const auto h = c->impulse_response(1 << 16);
            double peak = 0;
            for (double v : h) peak = std::max(peak, std::fabs(v));
            EXPECT_LT(std::fabs(h.back()), 1e-4 * peak);
        }
    }
}

TEST(EqCompensation, AnInverseThatWouldBeUnstableIsRefusedWithItsReason)
{
    DesignOptions o = options(Method::inverse);
    o.order = 200;  // a long model puts zeros on the unit circle
    try {
        design_compensation(tile_at(0.0), o);
        FAIL() << "an unstable inverse was designed";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("the inverse would be unstable"), std::string::npos) << e.what();
    }
}

TEST(EqCompensation, KirkebyFirImprovesWithItsOrder)
{
    const Spectrum s = tile_at(500.0);
    DesignOptions o = options(Method::fir);
    o.order = 1024;
    const Figures f = evaluate(s, design_compensation(s, o), 20.0, 800.0);
    EXPECT_LT(f.after.plus_minus(), 0.6 * f.before.plus_minus());
    EXPECT_GT(f.added_delay, 0.0);  // the modelling delay
}

TEST(EqCompensation, BadInputGivesAOneLineReason)
{
    EXPECT_EQ(check_impulse_response(std::vector<double>(100, 0.0)), "the impulse response is silent (every sample is 0)");
    EXPECT_EQ(check_impulse_response({}), "the impulse response is empty");
    EXPECT_THROW(read_mono("/nonexistent/ir.wav"), std::runtime_error);
    DesignOptions o = options(Method::fbe);
    o.fbe.warp = 1.0;
    EXPECT_THROW(design_compensation(tile_at(0.0), o), std::invalid_argument);
    o = options(Method::fir);
    o.hi_hz = 30000.0;
    EXPECT_EQ(check_options(o, 48000.0), "the band's upper edge must lie below half the sample rate");
}

TEST(EqCompensation, WavRoundTrip)
{
    const auto ir = niw::sim::tile_impulse_response(niw::sim::TileParams{}, 300.0, 0.1);
    const std::string path = ::testing::TempDir() + "eq_roundtrip.wav";
    write_mono_wav(path, 48000.0, ir);
    const MonoAudio a = read_mono(path);
    EXPECT_EQ(a.rate_hz, 48000.0);
    ASSERT_EQ(a.samples.size(), ir.size());
    for (std::size_t i = 0; i < ir.size(); ++i) EXPECT_NEAR(a.samples[i], ir[i], 1e-6 * std::max(1.0, std::fabs(ir[i])));
    std::filesystem::remove(path);
}

TEST(EqCompensation, GuitarixCabinetResponsesReportTheirFigures)
{
    // Real measured transducer responses (Debian guitarix-common), read where the package
    // puts them. Their figure is reported, not asserted: a cabinet falls by 40-60 dB
    // towards 20 Hz, beyond the 20 dB the regularisation allows.
    const std::filesystem::path dir = "/usr/share/gx_head/sounds/amps";
    if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "guitarix-common is not installed (mk/deps.sh)";
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".wav") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty());
    for (const auto& p : files) {
        const MonoAudio a = read_mono(p.string());
        const Spectrum s(a.samples, a.rate_hz);
        DesignOptions o = band_design_options(a.rate_hz, 20.0, 800.0);
        o.method = Method::fbe_lowdelay;
        const Figures f = evaluate(s, design_compensation(s, o), 20.0, 800.0);
        DesignOptions o80 = band_design_options(a.rate_hz, 80.0, 800.0);
        o80.method = Method::fbe_lowdelay;
        const Figures g = evaluate(s, design_compensation(s, o80), 80.0, 800.0);
        std::printf("%-42s 20-800 Hz: +-%5.2f -> +-%5.2f dB  80-800 Hz: +-%5.2f -> +-%5.2f dB  added delay %.3f ms\n",
                    p.filename().c_str(), f.before.plus_minus(), f.after.plus_minus(), g.before.plus_minus(),
                    g.after.plus_minus(), 1000 * f.added_delay / a.rate_hz);
        EXPECT_LT(f.after.plus_minus(), f.before.plus_minus()) << p;
        EXPECT_LE(f.added_delay / a.rate_hz, 0.002) << p;
    }
}
