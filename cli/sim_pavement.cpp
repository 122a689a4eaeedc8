// niw sim pavement: the acoustically sensitive pavement simulated (issue 6; seed section
// 6): a footprint library (a tap at every tile corner) and walk recordings from eight
// accelerometers on a slab, with the steps' ground truth (CONTRACTS.md sections 3 and
// 4). The physics is in dsp/include/niw/sim/pavement_slab.hpp, the scene in
// pavement_walk.hpp; this file is options and files.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/pavement/wav.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "niw/sim/pavement_walk.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw sim pavement [--library DIR] [-o WALK.wav --truth STEPS.csv] [options]

Simulates the seed's acoustically sensitive pavement (section 6): a 12 cm concrete slab
(7.3 m x 6.5 m, simply supported edges; a Kirchhoff plate by modal synthesis: dispersive
bending waves, each mode damped, 60 dB down in ~0.5 s at 200 Hz and ~0.2 s at 1 kHz: a
reverberant cavity) under footsteps, heard by eight accelerometers placed as in seed
Figure 6.1: on an arc of 2 m about the monitored area's centre, just beyond the
boundary and beside line 1. The monitored area
is the seed's 2.5 m x 3 m in 6 lines of 0.5 m (line 1 on the boundary y = 0, the
forbidden side y < 0) and 4 columns of 0.625 m: a grid of 7 x 5 = 35 corners (the seed's
Figure 6.2 counts 32 sampling points, which no full grid of 6 lines has). Coordinates:
x along the boundary 0..2.5 m, y away from it 0..3 m.

Output (at least one of --library and -o):
  --library DIR       write a footprint library (CONTRACTS.md section 3): DIR/
                      footprints.csv (file,row,col,x,y) and one WAV per corner and take,
                      corner_ROW_COL.wav (corner_ROW_COL_tK.wav for takes K > 0): a heel
                      tap at the corner, 0.2 s in, 1 s long
  -o WALK.wav         a walk recording: 8 channels, one per accelerometer
  --truth STEPS.csv   its steps: t,x,y,inside,row,col,line,shoe,force (t the heel
                      strike's start, s; x, y in m; inside 1 in the area; row, col, line
                      the tile it belongs to: the containing one, or for a step outside
                      the nearest edge tile; shoe hard or soft; force the impact's peak, N)

Walk:
  --script NAME       towards: lanes straight at the boundary from 1 m behind line 6 to
                      one step beyond it; along: lanes along lines 1-3 from 1 m beside the
                      area to 1 m past it; random: steps anywhere in the area and up to
                      0.7 m around it; mixed: the three in turn (default)
  --steps N           number of steps (default 60; 0 with --seconds: noise only)
  --cadence N         steps per minute (default 105)
  --step-length M     default 0.6
  --shoes KIND        hard (leather: 6 ms impact and a click), soft (sneakers: 18 ms),
                      alternate: per lane (default)
  --variation X       step-to-step variation: 1 = placement 3 cm, timing 2%, force 15%,
                      impact duration 10% (default 1; 0: identical steps)
  --seconds S         recording length (default: the last step + 1 s)

Taps (--library):
  --takes N           takes per corner (default 1)
  --tap-shoe KIND     hard or soft (default hard)

Recording:
  --rate HZ           sample rate (default 8000; modes up to 0.45 x rate)
  --noise A           white sensor noise, m/s^2 rms per channel (default 0.001: a good
                      IEPE accelerometer; a step 2 m away peaks at ~0.05-0.5 m/s^2);
                      0: none. Samples are in g (1.0 = 9.80665 m/s^2), 32-bit float WAV
  --seed N            every random draw (default 1); the same options give the same bytes
  --thickness M       slab thickness (default 0.12)
  --loss-factor X     modal loss factor eta (default 0.01, concrete)

At the end one line on stderr: modes, steps (inside / outside), files written.
)";

struct Options {
    std::string library, out, truth;
    sim::WalkParams walk;
    sim::TapParams taps;
    sim::SlabParams slab;
    sim::NoiseParams noise;
    double rate_hz = 8000.0;
    double seconds = -1.0;
    std::uint64_t seed = 1;
};

