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
#include "csv.hpp"
#include "niw/floor/filters.hpp"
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
                      left/right labelling accuracy and contact-state accuracy to stderr;
                      scored are the frames with the walker on the floor (a true foot in
                      contact); frames with nobody on it are counted apart
  --particles N       number of particles (default 200; 5000 with --improved)
  --seed S            random seed (default 1); the same seed gives the same output
  --heading RAD       heading of the starting pose (default 0: walking towards +x)
  --drift-sigma M     sigma_u = sigma_v of the swing foot's drift noise, metres per step
                      (default 0.003048)
  --roughen-sigma M   roughening of positions, metres (default 3.048e-5)
  --delta P           probability that the contact state stays in a step (default 0.55)
  --literal-gamma     Gamma exactly as printed in the seed (see niw/track/sir.hpp)
  --inverse-distance  corner forces by the seed's inverse-distance formula instead of
                      the tile's static equilibrium
  --improved          the improved filter, SirConfig::improved() (issue 4; niw/track/
                      sir.hpp): a walking cycle with a heel-to-toe rolling sole, a
                      likelihood on each tile's force and moments with the two loads
                      solved per particle, landings proposed where load appears, both
                      readings of which foot came first kept alive, on top of the earlier
                      switches below; 5000 particles unless --particles; options after it
                      change its settings
  --without NAME[,NAME...]
                      with --improved: that improvement off, to measure what it brings:
                      gait-model (the walking cycle; its dependants rolling-sole,
                      landing-proposal and label-groups go with it, and the swing is the
                      --gait one), rolling-sole (point feet), tile-likelihood (S^50 in its
                      place), landing-proposal, label-groups, limits, mean (the MAP
                      particle), restart, resampling (multinomial every frame)
  --gait              gait-aware swing: a foot in the air moves towards its landing, one
                      step (0.65 m) ahead of the foot on the floor along the heading
  --swing-time S      time constant of that approach (default 0.12 s)
  --swing-sigma M     noise of the swing per frame (default 0.02 m)
  --log-weights       weights as logarithms
  --systematic        systematic resampling when the effective sample size < N/2
  --limits            kinematic limits: feet at most 1 m apart, left -0.02..0.45 m left
                      of right across the heading
  --power K           weights use S^K (default 1, as in the seed)
  --reading-floor N   readings at or below N newtons count as 0 (default 0)
  --mean              the estimate is the cloud's weighted mean, not the MAP particle
  --restart S         after S seconds of an empty floor start afresh on the next step,
                      heading to the floor's centre (default 0: never)
  --footprint         extended footprint: H spreads each foot's load over a 0.26 x 0.10 m
                      sole along its heading instead of one point (not in --improved)
  --point-feet        the seed's point feet (turns --footprint off again)
  --sole-samples K    samples along the sole, times 2 across (default 4; 1 to 8)
  --exit-step         with --gait: off the floor the swing foot closes to beside the
                      other (the walker stops), instead of drifting; --no-exit-step: off
  --contact-stay P    probability that the contact state stays in a step, in place of
                      --delta (default 0: --delta's)
  --compare           with --truth: run the faithful and the improved filter (each with
                      its defaults and the other options given) and print their Table
                      3.1 side by side; the CSV is the one selected
  --filter            first pass each frame through the data server's filters with
                      [niw/floor]'s defaults (spike median of 3, re-zero of unloaded
                      sensors, noise gate 0.5 N), as patches/aggregator.pd does
  --plot FILE.png     with --truth: draw each foot's x and y over time, estimated (both
                      filters with --compare) against true, contact shaded, as seed Figure
                      3.7 (needs gnuplot)
  --help              this text

Bad input (a row without 145 values, a value that is not a number) gives a one-line
error naming the line and exit status 2. A frame with time not after the previous one's
is skipped (its row repeats the last estimate) and counted on stderr.
)";

struct Options {
    track::SirConfig sir;
    std::vector<std::string> without;  // --without: improvements to switch off
    track::InitialPose init;
    std::string in, out, truth;
    std::string plot;  // --plot: Figure 3.7 into this PNG
    bool particles_given = false;
    bool compare = false;
    bool filter = false;  // --filter: the data server's filters first
};

// The improved filter (SirConfig::improved()) or the seed's (SirConfig{}), keeping the run's
// seed and first step, and the particle count when --particles gave one.
void set_improvements(track::SirConfig& c, bool on, bool keep_particles)
{
    const track::SirConfig keep = c;
    c = on ? track::SirConfig::improved() : track::SirConfig{};
    c.seed = keep.seed;
    c.default_dt_s = keep.default_dt_s;
    if (keep_particles) c.particles = keep.particles;
}

