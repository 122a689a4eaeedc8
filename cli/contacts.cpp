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
#include "options.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kHead[] = R"(usage: niw contacts [options] FRAMES.csv

Reads force frames of the NIW floor (CSV t,s0,...,s143 in newtons, one header line;
docs/formats.md, the floor; `niw sim floor` writes them) and writes the contacts the data
server sees: CSV t,id,x,y,force, one row per live contact per frame, in metres and
newtons. Each frame goes through the data server's filters (spike median, re-zero of
unloaded sensors, low-pass, noise gate), then each tile's net force and pressure centroid
by static equilibrium; loaded tiles are grouped into contacts (a foot may rest on up to
four tiles), each at the pressure centroid of what it carries, and matched to the previous
frame's so that an id lasts while its contact stays on the floor. Ids are never reused
within a run and stay below 2^24.
)";

const char kNotes[] = R"(The settings are [niw/floor]'s and [niw/contacts]' (`niw params floor contacts`). At
the end one line on stderr: frames, contact rows, ids given. Bad input (a row without 145
values, a value that is not a number or not finite) gives a one-line error naming the
line and a non-zero exit.
)";

struct Options {
    floor::FilterConfig filter;
    floor::ContactConfig tracker;
    bool rate_given = false;  // else from the t column
    std::string in, out;
};

// False when --help was asked for.
bool parse(int argc, char** argv, Options& o)
{
    CommandLine cl("contacts", kHead, kNotes);
    cl.input("FRAMES.csv", "the frames; - for stdin")
        .option("-o", "OUT", "write the CSV to OUT (default: stdout)", [&](const std::string& v) { o.out = v; })
        .heading("Filters:")
        .settings(floor::kFilterParams, o.filter, {{"rate_hz", "from the t column's first two rows, else 100"}})
        .heading("Tracker:")
        .settings(floor::kContactParams, o.tracker);
    if (!cl.parse(argc, argv)) return false;
    o.in = cl.input_path();
    o.rate_given = cl.given("--rate");
    CommandLine::check(floor::kContactParams, o.tracker);
    // The filters are checked once the rate is known.
    return true;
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
    Options o;
    if (!parse(argc, argv, o)) return 0;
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
    if (!o.rate_given) o.filter.rate_hz = have_second && t1 > t0 ? 1.0 / (t1 - t0) : 100.0;
    CommandLine::check(floor::kFilterParams, o.filter);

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
                 tracker.next_id() - 1, o.filter.rate_hz);
    return 0;
}

}  // namespace niw::cli