sim::Shoe parse_shoe(const std::string& option, const std::string& v)
{
    if (v == "hard") return sim::Shoe::hard;
    if (v == "soft") return sim::Shoe::soft;
    throw UsageError{option + ": '" + v + "' is not hard or soft"};
}

Options parse(int argc, char** argv)
{
    Options o;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--library", v)) {
            o.library = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "--script", v)) {
            if (!sim::parse_walk_script(v, o.walk.script))
                throw UsageError{"--script: '" + v + "' is not towards, along, random or mixed"};
        } else if (take_option(argc, argv, i, "--steps", v)) {
            const long n = parse_integer("--steps", v);
            if (n < 0 || n > 100000) throw UsageError{"--steps: '" + v + "' is not 0 to 100000"};
            o.walk.steps = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--cadence", v)) {
            o.walk.cadence_steps_per_min = parse_finite("--cadence", v);
            if (!(o.walk.cadence_steps_per_min >= 10 && o.walk.cadence_steps_per_min <= 300))
                throw UsageError{"--cadence: '" + v + "' is not 10 to 300 steps per minute"};
        } else if (take_option(argc, argv, i, "--step-length", v)) {
            o.walk.step_length_m = parse_finite("--step-length", v);
            if (!(o.walk.step_length_m >= 0.2 && o.walk.step_length_m <= 1.5))
                throw UsageError{"--step-length: '" + v + "' is not 0.2 to 1.5 m"};
        } else if (take_option(argc, argv, i, "--shoes", v)) {
            if (v == "alternate") o.walk.shoes = sim::WalkParams::Shoes::alternate;
            else o.walk.shoes = parse_shoe("--shoes", v) == sim::Shoe::hard ? sim::WalkParams::Shoes::hard : sim::WalkParams::Shoes::soft;
        } else if (take_option(argc, argv, i, "--variation", v)) {
            o.walk.variation = parse_finite("--variation", v);
            if (!(o.walk.variation >= 0 && o.walk.variation <= 5)) throw UsageError{"--variation: '" + v + "' is not 0 to 5"};
            o.taps.variation = o.walk.variation;
        } else if (take_option(argc, argv, i, "--seconds", v)) {
            o.seconds = parse_finite("--seconds", v);
            if (!(o.seconds > 0 && o.seconds <= 3600)) throw UsageError{"--seconds: '" + v + "' is not > 0 and at most 3600"};
        } else if (take_option(argc, argv, i, "--takes", v)) {
            const long n = parse_integer("--takes", v);
            if (n < 1 || n > 20) throw UsageError{"--takes: '" + v + "' is not 1 to 20"};
            o.taps.takes = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--tap-shoe", v)) {
            o.taps.shoe = parse_shoe("--tap-shoe", v);
        } else if (take_option(argc, argv, i, "--rate", v)) {
            o.rate_hz = parse_finite("--rate", v);
            if (!(o.rate_hz >= 1000 && o.rate_hz <= 96000) || std::floor(o.rate_hz) != o.rate_hz)
                throw UsageError{"--rate: '" + v + "' is not a whole number of hertz, 1000 to 96000"};
        } else if (take_option(argc, argv, i, "--noise", v)) {
            o.noise.rms_m_s2 = parse_finite("--noise", v);
            if (!(o.noise.rms_m_s2 >= 0 && o.noise.rms_m_s2 <= 100)) throw UsageError{"--noise: '" + v + "' is not 0 to 100 m/s^2"};
        } else if (take_option(argc, argv, i, "--seed", v)) {
            const long n = parse_integer("--seed", v);
            if (n < 0) throw UsageError{"--seed: '" + v + "' is negative"};
            o.seed = static_cast<std::uint64_t>(n);
        } else if (take_option(argc, argv, i, "--thickness", v)) {
            o.slab.thickness_m = parse_finite("--thickness", v);
            if (!(o.slab.thickness_m >= 0.02 && o.slab.thickness_m <= 0.5)) throw UsageError{"--thickness: '" + v + "' is not 0.02 to 0.5 m"};
        } else if (take_option(argc, argv, i, "--loss-factor", v)) {
            o.slab.loss_factor = parse_finite("--loss-factor", v);
            if (!(o.slab.loss_factor >= 0.001 && o.slab.loss_factor <= 1)) throw UsageError{"--loss-factor: '" + v + "' is not 0.001 to 1"};
        } else {
            throw UsageError{"unknown option or argument '" + a + "' (niw sim pavement --help)"};
        }
    }
    if (o.library.empty() && o.out.empty()) throw UsageError{"nothing to write: give --library DIR and/or -o WALK.wav"};
    if (!o.truth.empty() && o.out.empty()) throw UsageError{"--truth: needs -o WALK.wav"};
    if (o.walk.steps == 0 && o.seconds < 0 && !o.out.empty()) throw UsageError{"--steps 0: give --seconds for the recording's length"};
    return o;
}