bool any_improvement(const track::SirConfig& c)
{
    return c.gait_swing || c.log_weights || c.systematic_resampling || c.kinematic_limits || c.likelihood_power != 1.0 ||
           c.reading_floor_n != 0.0 || c.mean_estimate || c.restart_after_s != 0.0 || c.footprint || c.contact_stay != 0.0 ||
           c.exit_step || c.gait_model || c.rolling_sole || c.tile_likelihood || c.landing_proposal != 0.0 || c.label_groups;
}

// --without NAME: one improvement of the improved filter off.
void switch_off(track::SirConfig& c, const std::string& name)
{
    if (!c.gait_model)
        throw UsageError{"--without " + name + ": switches improvements of --improved off; give --improved first"};
    if (name == "gait-model") {
        c.gait_model = c.rolling_sole = c.label_groups = false;
        c.landing_proposal = 0.0;
    } else if (name == "rolling-sole") {
        c.rolling_sole = false;
    } else if (name == "tile-likelihood") {
        c.tile_likelihood = false;
    } else if (name == "landing-proposal") {
        c.landing_proposal = 0.0;
    } else if (name == "label-groups") {
        c.label_groups = false;
    } else if (name == "limits") {
        c.kinematic_limits = false;
    } else if (name == "mean") {
        c.mean_estimate = false;
    } else if (name == "restart") {
        c.restart_after_s = 0.0;
    } else if (name == "resampling") {
        c.systematic_resampling = false;
    } else {
        throw UsageError{"--without: '" + name +
                         "' is not one of gait-model, rolling-sole, tile-likelihood, landing-proposal, label-groups, "
                         "limits, mean, restart, resampling"};
    }
}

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
            o.particles_given = true;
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
        } else if (take_option(argc, argv, i, "--power", v)) {
            o.sir.likelihood_power = parse_number("--power", v);
        } else if (take_option(argc, argv, i, "--reading-floor", v)) {
            o.sir.reading_floor_n = parse_number("--reading-floor", v);
        } else if (take_option(argc, argv, i, "--swing-time", v)) {
            o.sir.swing_time_s = parse_number("--swing-time", v);
        } else if (take_option(argc, argv, i, "--swing-sigma", v)) {
            o.sir.swing_sigma_m = parse_number("--swing-sigma", v);
        } else if (take_option(argc, argv, i, "--restart", v)) {
            o.sir.restart_after_s = parse_number("--restart", v);
        } else if (take_option(argc, argv, i, "--contact-stay", v)) {
            o.sir.contact_stay = parse_number("--contact-stay", v);
        } else if (a == "--footprint") {
            o.sir.footprint = true;
        } else if (a == "--exit-step") {
            o.sir.exit_step = true;
        } else if (a == "--no-exit-step") {
            o.sir.exit_step = false;
        } else if (a == "--point-feet") {
            o.sir.footprint = false;
        } else if (take_option(argc, argv, i, "--sole-samples", v)) {
            const long n = parse_integer("--sole-samples", v);
            if (n < 1 || n > track::SirConfig::kMaxSoleSamples) throw UsageError{"--sole-samples: '" + v + "' is not 1 to 8"};
            o.sir.sole_samples = static_cast<int>(n);
        } else if (a == "--mean") {
            o.sir.mean_estimate = true;
        } else if (a == "--improved") {
            set_improvements(o.sir, true, o.particles_given);
        } else if (take_option(argc, argv, i, "--without", v)) {
            std::size_t from = 0;
            while (from <= v.size()) {
                const std::size_t comma = std::min(v.find(',', from), v.size());
                o.without.push_back(v.substr(from, comma - from));
                from = comma + 1;
            }
        } else if (a == "--gait") {
            o.sir.gait_swing = true;
        } else if (a == "--log-weights") {
            o.sir.log_weights = true;
        } else if (a == "--systematic") {
            o.sir.systematic_resampling = true;
        } else if (a == "--limits") {
            o.sir.kinematic_limits = true;
        } else if (a == "--filter") {
            o.filter = true;
        } else if (take_option(argc, argv, i, "--plot", v)) {
            o.plot = v;
        } else if (a == "--compare") {
            o.compare = true;
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else {
            take_input("track", a, o.in, have_in);
        }
    }
    for (const std::string& name : o.without) switch_off(o.sir, name);
    if (!have_in) throw UsageError{"no input: give a frames CSV, or - for stdin"};
    if (o.compare && o.truth.empty()) throw UsageError{"--compare: needs --truth"};
    if (!o.plot.empty() && o.truth.empty()) throw UsageError{"--plot: needs --truth"};
    if (const char* why = track::validate(o.sir)) throw UsageError{why};
    return o;
}

