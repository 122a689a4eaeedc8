// niw track: force frames (CSV t,s0..s143) -> feet (CSV t,left_x,left_y,left_theta,
// left_contact,right_x,...; CONTRACTS.md sections 1 and 4), one row per input frame, by
// the SIR particle filter of seed section 3 (niw/track/sir.hpp). With --truth it scores the
// estimate as seed Table 3.1 does. This file is options, CSV in and out, and the scoring.
#include <array>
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
#include "niw/floor/geometry.hpp"
#include "niw/track/sir.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw track [options] FRAMES.csv

Tracks one pedestrian's feet on the NIW floor from force frames (CSV t,s0,...,s143 in
newtons, one header line; `niw sim floor` writes them) with the SIR particle filter of
seed section 3, and writes one row per input frame:
t,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact
(the MAP particle's feet: midpoints in metres, headings in radians, contact 0 or 1).
Until the floor first carries 50 N the rows repeat the starting pose with contact 0.
The defaults are the seed's Table 3.2: 200 particles, initial noise 4.572 cm, roughening
0.003048 cm / rad, stance prior N(30.48 cm, 30.48 cm), angle prior N(0, pi/2), drift
noise 0.3048 cm and 0.003048 rad, gamma 0.9, alpha 0.55, delta 0.55.

  FRAMES.csv          the frames; - for stdin
  -o OUT              write the feet CSV to OUT (default: stdout)
  --truth T.csv       ground-truth feet (same columns, one row per frame, as `niw sim
                      floor --truth` writes): print the RMS position errors of seed Table
                      3.1 (per foot, frames with and without true contact, all frames;
                      windowed: the best match within +-0.5 s, 10 samples at 20 Hz),
                      left/right labelling accuracy and contact-state accuracy to stderr
  --particles N       number of particles (default 200)
  --seed S            random seed (default 1); the same seed gives the same output
  --heading RAD       heading of the starting pose (default 0: walking towards +x)
  --drift-sigma M     sigma_u = sigma_v of the swing foot's drift noise, metres per step
                      (default 0.003048)
  --roughen-sigma M   roughening of positions, metres (default 3.048e-5)
  --delta P           probability that the contact state stays in a step (default 0.55)
  --literal-gamma     Gamma exactly as printed in the seed (see niw/track/sir.hpp)
  --inverse-distance  corner forces by the seed's inverse-distance formula instead of
                      the tile's static equilibrium
  --help              this text

Bad input (a row without 145 values, a value that is not a number) gives a one-line
error naming the line and exit status 2. A frame with time not after the previous one's
is skipped (its row repeats the last estimate) and counted on stderr.
)";

struct Options {
    track::SirConfig sir;
    track::InitialPose init;
    std::string in, out, truth;
};

Options parse(int argc, char** argv)
{
    Options o;
    bool have_in = false;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--particles", v)) {
            const long n = parse_integer("--particles", v);
            if (n < 1 || n > 10'000'000) throw UsageError{"--particles: '" + v + "' is not 1 to 10000000"};
            o.sir.particles = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--seed", v)) {
            const long n = parse_integer("--seed", v);
            if (n < 0) throw UsageError{"--seed: '" + v + "' is negative"};
            o.sir.seed = static_cast<std::uint64_t>(n);
        } else if (take_option(argc, argv, i, "--heading", v)) {
            o.init.theta_rad = parse_number("--heading", v);
            if (!std::isfinite(o.init.theta_rad)) throw UsageError{"--heading: '" + v + "' is not finite"};
        } else if (take_option(argc, argv, i, "--drift-sigma", v)) {
            o.sir.noise_sigma_m = parse_number("--drift-sigma", v);
        } else if (take_option(argc, argv, i, "--roughen-sigma", v)) {
            o.sir.roughen_sigma_m = parse_number("--roughen-sigma", v);
        } else if (take_option(argc, argv, i, "--delta", v)) {
            o.sir.delta = parse_number("--delta", v);
        } else if (a == "--literal-gamma") {
            o.sir.literal_gamma = true;
        } else if (a == "--inverse-distance") {
            o.sir.corners = track::CornerModel::inverse_distance;
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else {
            take_input("track", a, o.in, have_in);
        }
    }
    if (!have_in) throw UsageError{"no input: give a frames CSV, or - for stdin"};
    if (const char* why = track::validate(o.sir)) throw UsageError{why};
    return o;
}

// A CSV of numbers with one header line and a fixed column count.
class NumberCsv {
public:
    NumberCsv(std::FILE* f, std::string name, std::size_t columns, std::string_view header_start)
        : f_(f), name_(std::move(name)), columns_(columns)
    {
        if (!next_line()) throw UsageError{name_ + ": empty (expected a header line)"};
        std::size_t cols = 1;
        for (char c : line_) cols += c == ',';
        if (line_.rfind(header_start, 0) != 0 || cols != columns_)
            throw UsageError{name_ + " line 1: expected a header of " + std::to_string(columns_) + " columns starting '" +
                             std::string(header_start) + "', found " + std::to_string(cols) + " columns"};
    }

