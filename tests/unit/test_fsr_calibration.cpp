// Shoe calibration (dsp/include/niw/fsr/calibration.hpp): exact interpolation of
// monotone data, monotone output from noisy data, pool-adjacent-violators, the physical
// default, and a one-line error naming the line for every kind of bad file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "niw/fsr/calibration.hpp"
#include "niw/fsr/fsr_model.hpp"

using niw::fsr::Calibration;
using niw::fsr::CalibrationError;
using niw::fsr::CalibrationPoint;

namespace {

std::string csv_for(const std::vector<CalibrationPoint>& pts)
{
    std::string s = "channel,force,adc\n";
    char line[96];
    for (const auto& p : pts) {
        std::snprintf(line, sizeof line, "%d,%.17g,%.17g\n", p.channel, p.force_n, p.adc);
        s += line;
    }
    return s;
}

bool monotone(const Calibration& cal, int ch)
{
    for (int c = 1; c <= 1023; ++c)
        if (!(cal.newtons(ch, static_cast<uint16_t>(c)) >= cal.newtons(ch, static_cast<uint16_t>(c - 1))))
            return false;
    return true;
}

struct TempFile {
    std::string path;
    explicit TempFile(const std::string& text)
    {
        char tmpl[] = "/tmp/niw-cal-XXXXXX";
        const int fd = mkstemp(tmpl);
        path = tmpl;
        const ssize_t n = write(fd, text.data(), text.size());
        (void)n;
        close(fd);
    }
    ~TempFile() { std::remove(path.c_str()); }
};

// The message of the CalibrationError that loading `text` from a file throws ("" if
// none), with the file's name replaced by "cal.csv".
std::string load_error(const std::string& text)
{
    const TempFile f(text);
    try {
        Calibration::load_csv(f.path);
    } catch (const CalibrationError& e) {
        std::string m = e.what();
        if (m.rfind(f.path, 0) == 0) m = "cal.csv" + m.substr(f.path.size());
        return m;
    }
    return "";
}

}  // namespace

TEST(FsrCalibration, StrictlyMonotoneDataIsInterpolatedExactly)
{
    // A smooth, strictly increasing, curved calibration sampled at irregular codes.
    std::vector<CalibrationPoint> pts;
    const int codes[] = {40, 90, 170, 300, 410, 555, 700, 812, 900, 960, 1001};
    for (int ch = 0; ch < 4; ++ch)
        for (int c : codes) pts.push_back({ch, (ch + 1) * 0.002 * c * c / (1100.0 - c), static_cast<double>(c)});
    for (const Calibration& cal : {Calibration::fit(pts), Calibration::load_csv(TempFile(csv_for(pts)).path)}) {
        for (const auto& p : pts) {
            EXPECT_EQ(cal.newtons(p.channel, static_cast<uint16_t>(p.adc)), static_cast<float>(p.force_n))
                << p.channel << " " << p.adc;
        }
        for (int ch = 0; ch < 4; ++ch) {
            EXPECT_TRUE(monotone(cal, ch));
            // Above the last point: saturation holds the last force.
            EXPECT_EQ(cal.newtons(ch, 1023), cal.newtons(ch, 1001));
            // Below the first: straight down to 0 N at code 0.
            EXPECT_EQ(cal.newtons(ch, 0), 0.0f);
            EXPECT_NEAR(cal.newtons(ch, 20), cal.newtons(ch, 40) / 2, 1e-6);
        }
    }
}

TEST(FsrCalibration, LinearDataGiveALinearTable)
{
    // Fritsch-Carlson reproduces a straight line: equal secants leave equal tangents.
    std::vector<CalibrationPoint> pts;
    for (int c = 100; c <= 900; c += 200) pts.push_back({2, 0.25 * c, static_cast<double>(c)});
    const Calibration cal = Calibration::fit(pts);
    for (int c = 0; c <= 900; ++c) EXPECT_NEAR(cal.newtons(2, static_cast<uint16_t>(c)), 0.25 * c, 1e-4) << c;
    for (int c = 900; c <= 1023; ++c) EXPECT_EQ(cal.newtons(2, static_cast<uint16_t>(c)), 225.0f);
}