struct FeetRow {
    double t = 0.0;
    std::array<double, 2> x{}, y{}, theta{};
    std::array<bool, 2> contact{};
};


// Seed Table 3.1 and the labelling and contact scores of `est` against `truth` (row by
// row; the shorter decides). Only frames with the walker on the floor are scored: at
// least one true foot in contact (walking always has one; the seed's recordings were of
// pedestrians crossing the apparatus). Frames with nobody on the floor (the cross walk
// turns round beyond the floor's edge) leave nothing to observe; they are counted apart
// with their error, for information.
struct Scores {
    // [foot 0 left, 1 right][0 no contact, 1 contact, 2 all]: RMS error and windowed RMS.
    double rms[2][3] = {}, windowed[2][3] = {};
    long count[2][3] = {};
    long labels_ok = 0, contact_ok = 0, frames = 0;
    long swaps = 0;             // scored frames where the labels turn from right to wrong
    long off_floor = 0;         // frames not scored: no true foot in contact
    double off_floor_rms = NAN; // both feet, those frames
    int shift = 0;
};

Scores score(const std::vector<FeetRow>& est, const std::vector<FeetRow>& truth, double rate_hz)
{
    Scores r;
    const std::size_t n = std::min(est.size(), truth.size());
    r.shift = static_cast<int>(std::lround(0.5 * rate_hz));  // 10 samples at 20 Hz
    double se[2][3] = {}, sw[2][3] = {}, off = 0.0;
    const auto dist2 = [](const FeetRow& a, int fa, const FeetRow& b, int fb) {
        const double dx = a.x[fa] - b.x[fb], dy = a.y[fa] - b.y[fb];
        return dx * dx + dy * dy;
    };
    bool was_right = true;
    for (std::size_t t = 0; t < n; ++t) {
        const FeetRow& e = est[t];
        const FeetRow& g = truth[t];
        if (!g.contact[0] && !g.contact[1]) {
            ++r.off_floor;
            off += dist2(e, 0, g, 0) + dist2(e, 1, g, 1);
            continue;
        }
        ++r.frames;
        const bool right = dist2(e, 0, g, 0) + dist2(e, 1, g, 1) <= dist2(e, 0, g, 1) + dist2(e, 1, g, 0);
        r.labels_ok += right;
        r.swaps += was_right && !right;
        was_right = right;
        for (int f = 0; f < 2; ++f) {
            r.contact_ok += e.contact[f] == g.contact[f];
            const double d2 = dist2(e, f, g, f);
            double best = d2;
            const long lo = std::max<long>(0, static_cast<long>(t) - r.shift);
            const long hi = std::min<long>(static_cast<long>(n) - 1, static_cast<long>(t) + r.shift);
            for (long s = lo; s <= hi; ++s) best = std::min(best, dist2(e, f, truth[static_cast<std::size_t>(s)], f));
            for (int k : {g.contact[f] ? 1 : 0, 2}) {
                se[f][k] += d2;
                sw[f][k] += best;
                ++r.count[f][k];
            }
        }
    }
    if (r.off_floor > 0) r.off_floor_rms = std::sqrt(off / (2.0 * static_cast<double>(r.off_floor)));
    for (int f = 0; f < 2; ++f)
        for (int k = 0; k < 3; ++k) {
            const long c = r.count[f][k];
            r.rms[f][k] = c > 0 ? std::sqrt(se[f][k] / static_cast<double>(c)) : NAN;
            r.windowed[f][k] = c > 0 ? std::sqrt(sw[f][k] / static_cast<double>(c)) : NAN;
        }
    return r;
}

