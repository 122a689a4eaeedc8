// niw sim pavement: the acoustically sensitive pavement simulated (seed section
// 6): a footprint library (a tap at every tile corner) and walk recordings from eight
// accelerometers on a slab, with the steps' ground truth (docs/formats.md, the pavement and
// the command line). The physics is in dsp/include/niw/sim/pavement_slab.hpp, the scene in
// pavement_walk.hpp; this file is options and files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/pavement/wav.hpp"
#include "niw/sim/pavement_family.hpp"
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
  --library DIR       write a footprint library (docs/formats.md, the pavement): DIR/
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

Other slabs (docs/pavement-slabs.md):
  --slab NAME         a slab of the family instead of the seed's (its material, size,
                      outline, area, sensors and rate; --rate, --thickness, --loss-factor
                      and the plate options below still override); --list-slabs prints
                      the family (CSV: name,role,model,...; role dev or heldout)
  --model NAME        modal (the seed's slab, the default) or plate: a finite-difference
                      Kirchhoff plate on an irregular outline with a random stiffness and
                      density field, expansion joints and damping rising with frequency
                      (starting from the family's c8-plate-joint)
  --material NAME     concrete, asphalt or wood (Young's modulus, density, loss)
  --inhomogeneity X   plate: relative spread of stiffness and density (0 to 0.5)
  --joint X0,Y0,X1,Y1[,RATIO]
                      plate: an expansion joint along that segment, its bending
                      stiffness RATIO times the slab's (default 0.05; repeatable; the
                      first replaces the slab's own)
  --no-joints         plate: none
  --outline X,Y,...   plate: the slab's outline, a polygon of at least 3 corners
  --subgrade K        plate: Winkler subgrade modulus, N/m^3 (0: none)
  --max-hz F          plate: simulated band's top (default 1000)
  --sensors N         4 to 12 accelerometers ...
  --layout NAME       ... on an arc beyond the boundary (arc), around the area (around)
                      or in a row along the boundary (line)
  --sensor-radius M   the arc's radius, or the distance outside the area
With --slab or --model the walk is a tour unless --script says otherwise: lanes at the
boundary (from 1 m behind to 1 m beyond), along it (from 1 m beside to 1 m past), steps
inside and 0.1-1 m outside all round, and stretches of silence and of noise (--silence S,
--noise-stretch S, default 3 s each; --noise-level A m/s^2 rms below 150 Hz, default
0.005) with no steps; --steps defaults to 40, and the truth gains a column zone (inside,
beyond, behind, beside).
  --stretches F.csv   write the tour's stretches: t0,t1,kind (silence or noise)

Library variants (as real libraries come):
  --tap-at S          the tap's start in its file (default 0.2; 0: at sample 0, trimmed)
  --tap-seconds S     each file's length (default 1)
  --units NAME        g (default), volts (100 mV/g) or counts (a 24-bit ADC at +-10 V,
                      whole numbers); the walk's recording too
  --dc X              a DC offset on every channel (X in g, a different one per channel:
                      X (1 + c / 4), alternating sign); the walk too
  --clip N            clip the N largest samples of every tap file
  --scattered N       4 to 20 taps at scattered points of the area instead of the grid:
                      footprints.csv file,x,y (point_K.wav)
  --bad KIND          a library the localizer must refuse: silent-channel (one file's
                      middle channel all zeros) or differing-rates (one file at another
                      rate)

At the end one line on stderr: modes, steps (inside / outside), files written.
)";

struct Options {
    std::string library, out, truth, stretches;
    sim::WalkParams walk;
    sim::TapParams taps;
    sim::SlabParams slab;
    sim::NoiseParams noise;
    double rate_hz = 8000.0;
    double seconds = -1.0;
    std::uint64_t seed = 1;
    // Other slabs: the spec starts as the family's and takes the options given.
    bool family = false, tour = false, steps_given = false, script_given = false, list = false;
    bool rate_given = false, thickness_given = false, loss_given = false, no_joints = false;
    std::string slab_name, model, material, layout;
    std::optional<double> inhomogeneity, subgrade, max_hz, sensor_r;
    std::optional<int> sensors;
    std::vector<sim::PlateJoint> joints;
    std::vector<sim::Point2> outline;
    sim::SlabSpec spec;
    sim::TourParams tour_params;
    // Library variants.
    std::string units = "g", bad;
    double dc_g = 0.0;
    int clip = 0, scattered = 0;
};

sim::SlabSpec plate_start()
{
    return *sim::find_slab("c8-plate-joint");
}

std::vector<double> parse_numbers(const std::string& option, const std::string& v)
{
    std::vector<double> out;
    std::size_t a = 0;
    while (a <= v.size()) {
        const std::size_t b = std::min(v.find(',', a), v.size());
        out.push_back(parse_finite(option, v.substr(a, b - a)));
        a = b + 1;
    }
    return out;
}

sim::Shoe parse_shoe(const std::string& option, const std::string& v)
{
    if (v == "hard") return sim::Shoe::hard;
    if (v == "soft") return sim::Shoe::soft;
    throw UsageError{option + ": '" + v + "' is not hard or soft"};
}

bool parse_family_option(int argc, char** argv, int& i, Options& o);
void finish_family(Options& o);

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
            o.script_given = true;
            o.tour = v == "tour";
            if (!o.tour && !sim::parse_walk_script(v, o.walk.script))
                throw UsageError{"--script: '" + v + "' is not towards, along, random, mixed or tour"};
        } else if (take_option(argc, argv, i, "--steps", v)) {
            const long n = parse_integer("--steps", v);
            if (n < 0 || n > 100000) throw UsageError{"--steps: '" + v + "' is not 0 to 100000"};
            o.walk.steps = static_cast<int>(n);
            o.steps_given = true;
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
            o.rate_given = true;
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
            o.thickness_given = true;
            if (!(o.slab.thickness_m >= 0.02 && o.slab.thickness_m <= 0.5)) throw UsageError{"--thickness: '" + v + "' is not 0.02 to 0.5 m"};
        } else if (take_option(argc, argv, i, "--loss-factor", v)) {
            o.slab.loss_factor = parse_finite("--loss-factor", v);
            o.loss_given = true;
            if (!(o.slab.loss_factor >= 0.001 && o.slab.loss_factor <= 1)) throw UsageError{"--loss-factor: '" + v + "' is not 0.001 to 1"};
        } else if (parse_family_option(argc, argv, i, o)) {
        } else {
            throw UsageError{"unknown option or argument '" + a + "' (niw sim pavement --help)"};
        }
    }
    finish_family(o);
    if (o.list) return o;
    if (o.taps.lead_in_s >= o.taps.seconds) throw UsageError{"--tap-at: the tap must start before the file ends (--tap-seconds)"};
    if (o.library.empty() && o.out.empty()) throw UsageError{"nothing to write: give --library DIR and/or -o WALK.wav"};
    if (!o.truth.empty() && o.out.empty()) throw UsageError{"--truth: needs -o WALK.wav"};
    if (o.walk.steps == 0 && o.seconds < 0 && !o.out.empty()) throw UsageError{"--steps 0: give --seconds for the recording's length"};
    return o;
}

