// The floor simulator (seed sections 1, 2.1.5, 2.2.2 and 3.1.1): walkers on the
// NIW floor as two feet each (gait with stance and swing, heel-to-toe roll, turning;
// standing, one-foot stance, crouch, jump) and the force frames the 144 corner sensors
// would read. Each foot's sole pressure is integrated over every tile it touches (a grid
// of sample points over the sole), and each tile's net force and pressure centroid reach
// its four corners by static equilibrium (seed 3.1.1; floor/geometry.hpp). The walking
// load is the double-hump vertical ground reaction force of gait analysis (peaks ~1.1 and
// valley ~0.75 body weight per foot, stance 62% of a stride, one stride's impulse = m g T);
// crouch and jump follow Newton's law on the body's centre of mass, F = m (g + z''), with
// a countermovement jump's impulse balanced against its flight time.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "niw/floor/geometry.hpp"

namespace niw::sim {

class PlateWalker;
inline constexpr double kGravity = 9.80665;

// Where a foot is: the midpoint of its sole and its heading (heel to toe, radians
// counter-clockwise from +x), floor coordinates.
struct Pose {
    double x_m = 0.0;
    double y_m = 0.0;
    double theta_rad = 0.0;
};

// How the load under a foot is spread over its sole: weights of four regions (heel,
// lateral midfoot, metatarsal heads, toes; each >= 0, not all 0) and a tilt in [-0.8, 0.8]
// that moves load to the lateral (+) or medial (-) edge.
struct SoleRoll {
    double heel = 0.0, mid = 0.0, fore = 0.0, toe = 0.0;
    double tilt = 0.0;
};

// Stance phase s in [0, 1] (heel strike to toe off): the roll from heel to toe.
SoleRoll gait_roll(double s);
SoleRoll standing_roll();  // quiet standing: centre of pressure at ~41% of the foot
SoleRoll tiptoe_roll();    // heel off the floor
// Vertical force of one foot at stance phase s, in body weights, for a stance lasting
// `stance_fraction` of a stride; two feet over one stride average exactly one body weight.
double gait_force_bw(double s, double stance_fraction);

// The sole: an outline about 0.26 m x 0.10 m (rounded heel, lateral midfoot band, wide
// forefoot, toes) sampled on a square grid; each sample carries each region's density.
class Footprint {
public:
    // Per-tile running sums of pressure: force and its first moments.
    struct TileSum {
        double force_n = 0.0, moment_x = 0.0, moment_y = 0.0;
    };
    // One foot pressed on the floor: the part of its load on the floor and its centroid
    // (the pose's midpoint when nothing is on the floor), and how many of its samples were.
    struct Load {
        double force_n = 0.0;
        floor::Point centroid;
        int samples_on_floor = 0;
    };

    // A sole's pressure summed sample by sample: a sample on a tile adds to that tile's
    // sums and to the foot's load (both walker models' soles press through it).
    struct Accumulator {
        std::span<TileSum> tiles;
        Load& out;
        double f = 0.0, fx = 0.0, fy = 0.0;
        void add(int tile, double p, double x, double y)
        {
            ++out.samples_on_floor;
            TileSum& t = tiles[static_cast<std::size_t>(tile)];
            t.force_n += p;
            t.moment_x += p * x;
            t.moment_y += p * y;
            f += p;
            fx += p * x;
            fy += p * y;
        }
        void finish()
        {
            out.force_n = f;
            if (f > 0.0) out.centroid = {fx / f, fy / f};
        }
    };

    explicit Footprint(double length_m = 0.26, double width_m = 0.10, double spacing_m = 0.005);

    // Adds the pressure of a foot (side 0 left, 1 right) carrying `force_n` with `roll`
    // to `tiles` (g.tiles() entries, row-major). The whole sole's pressure integrates to
    // force_n; samples off the floor are lost. Allocates nothing.
    Load press(const floor::Geometry& g, const Pose& pose, int side, double force_n, const SoleRoll& roll,
               std::span<TileSum> tiles) const;