// Table 3.1's rows for one filter, or for two side by side (names over the columns).
void print_scores(const Scores* s, const char* const* names, int filters)
{
    if (s[0].frames == 0) {
        std::fprintf(stderr, "niw track: no frames to score\n");
        return;
    }
    if (filters == 1) {
        std::fprintf(stderr, "Foot                  Error (m)  Windowed error (m)   frames\n");
    } else {
        std::fprintf(stderr, "%-22s", "");
        for (int k = 0; k < filters; ++k) std::fprintf(stderr, " %-30s", names[k]);
        std::fprintf(stderr, "\nFoot                 ");
        for (int k = 0; k < filters; ++k) std::fprintf(stderr, " Error (m)  Windowed error (m) ");
        std::fprintf(stderr, "  frames\n");
    }
    const char* kind[3] = {"no contact", "contact", "all"};
    for (int k = 0; k < 3; ++k) {
        for (int row = 0; row < 3; ++row) {  // right, left, average
            static const char* const who[3] = {"Right", "Left", "Average"};
            char label[32];
            std::snprintf(label, sizeof label, "%s (%s)", who[row], kind[k]);
            std::fprintf(stderr, "%-21s", label);
            for (int m = 0; m < filters; ++m) {
                const double e = row == 2 ? (s[m].rms[1][k] + s[m].rms[0][k]) / 2.0 : s[m].rms[row == 0 ? 1 : 0][k];
                const double w =
                    row == 2 ? (s[m].windowed[1][k] + s[m].windowed[0][k]) / 2.0 : s[m].windowed[row == 0 ? 1 : 0][k];
                std::fprintf(stderr, " %9.4f  %18.4f ", e, w);
            }
            if (row < 2) std::fprintf(stderr, "  %6ld", s[0].count[row == 0 ? 1 : 0][k]);
            std::fprintf(stderr, "\n");
        }
    }
    const double n = static_cast<double>(s[0].frames);
    std::fprintf(stderr, "left/right labels right in");
    for (int m = 0; m < filters; ++m)
        std::fprintf(stderr, "%s %.1f%% of frames (%ld of %ld), swapped %ld times%s", m ? " |" : "",
                     100.0 * s[m].labels_ok / n, s[m].labels_ok, s[m].frames, s[m].swaps,
                     filters > 1 ? (m ? " improved" : " faithful") : "");
    std::fprintf(stderr, "\ncontact state right in");
    for (int m = 0; m < filters; ++m)
        std::fprintf(stderr, "%s %.1f%% of foot-frames (%ld of %ld)%s", m ? " |" : "", 100.0 * s[m].contact_ok / (2.0 * n),
                     s[m].contact_ok, 2 * s[m].frames, filters > 1 ? (m ? " improved" : " faithful") : "");
    std::fprintf(stderr, "\n(windowed: best match within +-%d samples; scored: the %ld frames with a foot on the floor",
                 s[0].shift, s[0].frames);
    if (s[0].off_floor > 0) {
        std::fprintf(stderr, "; not scored: %ld frames with the walker off the floor, error there", s[0].off_floor);
        for (int m = 0; m < filters; ++m) std::fprintf(stderr, "%s %.2f m", m ? " |" : "", s[m].off_floor_rms);
    }
    std::fprintf(stderr, ")\n");
}