bool parse_family_option(int argc, char** argv, int& i, Options& o)
{
    std::string v;
    auto range = [&](const char* opt, double lo, double hi, const char* unit) {
        const double x = parse_finite(opt, v);
        if (!(x >= lo && x <= hi)) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "' is not %g to %g%s", lo, hi, unit);
            throw UsageError{std::string(opt) + ": '" + v + buf};
        }
        return x;
    };
    if (std::string(argv[i]) == "--list-slabs") {
        o.list = true;
    } else if (std::string(argv[i]) == "--no-joints") {
        o.no_joints = true;
    } else if (take_option(argc, argv, i, "--slab", v)) {
        if (!sim::find_slab(v)) throw UsageError{"--slab: no slab '" + v + "' (niw sim pavement --list-slabs)"};
        o.slab_name = v;
    } else if (take_option(argc, argv, i, "--model", v)) {
        if (v != "modal" && v != "plate") throw UsageError{"--model: '" + v + "' is not modal or plate"};
        o.model = v;
    } else if (take_option(argc, argv, i, "--material", v)) {
        if (v != "concrete" && v != "asphalt" && v != "wood") throw UsageError{"--material: '" + v + "' is not concrete, asphalt or wood"};
        o.material = v;
    } else if (take_option(argc, argv, i, "--inhomogeneity", v)) {
        o.inhomogeneity = range("--inhomogeneity", 0, 0.5, "");
    } else if (take_option(argc, argv, i, "--subgrade", v)) {
        o.subgrade = range("--subgrade", 0, 1e10, " N/m^3");
    } else if (take_option(argc, argv, i, "--max-hz", v)) {
        o.max_hz = range("--max-hz", 100, 5000, " Hz");
    } else if (take_option(argc, argv, i, "--sensor-radius", v)) {
        o.sensor_r = range("--sensor-radius", 0.05, 5, " m");
    } else if (take_option(argc, argv, i, "--sensors", v)) {
        o.sensors = static_cast<int>(range("--sensors", 4, 12, ""));
    } else if (take_option(argc, argv, i, "--layout", v)) {
        if (v != "arc" && v != "around" && v != "line") throw UsageError{"--layout: '" + v + "' is not arc, around or line"};
        o.layout = v;
    } else if (take_option(argc, argv, i, "--joint", v)) {
        const std::vector<double> x = parse_numbers("--joint", v);
        if ((x.size() != 4 && x.size() != 5) || (x.size() == 5 && !(x[4] > 0 && x[4] <= 1)))
            throw UsageError{"--joint: '" + v + "' is not X0,Y0,X1,Y1[,RATIO] (RATIO in (0, 1])"};
        o.joints.push_back({{x[0], x[1]}, {x[2], x[3]}, x.size() == 5 ? x[4] : 0.05});
    } else if (take_option(argc, argv, i, "--outline", v)) {
        const std::vector<double> x = parse_numbers("--outline", v);
        if (x.size() < 6 || x.size() % 2) throw UsageError{"--outline: '" + v + "' is not at least 3 corners X,Y,X,Y,..."};
        o.outline.clear();
        for (std::size_t k = 0; k < x.size(); k += 2) o.outline.push_back({x[k], x[k + 1]});
    } else if (take_option(argc, argv, i, "--stretches", v)) {
        o.stretches = v;
    } else if (take_option(argc, argv, i, "--silence", v)) {
        o.tour_params.silence_s = range("--silence", 0, 60, " s");
    } else if (take_option(argc, argv, i, "--noise-stretch", v)) {
        o.tour_params.noise_s = range("--noise-stretch", 0, 60, " s");
    } else if (take_option(argc, argv, i, "--noise-level", v)) {
        o.tour_params.noise_rms_m_s2 = range("--noise-level", 0, 10, " m/s^2");
    } else if (take_option(argc, argv, i, "--tap-at", v)) {
        o.taps.lead_in_s = range("--tap-at", 0, 60, " s");
    } else if (take_option(argc, argv, i, "--tap-seconds", v)) {
        o.taps.seconds = range("--tap-seconds", 0.05, 120, " s");
    } else if (take_option(argc, argv, i, "--units", v)) {
        if (v != "g" && v != "volts" && v != "counts") throw UsageError{"--units: '" + v + "' is not g, volts or counts"};
        o.units = v;
    } else if (take_option(argc, argv, i, "--dc", v)) {
        o.dc_g = range("--dc", -10, 10, " g");
    } else if (take_option(argc, argv, i, "--clip", v)) {
        o.clip = static_cast<int>(range("--clip", 0, 1000, " samples"));
    } else if (take_option(argc, argv, i, "--scattered", v)) {
        o.scattered = static_cast<int>(range("--scattered", 4, 20, " points"));
    } else if (take_option(argc, argv, i, "--bad", v)) {
        if (v != "silent-channel" && v != "differing-rates") throw UsageError{"--bad: '" + v + "' is not silent-channel or differing-rates"};
        o.bad = v;
    } else {
        return false;
    }
    return true;
}

