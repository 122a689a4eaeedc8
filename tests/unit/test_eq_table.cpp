// Gain tables as CSV (niw/eq/table.hpp): a load table and a preset table parsed into the
// adaptive tables (gains in dB -> the same interpolation as LoadGainTable built by hand),
// comments and spaces ignored, and every malformed file refused with its line and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "niw/eq/table.hpp"

using namespace niw::eq;

namespace {

std::string error_of(const std::string& text)
{
    try {
        parse_gain_table(text, "t.csv");
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(EqTable, LoadTableReadsDecibelsAndInterpolates)
{
    const GainTableFile t = parse_gain_table("# a tile\n\nload_n, db_0, db_1,db_2\n500,-6,0,6\n0, 6 ,0,+0\n", "t.csv");
    EXPECT_EQ(t.kind, GainTableFile::Kind::loads);
    EXPECT_EQ(t.bands, 3u);
    EXPECT_EQ(t.rows, 2u);
    ASSERT_EQ(t.loads.size(), 2u);
    std::vector<double> g(3);
    t.loads.gains_at(250.0, g);
    EXPECT_NEAR(g[0], 1.0, 1e-12);                      // halfway between +6 and -6 dB
    EXPECT_NEAR(g[2], std::pow(10.0, 3.0 / 20.0), 1e-12);
    t.loads.gains_at(0.0, g);
    EXPECT_NEAR(20.0 * std::log10(g[0]), 6.0, 1e-12);
}

TEST(EqTable, PresetTableKeysAreTheColumnsBeforeTheGains)
{
    const GainTableFile t = parse_gain_table("mass_kg,area_m2,db_0,db_1\n50,0.02,0,0\n90,0.03,12,-6\n", "p.csv");
    EXPECT_EQ(t.kind, GainTableFile::Kind::presets);
    EXPECT_EQ(t.keys, (std::vector<std::string>{"mass_kg", "area_m2"}));
    EXPECT_EQ(t.presets.parameters(), 2u);
    std::vector<double> g(2);
    t.presets.preset_for(std::vector<double>{90, 0.03}, g);
    EXPECT_NEAR(20.0 * std::log10(g[0]), 12.0, 1e-9);
    t.presets.preset_for(std::vector<double>{70, 0.025}, g);  // equidistant: the mean in dB
    EXPECT_NEAR(20.0 * std::log10(g[0]), 6.0, 1e-9);
}

TEST(EqTable, MalformedTablesNameTheLineAndTheProblem)
{
    EXPECT_EQ(error_of(""), "t.csv: no header line (expected e.g. load_n,db_0,db_1,...)");
    EXPECT_EQ(error_of("load_n,db_0,db_1\n"), "t.csv: a header but no rows");
    EXPECT_NE(error_of("load_n,g0,g1\n0,1,1\n").find("t.csv:1: the header has no gain columns"), std::string::npos);
    EXPECT_NE(error_of("db_0,db_1\n1,1\n").find("t.csv:1: the header has no key column"), std::string::npos);
    EXPECT_NE(error_of("load_n,db_0,db_2\n0,1,1\n").find("t.csv:1: gain column 2 is 'db_2', expected db_1"), std::string::npos);
    EXPECT_NE(error_of("load_n,db_0\n0,1\n").find("1 gain columns; an equaliser has 2 to 257 bands"), std::string::npos);
    EXPECT_EQ(error_of("load_n,db_0,db_1\n0,1,1\n# c\n5,1\n"), "t.csv:4: 2 fields, the header has 3");
    EXPECT_EQ(error_of("load_n,db_0,db_1\n0,1,x\n"), "t.csv:2: field 3 'x' is not a finite number");
    EXPECT_EQ(error_of("load_n,db_0,db_1\n0,1,nan\n"), "t.csv:2: field 3 'nan' is not a finite number");
    EXPECT_EQ(error_of("load_n,db_0,db_1\n0,1,90\n"), "t.csv:2: gain 90 dB is outside -80 to +80 dB");
    EXPECT_NE(error_of("load_n,db_0,db_1\n0,1,1\n0,2,2\n").find("t.csv:3: that load is in the table already"),
              std::string::npos);
    EXPECT_NE(error_of("load_n,db_0,db_1\n-5,1,1\n").find("t.csv:2: a load must be"), std::string::npos);
}

TEST(EqTable, AMissingFileIsNamed)
{
    try {
        read_gain_table("/nonexistent/loads.csv");
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/loads.csv: cannot open it");
    }
}
