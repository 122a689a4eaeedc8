// niw track: force frames (CSV t,s0..s143) -> feet (CSV t,left_x,left_y,left_theta,
// left_contact,right_x,...; docs/formats.md, the floor and the command line), one row per input frame, by the
// stance tracker (niw/track/stance.hpp) or the SIR particle filter of seed section 3
// (niw/track/sir.hpp). With --truth it scores the estimate as seed Table 3.1 does
// (track_score.cpp). This file is options, CSV in and out.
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
#include "niw/track/stance.hpp"
#include "track_score.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw track [options] FRAMES.csv

Tracks one pedestrian's feet on the NIW floor from force frames (CSV t,s0,...,s143 in
newtons, one header line; `niw sim floor` writes them) and writes one row per input frame:
t,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact
(midpoints in metres, headings in radians, contact 0 or 1).

By default the stance tracker (docs/tracking.md): the floor's contacts (as `niw contacts`
finds them) are the stances; which foot made each is weighed over the 32 likeliest
labellings; a stance's midpoint comes from its centre of pressure's heel-to-toe roll; a
foot in the air is carried towards its mirrored step. It assumes nothing about where the
walker goes: standing, turning on the spot, side and back steps, stopping, sliding. While
the floor carries load the feet are on it. With --smoothed it writes the fixed-lag
smoothed feet instead (each frame estimated with --lag seconds of what came after).
Until the floor first carries 50 N the rows repeat the starting pose with contact 0.