// The slab the options describe: the family's (--slab), the plate's start (--model plate)
// or the seed's, with the options given laid over it.
void finish_family(Options& o)
{
    const bool plate_opts = o.inhomogeneity || o.subgrade || o.max_hz || !o.joints.empty() || o.no_joints || !o.outline.empty();
    o.family = !o.slab_name.empty() || !o.model.empty() || !o.material.empty() || o.sensors || !o.layout.empty() || o.sensor_r || plate_opts;
    if (!o.family) {
        if (o.tour) throw UsageError{"--script tour: needs --slab or --model"};
        if (!o.stretches.empty()) throw UsageError{"--stretches: needs --slab or --model (the tour)"};
        return;
    }
    o.spec = !o.slab_name.empty() ? *sim::find_slab(o.slab_name) : o.model == "plate" ? plate_start() : sim::slab_family().front();
    if (!o.slab_name.empty() && !o.model.empty() && o.model != sim::slab_model_name(o.spec.model))
        throw UsageError{"--model: slab " + o.slab_name + " is " + std::string(sim::slab_model_name(o.spec.model))};
    const bool plate = o.spec.model == sim::SlabModel::plate;
    if (plate_opts && !plate) throw UsageError{"--inhomogeneity, --joint, --outline, --subgrade, --max-hz: need the plate (--model plate)"};
    if (!o.material.empty()) {
        // The material's constants from a family slab of that material and model.
        for (const sim::SlabSpec& f : sim::slab_family())
            if (f.material == o.material && f.model == o.spec.model) {
                if (plate) {
                    o.spec.plate.youngs_pa = f.plate.youngs_pa, o.spec.plate.poisson = f.plate.poisson;
                    o.spec.plate.density_kg_m3 = f.plate.density_kg_m3, o.spec.plate.loss_factor = f.plate.loss_factor;
                    o.spec.plate.support_decay_per_s = f.plate.support_decay_per_s;
                } else {
                    o.spec.modal.youngs_pa = f.modal.youngs_pa, o.spec.modal.poisson = f.modal.poisson;
                    o.spec.modal.density_kg_m3 = f.modal.density_kg_m3, o.spec.modal.loss_factor = f.modal.loss_factor;
                    o.spec.modal.support_decay_per_s = f.modal.support_decay_per_s;
                }
                o.spec.material = o.material;
                break;
            }
    }
    if (o.thickness_given) (plate ? o.spec.plate.thickness_m : o.spec.modal.thickness_m) = o.slab.thickness_m;
    if (o.loss_given) (plate ? o.spec.plate.loss_factor : o.spec.modal.loss_factor) = o.slab.loss_factor;
    if (o.rate_given) {
        o.spec.rate_hz = o.rate_hz;
        if (!plate && o.spec.modal_max_hz > 0) o.spec.modal_max_hz = std::min(2500.0, 0.45 * o.rate_hz);
    }
    o.rate_hz = o.spec.rate_hz;
    if (o.inhomogeneity) o.spec.plate.inhomogeneity = *o.inhomogeneity;
    if (o.subgrade) o.spec.plate.subgrade_n_m3 = *o.subgrade;
    if (o.max_hz) o.spec.plate.max_hz = *o.max_hz;
    if (o.no_joints) o.spec.plate.joints.clear();
    if (!o.joints.empty()) o.spec.plate.joints = o.joints;
    if (!o.outline.empty()) o.spec.plate.outline = o.outline;
    if (o.sensors) o.spec.sensors = *o.sensors;
    if (o.sensor_r) o.spec.sensor_r_m = *o.sensor_r;
    if (!o.layout.empty())
        o.spec.layout = o.layout == "arc" ? sim::SensorLayout::arc : o.layout == "around" ? sim::SensorLayout::around : sim::SensorLayout::line;
    if (!o.script_given) o.tour = true;
    if (!o.steps_given) o.walk.steps = 40;
    if (!o.stretches.empty() && !o.tour) throw UsageError{"--stretches: needs the tour (--script tour)"};
}

