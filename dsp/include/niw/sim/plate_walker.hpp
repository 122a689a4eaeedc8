// The plate walker: a second walker model for the floor simulator, with physics of its own
// so that a tracker is not judged only on the walks of the model it was built beside
// (seed section 3.2's walks; docs/tracking-scenarios.md). Its body carries m (g + z'') with
// z the centre of mass (a vertical bounce per step, a crouch, a jump), shared between the
// feet by how far each has taken or given up the weight; the weight-acceptance curve, the
// centre-of-pressure path along and across the sole and the bounce are fitted to a real
// force-plate walk (bench/fit_plate_walker.py; data: BTKData's Eb015pi, licence in
// dsp/src/sim/COPYRIGHT-BTKData.txt). Its sole is a shoe outline sampled on a hexagonal
// lattice, loaded over the part of it on the ground by a linear pressure ramp that puts the
// centroid on the path; swings follow cycloids; each step is placed from the stance foot.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "niw/sim/floor_walker.hpp"
#include "niw/sim/scenario.hpp"

namespace niw::sim {

// One foot of the plate walker: where it is, whether it is on the ground, its load, and
// where that load's centre is on the sole: cop_along in foot lengths from the midpoint
// (+ towards the toe), cop_lateral in foot widths (+ towards the lateral edge), and the
// length of sole on the ground (foot lengths) around it.
struct PlateFoot {
    Pose pose;
    bool stance = false;
    double force_n = 0.0;
    double cop_along = 0.0, cop_lateral = 0.0, ground = 1.0;
};
struct PlateState {
    std::array<PlateFoot, 2> feet;
};

// A shoe's sole: rounded heel and toe, widest across the forefoot, no arch cut-out.
class ShoeSole {
public:
    explicit ShoeSole(double length_m = 0.26, double width_m = 0.10, double spacing_m = 0.005);
    // Adds the foot's load to `tiles` (g.tiles() entries) and returns what reached the
    // floor. Allocates nothing.
    Footprint::Load press(const floor::Geometry& g, const PlateFoot& foot, int side,
                          std::span<Footprint::TileSum> tiles) const;
    // Whether a point in the foot's frame (along + to the toe, lateral + outwards, metres)
    // is on the sole.
    bool covers(double along_m, double lateral_m) const;
    double length_m() const { return length_m_; }
    double width_m() const { return width_m_; }
    std::size_t samples() const { return along_.size(); }

private:
    double half_width(double t) const;  // t = 0 heel .. 1 toe, metres
    double length_m_, width_m_;
    std::vector<double> along_, lateral_;  // sample positions, metres
};

// A foot's timeline: on the ground (still, or sliding from `from` to `to`) or in the air.
struct PlateSegment {
    enum class Kind { stance, swing, slide, slide_steady };
    Kind kind = Kind::stance;
    double start_s = 0.0, end_s = 0.0;
    Pose from, to;
    bool step = false;  // a stance between two swings of a walk (the centre of pressure rolls)
};

// What the body does besides stepping: a bounce per step, a crouch, a jump, a weight shift.
struct BodyEvent {
    enum class Kind { bounce, crouch, jump, shift };
    Kind kind = Kind::bounce;
    double start_s = 0.0;
    double a = 0.0, b = 0.0, c = 0.0, d = 0.0;  // bounce: period, amplitude (g); crouch: descent,
                                                // hold, ascent, depth; jump: push, flight,
                                                // landing, toes-up time before; shift: time, share
    double gain_push = 0.0, gain_land = 0.0;    // jump: set by the walker so the impulses balance the flight
};

struct PlateTuning {
    double standing_cop = 0.42;      // from the heel, foot lengths (quiet standing)
    // The per-step bounce, body weights: fitted at the real walk's cadence, growing in
    // proportion to the cadence (gait analysis: ~0.2 at 105 steps/min), capped.
    double bounce_fit = 0.078;
    double bounce_fit_cadence = 45.1;  // steps/min of the real walk
    double bounce_max = 0.30;
    double cop_travel = 0.48;        // along the sole over a stance, foot lengths (0.130 m of a ~0.27 m shoe)
    double cop_start = 0.15;         // at heel strike, foot lengths from the heel (the heel pad)
    double cop_medial = 0.17;        // the medial shift over a stance, foot widths (0.017 m)
    double slow_stance = 0.779;      // stance fraction of the real (slow) walk
    double slow_cadence = 45.1;
    double brisk_stance = 0.60, brisk_cadence = 115.0;  // gait-analysis norm for brisk walking
    double back_step = 0.55;         // backward steps, fraction of the step length
    double side_step_m = 0.25;       // one side step's reach
    double turn_step_s = 1.15;       // on-the-spot steps take this many step periods
};

class PlateWalker {
public:
    // Each foot's segments in time order covering [0, period) (period 0: no repetition;
    // the last segment lasts for ever).
    PlateWalker(const WalkerParams& p, std::array<std::vector<PlateSegment>, 2> feet, std::vector<BodyEvent> events,
                double period_s, std::uint64_t seed);

    PlateState state(double t_s) const;
    double body_force_n(double t_s) const;  // m (g + z''), 0 in flight
    std::vector<GestureEvent> gestures(double seconds) const;
    const WalkerParams& params() const { return params_; }
    const ShoeSole& sole() const { return sole_; }
    std::span<const PlateSegment> segments(int side) const { return feet_[side]; }
    double weight_ramp_s() const { return ramp_s_; }
    static double stance_fraction(double cadence_steps_per_min, const PlateTuning& k = {});

private:
    double capacity(int side, double t, const PlateSegment*& seg) const;
    double sway(int k, double t) const;
    WalkerParams params_;
    std::array<std::vector<PlateSegment>, 2> feet_;
    std::vector<BodyEvent> events_;
    double period_ = 0.0, ramp_s_ = 0.2, stance_s_ = 0.7;
    ShoeSole sole_;
    std::array<std::array<double, 3>, 4> sway_freq_{}, sway_phase_{};
    PlateTuning k_;
};

// The plate walkers of a script (two for two-walkers), as make_walkers gives the standard.
std::vector<PlateWalker> make_plate_walkers(FloorScript script, const WalkerParams& p, const floor::Geometry& g,
                                            double seconds, std::uint64_t seed, std::optional<Pose> at = {},
                                            std::optional<double> lane = {});

}  // namespace niw::sim