    bool row(std::span<double> out)
    {
        do {
            if (!next_line()) return false;
        } while (line_.empty());
        const char* p = line_.data();
        const char* end = p + line_.size();
        std::size_t k = 0;
        while (true) {
            const char* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
            const char* stop = comma ? comma : end;
            const char* a = p;
            const char* b = stop;
            while (a < b && (*a == ' ' || *a == '\t')) ++a;
            while (b > a && (b[-1] == ' ' || b[-1] == '\t')) --b;
            if (k < columns_) {
                double v = 0.0;
                const auto r = std::from_chars(a, b, v);
                if (r.ec != std::errc() || r.ptr != b || a == b)
                    throw UsageError{where() + "column " + std::to_string(k + 1) + ": '" + std::string(a, b) +
                                     "' is not a number"};
                out[k] = v;
            }
            ++k;
            if (!comma) break;
            p = comma + 1;
        }
        if (k != columns_)
            throw UsageError{where() + std::to_string(k) + " values, expected " + std::to_string(columns_)};
        return true;
    }
    long line() const { return line_no_; }

private:
    std::string where() const { return name_ + " line " + std::to_string(line_no_) + ": "; }
    bool next_line()
    {
        line_.clear();
        int c;
        bool any = false;
        while ((c = std::getc(f_)) != EOF) {
            any = true;
            if (c == '\n') break;
            line_.push_back(static_cast<char>(c));
        }
        if (std::ferror(f_)) throw std::runtime_error(name_ + ": read failed: " + std::strerror(errno));
        if (!line_.empty() && line_.back() == '\r') line_.pop_back();
        if (any) ++line_no_;
        return any;
    }
    std::FILE* f_;
    std::string name_;
    std::size_t columns_;
    std::string line_;
    long line_no_ = 0;
};

struct FeetRow {
    double t = 0.0;
    std::array<double, 2> x{}, y{}, theta{};
    std::array<bool, 2> contact{};
};

void put(std::string& s, double v, int decimals)
{
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v + 0.0, std::chars_format::fixed, decimals);
    s.append(buf, r.ptr);
}

struct Closer {
    std::FILE* f;
    ~Closer() { close_file(f); }
};

// Seed Table 3.1 and the labelling and contact scores of `est` against `truth` (row by
// row; the shorter decides).
void score(const std::vector<FeetRow>& est, const std::vector<FeetRow>& truth, double rate_hz)
{
    const std::size_t n = std::min(est.size(), truth.size());
    if (n == 0) {
        std::fprintf(stderr, "niw track: no frames to score\n");
        return;
    }
    const int shift = static_cast<int>(std::lround(0.5 * rate_hz));  // 10 samples at 20 Hz
    // [foot][0 no contact, 1 contact, 2 all]: sums of squared error and counts.
    double se[2][3] = {}, sw[2][3] = {};
    long count[2][3] = {};
    long labels_ok = 0, contact_ok = 0;
    const auto dist2 = [](const FeetRow& a, int fa, const FeetRow& b, int fb) {
        const double dx = a.x[fa] - b.x[fb], dy = a.y[fa] - b.y[fb];
        return dx * dx + dy * dy;
    };
    for (std::size_t t = 0; t < n; ++t) {
        const FeetRow& e = est[t];
        const FeetRow& g = truth[t];
        if (dist2(e, 0, g, 0) + dist2(e, 1, g, 1) <= dist2(e, 0, g, 1) + dist2(e, 1, g, 0)) ++labels_ok;
        for (int f = 0; f < 2; ++f) {
            contact_ok += e.contact[f] == g.contact[f];
            const double d2 = dist2(e, f, g, f);
            double best = d2;
            const long lo = std::max<long>(0, static_cast<long>(t) - shift);
            const long hi = std::min<long>(static_cast<long>(n) - 1, static_cast<long>(t) + shift);
            for (long s = lo; s <= hi; ++s) best = std::min(best, dist2(e, f, truth[static_cast<std::size_t>(s)], f));
            for (int k : {g.contact[f] ? 1 : 0, 2}) {
                se[f][k] += d2;
                sw[f][k] += best;
                ++count[f][k];
            }
        }
    }
    const auto rms = [&](double s, long c) { return c > 0 ? std::sqrt(s / static_cast<double>(c)) : NAN; };
    std::fprintf(stderr, "Foot                  Error (m)  Windowed error (m)   frames\n");
    const char* kind[3] = {"no contact", "contact", "all"};
    for (int k = 0; k < 3; ++k) {
        const double er = rms(se[1][k], count[1][k]), el = rms(se[0][k], count[0][k]);
        const double wr = rms(sw[1][k], count[1][k]), wl = rms(sw[0][k], count[0][k]);
        std::fprintf(stderr, "Right (%s)%*s %9.4f  %18.4f   %6ld\n", kind[k], 14 - static_cast<int>(std::strlen(kind[k])), "", er, wr, count[1][k]);
        std::fprintf(stderr, "Left (%s)%*s %9.4f  %18.4f   %6ld\n", kind[k], 15 - static_cast<int>(std::strlen(kind[k])), "", el, wl, count[0][k]);
        std::fprintf(stderr, "Average (%s)%*s %9.4f  %18.4f\n", kind[k], 12 - static_cast<int>(std::strlen(kind[k])), "", (er + el) / 2.0, (wr + wl) / 2.0);
    }
    std::fprintf(stderr, "left/right labels right in %.1f%% of frames (%ld of %zu)\n", 100.0 * labels_ok / n, labels_ok, n);
    std::fprintf(stderr, "contact state right in %.1f%% of foot-frames (%ld of %zu)\n", 100.0 * contact_ok / (2.0 * n),
                 contact_ok, 2 * n);
    std::fprintf(stderr, "(windowed: best match within +-%d samples; rate %g Hz)\n", shift, rate_hz);
}

}  // namespace