void write_text(const std::string& path, const std::string& text)
{
    std::FILE* f = open_output(path);
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
    close_file(f);
    if (!ok) throw std::runtime_error("cannot write '" + path + "'");
}


// A recording as written: clipped (the N largest magnitudes, before the offset, as an
// ADC clips the signal), offset, in the units asked for.
std::vector<float> as_written(std::vector<float> x, int channels, const Options& o, int clip)
{
    if (clip > 0 && !x.empty()) {
        std::vector<float> mag(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) mag[i] = std::abs(x[i]);
        const std::size_t k = std::min(x.size() - 1, static_cast<std::size_t>(clip));
        std::nth_element(mag.begin(), mag.begin() + static_cast<long>(k), mag.end(), std::greater<float>());
        const float level = mag[k];
        for (float& v : x) v = std::clamp(v, -level, level);
    }
    const double scale = o.units == "volts" ? 0.1 : o.units == "counts" ? 0.1 * 8388608.0 / 10.0 : 1.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const int c = static_cast<int>(i % static_cast<std::size_t>(channels));
        const double dc = o.dc_g * (1.0 + c / 4.0) * (c % 2 ? -1.0 : 1.0);
        double v = (x[i] + dc) * scale;
        if (o.units == "counts") v = std::round(v);
        x[i] = static_cast<float>(v);
    }
    return x;
}

}  // namespace

