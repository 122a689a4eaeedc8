// The parameter model (niw/util/params.hpp): every table's validate() refuses each
// setting just outside its range and admits it at its bounds, names the setting and the
// range, and takes its defaults from the configuration struct; the command line generated
// from a table (cli/options.hpp) lists every entry with its range and default and refuses
// what the table refuses, with the table's text.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "niw/floor/contacts.hpp"
#include "niw/floor/filters.hpp"
#include "niw/gesture/navigate.hpp"
#include "niw/gesture/pivot.hpp"
#include "niw/util/params.hpp"
// The generator itself, compiled into this test (the unit tests do not link cli/).
#include "../../cli/common.cpp"
#include "../../cli/options.cpp"

namespace {

namespace pa = niw::params;

template <class C> std::string refusal(const pa::Param<C>& p)
{
    char text[240];
    return pa::refusal_text(p, text, sizeof text);
}
template <class C> std::string range(const pa::Param<C>& p)
{
    char text[240];
    return pa::range_text(p, text, sizeof text);
}

// Values a setting must refuse and values it must admit, from its own bounds.
template <class C> std::vector<double> outside(const pa::Param<C>& p)
{
    std::vector<double> v{std::nan(""), HUGE_VAL, -HUGE_VAL};
    if (p.kind == pa::Kind::flag) return {};  // a bool member holds nothing else
    const double step = p.kind == pa::Kind::real ? 1e-9 * std::max(1.0, std::fabs(p.lo)) : 1.0;
    if (std::isfinite(p.lo)) v.push_back(p.lo_open ? p.lo : p.lo - step);
    if (std::isfinite(p.hi)) v.push_back(p.hi_open ? p.hi : p.hi + (p.kind == pa::Kind::odd ? 2.0 : step));
    if (p.kind != pa::Kind::real) v.push_back((std::isfinite(p.lo) ? p.lo : 0.0) + 0.5);
    if (p.kind == pa::Kind::odd) v.push_back(std::isfinite(p.lo) ? p.lo + 1.0 : 2.0);
    return v;
}
template <class C> std::vector<double> inside(const pa::Param<C>& p)
{
    if (p.kind == pa::Kind::flag) return {0.0, 1.0};
    std::vector<double> v{p.default_value()};
    if (std::isfinite(p.lo) && !p.lo_open) v.push_back(p.lo);
    if (std::isfinite(p.hi) && !p.hi_open) v.push_back(p.hi);
    return v;
}

template <class C, std::size_t N, class V>
void check_table(const pa::Table<C, N>& table, V validate, const char* what)
{
    SCOPED_TRACE(what);
    EXPECT_EQ(validate(C{}), nullptr) << "the defaults are admitted";
    for (const pa::Param<C>& p : table) {
        SCOPED_TRACE(p.name);
        EXPECT_EQ(int(p.real != nullptr) + int(p.integer != nullptr) + int(p.flag != nullptr), 1);
        EXPECT_EQ(p.flag != nullptr, p.kind == pa::Kind::flag);
        EXPECT_EQ(p.real != nullptr, p.kind == pa::Kind::real);
        EXPECT_TRUE(p.admits(p.default_value()));
        EXPECT_EQ(&p, pa::find(table, p.name));
        if (p.pd) {
            EXPECT_EQ(&p, pa::find(table, p.pd));
        }
        if (p.cli) {
            EXPECT_EQ(std::string(p.cli).rfind("--", 0), 0u);
        }
        if (p.kind == pa::Kind::flag) {
            EXPECT_FALSE(p.admits(0.5));
            EXPECT_FALSE(p.admits(2.0));
        }
        for (double v : outside(p)) {
            C c{};
            if (!p.set(c, v)) continue;  // not even the member's type: the adapters refuse it
            const char* why = validate(c);
            ASSERT_NE(why, nullptr) << "refuses " << v;
            EXPECT_EQ(std::string(why), refusal(p)) << v;
            EXPECT_NE(std::string(why).find(p.name), std::string::npos);
            EXPECT_NE(std::string(why).find(range(p)), std::string::npos);
        }
        for (double v : inside(p)) {
            C c{};
            ASSERT_TRUE(p.set(c, v));
            EXPECT_EQ(p.get(c), v);
            EXPECT_EQ(validate(c), nullptr) << "admits " << v;
        }
    }
}

TEST(Params, EveryFloorFilterSettingIsCheckedFromItsTable)
{
    check_table(niw::floor::kFilterParams, [](const auto& c) { return niw::floor::validate(c); }, "filters");
}
TEST(Params, EveryContactSettingIsCheckedFromItsTable)
{
    check_table(niw::floor::kContactParams, [](const auto& c) { return niw::floor::validate(c); }, "contacts");
}
TEST(Params, EveryPivotSettingIsCheckedFromItsTable)
{
    check_table(niw::gesture::kPivotParams, [](const auto& c) { return niw::gesture::validate(c); }, "pivot");
}
TEST(Params, EveryNavigationSettingIsCheckedFromItsTable)
{
    check_table(niw::gesture::kNavParams, [](const auto& c) { return niw::gesture::validate(c); }, "navigate");
}

// A table with a slip does not compile beside its struct (well_formed in a static_assert).
struct Two {
    double a = 5;
    int b = 2;
};
constexpr pa::Table<Two, 2> kGood{{{.name = "a", .real = &Two::a}, {.name = "b", .kind = pa::Kind::integer, .integer = &Two::b}}};
static_assert(pa::well_formed(kGood));
constexpr pa::Table<Two, 2> kDefaultOutside{
    {{.name = "a", .lo = 0, .hi = 1, .real = &Two::a}, {.name = "b", .kind = pa::Kind::integer, .integer = &Two::b}}};
static_assert(!pa::well_formed(kDefaultOutside));
constexpr pa::Table<Two, 2> kSameName{{{.name = "a", .real = &Two::a}, {.name = "a", .kind = pa::Kind::integer, .integer = &Two::b}}};
static_assert(!pa::well_formed(kSameName));
constexpr pa::Table<Two, 1> kWrongKind{{{.name = "b", .integer = &Two::b}}};  // an int member as a real
static_assert(!pa::well_formed(kWrongKind));

TEST(Params, DefaultsAreTheStructsOwn)
{
    const niw::floor::FilterConfig f;
    EXPECT_EQ(pa::find(niw::floor::kFilterParams, "median")->default_value(), f.median_window);
    EXPECT_EQ(pa::find(niw::floor::kFilterParams, "offsets")->default_value(), f.remove_offsets ? 1.0 : 0.0);
    const niw::gesture::NavConfig n;
    EXPECT_EQ(pa::find(niw::gesture::kNavParams, "tape")->default_value(), n.tape_inset_m);
}

// A bound on another setting: the low-pass below half the rate, the tape inside the floor.
TEST(Params, ABoundOnAnotherSettingIsCheckedAndNamed)
{
    niw::floor::FilterConfig f;
    f.lowpass_hz = 10.0;
    f.rate_hz = 20.0;
    const char* why = niw::floor::validate(f);
    ASSERT_NE(why, nullptr);
    EXPECT_NE(std::string(why).find("lowpass_hz"), std::string::npos);
    EXPECT_NE(std::string(why).find("half the frame rate"), std::string::npos);
    f.rate_hz = 20.5;
    EXPECT_EQ(niw::floor::validate(f), nullptr);

    niw::gesture::NavConfig n;
    n.floor_h_m = 0.6;
    n.tape_inset_m = 0.3;
    ASSERT_NE(niw::gesture::validate(n), nullptr);
    EXPECT_NE(std::string(niw::gesture::validate(n)).find("tape_inset_m"), std::string::npos);
    n.tape_inset_m = 0.29;
    EXPECT_EQ(niw::gesture::validate(n), nullptr);
    n.pivot.radius_m = 0.0;  // the pivot's own table, through the navigator's validate()
    ASSERT_NE(niw::gesture::validate(n), nullptr);
    EXPECT_NE(std::string(niw::gesture::validate(n)).find("radius_m"), std::string::npos);
}

TEST(Params, RangesReadAsAUserWritesThem)
{
    const auto& f = niw::floor::kFilterParams;
    EXPECT_EQ(range(*pa::find(f, "median")), "odd, 1 to 31 frames (1 = off)");
    EXPECT_EQ(range(*pa::find(f, "rate")), "> 0 Hz");
    EXPECT_EQ(range(*pa::find(f, "lowpass")), ">= 0 Hz and below half the frame rate (0 = off)");
    EXPECT_EQ(range(*pa::find(f, "offsets")), "0 or 1");
    EXPECT_EQ(range(*pa::find(niw::floor::kContactParams, "missing")), "whole, 0 to 1000 frames");
    char t[32];
    pa::number_text(1e6, t, sizeof t);
    EXPECT_STREQ(t, "1000000");
    pa::number_text(0.3048, t, sizeof t);
    EXPECT_STREQ(t, "0.3048");
}

// --- the command line generated from the tables

// The help with each option's wrapped lines joined into one: "  --median N  text ...".
std::string squeeze(const std::string& s)
{
    std::string out;
    std::size_t at = 0;
    while (at < s.size()) {
        std::size_t end = s.find('\n', at);
        if (end == std::string::npos) end = s.size();
        const std::string line = s.substr(at, end - at);
        const std::size_t text = line.find_first_not_of(' ');
        if (text == 22 && !out.empty()) out += ' ' + line.substr(text);  // a continuation
        else out += '\n' + line;
        at = end + 1;
    }
    return out;
}

template <class C, std::size_t N> void check_command_line(const pa::Table<C, N>& table)
{
    C c{};
    niw::cli::CommandLine cl("test", "usage: niw test [options] IN");
    cl.input("IN", "the input").settings(table, c);
    const std::string help = squeeze(cl.usage());
    for (const pa::Param<C>& p : table) {
        if (!p.cli) continue;
        SCOPED_TRACE(p.name);
        const std::size_t at = help.find(std::string("\n  ") + p.cli + " ");
        ASSERT_NE(at, std::string::npos) << help;
        const std::string line = help.substr(at + 1, help.find('\n', at + 1) - at - 1);
        EXPECT_NE(line.find(p.desc), std::string::npos) << line;
        char def[32];
        pa::number_text(p.default_value(), def, sizeof def);
        if (p.kind == pa::Kind::flag) {
            EXPECT_NE(line.find(p.default_value() != 0 ? "(on by default)" : "(off by default)"), std::string::npos);
        } else {
            EXPECT_NE(line.find(range(p)), std::string::npos) << line;
            EXPECT_NE(line.find(std::string("; default ") + def), std::string::npos) << line;
        }
        // every refused value is refused with the table's text, naming the option
        for (double v : outside(p)) {
            if (p.kind == pa::Kind::flag || !std::isfinite(v)) continue;
            C d{};
            niw::cli::CommandLine one("test", "usage");
            one.input("IN", "the input").settings(table, d);
            char text[32];
            pa::number_text(v, text, sizeof text);
            std::string arg0 = "test", opt = p.cli, val = text, in = "-";
            char* argv[] = {arg0.data(), opt.data(), val.data(), in.data()};
            try {
                one.parse(4, argv);
                ADD_FAILURE() << p.cli << " " << text << " was taken";
            } catch (const niw::cli::UsageError& e) {
                EXPECT_EQ(e.message, std::string(p.cli) + " " + text + ": " + refusal(p));
            }
        }
    }
}

TEST(Params, TheCommandLineListsAndChecksEveryTableEntry)
{
    check_command_line(niw::floor::kFilterParams);
    check_command_line(niw::floor::kContactParams);
    check_command_line(niw::gesture::kPivotParams);
    check_command_line(niw::gesture::kNavParams);
}

TEST(Params, TheCommandLineSetsWhatItIsGiven)
{
    niw::floor::FilterConfig f;
    niw::floor::ContactConfig k;
    niw::cli::CommandLine cl("test", "usage");
    cl.input("IN", "in").settings(niw::floor::kFilterParams, f).settings(niw::floor::kContactParams, k);
    std::vector<std::string> args{"test", "--median", "7", "--no-rezero", "--hold", "--gate-m", "0.5", "x.csv"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    ASSERT_TRUE(cl.parse(static_cast<int>(argv.size()), argv.data()));
    EXPECT_EQ(f.median_window, 7);
    EXPECT_FALSE(f.remove_offsets);
    EXPECT_TRUE(k.hold_missing);
    EXPECT_EQ(k.gate_m, 0.5);
    EXPECT_EQ(cl.input_path(), "x.csv");
    EXPECT_TRUE(cl.given("--median"));
    EXPECT_FALSE(cl.given("--rate"));
    // a bound on another setting is checked once everything is known
    f.lowpass_hz = 60.0;
    try {
        niw::cli::CommandLine::check(niw::floor::kFilterParams, f);
        ADD_FAILURE() << "lowpass 60 at 100 Hz was taken";
    } catch (const niw::cli::UsageError& e) {
        EXPECT_EQ(e.message.rfind("--lowpass 60: lowpass_hz must be", 0), 0u) << e.message;
    }
}

}  // namespace
