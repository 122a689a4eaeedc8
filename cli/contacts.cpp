// niw contacts: force frames (CSV t,s0..s143) -> contacts with persistent ids (CSV
// t,id,x,y,force, one row per live contact per frame; docs/formats.md, the floor and the command line). The
// data server's chain is the core's: FrameFilter, compute_features, ContactTracker
// (niw/floor/); this file is options, CSV in and CSV out.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common.hpp"
#include "csv.hpp"
#include "niw/floor/contacts.hpp"
#include "niw/floor/features.hpp"
#include "niw/floor/filters.hpp"
#include "niw/floor/geometry.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw contacts [options] FRAMES.csv

Reads force frames of the NIW floor (CSV t,s0,...,s143 in newtons, one header line;
docs/formats.md, the floor; `niw sim floor` writes them) and writes the contacts the data
server sees: CSV t,id,x,y,force, one row per live contact per frame, in metres and
newtons. Each frame goes through the data server's filters (spike median, re-zero of
unloaded sensors, low-pass, noise gate), then each tile's net force and pressure centroid
by static equilibrium; loaded tiles are grouped into contacts (a foot may rest on up to
four tiles), each at the pressure centroid of what it carries, and matched to the previous
frame's so that an id lasts while its contact stays on the floor. Ids are never reused
within a run and stay below 2^24.

  FRAMES.csv          the frames; - for stdin
  -o OUT              write the CSV to OUT (default: stdout)

Filters:
  --rate HZ           frame rate for the filters' time constants (default: from the t
                      column's first two rows, else 100)
  --median N          spike filter over N frames, odd, 1 to 31; 1 = off (default 3)
  --lowpass HZ        one-pole low-pass cut-off, below half the rate; 0 = off (default 0)
  --gate N            sensor values within +-N newtons of 0 become 0; 0 = off (default 0.5)
  --no-rezero         keep each sensor's raw zero (by default a sensor that reads within
                      2 N of its offset for 0.5 s is re-zeroed with a 2 s time constant)

Tracker:
  --threshold N       a tile carrying less than N newtons is part of no contact (default 20)
  --gate-m M          farthest a contact may move between frames and keep its id, metres
                      (default 0.35)
  --max-missing N     frames a contact may vanish and come back with its id (default 2)
  --help              this text

The median delays the output by (N - 1) / 2 frames. At the end one line on stderr:
frames, contact rows, ids given. Bad input (a row without 145 values, a value that is
not a number or not finite) gives a one-line error naming the line and a non-zero exit.
)";

struct Options {
    floor::FilterConfig filter;
    floor::ContactConfig tracker;
    double rate_hz = 0.0;  // 0: from the t column
    std::string in, out;
};

Options parse(int argc, char** argv)
{
    Options o;
    bool have_in = false;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--rate", v)) {
            o.rate_hz = parse_finite("--rate", v);
            if (!(o.rate_hz > 0)) throw UsageError{"--rate: '" + v + "' is not a positive frame rate"};
        } else if (take_option(argc, argv, i, "--median", v)) {
            const long n = parse_integer("--median", v);
            if (n < 1 || n > floor::kMaxMedianWindow || n % 2 == 0)
                throw UsageError{"--median: '" + v + "' is not an odd window of 1 to 31 frames"};
            o.filter.median_window = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--lowpass", v)) {
            o.filter.lowpass_hz = parse_finite("--lowpass", v);
        } else if (take_option(argc, argv, i, "--gate", v)) {
            o.filter.gate_n = parse_finite("--gate", v);
        } else if (a == "--no-rezero") {
            o.filter.remove_offsets = false;
        } else if (take_option(argc, argv, i, "--threshold", v)) {
            o.tracker.tile_threshold_n = parse_finite("--threshold", v);
        } else if (take_option(argc, argv, i, "--gate-m", v)) {
            o.tracker.gate_m = parse_finite("--gate-m", v);
        } else if (take_option(argc, argv, i, "--max-missing", v)) {
            const long n = parse_integer("--max-missing", v);
            if (n < 0 || n > 100000) throw UsageError{"--max-missing: '" + v + "' is not 0 to 100000 frames"};
            o.tracker.max_missing_frames = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else {
            take_input("contacts", a, o.in, have_in);
        }
    }
    if (!have_in) throw UsageError{"no input: give a frames CSV, or - for stdin"};
    if (const char* why = floor::validate(o.tracker)) throw UsageError{why};
    // The filter's rate is checked with the others once it is known.
    return o;
}

// Reads the frames CSV line by line; a row is t and the sensors' values.
class FrameReader {
public:
    FrameReader(std::FILE* f, std::string name, int sensors)
        : csv_(f, std::move(name), static_cast<std::size_t>(sensors) + 1, "t,", true),
          row_(static_cast<std::size_t>(sensors) + 1)
    {
    }

    // The next row, or false at the end of the input. Throws UsageError naming the line.
    bool row(double& t, std::span<float> values)
    {
        if (!csv_.row(row_)) return false;
        t = row_[0];
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(row_[i + 1]);
        return true;
    }

private:
    NumberCsv csv_;
    std::vector<double> row_;
};


}  // namespace

int contacts(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    Options o = parse(argc, argv);
    const floor::Geometry g = floor::niw_floor();
    std::FILE* in = open_input(o.in);
    FileCloser close_in{in};
    FrameReader reader(in, o.in == "-" ? std::string("stdin") : o.in, g.sensors());

    // The first two rows give the rate unless --rate does.
    const auto n_sensors = static_cast<std::size_t>(g.sensors());
    std::vector<float> first(n_sensors), frame(n_sensors);
    double t0 = 0.0, t1 = 0.0;
    const bool have_first = reader.row(t0, first);
    const bool have_second = have_first && reader.row(t1, frame);
    if (o.rate_hz == 0.0) o.rate_hz = have_second && t1 > t0 ? 1.0 / (t1 - t0) : 100.0;
    o.filter.rate_hz = o.rate_hz;
    if (const char* why = floor::validate(o.filter)) throw UsageError{why};

    std::FILE* out = open_output(o.out);
    FileCloser close_out{out};
    std::fputs("t,id,x,y,force\n", out);

    floor::FrameFilter filter(g.sensors(), o.filter);
    floor::Features features(g);
    floor::ContactTracker tracker(g, o.tracker);
    long frames = 0, rows = 0;
    std::string line;
    const auto step = [&](double t, std::span<float> values) {
        filter.process(values);
        floor::compute_features(g, values, features);
        for (const floor::Contact& c : tracker.update(features)) {
            line.clear();
            append_number(line, t);
            line += ',';
            line += std::to_string(c.id);
            line += ',';
            append_number(line, c.position.x_m, 6);
            line += ',';
            append_number(line, c.position.y_m, 6);
            line += ',';
            append_number(line, c.force_n, 4);
            line += '\n';
            std::fwrite(line.data(), 1, line.size(), out);
            ++rows;
        }
        ++frames;
    };
    if (have_first) step(t0, first);
    if (have_second) {
        step(t1, frame);
        double t = 0.0;
        while (reader.row(t, frame)) step(t, frame);
    }
    if (std::fflush(out) != 0 || std::ferror(out))
        throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) +
                                 "': " + std::strerror(errno));
    std::fprintf(stderr, "niw contacts: frames %ld, contact rows %ld, ids %u, rate %g Hz\n", frames, rows,
                 tracker.next_id() - 1, o.rate_hz);
    return 0;
}

}  // namespace niw::cli