int sim_pavement(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    if (o.list) {
        const std::string csv = sim::slab_family_csv();
        std::fwrite(csv.data(), 1, csv.size(), stdout);
        return 0;
    }
    sim::SlabSpec spec = o.spec;
    if (!o.family) {  // the seed's slab, as it always was
        spec = sim::slab_family().front();
        spec.modal = o.slab;
        spec.rate_hz = o.rate_hz;
    }
    const bool plate = spec.model == sim::SlabModel::plate;
    const sim::SimulatedSlab slab = [&] {
        try {
            return sim::SimulatedSlab(spec);
        } catch (const std::invalid_argument& e) {
            throw UsageError{std::string(e.what())};
        }
    }();
    const sim::PavementArea& area = spec.area;
    const int ch = static_cast<int>(slab.sensor_points().size());
    std::string summary = "niw sim pavement: " + slab.describe();
    if (o.family) summary += ", slab " + spec.name;

    // Everything to render, at once (the plate runs its grid once per sensor for all).
    std::vector<sim::SimulatedSlab::Recording> recs;
    std::vector<sim::Tap> taps;
    std::vector<sim::Point2> points;  // a scattered library's
    if (!o.library.empty()) {
        taps = sim::corner_taps(area, o.taps, o.seed);
        if (o.scattered > 0) {
            // The grid's taps' pulses and hand placement, moved to scattered points.
            points = sim::scattered_points(area, o.scattered, std::min(area.tile_w(), area.tile_d()), o.seed);
            taps.resize(points.size() * static_cast<std::size_t>(o.taps.takes));
            for (std::size_t k = 0; k < taps.size(); ++k) {
                const sim::Point2 at = area.corner(taps[k].row, taps[k].col), to = points[k / static_cast<std::size_t>(o.taps.takes)];
                taps[k].strike.x_m += to.x_m - at.x_m;
                taps[k].strike.y_m += to.y_m - at.y_m;
                taps[k].row = static_cast<int>(k / static_cast<std::size_t>(o.taps.takes));
                taps[k].take = static_cast<int>(k % static_cast<std::size_t>(o.taps.takes));
            }
        }
        std::uint64_t stream = 1;
        for (const sim::Tap& t : taps) recs.push_back({{t.strike}, o.taps.seconds, stream++, {}});
    }
    std::vector<sim::StepTruth> steps;
    std::vector<sim::Strike> strikes;
    sim::Tour tour;
    double seconds = 0.0;
    if (!o.out.empty()) {
        if (o.tour) {
            sim::TourParams tp = o.tour_params;
            tp.steps = o.walk.steps;
            tour = sim::tour_walk(slab, o.walk, tp, o.seed);
            steps = tour.steps;
        } else {
            // The scripts of the seed's scene; on the plate, steps off its outline dropped.
            sim::SlabParams bounds = spec.modal;
            if (plate) bounds.origin_x_m = bounds.origin_y_m = -1e3, bounds.length_x_m = bounds.length_y_m = 2e3;
            steps = sim::walk_steps(area, bounds, o.walk, o.seed);
            if (plate) std::erase_if(steps, [&](const sim::StepTruth& s) { return !slab.on_slab(s.x_m, s.y_m); });
        }
        strikes = sim::step_strikes(steps, o.walk, o.seed);
        seconds = o.seconds > 0 ? o.seconds : o.tour ? tour.seconds : (steps.empty() ? 1.0 : steps.back().t_s + o.walk.tail_s);
        recs.push_back({strikes, seconds, 0, tour.stretches});
    }
    const std::vector<std::vector<float>> rendered = [&] {
        try {
            return slab.render(recs, o.noise, o.seed);
        } catch (const std::invalid_argument& e) {
            throw UsageError{std::string(e.what())};
        }
    }();

    if (!o.library.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(o.library, ec);
        if (ec) throw UsageError{"--library: cannot create '" + o.library + "': " + ec.message()};
        std::string csv = points.empty() ? "file,row,col,x,y\n" : "file,x,y\n";
        const std::size_t odd_one = taps.size() / 2;  // the file --bad spoils
        for (std::size_t k = 0; k < taps.size(); ++k) {
            const sim::Tap& t = taps[k];
            const std::string take = t.take > 0 ? "_t" + std::to_string(t.take) : "";
            const std::string name =
                points.empty() ? "corner_" + std::to_string(t.row) + "_" + std::to_string(t.col) + take + ".wav" : "point_" + std::to_string(t.row) + take + ".wav";
            std::vector<float> rec = rendered[k];
            if (o.clip > 0 || o.dc_g != 0.0 || o.units != "g") rec = as_written(std::move(rec), ch, o, o.clip);
            double rate = o.rate_hz;
            if (k == odd_one && o.bad == "silent-channel")
                for (std::size_t f = 0; f < rec.size() / static_cast<std::size_t>(ch); ++f) rec[f * static_cast<std::size_t>(ch) + static_cast<std::size_t>(ch / 2)] = 0.0f;
            if (k == odd_one && o.bad == "differing-rates") rate = o.rate_hz * 2;
            pavement::write_wav(o.library + "/" + name, rate, ch, rec);
            char buf[160];
            if (points.empty()) {
                const sim::Point2 at = area.corner(t.row, t.col);
                std::snprintf(buf, sizeof buf, "%s,%d,%d,%.4f,%.4f\n", name.c_str(), t.row, t.col, at.x_m, at.y_m);
            } else {
                const sim::Point2 at = points[static_cast<std::size_t>(t.row)];
                std::snprintf(buf, sizeof buf, "%s,%.4f,%.4f\n", name.c_str(), at.x_m, at.y_m);
            }
            csv += buf;
        }
        write_text(o.library + "/footprints.csv", csv);
        summary += ", library " + o.library + " (" + std::to_string(taps.size()) + " taps)";
    }

    if (!o.out.empty()) {
        std::vector<float> rec = rendered.back();
        if (o.dc_g != 0.0 || o.units != "g") rec = as_written(std::move(rec), ch, o, 0);
        pavement::write_wav(o.out, o.rate_hz, ch, rec);
        int inside = 0, written = 0;
        std::string csv = o.family ? "t,x,y,inside,row,col,line,shoe,force,zone\n" : "t,x,y,inside,row,col,line,shoe,force\n";
        for (std::size_t i = 0; i < steps.size(); ++i) {
            const sim::StepTruth& s = steps[i];
            if (s.t_s >= seconds) continue;  // cut off by --seconds
            ++written;
            inside += s.inside;
            char buf[200];
            std::snprintf(buf, sizeof buf, "%.6f,%.4f,%.4f,%d,%d,%d,%d,%s,%.1f", s.t_s, s.x_m, s.y_m, s.inside ? 1 : 0, s.row, s.col,
                          s.row + 1, std::string(sim::shoe_name(s.shoe)).c_str(), strikes[i].pulse.peak_n);
            csv += buf;
            csv += o.family ? "," + std::string(sim::step_zone(area, s.x_m, s.y_m)) + "\n" : "\n";
        }
        if (!o.truth.empty()) write_text(o.truth, csv);
        if (!o.stretches.empty()) {
            std::string st = "t0,t1,kind\n";
            for (const auto& x : tour.stretches) {
                char buf[100];
                std::snprintf(buf, sizeof buf, "%.3f,%.3f,%s\n", x.t0_s, x.t1_s, x.rms_m_s2 > 0 ? "noise" : "silence");
                st += buf;
            }
            write_text(o.stretches, st);
        }
        char buf[200];
        std::snprintf(buf, sizeof buf, ", walk %s (%.1f s, %d steps: %d inside, %d outside)", o.out.c_str(), seconds, written, inside,
                      written - inside);
        summary += buf;
    }
    std::fprintf(stderr, "%s\n", summary.c_str());
    return 0;
}

}  // namespace niw::cli