    double length_m() const { return length_m_; }
    double width_m() const { return width_m_; }
    double area_m2() const;                  // the sole's contact area
    std::size_t samples() const { return samples_.size(); }

private:
    struct Sample {
        double u, m;            // along the foot (heel -) and towards its lateral edge (+)
        std::array<double, 4> density;  // heel, mid, fore, toe; each sums to 1 over the sole
    };
    double length_m_, width_m_, spacing_m_;
    std::vector<Sample> samples_;
    std::array<double, 4> lateral_moment_{};  // sum of density * m / (width / 2), per region
};

struct WalkerParams {
    double mass_kg = 70.0;
    double cadence_steps_per_min = 105.0;  // both feet together
    double step_length_m = 0.65;           // from one heel strike to the other foot's
    double step_width_m = 0.12;            // between the feet's midlines, walking
    double stance_width_m = 0.20;          // the same, standing
    double stance_fraction = 0.62;         // of a stride, each foot
    double toe_out_rad = 0.12;             // each foot turned out from the heading
    double variation = 1.0;                // scale of step-to-step variation (0: none)
    // Variations of the crouch and jump scripts (1, 1, 0: the scripts as timelined below).
    double gesture_speed = 1.0;    // time scale of the movement: 0.6 faster, 1.6 slower
    double gesture_depth = 1.0;    // crouch depth and jump height (flight time ~ sqrt)
    double gesture_pause_s = 0.0;  // extra hold at the bottom of a crouch / on the toes before a jump
    double foot_length_m = 0.26;   // the sole (both walker models)
    double foot_width_m = 0.10;
};
const char* validate(const WalkerParams& p);  // why it is refused, or nullptr

enum class FloorScript { cross, diagonal, turn, stand, one_foot, crouch, jump, two_walkers, shift,
                         pivot, slide, tape, arrow, slider,
                         spin_90, spin_180, side_step, backward, stop_and_stand, step_in_place, anywhere,
                         random_walk };
// "cross", "diagonal", "turn", "stand", "one-foot", "crouch", "jump", "two-walkers", "shift",
// the navigation scripts (seed 2.1, 2.2.1) "pivot", "slide", "tape", "arrow", "slider", and
// the scenario suite's (scenario.hpp) "spin-90", "spin-180", "side-step", "backward",
// "stop-and-stand", "step-in-place", "anywhere", "random-walk".
const char* script_name(FloorScript s);
bool parse_script(std::string_view name, FloorScript& out);
const char* script_names();  // all of them, comma-separated, for messages

// The walker models: standard (this file) and plate (plate_walker.hpp: other gait curves,
// load model, sole and stepping, fitted to a real force-plate walk).
enum class WalkerModel { standard, plate };
const char* model_name(WalkerModel m);
bool parse_model(std::string_view name, WalkerModel& out);

// The repeating timelines of the standing scripts (seconds from the start of each
// repetition). Between gestures the walker stands quietly.
namespace timeline {
inline constexpr double kOneFootPeriod = 6.0, kOneFootShift = 1.0, kOneFootShiftTime = 0.5, kOneFootDown = 5.5;
inline constexpr double kCrouchPeriod = 4.5, kCrouchStart = 1.0, kCrouchDescent = 0.7, kCrouchHold = 0.6,
                        kCrouchAscent = 0.8, kCrouchDepth_m = 0.25;
inline constexpr double kJumpPeriod = 4.0, kJumpStart = 1.0, kJumpPushOff = 0.85, kJumpFlight = 0.35,
                        kJumpLanding = 0.45, kJumpToesRise = 0.25;
// shift: both feet down, the weight moves onto the left foot, over to the right, back.
inline constexpr double kShiftPeriod = 8.0, kShiftLeft = 1.0, kShiftRight = 3.5, kShiftBack = 6.0,
                        kShiftTime = 0.6, kShiftShare = 0.85;
}  // namespace timeline

// One crouch or jump of a script: its name and its true start and end (seconds): a
// crouch from leaving the standing height to reaching it again; a jump from the start
// of the push-off's countermovement to the end of the landing (a pause on the toes comes
// before the start).
struct GestureEvent {
    const char* name = "";
    double start_s = 0.0, end_s = 0.0;
};

struct FootState {
    Pose pose;
    bool stance = false;   // on the ground
    double force_n = 0.0;  // vertical load
    SoleRoll roll;
};
struct WalkerState {
    std::array<FootState, 2> feet;  // 0 left, 1 right
};

// A foot's scripted movement (the navigation scripts): between start_s and end_s from
// `from` to `to` on a minimum-jerk path (at constant speed if `steady`), on the floor
// (sliding when the poses differ) or in the air.
struct FootMove {
    double start_s = 0.0, end_s = 0.0;
    Pose from, to;
    bool contact = true;
    bool steady = false;
};

struct Footfall {
    int side = 0;  // 0 left, 1 right
    Pose pose;
    double on_s = 0.0, off_s = 0.0;  // heel strike, toe off
};

// One person. A walking walker follows its footfalls (alternating sides); a standing one
// keeps its feet at a place and moves its weight by a script. state() is a pure function
// of time.
class Walker {
public:
    enum class Kind { walk, stand, one_foot, crouch, jump, shift, moves };

    // Walking along `footfalls` (in time order, sides alternating).
    Walker(const WalkerParams& p, std::vector<Footfall> footfalls);
    // Standing at `at` (midpoint between the feet, facing theta). Stands on the left foot
    // for one_foot. `seed` sets the postural sway.
    Walker(Kind kind, const WalkerParams& p, const Pose& at, std::uint64_t seed);
    // Scripted feet: each side's moves cover [0, period_s) in order and repeat. While
    // both feet are down they share the weight (with the postural sway); a foot about
    // to lift or just landed takes or gives it over kMoveLoadRamp_s.
    Walker(const WalkerParams& p, std::array<std::vector<FootMove>, 2> moves, double period_s, std::uint64_t seed);
    static constexpr double kMoveLoadRamp_s = 0.2;

