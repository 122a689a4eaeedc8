// Footprint libraries as they come (dsp/include/niw/pavement/library.hpp; docs/pavement.md):
// taps at sample 0, late in a long file, at ADC-count gain, on a DC offset, clipped, or in
// zero padding cut the same window as a clean tap; scattered libraries (file,x,y) load as
// points; a silent channel and a mixed grid/scattered library are refused naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/pavement/wav.hpp"
#include "test_pavement_support.hpp"

using namespace niw::pavement;
using namespace niw::pavement::testing;

namespace {

std::string load_error(const std::string& dir)
{
    try {
        FootprintLibrary::load(dir, small_config());
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

// The NCC of two windows (planar, channel 0) at lag 0.
double ncc0(std::span<const float> a, std::span<const float> b)
{
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) ab += a[k] * b[k], aa += a[k] * a[k], bb += b[k] * b[k];
    return ab / std::sqrt(aa * bb);
}

}  // namespace

TEST(PavementKinds, TapsAsTheyComeCutTheSameWindow)
{
    // One tap (2 channels), then the same tap trimmed to start at sample 0, late in a
    // 6 s file, in ADC counts on a DC offset of 2048 with its peaks clipped, and after
    // 0.3 s of zero padding: each window matches the clean one within a few samples.
    TempDir d;
    const std::vector<float> clean = burst(2, 2000, 800, 7);
    std::vector<float> trimmed(clean.begin() + 800 * 2, clean.end());
    std::vector<float> late(static_cast<std::size_t>(2 * 48000), 0.0f);
    const std::vector<float> noise = burst(2, 48000, 48000, 9);  // noise only
    std::copy(noise.begin(), noise.end(), late.begin());
    for (std::size_t k = 0; k < clean.size(); ++k) late[40000 * 2 + k] += clean[k];
    std::vector<float> counts(clean);
    float hi = 0.0f;
    for (float v : clean) hi = std::max(hi, std::fabs(v));
    for (float& v : counts) v = 2048.0f + std::clamp(v, -0.4f * hi, 0.4f * hi) * 4000.0f;
    std::vector<float> padded(static_cast<std::size_t>(2 * 2400), 0.0f);
    padded.insert(padded.end(), trimmed.begin(), trimmed.end());
    const std::vector<std::pair<std::string, const std::vector<float>*>> files = {
        {"clean.wav", &clean}, {"trimmed.wav", &trimmed}, {"late.wav", &late}, {"counts.wav", &counts}, {"padded.wav", &padded}};
    std::string csv = "file,row,col,x,y\n";
    int k = 0;
    for (const auto& [name, x] : files) {
        write_wav(d / name, kRate, 2, *x);
        csv += name + ",0," + std::to_string(k) + "," + std::to_string(0.5 * k) + ",0\n";
        csv += name + ",1," + std::to_string(k) + "," + std::to_string(0.5 * k) + ",0.5\n";
        ++k;
    }
    write_text(d / "footprints.csv", csv);
    const auto lib = FootprintLibrary::load(d.path, small_config());
    EXPECT_GT(lib->clipped(), 0u);
    const std::span<const float> ref = lib->window_samples(0, 0);
    for (int i = 2; i < 10; i += 2) {
        const std::span<const float> w = lib->window_samples(i, 0);
        EXPECT_GT(ncc0(ref, w), 0.9) << lib->footprints()[static_cast<std::size_t>(i)].file;
    }
    EXPECT_EQ(lib->footprints()[2].onset, 0u);       // trimmed: the tap at sample 0
    EXPECT_NEAR(static_cast<double>(lib->footprints()[4].onset), 40800.0, 8.0);
    EXPECT_NEAR(static_cast<double>(lib->footprints()[8].onset), 2400.0, 8.0);
}

TEST(PavementKinds, AScatteredLibraryLoadsAsPointsAndLocatesItsOwnTaps)
{
    TempDir d;
    std::string csv = "file,x,y\n";
    const double xs[5] = {0.0, 1.2, 0.4, 2.0, 1.6}, ys[5] = {0.0, 0.3, 1.5, 1.1, 2.2};
    for (int i = 0; i < 5; ++i) {
        const std::string name = "p" + std::to_string(i) + ".wav";
        write_wav(d / name, kRate, 2, burst(2, 2000, 800, static_cast<std::uint32_t>(50 + i)));
        csv += name + "," + std::to_string(xs[i]) + "," + std::to_string(ys[i]) + "\n";
    }
    // A second take of point 3 (another file at the same place).
    write_wav(d / "p3b.wav", kRate, 2, burst(2, 2000, 700, 53));
    csv += "p3b.wav,2.0,1.1\n";
    write_text(d / "footprints.csv", csv);
    const auto lib = FootprintLibrary::load(d.path, small_config());
    EXPECT_TRUE(lib->scattered());
    EXPECT_EQ(lib->points(), 5);
    EXPECT_EQ(lib->takes(3).size(), 2u);
    EXPECT_EQ(lib->lines(), 0);
    Localizer loc(lib);
    for (int i = 0; i < 5; ++i) {
        const int f = lib->takes(i)[0];
        const StepEstimate e = loc.localise(std::span<const float>(lib->window_samples(f, 0).data(), 2 * 512u));
        EXPECT_EQ(e.point, i);
        EXPECT_EQ(e.row, -1);
        EXPECT_EQ(e.line, -1);
        EXPECT_EQ(e.level, -1);
        EXPECT_NEAR(e.centre_x_m, xs[i], 1e-9);
        EXPECT_LT(std::hypot(e.x_m - xs[i], e.y_m - ys[i]), 0.5);
    }
}

TEST(PavementKinds, ASilentChannelAndMixedKindsNameTheFile)
{
    TempDir d;
    write_library(d, 2, 2);
    std::vector<float> x = burst(2, 2000, 800, 3);
    for (std::size_t f = 0; f < 2000; ++f) x[f * 2 + 1] = 0.25f;  // channel 1: a constant (DC only)
    write_wav(d / "c_1_0.wav", kRate, 2, x);
    const std::string e = load_error(d.path);
    EXPECT_NE(e.find("c_1_0.wav: channel 1"), std::string::npos) << e;
    EXPECT_NE(e.find("silent"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);

    TempDir s;
    write_wav(s / "a.wav", kRate, 2, burst(2, 2000, 800, 1));
    write_text(s / "footprints.csv", "file,x,y\na.wav,0,0\n");
    EXPECT_NE(load_error(s.path).find("at least 2 points"), std::string::npos);
    write_text(s / "footprints.csv", "file,x\na.wav,0\n");
    EXPECT_NE(load_error(s.path).find("file,row,col,x,y (a grid) or file,x,y"), std::string::npos);
    write_text(s / "footprints.csv", "file,x,y\na.wav,0,0,1\n");
    EXPECT_NE(load_error(s.path).find("line 2: 4 fields, expected 3 (file,x,y)"), std::string::npos) << load_error(s.path);
}
