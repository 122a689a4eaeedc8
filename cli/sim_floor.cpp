// niw sim floor: people on the NIW floor -> the 144 corner sensors' force frames, as CSV
// with ground truth, or streamed as OSC over UDP in real time (docs/formats.md, the floor
// and the command line). The physics is in dsp/include/niw/sim/floor_walker.hpp.
#include <netdb.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/io/osc.hpp"
#include "niw/io/text.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/sim/mocap.hpp"
#include "niw/sim/scenario.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char* const kHelp = R"(usage: niw sim floor [--script NAME] [options]

Simulates people on the NIW floor (6 x 6 tiles of 0.3048 m, a force sensor under each
tile corner: 144 sensors, docs/formats.md, the floor) and writes the force frames the sensors
read, with ground truth, or streams them over UDP in real time. Each foot is a sole of
0.26 m x 0.10 m whose pressure rolls from heel to toe; it is integrated over each tile
(5 mm grid) and each tile's force reaches its four corners by static equilibrium.
Walking loads each foot with the double hump of gait (peaks ~1.1, valley ~0.75 body
weight; stance 62% of a stride); standing carries exactly m g; crouch and jump follow
F = m (g + z'') of the centre of mass. The same options and seed give the same frames.

Scripts (--script NAME, default cross):
  cross        walk straight across the middle along x, turn round 0.6 m beyond the
               edge (four steps on the spot), walk back; repeated
  diagonal     the same from corner to corner
  turn         walk in to the middle, turn round there in four steps, walk out; repeated
  stand        quiet standing with postural sway
  one-foot     every 6 s: stand 1 s, shift the weight onto the left foot (0.5 s), lift
               the right foot from 1.5 s to 5.5 s, put it down (0.5 s)
  crouch       every 4.5 s from 1 s: down 0.25 m in 0.7 s, hold 0.6 s, up in 0.8 s; the
               total force dips to ~0.7 then rises to ~1.3 m g going down, the reverse
               coming up
  jump         every 4 s from 1 s: a countermovement jump: push-off 0.85 s (dip to 0.4,
               peak ~2.3 m g, rising onto the toes), flight 0.35 s (no force, contacts
               0), landing (peak ~2.6 m g within 50 ms, forefoot first)
  two-walkers  two people crossing in opposite directions on lanes 0.45 m apart; the
               second has 0.8 x the mass, 1.06 x the cadence, 0.94 x the step length
  shift        standing with both feet down, every 8 s: shift the weight onto the left
               foot (85%, from 1 s, 0.6 s), over to the right (from 3.5 s, 1.2 s), back
               to the middle (from 6 s); the total force stays m g
Navigation (seed 2.1; `niw navigate`), feet facing +x 0.2 m apart, steps 0.4 s in the air:
  pivot        every 6 s at x = 0.76: stand 1.5 s; the left foot steps out one tile east
               and one north of the right (the pivot: 0.43 m at 45 degrees), stays 2 s,
               comes back
  slide        every 6 s at x = 0.76: stand 1.5 s; the left foot lands 0.5 m north of the
               right, rests 0.4 s, slides one tile east at 0.61 m/s and lifts while still
               moving (a flick), comes back
  tape         every 10 s: three steps east from x = 0.76 to 1.68 (beyond the magic tape,
               0.35 m from the edge), stand 3 s, four steps back
  arrow        every 6 s: standing among the classic interface's arrows (x = 0.46), the
               left foot presses the north arrow for 1.5 s
  slider       every 8 s: standing at x = 1.07, the right foot lands on the zoom slider
               (the last column) at y = 0.45, slides up to y = 1.35 in 1.5 s, comes back
  (--at X,Y moves them.)
Scenario suite (docs/tracking-scenarios.md), standing on the floor unless said:
  spin-90      every ~6 s: stand 1.5 s, turn 90 degrees left on the spot in 2 steps,
               stand 1.5 s, turn back in 1 step
  spin-180     the same with 180 degrees in 4 steps and back in 3
  side-step    side steps 0.45 m left, 0.9 m right, 0.45 m left, 1 s standing between
  backward     from x = 1.3: 0.8 m backwards, stand 1 s, 0.8 m forwards, stand 1 s
  stop-and-stand  walk in from off the floor to the middle, stand 5 s, walk on out,
               turn round off the floor; repeated
  step-in-place   stand 1 s, 8 steps on the spot, stand 1 s; repeated
  anywhere     stand 3 s at a place and heading drawn from --seed (or --at), 4 steps
               in place, turn towards the middle, walk up to 0.6 m towards it, stand
  random-walk  bouts of walking, turns on the spot (45-180 degrees in 1-4 steps), side
               and back steps, standing and stepping in place, drawn from --seed, the
               body's midpoint kept 0.4 m inside the edges (give it --seconds 120)

