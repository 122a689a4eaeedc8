// A verb's command line as a declaration: its own options (input, output, modes) and the
// settings tables of the core it exposes (niw/util/params.hpp). The --help text's option
// lines and the parsing both come from the declaration, so a setting's name, range and
// default are written once, in its table (docs/development.md, adding a setting).
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common.hpp"
#include "niw/util/params.hpp"

namespace niw::cli {

// In help text: a space that a wrapped line never breaks at ("> 0 m", "(1 = off)").
inline constexpr char kKeep = '\x1f';

class CommandLine {
public:
    // usage: the help's first line and prose; the option lines follow, then `notes`.
    CommandLine(std::string verb, std::string usage, std::string notes = {});

    // The one input (`-` is stdin), listed first.
    CommandLine& input(const char* name, const char* help);
    // A verb's own option with a value; `take` stores it (and may throw UsageError).
    CommandLine& option(const char* name, const char* metavar, const char* help,
                        std::function<void(const std::string&)> take);
    // A verb's own option without a value.
    CommandLine& flag(const char* name, const char* help, std::function<void()> set);
    // A heading between groups of options ("Filters:").
    CommandLine& heading(const char* text);

    // Every entry of the table with a command-line name becomes an option that sets c's
    // member; `defaults` replaces the help's "default X" of the named entries (e.g. a rate
    // read from the input when not given).
    template <class C, std::size_t N>
    CommandLine& settings(const params::Table<C, N>& table, C& c,
                          std::initializer_list<std::pair<const char*, const char*>> defaults = {})
    {
        for (const params::Param<C>& p : table) {
            if (!p.cli) continue;
            const char* note = nullptr;
            for (const auto& d : defaults)
                if (std::string_view(d.first) == p.name) note = d.second;
            Entry e;
            e.name = p.cli;
            e.is_flag = p.kind == params::Kind::flag;
            e.help = setting_help(p, note);
            if (e.is_flag) {
                const bool on = p.default_value() == 0.0;
                e.set = [&p, &c, on] { p.set(c, on ? 1.0 : 0.0); };
            } else {
                e.metavar = metavar(p.unit, p.kind != params::Kind::real);
                e.take = [&p, &c](const std::string& text) { set(p, c, text); };
            }
            entries_.push_back(std::move(e));
        }
        return *this;
    }

    // The whole --help text.
    std::string usage() const;
    // Parses argv[1..argc); false when --help or -h was asked for (the text is printed).
    // Throws UsageError for an unknown option, a missing value, a value refused by its
    // table, no input or a second one.
    bool parse(int argc, char** argv);
    bool given(std::string_view option) const;
    const std::string& input_path() const { return input_; }

    // The first setting of c its table refuses, as a UsageError naming the option (or the
    // member when it has none) and the value: "--lowpass 60: lowpass_hz must be ...".
    template <class C, std::size_t N> static void check(const params::Table<C, N>& table, const C& c)
    {
        if (const params::Param<C>* p = params::first_refused(c, table)) refuse(*p, p->get(c));
    }

private:
    struct Entry {
        std::string name{}, metavar{}, help{};
        bool is_flag = false;
        bool is_heading = false;
        std::function<void(const std::string&)> take{};
        std::function<void()> set{};
    };

    static const char* metavar(std::string_view unit, bool whole);
    // "DESC; RANGE; default X" for a setting, or "DESC (on by default)" for a flag.
    template <class C> static std::string setting_help(const params::Param<C>& p, const char* default_note)
    {
        char range[200], def[32];
        if (p.kind == params::Kind::flag)
            return p.default_value() != 0.0 ? std::string("turn off: ") + p.desc + " (on by default)"
                                            : std::string(p.desc) + " (off by default)";
        params::number_text(p.default_value(), def, sizeof def);
        std::string r = params::range_text(p, range, sizeof range);
        // the bounds and their unit stay together; "and below ..." may start a line
        for (char& ch : r)
            if (ch == ' ') ch = kKeep;
        for (std::size_t at; (at = r.find("\x1f" "and\x1f")) != std::string::npos;) r[at] = ' ', r[at + 4] = ' ';
        return std::string(p.desc) + "; " + r + "; default" + kKeep +
               (default_note ? std::string(default_note) : std::string(def));
    }
    template <class C> static void set(const params::Param<C>& p, C& c, const std::string& text)
    {
        const double v = parse_number(p.cli, text);
        if (!p.admits(v) || !p.set(c, v)) refuse(p, v);
    }
    template <class C> [[noreturn]] static void refuse(const params::Param<C>& p, double v)
    {
        char why[240], value[32];
        params::number_text(v, value, sizeof value);
        throw UsageError{std::string(p.cli ? p.cli : p.name) + " " + value + ": " +
                         params::refusal_text(p, why, sizeof why)};
    }

    std::string verb_, head_, notes_;
    std::vector<Entry> entries_;
    std::vector<std::string> given_;
    std::string input_name_, input_help_, input_;
};

}  // namespace niw::cli