TEST(FsrCalibration, PoolAdjacentViolatorsOnViolatingPoints)
{
    // (300, 20) violates (200, 30): the two pool to 25 N at code 250.
    const Calibration cal = Calibration::fit({{1, 10, 100}, {1, 30, 200}, {1, 20, 300}, {1, 40, 400}});
    EXPECT_EQ(cal.newtons(1, 100), 10.0f);
    EXPECT_EQ(cal.newtons(1, 250), 25.0f);
    EXPECT_EQ(cal.newtons(1, 400), 40.0f);
    EXPECT_TRUE(monotone(cal, 1));
    // A violation that reaches back: 50, 10, 5 pool into one block of mean 65/3.
    const Calibration back = Calibration::fit({{0, 1, 0}, {0, 50, 10}, {0, 10, 20}, {0, 5, 30}, {0, 60, 40}});
    EXPECT_FLOAT_EQ(back.newtons(0, 20), 65.0f / 3.0f);
    EXPECT_EQ(back.newtons(0, 0), 1.0f);
    EXPECT_EQ(back.newtons(0, 40), 60.0f);
    EXPECT_TRUE(monotone(back, 0));
}

TEST(FsrCalibration, RowsAtTheSameCodeAverage)
{
    const Calibration cal = Calibration::fit({{3, 10, 500}, {3, 14, 500}, {3, 30, 800}, {3, 2, 100}});
    EXPECT_EQ(cal.newtons(3, 500), 12.0f);
    EXPECT_EQ(cal.newtons(3, 100), 2.0f);
    EXPECT_EQ(cal.newtons(3, 800), 30.0f);
}

TEST(FsrCalibration, NoisyDataGiveMonotoneCurves)
{
    std::mt19937 rng(12);
    std::normal_distribution<double> noise(0.0, 3.0);
    std::uniform_real_distribution<double> code(0, 1023);
    std::vector<CalibrationPoint> pts;
    for (int ch = 0; ch < 4; ++ch)
        for (int i = 0; i < 300; ++i) {
            const double c = code(rng);
            pts.push_back({ch, std::max(0.0, 0.05 * c + noise(rng)), c});
        }
    const Calibration cal = Calibration::fit(pts);
    for (int ch = 0; ch < 4; ++ch) {
        EXPECT_TRUE(monotone(cal, ch)) << ch;
        // Still near the truth in the middle of the range.
        EXPECT_NEAR(cal.newtons(ch, 500), 25.0, 3.0);
    }
}

TEST(FsrCalibration, ExtremeButValidRowsGiveFiniteMonotoneTables)
{
    // Codes a hair apart with the largest allowed force step: no secant may overflow.
    const Calibration a = Calibration::fit({{0, 0, 0}, {0, 1e6, 1e-300}, {0, 1e6, 1023}});
    const Calibration b = Calibration::fit({{1, 0, 3}, {1, 1e6, 3 + 2e-9}, {1, 0.5, 3 + 4e-9}, {1, 1e6, 1000}});
    for (int c = 0; c <= 1023; ++c) {
        ASSERT_TRUE(std::isfinite(a.newtons(0, static_cast<uint16_t>(c)))) << c;
        ASSERT_TRUE(std::isfinite(b.newtons(1, static_cast<uint16_t>(c)))) << c;
    }
    EXPECT_TRUE(monotone(a, 0));
    EXPECT_TRUE(monotone(b, 1));
    EXPECT_EQ(a.newtons(0, 1023), 1e6f);
    // Rows closer than 1e-9 of a code are one code: a channel needs two further apart.
    EXPECT_THROW(Calibration::fit({{2, 1, 7}, {2, 2, 7 + 1e-10}}), CalibrationError);
}