Walker model (--walker NAME, default standard):
  standard     the model described above
  plate        a second model of other physics (dsp/include/niw/sim/plate_walker.hpp):
               the body carries m (g + z'') with a vertical bounce per step, shared
               between the feet by a weight-acceptance curve, and a centre-of-pressure
               path, fitted to a real force-plate walk (bench/fit_plate_walker.py); a
               shoe-shaped sole on a hexagonal lattice; cycloid swings; each step placed
               from the stance foot, turns pivoting about it
  Both play every script.

Variation (the scenario suite's runs):
  --vary N            draw mass (40-120 kg), foot length (0.22-0.30 m), step length and
                      cadence (x 0.7-1.3), sensor gain error (up to 5%), offset (0-3 N),
                      drift (0-2 N) and noise (0.5-2% of body weight on the floor's sum)
                      from seed N; options given explicitly win; the values drawn are
                      printed in the final line on stderr
  --foot-length M     the sole's length (default 0.26; its width 0.385 x the length)
  --gain-error G      each sensor's gain off by up to G (relative, uniform; default 0)

Crouch and jump variations (the defaults are the timelines above):
  --gesture-speed X   time scale of the movement: 0.6 faster, 1.6 slower (default 1);
                      the jump's flight time is set by its height, not by X
  --gesture-depth X   crouch depth and jump height scale (default 1; the flight lasts
                      sqrt(X) x 0.35 s)
  --gesture-pause S   an extra hold of S seconds at the bottom of a crouch, or up on the
                      toes (0.25 s to rise) before a jump's countermovement (default 0)
  The repetition period grows by the time the gesture gained.

Walker:
  --walker NAME       the walker model: standard (default) or plate (above)
  --mass KG           body mass (default 70)
  --cadence N         steps per minute, both feet (default 105)
  --step-length M     heel strike to the other foot's heel strike (default 0.65)
  --step-width M      between the feet's midlines when walking (default 0.12)
  --stance-width M    the same when standing (default 0.20)
  --variation X       step-to-step variation, 1 = placements ~8 mm, heading ~1.5 deg,
                      timing ~1%; 0 = identical steps (default 1)
  --lane Y            y of the cross and turn walks, midline of two-walkers (default the
                      middle of the floor, 0.9144)
  --at X,Y[,THETA]    where the standing scripts stand: midpoint between the feet and
                      heading (default 0.762,0.9144,0: each foot within one tile)

Sensors (each sensor's reading = exact force + offset + drift + noise):
  --noise N           white Gaussian noise, standard deviation N per sensor and frame
                      (default 0.5; the sum of 144 then has ~6 N rms, 0.9% of 70 kg)
  --offset N          each sensor's zero offset, uniform in [-N, N] (default 2)
  --drift N           each zero wanders by a sinusoid of amplitude up to N, period 60 to
                      300 s, starting at 0 (default 1)
  --clean             no noise, offsets or drift (--noise 0 --offset 0 --drift 0)

Time:
  --rate HZ           frames per second, up to 20000 (default 100)
  --seconds S         length; frames at t = n / rate for t < S (default 10)
  --seed N            noise, offsets, drift, sway and step variation (default 1)

Output:
  -o FRAMES.csv       frames t,s0,...,s143 in newtons (default stdout, unless --udp)
  --truth FEET.csv    t,left_x,left_y,left_theta,left_contact,right_x,right_y,
                      right_theta,right_contact per frame: each foot's sole midpoint and
                      heading; contact 1 while it is in stance with part of its sole on
                      the floor. With two-walkers, the first walker.
  --truth2 FEET.csv   the second walker's feet, same columns (two-walkers only)
  --centroids C.csv   t,foot,x,y,force: one row per foot and frame with force on the
                      floor: its exact pressure centroid and force (the part of the sole
                      on the floor; no sensor errors); foot 0 left, 1 right, 2 and 3 the
                      second walker's left and right
  --total FILE        the floor's total normal force per frame: header `value`, one line
                      per frame, the sum of the 144 readings as written (errors included)
  --events FILE       name,start,end: each crouch or jump's true start and end, seconds
                      (a crouch from leaving standing height to regaining it, a jump from
                      its countermovement to the end of the landing)
  --mocap M.csv       motion capture of the feet: t,id,x,y,z, one row per visible marker
                      per frame: a heel and a toe marker on each shoe (ids 1 left heel,
                      2 left toe, 3 right heel, 4 right toe; the second walker 5-8), 0.1 m
                      behind and ahead of the sole's midpoint, 2 cm up in stance and on a
                      swing arc (8 cm more at most) in the air
  --occlusion P       each foot hidden from the cameras in a frame with probability P
                      (default 0)
  --mocap-noise M     the markers' Gaussian noise, metres (default 0.001)
  --mocap-udp HOST[:PORT]  with --udp: send the markers too, as /niw/mocap/marker (i id,
                      f x, f y, f z), right after each frame, to HOST, port 9001 (the
                      aggregator's) unless given (with --occlusion, --mocap-noise)
  --udp HOST[:PORT]   stream /niw/floor/frame (i frame number from 0, then 144 f) to
                      HOST, port 9000 unless given, paced in real time against the
                      monotonic clock (absolute deadlines n / rate); CSV outputs are
                      written as well if asked for. Repeat it to send every datagram
                      to several places (e.g. the data servers of a distributed
                      floor, each serving part of the tiles), in the order given
  --per-tile          with --udp: send 36 /niw/floor/tile messages per frame instead
                      (i row, i col, 4 f in corner order 00, 01, 10, 11), rows then cols

At the end one line on stderr: frames, and for --udp the datagrams sent, failed sends
and the lateness of the sends against their deadlines (mean, max, and how many were
later than one frame period).
)";

constexpr int kDefaultPort = 9000;
constexpr double kFootWidthRatio = 0.10 / 0.26;  // the default sole's

struct Options {
    sim::FloorSimParams sim;
    std::string out, truth, truth2, centroids, total, events, mocap;
    std::vector<std::pair<std::string, int>> udp_to;  // --udp, each HOST, PORT
    sim::MocapParams mocap_params;
    std::string mocap_host;
    int mocap_port = 9001;  // the aggregator's
    bool udp = false, per_tile = false, mocap_udp = false;
    std::optional<std::uint64_t> vary;
    std::vector<std::string> given;  // the options given, which --vary leaves alone
};

bool given(const Options& o, const char* name) { return std::find(o.given.begin(), o.given.end(), name) != o.given.end(); }

// --vary: the drawn values for whatever was not set explicitly.
void apply_variation(Options& o)
{
    if (!o.vary) return;
    auto& w = o.sim.walker;
    const sim::Variation v = sim::draw_variation(*o.vary, w, floor::niw_floor());
    if (!given(o, "--mass")) w.mass_kg = v.mass_kg;
    if (!given(o, "--foot-length")) {
        w.foot_length_m = v.foot_length_m;
        w.foot_width_m = v.foot_length_m * kFootWidthRatio;
    }
    if (!given(o, "--step-length")) w.step_length_m = v.step_length_m;
    if (!given(o, "--cadence")) w.cadence_steps_per_min = v.cadence_steps_per_min;
    auto& e = o.sim.errors;
    if (!given(o, "--clean")) {
        if (!given(o, "--gain-error")) e.gain = v.gain_error;
        if (!given(o, "--noise")) e.noise_n = v.noise_n;
        if (!given(o, "--offset")) e.offset_n = v.offset_n;
        if (!given(o, "--drift")) e.drift_n = v.drift_n;
    }
}

sim::Pose parse_at(const std::string& v)
{
    double p[3] = {0, 0, 0};
    std::size_t n = 0, start = 0;
    while (true) {
        const std::size_t comma = v.find(',', start);
        if (n == 3) throw UsageError{"--at takes X,Y or X,Y,THETA, not '" + v + "'"};
        p[n++] = parse_finite("--at", v.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (n < 2) throw UsageError{"--at takes X,Y or X,Y,THETA, not '" + v + "'"};
    return {p[0], p[1], p[2]};
}

// HOST[:PORT] or [IPv6]:PORT for OPTION; the port stays `port` when not given.
void parse_host_port(const char* option, const std::string& v, std::string& host_out, int& port_out)
{
    const std::string opt = option;
    std::string host = v, port;
    if (!v.empty() && v[0] == '[') {  // [IPv6]:PORT
        const std::size_t close = v.find(']');
        if (close == std::string::npos) throw UsageError{opt + ": no ']' in '" + v + "'"};
        host = v.substr(1, close - 1);
        if (close + 1 < v.size()) {
            if (v[close + 1] != ':') throw UsageError{opt + ": expected HOST:PORT, not '" + v + "'"};
            port = v.substr(close + 2);
        }
    } else if (const std::size_t colon = v.find(':'); colon != std::string::npos) {
        if (v.find(':', colon + 1) != std::string::npos) throw UsageError{opt + ": write an IPv6 host as [HOST]:PORT"};
        host = v.substr(0, colon);
        port = v.substr(colon + 1);
    }
    if (host.empty()) throw UsageError{opt + ": no host in '" + v + "'"};
    if (!port.empty() || v.find(':') != std::string::npos) {
        const long p = parse_integer(opt + " port", port);
        if (p < 1 || p > 65535) throw UsageError{opt + ": port must be 1..65535, not '" + port + "'"};
        port_out = static_cast<int>(p);
    }
    host_out = host;
}

Options parse(int argc, char** argv)
{
    Options o;
    auto& w = o.sim.walker;
    for (int i = 1; i < argc; ++i) {
        std::string v;
        const std::string a = argv[i];
        if (a.rfind("--", 0) == 0) o.given.push_back(a);
        if (take_option(argc, argv, i, "--script", v)) {
            if (!sim::parse_script(v, o.sim.script))
                throw UsageError{"unknown script '" + io::printable(v) + "' (" + sim::script_names() + ")"};
        } else if (take_option(argc, argv, i, "--walker", v)) {
            if (!sim::parse_model(v, o.sim.model))
                throw UsageError{"unknown walker '" + io::printable(v) + "' (standard, plate)"};
        } else if (take_option(argc, argv, i, "--vary", v)) {
            const long s = parse_integer("--vary", v);
            if (s < 0) throw UsageError{"--vary must be >= 0, not '" + v + "'"};
            o.vary = static_cast<std::uint64_t>(s);
        } else if (take_option(argc, argv, i, "--foot-length", v)) {
            w.foot_length_m = parse_finite("--foot-length", v);
            w.foot_width_m = w.foot_length_m * kFootWidthRatio;
        } else if (take_option(argc, argv, i, "--gain-error", v)) {
            o.sim.errors.gain = parse_finite("--gain-error", v);
        } else if (take_option(argc, argv, i, "--mass", v)) {
            w.mass_kg = parse_finite("--mass", v);
        } else if (take_option(argc, argv, i, "--cadence", v)) {
            w.cadence_steps_per_min = parse_finite("--cadence", v);
        } else if (take_option(argc, argv, i, "--step-length", v)) {
            w.step_length_m = parse_finite("--step-length", v);
        } else if (take_option(argc, argv, i, "--step-width", v)) {
            w.step_width_m = parse_finite("--step-width", v);
        } else if (take_option(argc, argv, i, "--stance-width", v)) {
            w.stance_width_m = parse_finite("--stance-width", v);
        } else if (take_option(argc, argv, i, "--variation", v)) {
            w.variation = parse_finite("--variation", v);
        } else if (take_option(argc, argv, i, "--gesture-speed", v)) {
            w.gesture_speed = parse_finite("--gesture-speed", v);
        } else if (take_option(argc, argv, i, "--gesture-depth", v)) {
            w.gesture_depth = parse_finite("--gesture-depth", v);
        } else if (take_option(argc, argv, i, "--gesture-pause", v)) {
            w.gesture_pause_s = parse_finite("--gesture-pause", v);
        } else if (take_option(argc, argv, i, "--total", v)) {
            o.total = v;
        } else if (take_option(argc, argv, i, "--events", v)) {
            o.events = v;
        } else if (take_option(argc, argv, i, "--lane", v)) {
            o.sim.lane = parse_finite("--lane", v);
        } else if (take_option(argc, argv, i, "--at", v)) {
            o.sim.at = parse_at(v);
        } else if (take_option(argc, argv, i, "--noise", v)) {
            o.sim.errors.noise_n = parse_finite("--noise", v);
        } else if (take_option(argc, argv, i, "--offset", v)) {
            o.sim.errors.offset_n = parse_finite("--offset", v);
        } else if (take_option(argc, argv, i, "--drift", v)) {
            o.sim.errors.drift_n = parse_finite("--drift", v);
        } else if (a == "--clean") {
            o.sim.errors = {0.0, 0.0, 0.0};
        } else if (take_option(argc, argv, i, "--rate", v)) {
            o.sim.rate_hz = parse_finite("--rate", v);
            if (o.sim.rate_hz <= 0 || o.sim.rate_hz > 20000) throw UsageError{"--rate must be in (0, 20000] Hz, not '" + v + "'"};
        } else if (take_option(argc, argv, i, "--seconds", v)) {
            o.sim.seconds = parse_finite("--seconds", v);
            if (o.sim.seconds <= 0 || o.sim.seconds > 86400) throw UsageError{"--seconds must be in (0, 86400], not '" + v + "'"};
        } else if (take_option(argc, argv, i, "--seed", v)) {
            const long s = parse_integer("--seed", v);
            if (s < 0) throw UsageError{"--seed must be >= 0, not '" + v + "'"};
            o.sim.seed = static_cast<std::uint64_t>(s);
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else if (take_option(argc, argv, i, "--truth", v)) {
            o.truth = v;
        } else if (take_option(argc, argv, i, "--truth2", v)) {
            o.truth2 = v;
        } else if (take_option(argc, argv, i, "--centroids", v)) {
            o.centroids = v;
        } else if (take_option(argc, argv, i, "--udp", v)) {
            std::string host;
            int port = kDefaultPort;
            parse_host_port("--udp", v, host, port);
            o.udp_to.emplace_back(host, port);
            o.udp = true;
        } else if (a == "--per-tile") {
            o.per_tile = true;
        } else if (take_option(argc, argv, i, "--mocap", v)) {
            o.mocap = v;
        } else if (take_option(argc, argv, i, "--mocap-udp", v)) {
            parse_host_port("--mocap-udp", v, o.mocap_host, o.mocap_port);
            o.mocap_udp = true;
        } else if (take_option(argc, argv, i, "--occlusion", v)) {
            o.mocap_params.occlusion = parse_finite("--occlusion", v);
        } else if (take_option(argc, argv, i, "--mocap-noise", v)) {
            o.mocap_params.noise_m = parse_finite("--mocap-noise", v);
        } else {
            throw UsageError{"unknown option '" + io::printable(a) + "' (niw sim floor --help)"};
        }
    }
    apply_variation(o);
    if (const char* why = sim::validate(w)) throw UsageError{why};
    if (const char* why = sim::validate(o.sim.errors)) throw UsageError{why};
    if (const char* why = sim::validate(o.mocap_params)) throw UsageError{why};
    if (o.per_tile && !o.udp) throw UsageError{"--per-tile needs --udp"};
    if (o.mocap_udp && !o.udp) throw UsageError{"--mocap-udp needs --udp"};
    if (!o.truth2.empty() && o.sim.script != sim::FloorScript::two_walkers)
        throw UsageError{"--truth2 is for --script two-walkers"};
    if (!o.udp && o.out.empty()) o.out = "-";
    int to_stdout = 0;
    for (const std::string* p : {&o.out, &o.truth, &o.truth2, &o.centroids, &o.total, &o.events, &o.mocap})
        to_stdout += *p == "-";
    if (to_stdout > 1)
        throw UsageError{"only one of -o, --truth, --truth2, --centroids, --total, --events and --mocap can be stdout"};
    return o;
}

// --- CSV -------------------------------------------------------------------------------

// A line being built with to_chars: the shortest text that reads back as the same float,
// much cheaper than printf at 145 numbers a frame.
class Line {
public:
    void clear() { n_ = 0; }
    void put(float v)
    {
        auto r = std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 2, v + 0.0f);  // no "-0"
        n_ = static_cast<std::size_t>(r.ptr - buf_);
    }
    void put(double v)
    {
        auto r = std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 2, v + 0.0);
        n_ = static_cast<std::size_t>(r.ptr - buf_);
    }
    void fixed(double v, int decimals)
    {
        auto r = std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 2, v + 0.0, std::chars_format::fixed, decimals);
        n_ = static_cast<std::size_t>(r.ptr - buf_);
    }
    void put(int v)
    {
        auto r = std::to_chars(buf_ + n_, buf_ + sizeof buf_ - 2, v);
        n_ = static_cast<std::size_t>(r.ptr - buf_);
    }
    void comma() { buf_[n_++] = ','; }
    void write(std::FILE* f)
    {
        buf_[n_++] = '\n';
        if (std::fwrite(buf_, 1, n_, f) != n_) throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
        n_ = 0;
    }

private:
    char buf_[8192];
    std::size_t n_ = 0;
};

struct Outputs {
    std::FILE* frames = nullptr;
    std::FILE* truth = nullptr;
    std::FILE* truth2 = nullptr;
    std::FILE* centroids = nullptr;
    std::FILE* total = nullptr;
    std::FILE* events = nullptr;
    std::FILE* mocap = nullptr;
    sim::MocapRecorder recorder;
    Line line;

    ~Outputs()
    {
        for (std::FILE* f : {frames, truth, truth2, centroids, total, events, mocap}) close_file(f);
    }
    // Everything reached its file (a full disk shows here, not as a short CSV).
    void finish(const sim::MocapParams& mp)
    {
        if (mocap) {
            const auto markers = recorder.markers(mp);
            for (std::size_t k = 0; k < markers.size(); ++k)
                for (const sim::Marker& m : markers[k]) {
                    line.clear();
                    line.put(recorder.times()[k]);
                    line.comma();
                    line.put(m.id);
                    line.comma();
                    line.fixed(m.x_m, 6);
                    line.comma();
                    line.fixed(m.y_m, 6);
                    line.comma();
                    line.fixed(m.z_m, 6);
                    line.write(mocap);
                }
        }
        for (std::FILE* f : {frames, truth, truth2, centroids, total, events, mocap})
            if (f && (std::fflush(f) != 0 || std::ferror(f)))
                throw std::runtime_error(std::string("write failed: ") + std::strerror(errno));
    }

    void write_feet(std::FILE* f, double t, std::span<const sim::FootTruth> feet)
    {
        line.clear();
        line.put(t);
        for (const auto& foot : feet.first(2)) {
            line.comma();
            line.fixed(foot.pose.x_m, 6);
            line.comma();
            line.fixed(foot.pose.y_m, 6);
            line.comma();
            line.fixed(foot.pose.theta_rad, 6);
            line.comma();
            line.put(foot.contact ? 1 : 0);
        }
        line.write(f);
    }

    void write(const sim::FloorSimulator& sim, double t, std::span<const float> frame)
    {
        if (frames) {
            line.clear();
            line.put(t);
            for (float v : frame) {
                line.comma();
                line.put(v);
            }
            line.write(frames);
        }
        if (total) {
            double sum = 0.0;
            for (float v : frame) sum += v;
            line.clear();
            line.put(sum);
            line.write(total);
        }
        const auto feet = sim.feet();
        if (mocap) recorder.add(t, feet);
        if (truth) write_feet(truth, t, feet.first(2));
        if (truth2 && feet.size() >= 4) write_feet(truth2, t, feet.subspan(2, 2));
        if (centroids)
            for (std::size_t k = 0; k < feet.size(); ++k) {
                if (!(feet[k].force_n > 0.0)) continue;
                line.clear();
                line.put(t);
                line.comma();
                line.put(static_cast<int>(k));
                line.comma();
                line.fixed(feet[k].centroid.x_m, 6);
                line.comma();
                line.fixed(feet[k].centroid.y_m, 6);
                line.comma();
                line.fixed(feet[k].force_n, 4);
                line.write(centroids);
            }
    }
};

std::FILE* open_csv(const std::string& path, const std::string& header)
{
    if (path.empty()) return nullptr;
    std::FILE* f = open_output(path);
    std::fprintf(f, "%s\n", header.c_str());
    return f;
}

// --- UDP -------------------------------------------------------------------------------

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

class UdpSender {
public:
    UdpSender(const std::string& host, int port)
    {
        addrinfo hints{};
        hints.ai_family = AF_UNSPEC;
        hints.ai_socktype = SOCK_DGRAM;
        addrinfo* res = nullptr;
        const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
        if (rc != 0 || !res) throw UsageError{"--udp: cannot resolve '" + host + "': " + ::gai_strerror(rc)};
        fd_ = ::socket(res->ai_family, res->ai_socktype, res->ai_protocol);
        if (fd_ < 0) {
            ::freeaddrinfo(res);
            throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
        }
        std::memcpy(&addr_, res->ai_addr, res->ai_addrlen);
        len_ = res->ai_addrlen;
        ::freeaddrinfo(res);
    }
    ~UdpSender()
    {
        if (fd_ >= 0) ::close(fd_);
    }
    bool send(std::span<const uint8_t> b)
    {
        const ssize_t n = ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&addr_), len_);
        return n == static_cast<ssize_t>(b.size());
    }

private:
    int fd_ = -1;
    sockaddr_storage addr_{};
    socklen_t len_ = 0;
};

std::int64_t now_ns()
{
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t)
{
    timespec ts{static_cast<time_t>(t / 1000000000), static_cast<long>(t % 1000000000)};
    while (!g_stop && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
}

// The walker model and the drawn variation, for the summary line (empty by default).
std::string describe(const Options& o)
{
    std::string s;
    char buf[256];
    if (o.sim.model != sim::WalkerModel::standard) s += std::string(" walker=") + sim::model_name(o.sim.model);
    if (o.vary) {
        const auto& w = o.sim.walker;
        const auto& e = o.sim.errors;
        std::snprintf(buf, sizeof buf,
                      " vary=%llu mass=%.1f foot=%.3f step=%.3f cadence=%.1f gain=%.4f noise=%.3f offset=%.3f drift=%.3f",
                      static_cast<unsigned long long>(*o.vary), w.mass_kg, w.foot_length_m, w.step_length_m,
                      w.cadence_steps_per_min, e.gain, e.noise_n, e.offset_n, e.drift_n);
        s += buf;
    }
    return s;
}

}  // namespace

int sim_floor(int argc, char** argv)
{
    if (help_requested(argc, argv, kHelp)) return 0;
    const Options o = parse(argc, argv);
    const floor::Geometry g = floor::niw_floor();
    std::optional<sim::FloorSimulator> made;
    try {
        made.emplace(g, o.sim);
    } catch (const std::invalid_argument& e) {
        throw UsageError{e.what()};
    }
    sim::FloorSimulator& sim = *made;

    std::vector<std::unique_ptr<UdpSender>> udp_to;
    for (const auto& [host, port] : o.udp_to) udp_to.push_back(std::make_unique<UdpSender>(host, port));
    const bool udp = !udp_to.empty();
    // one datagram to every --udp destination: ok if every send went through
    const auto send_all = [&](std::span<const uint8_t> b) {
        bool ok = true;
        for (auto& u : udp_to) ok = u->send(b) && ok;
        return ok;
    };

    Outputs out;
    std::string header = "t";
    for (int i = 0; i < g.sensors(); ++i) header += ",s" + std::to_string(i);
    const char* feet_header = "t,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact";
    out.frames = open_csv(o.out, header);
    out.truth = open_csv(o.truth, feet_header);
    out.truth2 = open_csv(o.truth2, feet_header);
    out.centroids = open_csv(o.centroids, "t,foot,x,y,force");
    out.total = open_csv(o.total, "value");
    out.events = open_csv(o.events, "name,start,end");
    out.mocap = open_csv(o.mocap, "t,id,x,y,z");
    if (out.events)
        for (const sim::GestureEvent& e : sim.gestures(o.sim.seconds)) {
                out.line.clear();
                out.line.fixed(e.start_s, 6);
                out.line.comma();
                out.line.fixed(e.end_s, 6);
                std::fprintf(out.events, "%s,", e.name);
                out.line.write(out.events);
        }

    std::vector<float> frame(static_cast<std::size_t>(g.sensors()));
    const long frames = sim.frame_count();

    if (!udp) {
        for (long n = 0; n < frames; ++n) {
            sim.frame(n, frame);
            out.write(sim, sim.time_s(n), frame);
        }
        out.finish(o.mocap_params);
        std::fprintf(stderr, "niw sim floor: frames=%ld script=%s rate=%g seconds=%g%s\n", frames,
                     sim::script_name(o.sim.script), o.sim.rate_hz, o.sim.seconds, describe(o).c_str());
        return 0;
    }

    // Real time: frame n is computed ahead, then sent at start + n / rate (absolute
    // deadlines, so lateness never accumulates). Timer slack down to 1 us: the default
    // 50 us would be a twentieth of a period at 1 kHz.
    ::prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::vector<uint8_t> packet(2048);
    io::OscWriter w(packet);
    // The markers for --mocap-udp: the same run computed once ahead (a swing's arc needs
    // its landing); the simulator is deterministic.
    std::vector<std::vector<sim::Marker>> markers;
    std::unique_ptr<UdpSender> mocap_udp;
    if (o.mocap_udp) {
        mocap_udp = std::make_unique<UdpSender>(o.mocap_host, o.mocap_port);
        sim::FloorSimulator ahead(g, o.sim);
        sim::MocapRecorder rec;
        std::vector<float> scratch(static_cast<std::size_t>(g.sensors()));
        for (long n = 0; n < frames; ++n) {
            ahead.frame(n, scratch);
            rec.add(ahead.time_s(n), ahead.feet());
        }
        markers = rec.markers(o.mocap_params);
    }
    const std::string frame_tags = "i" + std::string(static_cast<std::size_t>(g.sensors()), 'f');
    long attempted = 0, sent_frames = 0, datagrams = 0, failed = 0, over_period = 0;
    double late_sum_us = 0.0, late_max_us = 0.0;
    const double period_ns = 1e9 / o.sim.rate_hz;
    const std::int64_t start = now_ns() + 1000000;  // 1 ms to compute the first frame
    for (long n = 0; n < frames && !g_stop; ++n) {
        sim.frame(n, frame);
        const std::int64_t deadline = start + static_cast<std::int64_t>(std::llround(static_cast<double>(n) * period_ns));
        sleep_until_ns(deadline);
        if (g_stop) break;
        ++attempted;
        bool ok = true;
        if (!o.per_tile) {
            w.clear();
            w.begin_message("/niw/floor/frame", frame_tags);
            w.add_int(static_cast<int32_t>(n));
            for (float v : frame) w.add_float(v);
            w.end_message();
            ok = w.ok() && send_all(w.bytes());
            ++datagrams;
            failed += !ok;
        } else {
            for (int r = 0; r < g.rows; ++r)
                for (int c = 0; c < g.cols; ++c) {
                    w.clear();
                    w.begin_message("/niw/floor/tile", "iiffff");
                    w.add_int(r);
                    w.add_int(c);
                    for (int k = 0; k < 4; ++k)
                        w.add_float(frame[static_cast<std::size_t>(g.sensor_index(r, c, k >> 1, k & 1))]);
                    w.end_message();
                    const bool one = w.ok() && send_all(w.bytes());
                    ++datagrams;
                    failed += !one;
                    ok = ok && one;
                }
        }
        if (o.mocap_udp)
            for (const sim::Marker& mk : markers[static_cast<std::size_t>(n)]) {
                w.clear();
                w.begin_message("/niw/mocap/marker", "ifff");
                w.add_int(mk.id);
                w.add_float(static_cast<float>(mk.x_m));
                w.add_float(static_cast<float>(mk.y_m));
                w.add_float(static_cast<float>(mk.z_m));
                w.end_message();
                const bool one = w.ok() && mocap_udp->send(w.bytes());
                ++datagrams;
                failed += !one;
            }
        const double late_us = static_cast<double>(now_ns() - deadline) / 1000.0;
        late_sum_us += late_us;
        late_max_us = std::max(late_max_us, late_us);
        over_period += late_us * 1000.0 > period_ns;
        sent_frames += ok;
        out.write(sim, sim.time_s(n), frame);
    }
    out.finish(o.mocap_params);
    std::fprintf(stderr,
                 "niw sim floor: frames=%ld sent=%ld datagrams=%ld failed=%ld script=%s rate=%g seconds=%g "
                 "late_mean_us=%.1f late_max_us=%.1f late_over_period=%ld%s\n",
                 frames, sent_frames, datagrams, failed, sim::script_name(o.sim.script), o.sim.rate_hz,
                 o.sim.seconds, late_sum_us / static_cast<double>(std::max(1L, attempted)), late_max_us, over_period,
                 g_stop ? " (interrupted)" : "");
    return g_stop ? 130 : 0;
}

}  // namespace niw::cli
