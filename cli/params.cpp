// niw params: the settings tables (niw/util/params.hpp) of the Pd objects and verbs built
// on them, as text: what each setting is called in Pd and on the command line, its unit,
// default, range and what a change does. The tests read --tsv to check the help patches
// and the verbs' --help against the tables.
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "common.hpp"
#include "niw/floor/contacts.hpp"
#include "niw/floor/filters.hpp"
#include "niw/floor/merge.hpp"
#include "niw/gesture/navigate.hpp"
#include "niw/gesture/pivot.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw params [--tsv] [OBJECT...]

Lists the settings of the Pd objects (default: every one with a table), each with its Pd
message, its command-line option, unit, default, range, what a change does and one line
on what it is. OBJECT is floor, contacts, merge, pivot or navigate.

  --tsv               tab-separated, one header line: object, verb, name, pd, cli,
                      unit, kind, default, range, change, arg, description
  --help              this text
)";

struct Row {
    const char* name;
    const char* pd;
    const char* cli;
    const char* unit;
    const char* kind;
    std::string def, range;
    const char* change;
    int arg;
    const char* desc;
};

template <class C, std::size_t N> void add(std::vector<Row>& rows, const params::Table<C, N>& t)
{
    for (const params::Param<C>& p : t) {
        char def[32], range[200];
        params::number_text(p.default_value(), def, sizeof def);
        const char* kind = p.kind == params::Kind::flag      ? "flag"
                           : p.kind == params::Kind::odd     ? "odd"
                           : p.kind == params::Kind::integer ? "integer"
                                                             : "real";
        const char* change = p.change == params::Change::rebuild ? "rebuild"
                             : p.change == params::Change::ramp  ? "ramp"
                                                                 : "at once";
        rows.push_back({p.name, p.pd ? p.pd : "", p.cli ? p.cli : "", p.unit, kind, def,
                        params::range_text(p, range, sizeof range), change, p.arg, p.desc});
    }
}

struct Object {
    const char* name;  // [niw/NAME]
    const char* verb;  // the niw verb that takes the same settings
    std::vector<Row> rows;
};

std::vector<Object> objects()
{
    std::vector<Object> o;
    o.push_back({"floor", "contacts", {}});
    add(o.back().rows, floor::kFilterParams);
    o.push_back({"contacts", "contacts", {}});
    add(o.back().rows, floor::kContactParams);
    o.push_back({"merge", "", {}});
    add(o.back().rows, floor::kMergeParams);
    o.push_back({"pivot", "", {}});
    add(o.back().rows, gesture::kPivotParams);
    o.push_back({"navigate", "navigate", {}});
    add(o.back().rows, gesture::kNavParams);
    add(o.back().rows, gesture::kPivotParams);
    for (Row& r : o.back().rows) r.arg = 0;  // [niw/navigate]'s argument is the paradigm
    return o;
}

}  // namespace

int params(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    bool tsv = false;
    std::vector<std::string> wanted;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--tsv") tsv = true;
        else if (a.size() > 1 && a[0] == '-') throw UsageError{"unknown option '" + a + "' (niw params --help)"};
        else wanted.push_back(a);
    }
    const std::vector<Object> all = objects();
    for (const std::string& w : wanted) {
        bool known = false;
        for (const Object& o : all) known = known || w == o.name;
        if (!known) throw UsageError{"no settings table for '" + w + "' (floor, contacts, merge, pivot or navigate)"};
    }
    if (tsv) std::puts("object\tverb\tname\tpd\tcli\tunit\tkind\tdefault\trange\tchange\targ\tdescription");
    for (const Object& o : all) {
        bool on = wanted.empty();
        for (const std::string& w : wanted) on = on || w == o.name;
        if (!on) continue;
        if (!tsv) std::printf("[niw/%s]%s%s\n", o.name, o.verb[0] ? ", niw " : "", o.verb);
        for (const Row& r : o.rows) {
            if (tsv) {
                std::printf("%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%d\t%s\n", o.name, o.verb, r.name, r.pd, r.cli,
                            r.unit, r.kind, r.def.c_str(), r.range.c_str(), r.change, r.arg, r.desc);
                continue;
            }
            std::printf("  %-12s %-16s %-20s default %s%s%s; %s; %s\n      %s\n", r.pd[0] ? r.pd : "-",
                        r.cli[0] ? r.cli : "-", r.name, r.def.c_str(), r.unit[0] ? " " : "", r.unit,
                        r.range.c_str(), r.change, r.desc);
        }
    }
    return 0;
}

}  // namespace niw::cli