// Seed Figure 3.7: each foot's x and y over time, estimated against true, the true contact
// domains shaded; drawn by gnuplot (pngcairo) into `path`. One or two estimates.
void plot(const std::string& path, const std::vector<FeetRow>& truth, const std::vector<FeetRow>* const* est,
          const char* const* names, int filters, const Scores* s)
{
    std::string g = "set terminal pngcairo size 1400,800 font 'sans,10'\nset output '" + path + "'\n$d << EOD\n";
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    const std::size_t n = truth.size();
    for (std::size_t t = 0; t < n; ++t) {
        append_number(g, truth[t].t, 4);
        for (int f = 0; f < 2; ++f) {
            for (double v : {truth[t].x[f], truth[t].y[f], truth[t].contact[f] ? 1.0 : 0.0}) g += ' ', append_number(g, v, 4);
            lo[0] = std::min(lo[0], truth[t].x[f]), hi[0] = std::max(hi[0], truth[t].x[f]);
            lo[1] = std::min(lo[1], truth[t].y[f]), hi[1] = std::max(hi[1], truth[t].y[f]);
        }
        for (int m = 0; m < filters; ++m)
            for (int f = 0; f < 2; ++f)
                for (double v : {(*est[m])[t].x[f], (*est[m])[t].y[f]}) g += ' ', append_number(g, v, 4);
        g += '\n';
    }
    g += "EOD\n";
    const double dt = n > 1 ? (truth.back().t - truth.front().t) / static_cast<double>(n - 1) : 0.05;
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "set multiplot layout 2,2 title 'niw track: estimated against true feet, as seed Figure 3.7 (shaded: "
                  "the true foot in contact; in the key: average RMS error over the frames with a foot on the floor)'\n"
                  "set xrange [%.3f:%.3f]\n",
                  n ? truth.front().t : 0.0, n ? truth.back().t : 1.0);
    g += buf;
    g += "set style fill transparent solid 0.18 noborder\nset key top left box opaque\nset grid\nset xlabel 'time (s)'\n";
    static const char* const colour[2] = {"#d62728", "#1f77b4"};
    for (int f = 0; f < 2; ++f)
        for (int axis = 0; axis < 2; ++axis) {
            const double a = lo[axis] - 0.3, b = hi[axis] + 0.3;
            std::snprintf(buf, sizeof buf, "set title '%s foot, %s'\nset ylabel '%s (m)'\nset yrange [%.3f:%.3f]\n",
                          f == 0 ? "left" : "right", axis == 0 ? "x" : "y", axis == 0 ? "x" : "y", a, b);
            g += buf;
            const int tc = 2 + 3 * f + axis, cc = 4 + 3 * f;  // columns of truth and contact
            std::snprintf(buf, sizeof buf,
                          "plot $d using 1:(%.3f):($1-%.5f):($1+%.5f):(%.3f):($%d>0?%.3f:%.3f) with boxxyerror lc rgb "
                          "'grey' notitle, $d using 1:%d with lines lw 2 lc rgb 'black' title 'true'",
                          a, dt / 2, dt / 2, a, cc, b, a, tc);
            g += buf;
            for (int m = 0; m < filters; ++m) {
                const int ec = 8 + 4 * m + 2 * f + axis;
                std::snprintf(buf, sizeof buf, ", $d using 1:%d with lines lw 1.5 lc rgb '%s' title '%s: %.2f m'", ec,
                              colour[m], names[m], (s[m].rms[0][2] + s[m].rms[1][2]) / 2.0);
                g += buf;
            }
            g += '\n';
        }
    g += "unset multiplot\n";
    std::FILE* p = popen("gnuplot 2>&1", "w");
    if (!p) throw std::runtime_error("--plot: cannot run gnuplot: " + std::string(std::strerror(errno)));
    std::fwrite(g.data(), 1, g.size(), p);
    const int status = pclose(p);
    if (status != 0) throw std::runtime_error("--plot: gnuplot failed drawing '" + path + "' (is gnuplot installed?)");
}

// Runs one filter over the frames: one row per frame (before the first loaded frame the
// starting pose with contact 0; a skipped frame repeats the last estimate).
std::vector<FeetRow> run_filter(const floor::Geometry& g, const track::SirConfig& c, const track::InitialPose& init,
                                const std::vector<double>& times, const std::vector<float>& frames, long& skipped)
{
    track::SirTracker tracker(g, c, init);
    const std::size_t m = static_cast<std::size_t>(g.sensors());
    track::Estimate current;
    for (int f = 0; f < 2; ++f) {
        const double side = f == 0 ? 1.0 : -1.0, half = init.stance_m / 2.0;
        current.feet[f] = {init.x_m - side * std::sin(init.theta_rad) * half,
                           init.y_m + side * std::cos(init.theta_rad) * half, init.theta_rad, false};
    }
    std::vector<FeetRow> est;
    est.reserve(times.size());
    skipped = 0;
    for (std::size_t n = 0; n < times.size(); ++n) {
        const track::FrameStatus s = tracker.update(times[n], std::span<const float>(frames.data() + n * m, m));
        if (s == track::FrameStatus::ok) current = tracker.estimate();
        else if (s != track::FrameStatus::waiting) ++skipped;
        FeetRow r;
        r.t = times[n];
        for (int f = 0; f < 2; ++f) {
            const track::FootEstimate& e = current.feet[f];
            r.x[f] = e.x_m, r.y[f] = e.y_m, r.theta[f] = e.theta_rad, r.contact[f] = e.contact;
        }
        est.push_back(r);
    }
    return est;
}

}  // namespace