int track(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    const floor::Geometry g = floor::niw_floor();
    std::FILE* in = open_input(o.in);
    Closer close_in{in};
    NumberCsv frames(in, o.in == "-" ? std::string("stdin") : o.in, static_cast<std::size_t>(g.sensors() + 1), "t,");

    std::vector<FeetRow> truth;
    if (!o.truth.empty()) {
        std::FILE* tf = open_input(o.truth);
        Closer close_truth{tf};
        NumberCsv tr(tf, o.truth, 9, "t,");
        std::array<double, 9> v{};
        while (tr.row(v)) {
            FeetRow r;
            r.t = v[0];
            for (int f = 0; f < 2; ++f) {
                r.x[f] = v[1 + 4 * f];
                r.y[f] = v[2 + 4 * f];
                r.theta[f] = v[3 + 4 * f];
                r.contact[f] = v[4 + 4 * f] != 0.0;
            }
            truth.push_back(r);
        }
    }

    track::InitialPose init = o.init;
    track::SirTracker tracker(g, o.sir, init);
    std::FILE* out = open_output(o.out);
    Closer close_out{out};
    std::fputs("t,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact\n", out);

    std::vector<double> row(static_cast<std::size_t>(g.sensors() + 1));
    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    std::vector<FeetRow> est;
    long skipped = 0;
    double t_first = 0.0, t_last = 0.0;
    // Before the first loaded frame: the starting pose, feet stance/2 either side.
    track::Estimate current;
    for (int f = 0; f < 2; ++f) {
        const double side = f == 0 ? 1.0 : -1.0, half = init.stance_m / 2.0;
        current.feet[f] = {init.x_m - side * std::sin(init.theta_rad) * half,
                           init.y_m + side * std::cos(init.theta_rad) * half, init.theta_rad, false};
    }
    std::string line;
    while (frames.row(row)) {
        for (std::size_t i = 0; i < frame.size(); ++i) {
            if (!std::isfinite(row[i + 1]))
                throw UsageError{(o.in == "-" ? std::string("stdin") : o.in) + " line " + std::to_string(frames.line()) +
                                 ": a value that is not finite"};
            frame[i] = static_cast<float>(row[i + 1]);
        }
        const track::FrameStatus s = tracker.update(row[0], frame);
        if (s == track::FrameStatus::ok) current = tracker.estimate();
        else if (s != track::FrameStatus::waiting) ++skipped;
        if (est.empty()) t_first = row[0];
        t_last = row[0];
        FeetRow r;
        r.t = row[0];
        line.clear();
        put(line, row[0], 6);
        for (int f = 0; f < 2; ++f) {
            const track::FootEstimate& e = current.feet[f];
            r.x[f] = e.x_m, r.y[f] = e.y_m, r.theta[f] = e.theta_rad, r.contact[f] = e.contact;
            line += ',';
            put(line, e.x_m, 6);
            line += ',';
            put(line, e.y_m, 6);
            line += ',';
            put(line, e.theta_rad, 6);
            line += e.contact ? ",1" : ",0";
        }
        line += '\n';
        std::fwrite(line.data(), 1, line.size(), out);
        est.push_back(r);
    }
    if (std::fflush(out) != 0 || std::ferror(out))
        throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) + "': " + std::strerror(errno));
    const double rate = est.size() > 1 && t_last > t_first ? (est.size() - 1) / (t_last - t_first) : 20.0;
    std::fprintf(stderr, "niw track: frames %zu, skipped %ld, particles %d, seed %llu\n", est.size(), skipped,
                 o.sir.particles, static_cast<unsigned long long>(o.sir.seed));
    if (!o.truth.empty()) {
        if (truth.size() != est.size())
            throw UsageError{o.truth + ": " + std::to_string(truth.size()) + " rows for " + std::to_string(est.size()) + " frames"};
        score(est, truth, rate);
    }
    return 0;
}

}  // namespace niw::cli
