// A footprint library used at another rate than it was recorded at
// (FootprintLibrary::load's rate; docs/formats.md, the pavement): its taps are resampled
// as they are read, exactly as if the files had been resampled beforehand
// (niw/util/resample.hpp); the onsets keep their time; the errors stay one line naming
// the file.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "niw/pavement/library.hpp"
#include "niw/pavement/wav.hpp"
#include "niw/util/resample.hpp"
#include "test_pavement_support.hpp"

using namespace niw::pavement;
using namespace niw::pavement::testing;

TEST(PavementResampled, ALibraryLoadsAtTheRateAskedFor)
{
    TempDir d;
    write_library(d, 3, 2);
    const auto as_is = FootprintLibrary::load(d.path, small_config());
    const auto lib = FootprintLibrary::load(d.path, small_config(), 48000.0);
    EXPECT_EQ(as_is->rate_hz(), kRate);
    EXPECT_EQ(as_is->recorded_rate_hz(), kRate);
    EXPECT_EQ(lib->rate_hz(), 48000.0);
    EXPECT_EQ(lib->recorded_rate_hz(), kRate);
    ASSERT_EQ(lib->footprints().size(), as_is->footprints().size());
    // The tap's moment kept: never later, and earlier by at most the kernel's half-length
    // (32 zero crossings at 0.9 x 4 kHz: 4.4 ms), as far as the sinc rings before an
    // onset as abrupt as these synthetic taps' (white noise switched on; the simulator's
    // taps move by under 0.8 ms, docs/pavement.md).
    const double half = 32.0 / (0.9 * kRate);
    for (std::size_t i = 0; i < lib->footprints().size(); ++i) {
        const double t8 = static_cast<double>(as_is->footprints()[i].onset) / kRate;
        const double t48 = static_cast<double>(lib->footprints()[i].onset) / 48000.0;
        EXPECT_NEAR(t8, 0.1, 1.5e-3);
        EXPECT_LE(t48, t8 + 0.5e-3);
        EXPECT_GE(t48, t8 - half);
    }
    // The lags are a time: six times as many samples.
    EXPECT_EQ(lib->max_lag(), 6 * as_is->max_lag());
    // 0: as recorded.
    EXPECT_EQ(FootprintLibrary::load(d.path, small_config(), 0.0)->rate_hz(), kRate);
}

TEST(PavementResampled, TheSameAsFilesResampledBeforehand)
{
    TempDir a, b;
    write_library(a, 2, 2, 3);
    std::string csv = "file,row,col,x,y\n";
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
            const std::string name = "c_" + std::to_string(r) + "_" + std::to_string(c) + ".wav";
            const Audio x = read_audio(a / name);
            write_wav(b / name, 22050.0, 3, niw::util::resample(x.samples, 3, x.rate_hz, 22050.0));
            csv += name + "," + std::to_string(r) + "," + std::to_string(c) + "," + std::to_string(0.5 * c) + "," +
                   std::to_string(0.5 * r) + "\n";
        }
    write_text(b / "footprints.csv", csv);
    const auto lib = FootprintLibrary::load(a.path, small_config(), 22050.0);
    const auto ref = FootprintLibrary::load(b.path, small_config());
    ASSERT_EQ(lib->footprints().size(), ref->footprints().size());
    for (std::size_t i = 0; i < lib->footprints().size(); ++i) {
        EXPECT_EQ(lib->footprints()[i].onset, ref->footprints()[i].onset);
        for (int ch = 0; ch < 3; ++ch) {
            const auto w = lib->window_samples(static_cast<int>(i), ch), v = ref->window_samples(static_cast<int>(i), ch);
            ASSERT_EQ(w.size(), v.size());
            for (std::size_t k = 0; k < w.size(); ++k) ASSERT_FLOAT_EQ(w[k], v[k]) << "footprint " << i << " channel " << ch;
        }
    }
}

TEST(PavementResampled, BadInputStaysOneLineNamingTheFile)
{
    TempDir d;
    write_library(d, 2, 2);
    write_wav(d / "c_1_1.wav", 16000.0, 2, burst(2, 4000, 1600, 7));
    try {
        FootprintLibrary::load(d.path, small_config(), 48000.0);
        FAIL() << "differing rates within the library were accepted";
    } catch (const std::runtime_error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("c_1_1.wav: 16000 Hz"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    write_library(d, 2, 2);
    EXPECT_THROW(FootprintLibrary::load(d.path, small_config(), -8000.0), std::runtime_error);
    EXPECT_THROW(FootprintLibrary::load(d.path, small_config(), NAN), std::runtime_error);
}