int track(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    const floor::Geometry g = floor::niw_floor();
    std::FILE* in = open_input(o.in);
    FileCloser close_in{in};
    NumberCsv csv(in, o.in == "-" ? std::string("stdin") : o.in, static_cast<std::size_t>(g.sensors() + 1), "t,");

    std::vector<FeetRow> truth;
    if (!o.truth.empty()) {
        std::FILE* tf = open_input(o.truth);
        FileCloser close_truth{tf};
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

    const track::InitialPose init = o.init;
    const std::size_t m = static_cast<std::size_t>(g.sensors());
    std::vector<double> times, row(m + 1);
    std::vector<float> frames;
    while (csv.row(row)) {
        for (std::size_t i = 0; i < m; ++i) {
            if (!std::isfinite(row[i + 1]))
                throw UsageError{(o.in == "-" ? std::string("stdin") : o.in) + " line " + std::to_string(csv.line()) +
                                 ": a value that is not finite"};
            frames.push_back(static_cast<float>(row[i + 1]));
        }
        times.push_back(row[0]);
    }
    // The first frame's step: one frame period, as [niw/feet] takes it from its rate.
    Options run = o;
    if (times.size() > 1 && times[1] > times[0]) run.sir.default_dt_s = times[1] - times[0];
    if (o.filter && !times.empty()) {
        // The rate from the first two rows, as `niw contacts` takes it.
        floor::FilterConfig fc;
        fc.rate_hz = times.size() > 1 && times[1] > times[0] ? 1.0 / (times[1] - times[0]) : 100.0;
        if (const char* why = floor::validate(fc)) throw UsageError{std::string("--filter: ") + why};
        floor::FrameFilter filter(g.sensors(), fc);
        for (std::size_t n = 0; n < times.size(); ++n) filter.process(std::span<float>(frames.data() + n * m, m));
    }
    if (!o.truth.empty() && truth.size() != times.size())
        throw UsageError{o.truth + ": " + std::to_string(truth.size()) + " rows for " + std::to_string(times.size()) + " frames"};

    long skipped = 0;
    const std::vector<FeetRow> est = run_filter(g, run.sir, init, times, frames, skipped);
    std::FILE* out = open_output(o.out);
    FileCloser close_out{out};
    std::string line = "t,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact\n";
    for (const FeetRow& r : est) {
        append_number(line, r.t, 6);
        for (int f = 0; f < 2; ++f) {
            line += ',';
            append_number(line, r.x[f], 6);
            line += ',';
            append_number(line, r.y[f], 6);
            line += ',';
            append_number(line, r.theta[f], 6);
            line += r.contact[f] ? ",1" : ",0";
        }
        line += '\n';
        if (line.size() > 65536) {
            std::fwrite(line.data(), 1, line.size(), out);
            line.clear();
        }
    }
    std::fwrite(line.data(), 1, line.size(), out);
    if (std::fflush(out) != 0 || std::ferror(out))
        throw std::runtime_error("cannot write '" + (o.out.empty() ? std::string("-") : o.out) + "': " + std::strerror(errno));
    const double t_first = times.empty() ? 0.0 : times.front(), t_last = times.empty() ? 0.0 : times.back();
    const double rate = times.size() > 1 && t_last > t_first ? (times.size() - 1) / (t_last - t_first) : 20.0;
    const bool improved = any_improvement(o.sir);
    std::string without;
    for (const std::string& name : o.without) without += (without.empty() ? " without " : ", ") + name;
    std::fprintf(stderr, "niw track: frames %zu, skipped %ld, particles %d, seed %llu%s%s\n", est.size(), skipped,
                 o.sir.particles, static_cast<unsigned long long>(o.sir.seed), improved ? ", improved" : "",
                 without.c_str());
    if (!o.truth.empty()) {
        if (!o.compare) {
            const Scores s = score(est, truth, rate);
            print_scores(&s, nullptr, 1);
            const std::vector<FeetRow>* e[1] = {&est};
            const char* const names[1] = {improved ? "improved" : "faithful"};
            if (!o.plot.empty()) plot(o.plot, truth, e, names, 1, &s);
        } else {
            // The other filter: the same options with the improvements off, or all on.
            track::SirConfig faithful = run.sir, better = run.sir;
            set_improvements(faithful, false, o.particles_given);
            set_improvements(better, true, o.particles_given);
            long other_skipped = 0;
            const std::vector<FeetRow> other = run_filter(g, improved ? faithful : better, init, times, frames, other_skipped);
            const Scores s[2] = {score(improved ? other : est, truth, rate), score(improved ? est : other, truth, rate)};
            const char* const names[2] = {"faithful (Table 3.2)", "improved"};
            print_scores(s, names, 2);
            const std::vector<FeetRow>* e[2] = {improved ? &other : &est, improved ? &est : &other};
            const char* const short_names[2] = {"faithful", "improved"};
            if (!o.plot.empty()) plot(o.plot, truth, e, short_names, 2, s);
        }
    }
    return 0;
}

}  // namespace niw::cli