void write_text(const std::string& path, const std::string& text)
{
    std::FILE* f = open_output(path);
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
    close_file(f);
    if (!ok) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

int sim_pavement(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    const sim::PavementArea area;
    const std::vector<sim::Point2> sensors = sim::seed_sensors(area);
    const sim::PavementSlab slab(o.slab, sensors, o.rate_hz);
    const int ch = static_cast<int>(sensors.size());
    std::string summary = "niw sim pavement: " + std::to_string(slab.modes()) + " modes";

    if (!o.library.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.library, ec);
        if (ec) throw UsageError{"--library: cannot create '" + o.library + "': " + ec.message()};
        const std::vector<sim::Tap> taps = sim::corner_taps(area, o.taps, o.seed);
        std::string csv = "file,row,col,x,y\n";
        std::uint64_t stream = 1;
        for (const sim::Tap& t : taps) {
            const std::string name = "corner_" + std::to_string(t.row) + "_" + std::to_string(t.col) +
                                     (t.take > 0 ? "_t" + std::to_string(t.take) : "") + ".wav";
            const std::vector<float> rec = sim::render(slab, std::span<const sim::Strike>(&t.strike, 1), o.taps.seconds, o.noise, o.seed, stream++);
            pavement::write_wav(o.library + "/" + name, o.rate_hz, ch, rec);
            const sim::Point2 at = area.corner(t.row, t.col);
            char buf[160];
            std::snprintf(buf, sizeof buf, "%s,%d,%d,%.4f,%.4f\n", name.c_str(), t.row, t.col, at.x_m, at.y_m);
            csv += buf;
        }
        write_text(o.library + "/footprints.csv", csv);
        summary += ", library " + o.library + " (" + std::to_string(taps.size()) + " taps)";
    }

    if (!o.out.empty()) {
        const std::vector<sim::StepTruth> steps = sim::walk_steps(area, o.slab, o.walk, o.seed);
        const std::vector<sim::Strike> strikes = sim::step_strikes(steps, o.walk, o.seed);
        const double seconds = o.seconds > 0 ? o.seconds : (steps.empty() ? 1.0 : steps.back().t_s + o.walk.tail_s);
        const std::vector<float> rec = sim::render(slab, strikes, seconds, o.noise, o.seed, 0);
        pavement::write_wav(o.out, o.rate_hz, ch, rec);
        int inside = 0, written = 0;
        std::string csv = "t,x,y,inside,row,col,line,shoe,force\n";
        for (std::size_t i = 0; i < steps.size(); ++i) {
            const sim::StepTruth& s = steps[i];
            if (s.t_s >= seconds) continue;  // cut off by --seconds
            ++written;
            inside += s.inside;
            char buf[200];
            std::snprintf(buf, sizeof buf, "%.6f,%.4f,%.4f,%d,%d,%d,%d,%s,%.1f\n", s.t_s, s.x_m, s.y_m, s.inside ? 1 : 0, s.row, s.col,
                          s.row + 1, std::string(sim::shoe_name(s.shoe)).c_str(), strikes[i].pulse.peak_n);
            csv += buf;
        }
        if (!o.truth.empty()) write_text(o.truth, csv);
        char buf[200];
        std::snprintf(buf, sizeof buf, ", walk %s (%.1f s, %d steps: %d inside, %d outside)", o.out.c_str(), seconds, written, inside,
                      written - inside);
        summary += buf;
    }
    std::fprintf(stderr, "%s\n", summary.c_str());
    return 0;
}

}  // namespace niw::cli