--seed-filter selects the seed's SIR filter with its Table 3.2 values: 200 particles,
initial noise 4.572 cm, roughening 0.003048 cm / rad, stance prior N(30.48 cm, 30.48 cm),
angle prior N(0, pi/2), drift noise 0.3048 cm and 0.003048 rad, gamma 0.9, alpha 0.55,
delta 0.55 (the MAP particle's feet); --improved the improved SIR filter. The options
from --particles to --contact-stay below are the SIR filters' (they need one of them).

  FRAMES.csv          the frames; - for stdin
  -o OUT              write the feet CSV to OUT (default: stdout)
  --seed-filter       the seed's SIR filter (Table 3.2)
  --tracker NAME      stance (default), seed (= --seed-filter) or improved (= --improved)
  --smoothed          stance tracker: write the fixed-lag smoothed feet (one row per frame,
                      the same columns; the last frames with what the stream left)
  --lag S             the smoother's lag in seconds, 0 to 2 (default 0.5)
  --ablate NAME[,NAME...]
                      stance tracker: one part swapped for its plain form, to measure
                      what it brings: labellings (1 labelling kept: greedy), heel-anchor
                      (the centre of pressure as the midpoint), swing-prediction (a foot
                      in the air held where it lifted), heading (no roll or step
                      direction weighed against a labelling's heading), side (no left-of-
                      right test)
  --truth T.csv       ground-truth feet (same columns, one row per frame, as `niw sim
                      floor --truth` writes): print the RMS position errors of seed Table
                      3.1 (per foot, frames with and without true contact, all frames;
                      windowed: the best match within +-0.5 s, 10 samples at 20 Hz),
                      left/right labelling accuracy and contact-state accuracy to stderr;
                      scored are the frames with the walker on the floor (a true foot in
                      contact); frames with nobody on it are counted apart. Then one
                      `targets NAME:` line per filter with the figures of
                      docs/tracking.md: RMS over feet in contact and over all feet
                      (before the second footfall with the nearer labelling), frames
                      with wrong labels from the second footfall on, contact state,
                      frames with an estimate off the floor while it carries load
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
  --improved          the improved filter, SirConfig::improved() (niw/track/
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
  --sir-part PART=NAME
                      a SIR filter with one of its parts swapped (niw/track/
                      sir_parts.hpp), an ablation: motion=seed|gait, observation=
                      similarity|tiles, resampler=multinomial|systematic|grouped,
                      estimator=map|mean|groups (repeatable); the parts a part needs are
                      refused in one line when missing (e.g. groups needs the gait motion)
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
  --compare           with --truth: run the stance tracker (causal and smoothed), the
                      faithful and the improved SIR filter (each with its defaults and
                      the other options given) and print their Table 3.1 side by side;
                      the CSV is the one selected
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
    track::TrackerKind kind = track::TrackerKind::stance;
    double lag_s = -1.0;   // --lag
    bool smoothed = false; // --smoothed
    std::string sir_option;  // the first SIR-only option given (refused with the stance tracker)
    track::StanceConfig stance;  // --lag, --ablate
    std::string ablated;
    track::SirConfig sir;
    std::vector<std::string> without;  // --without: improvements to switch off
    std::vector<std::string> sir_parts;  // --sir-part: PART=NAME swaps
    track::InitialPose init;
    std::string in, out, truth;
    std::string plot;  // --plot: Figure 3.7 into this PNG
    bool particles_given = false;
    bool compare = false;
    bool filter = false;  // --filter: the data server's filters first
};

// The parts of a SIR filter with config c: those its switches name, then --sir-part's swaps.
track::SirParts sir_parts_of(const Options& o, const track::SirConfig& c)
{
    track::SirParts parts = track::parts_of(c);
    const char* why = nullptr;
    for (const std::string& a : o.sir_parts) track::parse_part(a, parts, why);  // (checked as read)
    return parts;
}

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
    static const char* const kSirOptions[] = {
        "--particles", "--seed", "--heading", "--drift-sigma", "--roughen-sigma", "--delta", "--literal-gamma",
        "--inverse-distance", "--power", "--reading-floor", "--swing-time", "--swing-sigma", "--restart",
        "--contact-stay", "--footprint", "--exit-step", "--no-exit-step", "--point-feet", "--sole-samples", "--mean",
        "--without", "--gait", "--log-weights", "--systematic", "--limits"};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        for (const char* name : kSirOptions)
            if (o.sir_option.empty() && a.substr(0, a.find('=')) == name) o.sir_option = name;
        if (a == "--seed-filter") {
            o.kind = track::TrackerKind::seed;
        } else if (take_option(argc, argv, i, "--tracker", v)) {
            if (!track::parse_tracker(v, o.kind)) throw UsageError{"--tracker: '" + v + "' is not stance, seed or improved"};
            if (o.kind == track::TrackerKind::improved) set_improvements(o.sir, true, o.particles_given);
        } else if (take_option(argc, argv, i, "--ablate", v)) {
            std::size_t from = 0;
            while (from <= v.size()) {
                const std::size_t comma = std::min(v.find(',', from), v.size());
                const std::string name = v.substr(from, comma - from);
                if (name == "labellings") o.stance.hypotheses = 1;
                else if (name == "heel-anchor") o.stance.heel_anchor = false;
                else if (name == "swing-prediction") o.stance.swing_prediction = false;
                else if (name == "heading") o.stance.heading_weight = o.stance.step_weight = 0.0;
                else if (name == "side") o.stance.side_sigma_m = o.stance.roll_heading_sigma_rad = o.stance.psi_heading_sigma_rad = 1e9;
                else
                    throw UsageError{"--ablate: '" + name + "' is not labellings, heel-anchor, swing-prediction, heading or side"};
                o.ablated += (o.ablated.empty() ? "" : ", ") + name;
                from = comma + 1;
            }
        } else if (a == "--smoothed") {
            o.smoothed = true;
        } else if (take_option(argc, argv, i, "--lag", v)) {
            o.lag_s = parse_number("--lag", v);
            if (!(o.lag_s >= 0 && o.lag_s <= track::StanceConfig::max_lag_s))
                throw UsageError{"--lag: '" + v + "' is not 0 to 2 seconds"};
        } else if (take_option(argc, argv, i, "--particles", v)) {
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
            o.kind = track::TrackerKind::improved;
            set_improvements(o.sir, true, o.particles_given);
        } else if (take_option(argc, argv, i, "--without", v)) {
            std::size_t from = 0;
            while (from <= v.size()) {
                const std::size_t comma = std::min(v.find(',', from), v.size());
                o.without.push_back(v.substr(from, comma - from));
                from = comma + 1;
            }
        } else if (take_option(argc, argv, i, "--sir-part", v)) {
            track::SirParts probe;
            const char* why = nullptr;
            if (!track::parse_part(v, probe, why)) throw UsageError{"--sir-part: '" + v + "': " + why};
            o.sir_parts.push_back(v);
            if (o.sir_option.empty()) o.sir_option = "--sir-part";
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
    const bool sir = o.kind != track::TrackerKind::stance;
    if (!sir && !o.compare && !o.sir_option.empty())
        throw UsageError{o.sir_option + ": an option of the SIR filters; give --seed-filter or --improved first"};
    if (sir && !o.ablated.empty()) throw UsageError{"--ablate: the stance tracker's parts (not the SIR filters')"};
    if (o.lag_s >= 0) o.stance.lag_s = o.lag_s;
    if (sir && (o.smoothed || o.lag_s >= 0))
        throw UsageError{std::string(o.smoothed ? "--smoothed" : "--lag") + ": the stance tracker's smoother (the SIR filters have none)"};
    if (!have_in) throw UsageError{"no input: give a frames CSV, or - for stdin"};
    if (o.compare && o.truth.empty()) throw UsageError{"--compare: needs --truth"};
    if (!o.plot.empty() && o.truth.empty()) throw UsageError{"--plot: needs --truth"};
    if (const char* why = track::validate(o.sir)) throw UsageError{why};
    if (!o.sir_parts.empty() && sir)
        if (const char* why = track::validate(o.sir, sir_parts_of(o, o.sir))) throw UsageError{std::string("--sir-part: ") + why};
    return o;
}

// One tracker's rows, one per frame: causal, and smoothed when it has a smoother.
struct Run {
    std::vector<FeetRow> causal, smoothed;
    long skipped = 0;
};

FeetRow row_of(double t, const track::Estimate& e)
{
    FeetRow r;
    r.t = t;
    for (int f = 0; f < 2; ++f) {
        const track::FootEstimate& k = e.feet[static_cast<std::size_t>(f)];
        r.x[f] = k.x_m, r.y[f] = k.y_m, r.theta[f] = k.theta_rad, r.contact[f] = k.contact;
    }
    return r;
}

// Runs one tracker over the frames: one row per frame (before the first loaded frame the
// starting pose with contact 0; a skipped frame repeats the last estimate). The smoothed
// rows: each frame's once the tracker is `lag` past it, the last ones from what came.
Run run_tracker(const floor::Geometry& g, const Options& o, const track::TrackerKind kind,
                const std::vector<double>& times, const std::vector<float>& frames)
{
    std::unique_ptr<track::FeetTracker> tracker;
    if (kind == track::TrackerKind::stance) {
        tracker = std::make_unique<track::StanceTracker>(g, o.stance);
    } else {
        track::SirConfig c = o.sir;
        set_improvements(c, kind == track::TrackerKind::improved, o.particles_given);
        if (kind == o.kind) c = o.sir;  // the selected filter keeps every option given
        // (--sir-part swaps the selected filter's parts; with --compare the other keeps its own)
        const track::SirParts parts = kind == o.kind ? sir_parts_of(o, c) : track::parts_of(c);
        tracker = std::make_unique<track::SirTracker>(g, c, parts, o.init);
    }
    const std::size_t m = static_cast<std::size_t>(g.sensors());
    track::Estimate current;
    const track::InitialPose& init = o.init;
    for (int f = 0; f < 2; ++f) {
        const double side = f == 0 ? 1.0 : -1.0, half = init.stance_m / 2.0;
        current.feet[static_cast<std::size_t>(f)] = {init.x_m - side * std::sin(init.theta_rad) * half,
                                                     init.y_m + side * std::cos(init.theta_rad) * half, init.theta_rad, false};
    }
    Run run;
    run.causal.reserve(times.size());
    const auto* stance = dynamic_cast<const track::StanceTracker*>(tracker.get());
    std::size_t next_smoothed = 0;  // the next frame whose smoothed row is due
    for (std::size_t n = 0; n < times.size(); ++n) {
        const track::FrameStatus s = tracker->update(times[n], std::span<const float>(frames.data() + n * m, m));
        if (s == track::FrameStatus::ok) current = tracker->estimate();
        else if (s != track::FrameStatus::waiting) ++run.skipped;
        run.causal.push_back(row_of(times[n], current));
        if (!stance) continue;
        track::Estimate e;
        double t = 0;
        if (!tracker->smoothed(e, t)) continue;
        // Frames before the smoother had any (the walker not on the floor yet): as causal.
        while (next_smoothed <= n && times[next_smoothed] < t - 1e-9) run.smoothed.push_back(run.causal[next_smoothed++]);
        if (next_smoothed <= n && std::fabs(times[next_smoothed] - t) <= 1e-9) run.smoothed.push_back(row_of(t, e)), ++next_smoothed;
    }
    if (stance) {  // the stream's last frames: smoothed with what there is
        for (; next_smoothed < times.size(); ++next_smoothed) {
            track::Estimate e;
            double t = 0;
            const long back = static_cast<long>(times.size() - 1 - next_smoothed);
            if (stance->smoothed_back(back, e, t)) run.smoothed.push_back(row_of(times[next_smoothed], e));
            else run.smoothed.push_back(run.causal[next_smoothed]);
        }
    }
    return run;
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

    const Run main_run = run_tracker(g, run, o.kind, times, frames);
    const std::vector<FeetRow>& est = o.smoothed ? main_run.smoothed : main_run.causal;
    const long skipped = main_run.skipped;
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
    const bool stance = o.kind == track::TrackerKind::stance;
    const bool improved = !stance && any_improvement(o.sir);
    std::string without;
    for (const std::string& name : o.without) without += (without.empty() ? " without " : ", ") + name;
    if (stance)
        std::fprintf(stderr, "niw track: frames %zu, skipped %ld, stance tracker%s, lag %g s%s%s\n", est.size(), skipped,
                     o.smoothed ? " (smoothed)" : "", o.stance.lag_s, o.ablated.empty() ? "" : ", ablated: ",
                     o.ablated.c_str());
    else
    {
        char parts[128];
        track::describe(sir_parts_of(o, o.sir), parts, sizeof parts);
        std::fprintf(stderr, "niw track: frames %zu, skipped %ld, particles %d, seed %llu%s%s, parts: %s\n", est.size(), skipped,
                     o.sir.particles, static_cast<unsigned long long>(o.sir.seed), improved ? ", improved" : "",
                     without.c_str(), parts);
    }
    if (!o.truth.empty()) {
        const char* const selected = stance ? (o.smoothed ? "stance smoothed" : "stance") : improved ? "improved" : "faithful";
        if (!o.compare) {
            const Scores s = score(est, truth, rate);
            print_scores(&s, nullptr, 1);
            const char* const names[1] = {selected};
            print_targets(&s, names, 1);
            const std::vector<FeetRow>* e[1] = {&est};
            if (!o.plot.empty()) plot(o.plot, truth, e, names, 1, &s);
        } else {
            // Every tracker side by side; the selected one's run is reused.
            const auto runs_of = [&](track::TrackerKind k) { return k == o.kind ? main_run : run_tracker(g, run, k, times, frames); };
            const Run st = runs_of(track::TrackerKind::stance), faithful = runs_of(track::TrackerKind::seed),
                      better = runs_of(track::TrackerKind::improved);
            const std::vector<FeetRow>* e[4] = {&faithful.causal, &better.causal, &st.causal, &st.smoothed};
            const Scores s[4] = {score(*e[0], truth, rate), score(*e[1], truth, rate), score(*e[2], truth, rate),
                                 score(*e[3], truth, rate)};
            const char* const names[4] = {"faithful (Table 3.2)", "improved", "stance", "stance smoothed"};
            print_scores(s, names, 4);
            print_targets(s, names, 4);
            const char* const short_names[4] = {"faithful", "improved", "stance", "stance smoothed"};
            if (!o.plot.empty()) plot(o.plot, truth, e, short_names, 4, s);
        }
    }
    return 0;
}

}  // namespace niw::cli