    WalkerState state(double t_s) const;
    double body_force_n(double t_s) const;  // the sum over both feet
    // The crouches or jumps that start in [0, seconds) (none for the other kinds).
    std::vector<GestureEvent> gestures(double seconds) const;
    Kind kind() const { return kind_; }
    const WalkerParams& params() const { return params_; }
    std::span<const Footfall> footfalls(int side) const { return falls_[side]; }

private:
    Kind kind_;
    WalkerParams params_;
    std::array<std::vector<Footfall>, 2> falls_;
    std::array<Pose, 2> stand_feet_{};
    // Postural sway: signals 0 share of weight on the left foot, 1-2 each foot's heel-toe
    // balance, 3-4 each foot's tilt; each a sum of three slow sinusoids.
    std::array<std::array<double, 3>, 5> sway_freq_{}, sway_phase_{};
    double push_gain_ = 0.0, landing_gain_ = 0.0;  // jump: set so the impulses balance the flight
    // The gesture's timeline, scaled by the WalkerParams' gesture variations.
    struct Timing {
        double period = 0.0, start = 0.0;
        double descent = 0.0, hold = 0.0, ascent = 0.0, depth_m = 0.0;   // crouch
        double pause = 0.0, push = 0.0, flight = 0.0, landing = 0.0;     // jump
    } g_;

    double sway(int k, double t) const;
    WalkerState walk_state(double t) const;
    WalkerState stand_state(double t) const;
    WalkerState moves_state(double t) const;
    std::array<std::vector<FootMove>, 2> moves_;
    double moves_period_ = 0.0;
};

// The walkers of a script. `at` places the standing scripts (default: facing +x with the
// feet centred in tiles (2,2) and (3,2)); `lane` is the y of the straight and turning
// walks (default the middle of the floor). Footfalls cover [0, seconds + 3].
std::vector<Walker> make_walkers(FloorScript script, const WalkerParams& p, const floor::Geometry& g,
                                 double seconds, std::uint64_t seed, std::optional<Pose> at = {},
                                 std::optional<double> lane = {});

// Sensor errors added to the exact frame.
struct SensorErrors {
    double noise_n = 0.5;   // white Gaussian, standard deviation per sensor and frame
    double offset_n = 2.0;  // each sensor's zero offset, uniform in [-offset, +offset]
    double drift_n = 1.0;   // each zero wanders by a sinusoid of amplitude up to this, period 60-300 s
    double gain = 0.0;      // each sensor's gain error, uniform in [-gain, +gain] (relative)
};
const char* validate(const SensorErrors& e);

struct FloorSimParams {
    FloorScript script = FloorScript::cross;
    WalkerModel model = WalkerModel::standard;
    WalkerParams walker;
    SensorErrors errors;
    double rate_hz = 100.0;
    double seconds = 10.0;
    std::uint64_t seed = 1;
    std::optional<Pose> at;
    std::optional<double> lane;
};

// What one foot did in the last frame.
struct FootTruth {
    Pose pose;
    bool stance = false;       // on the ground, on the floor or off it
    bool contact = false;      // in stance with part of its sole on the floor
    double body_force_n = 0.0; // its vertical load
    double force_n = 0.0;      // the part of it on the floor
    floor::Point centroid;     // pressure centroid of that part (the midpoint if none)
};

class FloorSimulator {
public:
    // Throws std::invalid_argument naming a bad parameter.
    FloorSimulator(const floor::Geometry& g, const FloorSimParams& p);
    ~FloorSimulator();

    // Computes frame n (t = n / rate): the measured values, with sensor errors, into `out`
    // (g.sensors() values, docs/formats.md order). Deterministic in (seed, n); allocates nothing.
    void frame(long n, std::span<float> out);
    double time_s(long n) const { return static_cast<double>(n) / params_.rate_hz; }
    long frame_count() const;  // frames in `seconds`

    // Of the last frame computed:
    std::span<const float> clean() const { return clean_; }      // exact, no sensor errors
    std::span<const FootTruth> feet() const { return feet_; }    // walker w: 2w left, 2w+1 right
    std::span<const Footprint::TileSum> tile_sums() const { return tiles_; }

    const floor::Geometry& geometry() const { return geometry_; }
    const FloorSimParams& params() const { return params_; }
    std::span<const Walker> walkers() const { return walkers_; }  // the standard model's
    std::span<const PlateWalker> plate_walkers() const;  // the plate model's
    const Footprint& footprint() const { return footprint_; }
    // Every walker's crouches and jumps that start in [0, seconds), in walker order.
    std::vector<GestureEvent> gestures(double seconds) const;

private:
    floor::Geometry geometry_;
    FloorSimParams params_;
    Footprint footprint_;
    std::vector<Walker> walkers_;
    std::vector<PlateWalker> plate_walkers_;
    std::vector<Footprint::TileSum> tiles_;
    std::vector<float> clean_;
    std::vector<FootTruth> feet_;
    std::vector<double> offset_, drift_amp_, drift_omega_, drift_phase_, gain_;
    std::uint64_t noise_key_ = 0;
};

}  // namespace niw::sim
