// niw locate: footsteps in a pavement recording located by time reversal against a
// footprint library (seed section 6; the formats in docs/pavement.md): CSV
// t,x,y,row,col,line,level,score, one row per step. The method is in
// dsp/include/niw/pavement/ (detector, library, localizer); this file is options, the
// recording, the CSV and, with --truth, the accuracy of the seed's four estimators.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "locate_cache.hpp"
#include "niw/io/text.hpp"
#include "niw/pavement/calibrate.hpp"
#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"
#include "niw/pavement/wav.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw locate --footprints DIR [options] REC.wav
       niw locate --footprints DIR --calibrate

Finds the footsteps in a recording of the pavement's accelerometers and locates each by
the time-reversal method of seed section 6: the window around each step is cross-
correlated (band-limited, normalised, peak over lags) with every footprint of the library
DIR, channel by channel, and each tile is scored from its four corners' footprints and
the sensors (seed 6.3). Writes one row per step:
t,x,y,row,col,line,level,score
(t the step's onset, s; x, y the step's position, m, interpolated from the scores of the
corners around the winning tile and kept inside it; row, col the tile; line = row + 1,
line 1 on the boundary; level the warning level of the line; score the tile's combined
correlation, 0 to 1). Steps outside the monitored area land on the nearest edge tile.
With a scattered library (file,x,y) x, y come from the best-matching points and row, col,
line and level are -1.

