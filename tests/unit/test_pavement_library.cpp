// The footprint library (dsp/include/niw/pavement/library.hpp; docs/formats.md, the pavement):
// a valid folder loads with its grid, takes and spectra; each kind of bad folder fails
// with one line naming the file or the corner.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "niw/pavement/library.hpp"
#include "niw/pavement/wav.hpp"
#include "test_pavement_support.hpp"

using namespace niw::pavement;
using namespace niw::pavement::testing;

namespace {

// The message of the runtime_error load() throws ("" if it does not).
std::string load_error(const std::string& dir)
{
    try {
        FootprintLibrary::load(dir, small_config());
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

void expect_one_line_naming(const std::string& msg, const std::string& what)
{
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

}  // namespace

TEST(PavementLibrary, LoadsTheGridItsTakesAndSpectra)
{
    TempDir d;
    write_library(d, 3, 2);
    const auto lib = FootprintLibrary::load(d.path, small_config());
    EXPECT_EQ(lib->corner_rows(), 3);
    EXPECT_EQ(lib->corner_cols(), 2);
    EXPECT_EQ(lib->lines(), 2);
    EXPECT_EQ(lib->tile_cols(), 1);
    EXPECT_EQ(lib->channels(), 2);
    EXPECT_EQ(lib->rate_hz(), kRate);
    ASSERT_EQ(lib->footprints().size(), 6u);
    EXPECT_GE(lib->fft_size(), static_cast<std::size_t>(512 + 16));
    for (const Footprint& f : lib->footprints()) {
        // The tap starts at frame 800; the detector finds it within a few samples.
        EXPECT_GE(f.onset, 800u);
        EXPECT_LE(f.onset, 810u);
    }
    EXPECT_DOUBLE_EQ(lib->corner_x(lib->corner_index(2, 1)), 0.5);
    EXPECT_DOUBLE_EQ(lib->corner_y(lib->corner_index(2, 1)), 1.0);
    // The spectrum is the r2c of the zero-padded window: bin 0 is the window's sum.
    const std::span<const float> w = lib->window_samples(3, 1);
    double sum = 0.0;
    for (float v : w) sum += v;
    EXPECT_NEAR(lib->spectrum(3, 1)[0].real(), sum, 1e-9);
    EXPECT_EQ(lib->spectrum(3, 1).size(), lib->fft_size() / 2 + 1);
}

TEST(PavementLibrary, RepeatedTakesOfACornerAreKept)
{
    TempDir d;
    std::string csv = write_library(d, 2, 2);
    write_wav(d / "again.wav", kRate, 2, burst(2, 2000, 700, 999));
    write_text(d / "footprints.csv", csv + "again.wav,1,1,0.5,0.5\n");
    const auto lib = FootprintLibrary::load(d.path, small_config());
    EXPECT_EQ(lib->footprints().size(), 5u);
    EXPECT_EQ(lib->takes(lib->corner_index(1, 1)).size(), 2u);
    EXPECT_EQ(lib->takes(lib->corner_index(0, 0)).size(), 1u);
}

TEST(PavementLibrary, DifferingRatesNameTheFile)
{
    TempDir d;
    write_library(d, 2, 2);
    write_wav(d / "c_1_0.wav", 16000.0, 2, burst(2, 4000, 1600, 7));
    const std::string msg = load_error(d.path);
    expect_one_line_naming(msg, "c_1_0.wav");
    expect_one_line_naming(msg, "16000 Hz");
}

TEST(PavementLibrary, DifferingChannelCountsNameTheFile)
{
    TempDir d;
    write_library(d, 2, 2);
    write_wav(d / "c_0_1.wav", kRate, 3, burst(3, 2000, 800, 7));
    const std::string msg = load_error(d.path);
    expect_one_line_naming(msg, "c_0_1.wav");
    expect_one_line_naming(msg, "3 channels");
}

TEST(PavementLibrary, AMissingFileIsNamed)
{
    TempDir d;
    const std::string csv = write_library(d, 2, 2);
    write_text(d / "footprints.csv", csv + "nowhere.wav,1,1,0.5,0.5\n");
    const std::string msg = load_error(d.path);
    expect_one_line_naming(msg, "nowhere.wav");
    expect_one_line_naming(msg, "no such file");
}

TEST(PavementLibrary, AHoleInTheGridNamesTheCorner)
{
    TempDir d;
    write_library(d, 3, 3);
    // Drop corner (1, 2) from the CSV.
    std::string csv = "file,row,col,x,y\n";
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (!(r == 1 && c == 2))
                csv += "c_" + std::to_string(r) + "_" + std::to_string(c) + ".wav," + std::to_string(r) + "," + std::to_string(c) +
                       "," + std::to_string(0.5 * c) + "," + std::to_string(0.5 * r) + "\n";
    write_text(d / "footprints.csv", csv);
    const std::string msg = load_error(d.path);
    expect_one_line_naming(msg, "corner (row 1, col 2)");
}

TEST(PavementLibrary, BadCsvNamesTheLine)
{
    TempDir d;
    write_library(d, 2, 2);
    write_text(d / "footprints.csv", "file,row,col,x\nc_0_0.wav,0,0,0\n");
    expect_one_line_naming(load_error(d.path), "line 1");
    write_text(d / "footprints.csv", "file,row,col,x,y\nc_0_0.wav,zero,0,0,0\n");
    expect_one_line_naming(load_error(d.path), "line 2: row 'zero'");
    write_text(d / "footprints.csv", "file,row,col,x,y\nc_0_0.wav,0,0,nan,0\n");
    expect_one_line_naming(load_error(d.path), "x 'nan' is not a finite number");
    expect_one_line_naming(load_error(d / "absent"), "footprints.csv");
}

TEST(PavementLibrary, OneCornerInTwoPlacesIsAnError)
{
    TempDir d;
    const std::string csv = write_library(d, 2, 2);
    write_text(d / "footprints.csv", csv + "c_0_0.wav,1,1,2.0,2.0\n");
    expect_one_line_naming(load_error(d.path), "corner (row 1, col 1)");
}

TEST(PavementLibrary, NonFiniteSamplesAndSilentTapsNameTheFile)
{
    TempDir d;
    write_library(d, 2, 2);
    std::vector<float> x = burst(2, 2000, 800, 3);
    x[101] = std::nanf("");
    write_wav(d / "c_1_1.wav", kRate, 2, x);
    expect_one_line_naming(load_error(d.path), "c_1_1.wav: sample 50 of channel 1 is not finite");
    write_wav(d / "c_1_1.wav", kRate, 2, std::vector<float>(4000, 0.0f));
    expect_one_line_naming(load_error(d.path), "c_1_1.wav: no tap found");
}

TEST(PavementLibrary, OneRowIsNoTile)
{
    TempDir d;
    write_library(d, 1, 3);
    expect_one_line_naming(load_error(d.path), "a tile needs corners 0..1 x 0..1");
}