TEST(FsrCalibration, ChannelsWithoutRowsKeepThePhysicalDefault)
{
    const Calibration def = Calibration::physical_default();
    const Calibration cal = Calibration::fit({{1, 5, 100}, {1, 50, 700}});
    for (int c = 0; c <= 1023; c += 7) {
        EXPECT_EQ(cal.newtons(0, static_cast<uint16_t>(c)), def.newtons(0, static_cast<uint16_t>(c)));
        EXPECT_EQ(cal.newtons(3, static_cast<uint16_t>(c)), def.newtons(3, static_cast<uint16_t>(c)));
    }
    EXPECT_EQ(cal.newtons(1, 700), 50.0f);
}

TEST(FsrCalibration, PhysicalDefaultFollowsTheModelAndStaysFinite)
{
    const Calibration cal;  // the default constructor is the physical default
    for (int ch = 0; ch < 4; ++ch) {
        const auto fe = niw::fsr::default_front_end(ch);
        EXPECT_TRUE(monotone(cal, ch));
        EXPECT_EQ(cal.newtons(ch, 0), 0.0f);
        int reachable = 0;  // the highest code the divider can produce
        reachable = fe.adc_code(1e9);
        for (int c = 0; c <= 1023; ++c) {
            const float f = cal.newtons(ch, static_cast<uint16_t>(c));
            ASSERT_TRUE(std::isfinite(f)) << ch << " " << c;
            const double model = fe.force_for_code(c);
            if (model < 1e6) {
                EXPECT_FLOAT_EQ(f, static_cast<float>(model)) << ch << " " << c;
            }
            // Every reachable code maps to a force that reads as that code.
            if (c >= 1 && c <= reachable && f > 0.0f) {
                EXPECT_EQ(fe.adc_code(f * (1 + 1e-6)), c) << ch << " " << c;
            }
        }
        EXPECT_EQ(cal.newtons(ch, 1023), cal.newtons(ch, static_cast<uint16_t>(reachable)));
        EXPECT_GT(cal.newtons(ch, 1023), 100.0f);
    }
}

TEST(FsrCalibration, RawCodesIsTheIdentity)
{
    const Calibration raw = Calibration::raw_codes();
    for (int ch = 0; ch < 4; ++ch)
        for (int c = 0; c <= 1023; ++c) EXPECT_EQ(raw.newtons(ch, static_cast<uint16_t>(c)), static_cast<float>(c));
    std::array<float, 4> forces{};
    raw.apply(niw::fsr::Frame{{1, 20, 300, 1023}}, forces);
    EXPECT_EQ(forces, (std::array<float, 4>{1, 20, 300, 1023}));
}

TEST(FsrCalibration, CsvToleratesWhitespaceCommentsAndCrLf)
{
    const std::string text =
        "# press run 3\r\n"
        "\r\n"
        "  Channel , FORCE , adc  \r\n"
        "0, 0, 0   # unloaded\r\n"
        "\t0 ,\t10.5,  512.5\r\n"
        "0,20,1000";
    const auto pts = Calibration::parse_csv(text, "x.csv");
    ASSERT_EQ(pts.size(), 3u);
    EXPECT_EQ(pts[1].channel, 0);
    EXPECT_EQ(pts[1].force_n, 10.5);
    EXPECT_EQ(pts[1].adc, 512.5);
    EXPECT_EQ(pts[2].force_n, 20.0);
}