Whenever a library is loaded it is calibrated from its own taps (docs/pavement.md): the
band, lags, window, whitening, estimator and outside threshold are chosen by leaving each
corner (and each take) out and locating it with the rest; one line on stderr says what
was chosen and the cross-validated figures. An option given below fixes that setting.

  REC.wav             the recording: one channel per accelerometer, the footprints'
                      channels (any libsndfile format, any rate: footprints at another
                      rate are resampled to the recording's); - for stdin
  --footprints DIR    the footprint library: DIR/footprints.csv (file,row,col,x,y for a
                      grid of corners, or file,x,y for scattered points) and the WAVs it
                      names (docs/pavement.md)
  --calibrate         calibrate and report only (no REC.wav needed; with one, the same as
                      without this option)
  --no-calibrate      locate with the built-in defaults (those suit the simulated 12 cm
                      slab of `niw sim pavement` and 0.5-0.6 m tiles)
  --no-cache          calibrate afresh and keep nothing. Otherwise a calibration is kept
                      in $XDG_CACHE_HOME/niw (default ~/.cache/niw), keyed by the
                      library's contents, the rate and the options that steer it, and
                      the next run with the same ones takes it from there ("calibration:
                      from cache" on stderr); a changed WAV or footprints.csv misses it
  --outside-below X   a step whose best tile scores below X is outside the area and goes
                      to the nearest edge tile (0: never)
  --centre            x, y the winning tile's centre (the best point's, scattered)
  -o OUT              write the CSV to OUT (default: stdout)
  --estimator NAME    how a tile's score combines corners and sensors (seed 6.3):
                      median-of-corner-means (default; seed Figure 6.5: the median over
                      sensors of the mean over the tile's corners; also median-of-means),
                      median-of-corner-medians, mean-of-sensor-medians (the mean over
                      corners of the median over sensors; also mean-of-medians),
                      median-of-sensor-medians. A calibrated library weighs its
                      sensors by their own reliability and combines them by that
                      weighted mean instead of the median ("sensors weighted")
  --truth STEPS.csv   true steps (t,x,y first; more columns ignored: `niw sim pavement
                      --truth` writes them): print to stderr, for each of the four
                      estimators, inside the area the line exact, within one line and tile
                      exact rates, outside it the rate of steps on the nearest edge line
                      and tile, and overall recall and false steps (a detected step
                      matches a true one starting within -0.02 to +0.10 s of it)
  --confidence        append a column confidence (1 - runner-up / best tile score)
  --levels L1,L2,...  warning level of line 1, 2, ...; later lines 0 (default 3,3,2,2,1,1)

Correlation (chosen by the calibration; the built-in defaults in brackets):
  --band LO,HI        band in Hz (40,400)
  --max-lag S         lags searched either side, s (0.005)
  --signed            peak of NCC instead of |NCC|
  --whiten HZ         whiten the spectra (the channels' summed power smoothed over HZ)
                      before correlating (0: off)
Detection (the same settings cut the footprints' windows):
  --window N          samples per step window (4096; calibrated)
  --pre-trigger N     of them before the onset (default 256)
  --threshold R       short-term energy over the noise floor to trigger (default 20)
  --rise R            short-term over long-term energy to trigger (default 4)
  --refractory S      no second step sooner (default 0.25 s)
  --help              this text

Bad input (a library with differing rates or channels, a missing file, a hole in the
grid, a silent channel; a recording with other channels, or samples that are not
finite) gives a one-line error naming the file, channel or corner and a non-zero exit.
Taps at the first sample or late in a long file, any gain, DC offsets and a few clipped
samples are fine.
)";

struct Options {
    std::string footprints, in, out, truth;
    pavement::LibraryConfig lib;
    pavement::LocalizerConfig loc;
    pavement::CalibrationFixed fixed;
    bool confidence = false, calibrate_only = false, no_calibrate = false, no_cache = false;
};

std::vector<double> parse_list(const std::string& option, const std::string& v)
{
    std::vector<double> out;
    std::size_t start = 0;
    while (true) {
        const std::size_t comma = v.find(',', start);
        out.push_back(parse_finite(option, v.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

Options parse(int argc, char** argv)
{
    Options o;
    bool have_in = false;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--footprints", v)) {
            o.footprints = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "--estimator", v)) {
            const auto e = pavement::parse_estimator(v);
            if (!e)
                throw UsageError{"--estimator: '" + v +
                                 "' is not median-of-corner-means, median-of-corner-medians, mean-of-sensor-medians or "
                                 "median-of-sensor-medians"};
            o.loc.estimator = *e;
            o.fixed.estimator = true;
        } else if (a == "--confidence") {
            o.confidence = true;
        } else if (a == "--calibrate") {
            o.calibrate_only = true;
        } else if (a == "--no-calibrate") {
            o.no_calibrate = true;
        } else if (a == "--no-cache") {
            o.no_cache = true;
        } else if (a == "--centre") {
            o.loc.interpolate_position = false;
        } else if (take_option(argc, argv, i, "--outside-below", v)) {
            o.loc.outside_below = parse_finite("--outside-below", v);
            if (!(o.loc.outside_below >= 0 && o.loc.outside_below <= 1)) throw UsageError{"--outside-below: '" + v + "' is not 0 to 1"};
            o.fixed.outside = true;
        } else if (take_option(argc, argv, i, "--whiten", v)) {
            o.loc.whiten_hz = parse_finite("--whiten", v);
            if (!(o.loc.whiten_hz >= 0 && o.loc.whiten_hz <= 1000)) throw UsageError{"--whiten: '" + v + "' is not 0 to 1000 Hz"};
            o.fixed.whiten = true;
        } else if (a == "--signed") {
            o.loc.signed_peak = true;
        } else if (take_option(argc, argv, i, "--levels", v)) {
            o.loc.level_by_line.clear();
            for (double l : parse_list("--levels", v)) {
                if (l < 0 || l > 1000 || std::floor(l) != l) throw UsageError{"--levels: '" + v + "' must be whole numbers 0 to 1000"};
                o.loc.level_by_line.push_back(static_cast<int>(l));
            }
        } else if (take_option(argc, argv, i, "--band", v)) {
            const std::vector<double> b = parse_list("--band", v);
            if (b.size() != 2 || !(b[0] >= 0 && b[1] > b[0])) throw UsageError{"--band: '" + v + "' is not LO,HI with 0 <= LO < HI"};
            o.loc.band_lo_hz = b[0];
            o.loc.band_hi_hz = b[1];
            o.fixed.band = true;
        } else if (take_option(argc, argv, i, "--max-lag", v)) {
            o.lib.max_lag_s = parse_finite("--max-lag", v);
            if (!(o.lib.max_lag_s >= 0 && o.lib.max_lag_s <= 10)) throw UsageError{"--max-lag: '" + v + "' is not 0 to 10 s"};
            o.fixed.lag = true;
        } else if (take_option(argc, argv, i, "--window", v)) {
            const long n = parse_integer("--window", v);
            if (n < 16 || n > (1 << 20)) throw UsageError{"--window: '" + v + "' is not 16 to 1048576"};
            o.lib.detector.window = static_cast<int>(n);
            o.fixed.window = true;
        } else if (take_option(argc, argv, i, "--pre-trigger", v)) {
            const long n = parse_integer("--pre-trigger", v);
            if (n < 0 || n > (1 << 20)) throw UsageError{"--pre-trigger: '" + v + "' is not 0 to 1048576"};
            o.lib.detector.pre_trigger = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--threshold", v)) {
            o.lib.detector.threshold_ratio = parse_finite("--threshold", v);
        } else if (take_option(argc, argv, i, "--rise", v)) {
            o.lib.detector.rise_ratio = parse_finite("--rise", v);
        } else if (take_option(argc, argv, i, "--refractory", v)) {
            o.lib.detector.refractory_s = parse_finite("--refractory", v);
        } else {
            take_input("locate", a, o.in, have_in);
        }
    }
    if (o.footprints.empty()) throw UsageError{"no footprint library: give --footprints DIR"};
    if (!have_in && !o.calibrate_only) throw UsageError{"no recording: give REC.wav, or - for stdin"};
    if (o.calibrate_only && o.no_calibrate) throw UsageError{"--calibrate and --no-calibrate: one or the other"};
    if (have_in) o.calibrate_only = false;
    return o;
}

struct Located {
    double t = 0.0;
    pavement::StepEstimate e[4];  // by estimator, kEstimators order
};

struct TrueStep {
    double t = 0.0, x = 0.0, y = 0.0;
    bool inside = false;
    int row = 0, col = 0;
    int point = -1;  // scattered: the nearest point
};

int nearest_point(const pavement::FootprintLibrary& lib, double x, double y)
{
    int best = 0;
    for (int q = 1; q < lib.points(); ++q)
        if (std::hypot(lib.corner_x(q) - x, lib.corner_y(q) - y) < std::hypot(lib.corner_x(best) - x, lib.corner_y(best) - y)) best = q;
    return best;
}

double quantile(std::vector<double> v, double q)
{
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

// The tile a true step belongs to: the one whose corners' bounding box is nearest (0:
// containing it; ties by the distance to the centre).
void expected_tile(const pavement::FootprintLibrary& lib, TrueStep& s)
{
    if (lib.scattered()) {
        s.point = nearest_point(lib, s.x, s.y);
        s.inside = true;
        return;
    }
    double best_d = 1e300, best_c = 1e300;
    s.inside = false;
    for (int r = 0; r < lib.lines(); ++r)
        for (int c = 0; c < lib.tile_cols(); ++c) {
            double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
            for (int k : {lib.corner_index(r, c), lib.corner_index(r, c + 1), lib.corner_index(r + 1, c), lib.corner_index(r + 1, c + 1)}) {
                x0 = std::min(x0, lib.corner_x(k)), x1 = std::max(x1, lib.corner_x(k));
                y0 = std::min(y0, lib.corner_y(k)), y1 = std::max(y1, lib.corner_y(k));
            }
            const double dx = std::max({x0 - s.x, 0.0, s.x - x1}), dy = std::max({y0 - s.y, 0.0, s.y - y1});
            const double d = std::hypot(dx, dy), dc = std::hypot(s.x - (x0 + x1) / 2, s.y - (y0 + y1) / 2);
            if (d == 0.0) s.inside = true;
            if (d < best_d - 1e-12 || (std::fabs(d - best_d) <= 1e-12 && dc < best_c)) {
                best_d = d, best_c = dc;
                s.row = r, s.col = c;
            }
        }
}

std::vector<TrueStep> read_truth(const std::string& path, const pavement::FootprintLibrary& lib)
{
    std::string text, error;
    if (!io::read_file(path, text, error)) throw UsageError{"--truth: cannot read '" + path + "': " + error};
    io::LineReader lines(text);
    std::string_view line, f[3];
    std::vector<TrueStep> out;
    bool header = false;
    while (lines.next(line)) {
        if (io::trim(line).empty()) continue;
        if (!header) {
            if (io::split(line, ',', f) < 3 || f[0] != "t" || f[1] != "x" || f[2] != "y")
                throw UsageError{path + " line " + std::to_string(lines.number()) + ": the header must start t,x,y"};
            header = true;
            continue;
        }
        TrueStep s;
        if (io::split(line, ',', f) < 3 || !io::parse_double(f[0], s.t) || !io::parse_double(f[1], s.x) ||
            !io::parse_double(f[2], s.y) || !std::isfinite(s.t) || !std::isfinite(s.x) || !std::isfinite(s.y))
            throw UsageError{path + " line " + std::to_string(lines.number()) + ": t, x and y must be finite numbers"};
        expected_tile(lib, s);
        out.push_back(s);
    }
    return out;
}

// A scattered library: the best point and the position against the nearest point.
void score_points(const pavement::FootprintLibrary& lib, const std::vector<Located>& found, const std::vector<TrueStep>& truth,
                  const std::vector<int>& match, int sel)
{
    long n = 0, best_ok = 0, pos_ok = 0;
    std::vector<double> err;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        if (match[i] < 0) continue;
        const pavement::StepEstimate& e = found[static_cast<std::size_t>(match[i])].e[sel];
        ++n;
        best_ok += e.point == truth[i].point;
        pos_ok += nearest_point(lib, e.x_m, e.y_m) == truth[i].point;
        err.push_back(std::hypot(e.x_m - truth[i].x, e.y_m - truth[i].y));
    }
    std::fprintf(stderr,
                 "scattered library (%d points): best point the nearest %ld of %ld (%.1f%%), position nearest the nearest point %ld "
                 "of %ld; position error median %.1f cm, 90th percentile %.1f cm\n",
                 lib.points(), best_ok, n, n ? 100.0 * static_cast<double>(best_ok) / static_cast<double>(n) : 0.0, pos_ok, n,
                 100.0 * quantile(err, 0.5), 100.0 * quantile(err, 0.9));
}

// Accuracy against the truth, each estimator; printed to stderr.
void score(const pavement::FootprintLibrary& lib, const std::vector<Located>& found, const std::vector<TrueStep>& truth, int sel)
{
    std::vector<int> match(truth.size(), -1);
    std::vector<bool> used(found.size(), false);
    for (std::size_t i = 0; i < truth.size(); ++i)
        for (std::size_t j = 0; j < found.size(); ++j)
            if (!used[j] && found[j].t >= truth[i].t - 0.02 && found[j].t <= truth[i].t + 0.10) {
                match[i] = static_cast<int>(j);
                used[j] = true;
                break;
            }
    long inside = 0, outside = 0, matched = 0, in_m = 0, out_m = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        (truth[i].inside ? inside : outside)++;
        if (match[i] < 0) continue;
        ++matched;
        (truth[i].inside ? in_m : out_m)++;
    }
    const long false_steps = static_cast<long>(std::count(used.begin(), used.end(), false));
    const auto pct = [](long a, long b) { return b > 0 ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; };
    std::fprintf(stderr,
                 "niw locate: %zu true steps (%ld inside the area, %ld outside), %zu detected: recall %.1f%% (%ld of %zu), "
                 "false steps %ld\n",
                 truth.size(), inside, outside, found.size(), pct(matched, static_cast<long>(truth.size())), matched, truth.size(),
                 false_steps);
    if (lib.scattered()) {
        score_points(lib, found, truth, match, sel);
        return;
    }
    std::fprintf(stderr, "%-26s %12s %14s %11s %13s %12s %11s\n", "estimator", "line exact", "within 1 line", "tile exact",
                 "outside: line", "outside: tile", "mean score");
    for (int k = 0; k < 4; ++k) {
        long line_ok = 0, near_ok = 0, tile_ok = 0, out_line = 0, out_tile = 0;
        double sum = 0.0;
        for (std::size_t i = 0; i < truth.size(); ++i) {
            if (match[i] < 0) continue;
            const pavement::StepEstimate& e = found[static_cast<std::size_t>(match[i])].e[k];
            const TrueStep& s = truth[i];
            sum += e.score;
            if (s.inside) {
                line_ok += e.row == s.row;
                near_ok += std::abs(e.row - s.row) <= 1;
                tile_ok += e.row == s.row && e.col == s.col;
            } else {
                out_line += e.row == s.row;
                out_tile += e.row == s.row && e.col == s.col;
            }
        }
        std::fprintf(stderr, "%-26s %11.1f%% %13.1f%% %10.1f%% %12.1f%% %12.1f%% %11.3f\n",
                     std::string(pavement::estimator_name(pavement::kEstimators[k])).c_str(), pct(line_ok, in_m), pct(near_ok, in_m),
                     pct(tile_ok, in_m), pct(out_line, out_m), pct(out_tile, out_m), matched ? sum / static_cast<double>(matched) : 0.0);
    }
    std::fprintf(stderr, "(inside: %ld matched steps; outside: %ld, scored against the nearest edge tile)\n", in_m, out_m);
    std::vector<double> err, centre;
    for (std::size_t i = 0; i < truth.size(); ++i) {
        if (match[i] < 0 || !truth[i].inside) continue;
        const pavement::StepEstimate& e = found[static_cast<std::size_t>(match[i])].e[sel];
        err.push_back(std::hypot(e.x_m - truth[i].x, e.y_m - truth[i].y));
        centre.push_back(std::hypot(e.centre_x_m - truth[i].x, e.centre_y_m - truth[i].y));
    }
    std::fprintf(stderr,
                 "position inside (%s): error median %.1f cm, 90th percentile %.1f cm (the tile's centre: %.1f / %.1f cm)\n",
                 std::string(pavement::estimator_name(pavement::kEstimators[sel])).c_str(), 100.0 * quantile(err, 0.5),
                 100.0 * quantile(err, 0.9), 100.0 * quantile(centre, 0.5), 100.0 * quantile(centre, 0.9));
}

}  // namespace

int locate(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    Options o = parse(argc, argv);
    // The recording first: a library at another rate is resampled to the recording's.
    pavement::Audio rec;
    if (!o.calibrate_only) rec = pavement::read_audio(o.in);
    const std::string name = o.in == "-" ? "stdin" : o.in;
    auto lib = pavement::FootprintLibrary::load(o.footprints, o.lib, o.calibrate_only ? 0.0 : rec.rate_hz);
    if (const char* why = pavement::validate(o.loc, lib->rate_hz())) throw UsageError{why};
    if (lib->recorded_rate_hz() != lib->rate_hz())
        std::fprintf(stderr, "niw locate: the footprints resampled from %g Hz to the recording's %g Hz\n", lib->recorded_rate_hz(),
                     lib->rate_hz());
    const auto calibrate = [&] {
        const pavement::Calibration cal = calibrate_cached(lib, o.footprints, o.loc, o.fixed, !o.no_cache);
        std::fprintf(stderr, "niw locate: %s\n", cal.summary().c_str());
        lib = cal.calibrated;
        o.loc = cal.localizer;
    };
    if (o.calibrate_only) {
        calibrate();
        return 0;
    }

    if (rec.channels != lib->channels())
        throw UsageError{name + ": " + std::to_string(rec.channels) + " channels, but the footprints have " + std::to_string(lib->channels())};
    const std::size_t ch = static_cast<std::size_t>(rec.channels);
    for (std::size_t k = 0; k < rec.samples.size(); ++k)
        if (!std::isfinite(rec.samples[k]))
            throw UsageError{name + ": sample " + std::to_string(k / ch) + " of channel " + std::to_string(k % ch) + " is not finite"};

    std::vector<TrueStep> truth;
    if (!o.truth.empty()) truth = read_truth(o.truth, *lib);
    // Only once the inputs are known to be usable (a bad one gives its one line alone).
    if (!o.no_calibrate) calibrate();
    if (lib->clipped() > 0) std::fprintf(stderr, "niw locate: %zu clipped samples in the footprints (kept)\n", lib->clipped());
    pavement::Localizer loc(lib, o.loc);

    pavement::StepDetector det(rec.channels, rec.rate_hz, lib->config().detector);
    std::vector<Located> found;
    const auto drain = [&] {
        while (const pavement::StepWindow* w = det.front()) {
            loc.correlate(w->samples);
            Located l;
            l.t = static_cast<double>(w->onset) / rec.rate_hz;
            for (int k = 0; k < 4; ++k) l.e[k] = loc.estimate(pavement::kEstimators[k]);
            found.push_back(l);
            det.pop();
        }
    };
    const std::size_t block = 512 * ch;
    for (std::size_t at = 0; at < rec.samples.size(); at += block) {
        det.process_interleaved(std::span<const float>(rec.samples).subspan(at, std::min(block, rec.samples.size() - at)));
        drain();
    }
    det.finish();
    drain();

    int sel = 0;
    for (int k = 0; k < 4; ++k)
        if (pavement::kEstimators[k] == o.loc.estimator) sel = k;
    std::FILE* out = open_output(o.out);
    std::string csv = o.confidence ? "t,x,y,row,col,line,level,score,confidence\n" : "t,x,y,row,col,line,level,score\n";
    for (const Located& l : found) {
        const pavement::StepEstimate& e = l.e[sel];
        char buf[200];
        std::snprintf(buf, sizeof buf, "%.6f,%.4f,%.4f,%d,%d,%d,%d,%.6f", l.t, e.x_m + 0.0, e.y_m + 0.0, e.row, e.col, e.line, e.level,
                      e.score);
        csv += buf;
        if (o.confidence) {
            std::snprintf(buf, sizeof buf, ",%.6f", e.confidence);
            csv += buf;
        }
        csv += '\n';
    }
    const bool ok = std::fwrite(csv.data(), 1, csv.size(), out) == csv.size() && std::fflush(out) == 0 && !std::ferror(out);
    close_file(out);
    if (!ok) throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) + "': " + std::strerror(errno));
    if (det.dropped() > 0) std::fprintf(stderr, "niw locate: %llu steps dropped (windows in flight)\n", static_cast<unsigned long long>(det.dropped()));
    if (!o.truth.empty()) score(*lib, found, truth, sel);
    return 0;
}

}  // namespace niw::cli
