// niw navigate: a contacts CSV (t,id,x,y,force; `niw contacts` writes it) -> the map's pan
// and zoom under one of the paradigms of seed section 2.1 (niw/gesture/navigate.hpp), one
// row per input frame: t,pan_x,pan_y,zoom (docs/formats.md, the command line).
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "csv.hpp"
#include "niw/gesture/navigate.hpp"
#include "options.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kHead[] = R"(usage: niw navigate --paradigm classic|bezel|sliding|magic-tape [options] CONTACTS.csv

Turns the floor's contact points (CSV t,id,x,y,force, one row per live contact per frame,
as `niw contacts` writes them) into map navigation, as a paradigm of seed section 2.1
does, and writes one row per input frame (each distinct t):
t,pan_x,pan_y,zoom
pan: the view's velocity in metres of map per second (the content moves the other way);
zoom: the zoom level, 1 at the start, more than 1 zoomed in.

  classic     four arrow buttons (north, south, east, west around x = 0.46, y = 0.91 on
              the default floor, one tile out, 0.26 m square) pan at --arrow-speed while
              pressed; a zoom slider (the floor's right sixth, x 1.52..1.83, y 0.26..1.57)
              sets the zoom, 1/--zoom-range at its bottom to --zoom-range at its top
  bezel       stand still for --dwell seconds, lift one foot: the other is the pivot;
              that foot put down outside the pivot area (--radius around the pivot)
              pans from the pivot towards it, --bezel-gain m/s per metre beyond the area
  sliding     a pivot as for bezel; the other foot sliding outside the area drags the
              map (the content follows the foot, --drag-gain times as fast); released,
              it glides on and slows (time constant --inertia)
  magic-tape  walking inside the tape (--tape-inset from the floor's edges) does
              nothing; beyond it the map pans from the floor's centre towards the
              walker, --tape-gain m/s per metre beyond the tape
  Speeds are capped at --max-speed. Crouch and jump zoom come from the weight gestures
  (patches/weight-gestures.pd), not from contacts.
)";

const char kNotes[] = R"(The settings are [niw/navigate]'s (`niw params navigate`). At the end one line on
stderr: frames, and for bezel and sliding the pivots set. Bad input (a row without 5
values, a value that is not a finite number, an id that is not a whole number 0..2^24,
time going backwards) gives a one-line error naming the line and exit status 2.
)";

struct Options {
    std::string in, out;
    bool have_paradigm = false;
    gesture::Paradigm paradigm = gesture::Paradigm::bezel;
    gesture::NavConfig nav;
};

// False when --help was asked for.
bool parse(int argc, char** argv, Options& o)
{
    CommandLine cl("navigate", kHead, kNotes);
    cl.input("CONTACTS.csv", "the contacts; - for stdin")
        .option("-o", "OUT", "write the CSV to OUT (default: stdout)", [&](const std::string& v) { o.out = v; })
        .option("--paradigm", "NAME", "one of the four above (required)", [&](const std::string& v) {
            if (!gesture::parse_paradigm(v, o.paradigm))
                throw UsageError{"--paradigm: '" + v + "' is not classic, bezel, sliding or magic-tape"};
            o.have_paradigm = true;
        })
        .settings(gesture::kPivotParams, o.nav.pivot)
        .settings(gesture::kNavParams, o.nav);
    if (!cl.parse(argc, argv)) return false;
    if (!o.have_paradigm) throw UsageError{"--paradigm: give classic, bezel, sliding or magic-tape"};
    o.in = cl.input_path();
    CommandLine::check(gesture::kNavParams, o.nav);
    CommandLine::check(gesture::kPivotParams, o.nav.pivot);
    return true;
}

}  // namespace

int navigate(int argc, char** argv)
{
    Options o;
    if (!parse(argc, argv, o)) return 0;
    const std::string name = o.in == "-" ? std::string("stdin") : o.in;
    std::FILE* in = open_input(o.in);
    FileCloser close_in{in};
    NumberCsv csv(in, name, 5, "t,", true);
    std::FILE* out = open_output(o.out);
    FileCloser close_out{out};

    gesture::Navigator nav(o.paradigm, o.nav);
    std::vector<gesture::Cursor> frame;
    std::string text = "t,pan_x,pan_y,zoom\n";
    long frames = 0, pivots = 0;
    bool had_pivot = false;
    double t_frame = 0.0;
    bool have_frame = false;
    const auto flush = [&] {
        const gesture::NavState& s = nav.update(t_frame, frame);
        const bool p = nav.pivot().pivot().active;
        pivots += p && !had_pivot;
        had_pivot = p;
        append_number(text, t_frame, 6);
        text += ',';
        append_number(text, s.pan_x, 6);
        text += ',';
        append_number(text, s.pan_y, 6);
        text += ',';
        append_number(text, s.zoom, 6);
        text += '\n';
        ++frames;
        frame.clear();
        if (text.size() > 65536) {
            std::fwrite(text.data(), 1, text.size(), out);
            text.clear();
        }
    };
    double row[5];
    while (csv.row(row)) {
        const double t = row[0];
        if (have_frame && t < t_frame)
            throw UsageError{name + " line " + std::to_string(csv.line()) + ": time goes backwards"};
        if (!(row[1] >= 0.0 && row[1] < 16777216.0 && row[1] == std::floor(row[1])))
            throw UsageError{name + " line " + std::to_string(csv.line()) + ": id is not a whole number 0..2^24"};
        if (have_frame && t > t_frame) flush();
        t_frame = t;
        have_frame = true;
        frame.push_back({static_cast<std::uint32_t>(row[1]), row[2], row[3], row[4]});
    }
    if (have_frame) flush();
    std::fwrite(text.data(), 1, text.size(), out);
    if (std::fflush(out) != 0 || std::ferror(out))
        throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) + "': " + std::strerror(errno));
    std::fprintf(stderr, "niw navigate: frames %ld, paradigm %s", frames, gesture::paradigm_name(o.paradigm));
    if (o.paradigm == gesture::Paradigm::bezel || o.paradigm == gesture::Paradigm::sliding)
        std::fprintf(stderr, ", pivots set %ld", pivots);
    std::fprintf(stderr, "\n");
    return 0;
}

}  // namespace niw::cli