TEST(FsrCalibration, EveryBadFileGivesOneLineNamingTheLine)
{
    const std::string h = "channel,force,adc\n";
    const struct {
        std::string text, want;
    } cases[] = {
        {"", "cal.csv:1: no header; expected 'channel,force,adc'"},
        {"# only a comment\n", "cal.csv:1: no header; expected 'channel,force,adc'"},
        {"chan,force,adc\n0,1,2\n", "cal.csv:1: header must be 'channel,force,adc', got 'chan,force,adc'"},
        {"\n\nchannel;force;adc\n", "cal.csv:3: header must be 'channel,force,adc', got 'channel;force;adc'"},
        {h, "cal.csv:1: no calibration rows after the header"},
        {h + "0,1,2\n0,1\n", "cal.csv:3: expected 3 fields channel,force,adc, got 2"},
        {h + "0,1,2,3\n", "cal.csv:2: expected 3 fields channel,force,adc, got 4"},
        {h + "x,1,2\n", "cal.csv:2: channel 'x' is not an integer"},
        {h + "1.5,1,2\n", "cal.csv:2: channel '1.5' is not an integer"},
        {h + "4,1,2\n", "cal.csv:2: channel 4 out of range 0..3"},
        {h + "-1,1,2\n", "cal.csv:2: channel -1 out of range 0..3"},
        {h + "0,1,5\n0,abc,2\n", "cal.csv:3: force 'abc' is not a number"},
        {h + "0,,2\n", "cal.csv:2: force '' is not a number"},
        {h + "0,nan,2\n", "cal.csv:2: force is NaN"},
        {h + "0,inf,2\n", "cal.csv:2: force inf is not finite"},
        {h + "0,-0.5,2\n", "cal.csv:2: force -0.5 is negative"},
        {h + "0,1,2\n0,1.7e119,3\n", "cal.csv:3: force 1.7e+119 is beyond 1e+06 N"},
        {h + "0,1,2x\n", "cal.csv:2: adc '2x' is not a number"},
        {h + "0,1,1024\n", "cal.csv:2: adc 1024 out of range 0..1023"},
        {h + "0,1,-1\n", "cal.csv:2: adc -1 out of range 0..1023"},
        {h + "0,1,nan\n", "cal.csv:2: adc nan is not finite"},
        {h + "0,1,100\n1,1,5\n1,2,9\n", "cal.csv:2: channel 0 has rows at only one adc code (100); a curve needs at least 2 distinct codes"},
        {h + "2,1,100\n2,3,100\n", "cal.csv:3: channel 2 has rows at only one adc code (100); a curve needs at least 2 distinct codes"},
        {h + "0,1,2\n0,\x01\x02zz,3\n", "cal.csv:3: force '??zz' is not a number"},
    };
    for (const auto& c : cases) {
        const std::string got = load_error(c.text);
        EXPECT_EQ(got, c.want) << "input: " << c.text;
        EXPECT_EQ(got.find('\n'), std::string::npos);
    }
}

TEST(FsrCalibration, FileErrorsNameTheFile)
{
    try {
        Calibration::load_csv("/nonexistent/niw-cal.csv");
        FAIL() << "no error";
    } catch (const CalibrationError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read calibration '/nonexistent/niw-cal.csv': No such file or directory");
    }
    try {
        Calibration::load_csv("/tmp");
        FAIL() << "no error";
    } catch (const CalibrationError& e) {
        EXPECT_EQ(std::string(e.what()), "cannot read calibration '/tmp': is a directory");
    }
    const TempFile bad("channel,force,adc\n0,1,2\n0,1,oops\n");
    try {
        Calibration::load_csv(bad.path);
        FAIL() << "no error";
    } catch (const CalibrationError& e) {
        EXPECT_EQ(std::string(e.what()), bad.path + ":3: adc 'oops' is not a number");
    }
}

TEST(FsrCalibration, ParseCsvNamesTheTextItWasGiven)
{
    try {
        Calibration::parse_csv("channel,force,adc\n9,1,2\n", "press.csv");
        FAIL() << "no error";
    } catch (const CalibrationError& e) {
        EXPECT_EQ(std::string(e.what()), "press.csv:2: channel 9 out of range 0..3");
    }
}

TEST(FsrCalibration, FitFromCodeNamesThePoint)
{
    try {
        Calibration::fit({{0, 1, 2}, {0, -3, 4}});
        FAIL() << "no error";
    } catch (const CalibrationError& e) {
        EXPECT_EQ(std::string(e.what()), "calibration point 2: force -3 is negative");
    }
}
