// The map-navigation paradigms of seed section 2.1: each turns a stream of contact frames
// into a pan velocity (metres of map per second, the view's motion: the content moves the
// other way) and a zoom level (1 at the start, > 1 zoomed in).
//   classic     four arrow buttons and a zoom slider placed on the floor (2.1.1): an arrow
//               pans its way at classic_speed while pressed; the slider's position sets the
//               zoom, 1/zoom_range at its low end to zoom_range at its high end.
//   bezel       a pivot (pivot.hpp); the other foot outside the pivot area pans in the
//               direction from the pivot to it (2.1.2), at bezel_gain per metre beyond the
//               area's edge, at most max_speed.
//   sliding     a pivot; the other foot dragging outside the pivot area drags the map like
//               a touch screen's scroll (2.1.3): once it has moved drag_start_m from where it
//               landed, the content follows the foot (the view moves opposite, drag_gain
//               times the foot's speed); released, it glides on and slows with time constant
//               inertia_s.
//   magic-tape  walking inside the tape changes nothing; beyond it (the boundary inset
//               tape_inset_m from the floor's edges) the map pans in the direction from the
//               floor's centre to the walker (the force-weighted centroid of the contacts),
//               at tape_gain per metre beyond the tape, at most max_speed (2.1.4).
// Crouch and jump zooming (2.1.5) comes from the weight-gesture spotter ([niw/dtw]):
// zoom_by() multiplies the zoom, in every paradigm but classic.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include "niw/gesture/pivot.hpp"
#include "niw/gesture/widgets.hpp"
#include "niw/util/params.hpp"

namespace niw::gesture {

enum class Paradigm { classic, bezel, sliding, magic_tape };
const char* paradigm_name(Paradigm p);                       // classic bezel sliding magic-tape
bool parse_paradigm(std::string_view name, Paradigm& out);

struct NavConfig {
    double floor_w_m = 1.8288, floor_h_m = 1.8288;  // the floor: [0, w] x [0, h]
    double max_speed = 2.0;        // metres of map per second
    double classic_speed = 0.5;    // an arrow's pan speed
    double zoom_range = 4.0;       // the slider's ends: 1/range .. range
    double bezel_gain = 4.0;       // (m/s) per metre beyond the pivot area
    double drag_gain = 1.0;        // the view's speed per unit of the foot's
    double inertia_s = 0.8;        // sliding's glide time constant
    double drag_smooth_s = 0.08;   // the foot's velocity low-pass
    double drag_start_m = 0.03;    // a drag starts once the foot has moved this far from
                                   // where it landed (a standing foot's centroid wanders)
    double tape_inset_m = 0.35;    // the magic tape's distance from the floor's edges
    double tape_gain = 3.0;        // (m/s) per metre beyond the tape
    PivotConfig pivot;
};
// NavConfig's own settings as data (niw/util/params.hpp); its pivot's are kPivotParams.
// [niw/navigate] takes those with a Pd name as messages (the others: `niw navigate` only).
inline constexpr params::Table<NavConfig, 12> kNavParams{{
    {.name = "floor_w_m", .cli = "--floor-width", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the floor's width (x from 0 to it)", .change = params::Change::rebuild, .real = &NavConfig::floor_w_m},
    {.name = "floor_h_m", .cli = "--floor-height", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the floor's depth (y from 0 to it)", .change = params::Change::rebuild, .real = &NavConfig::floor_h_m},
    {.name = "max_speed", .pd = "speed", .cli = "--max-speed", .unit = "m/s", .lo = 0, .lo_open = true,
     .desc = "the largest pan speed", .change = params::Change::rebuild, .real = &NavConfig::max_speed},
    {.name = "classic_speed", .cli = "--arrow-speed", .unit = "m/s", .lo = 0, .lo_open = true,
     .desc = "classic: an arrow's pan speed while pressed", .change = params::Change::rebuild,
     .real = &NavConfig::classic_speed},
    {.name = "zoom_range", .cli = "--zoom-range", .lo = 1,
     .desc = "classic: the slider zooms from 1/this at its low end to this at its high end",
     .change = params::Change::rebuild, .real = &NavConfig::zoom_range},
    {.name = "bezel_gain", .cli = "--bezel-gain", .unit = "1/s", .lo = 0, .lo_open = true,
     .desc = "bezel: pan speed (m/s) per metre of the foot beyond the pivot area", .change = params::Change::rebuild,
     .real = &NavConfig::bezel_gain},
    {.name = "drag_gain", .cli = "--drag-gain", .lo = 0, .lo_open = true,
     .desc = "sliding: the view's speed per unit of the dragging foot's", .change = params::Change::rebuild,
     .real = &NavConfig::drag_gain},
    {.name = "inertia_s", .pd = "inertia", .cli = "--inertia", .unit = "s", .lo = 0, .lo_open = true,
     .desc = "sliding: the glide's time constant once the foot is released", .change = params::Change::rebuild,
     .real = &NavConfig::inertia_s},
    {.name = "drag_smooth_s", .cli = "--drag-smooth", .unit = "s", .lo = 0,
     .desc = "sliding: the time constant of the low-pass on the foot's velocity", .change = params::Change::rebuild,
     .real = &NavConfig::drag_smooth_s},
    {.name = "drag_start_m", .cli = "--drag-start", .unit = "m", .lo = 0,
     .desc = "sliding: a drag starts once the foot has moved this far from where it landed",
     .change = params::Change::rebuild, .real = &NavConfig::drag_start_m},
    {.name = "tape_inset_m", .pd = "tape", .cli = "--tape-inset", .unit = "m", .lo = 0,
     .desc = "magic tape: its distance from the floor's edges", .change = params::Change::rebuild,
     .real = &NavConfig::tape_inset_m,
     .below = [](const NavConfig& c) { return 0.5 * (c.floor_w_m < c.floor_h_m ? c.floor_w_m : c.floor_h_m); },
     .below_text = "half the floor's smaller side"},
    {.name = "tape_gain", .cli = "--tape-gain", .unit = "1/s", .lo = 0, .lo_open = true,
     .desc = "magic tape: pan speed (m/s) per metre of the walker beyond the tape", .change = params::Change::rebuild,
     .real = &NavConfig::tape_gain},
}};
static_assert(params::well_formed(kNavParams));
// The first of NavConfig's settings or its pivot's refused, or nullptr.
inline const char* validate(const NavConfig& c)
{
    if (const char* why = params::validate<kNavParams>(c)) return why;
    return validate(c.pivot);
}

// The classic layout (seed Figure 2.1): arrows left, a slider right. Widget names:
// north, south, east, west (0.26 m squares one sixth of the floor out from (w/4, h/2)),
// zoom (x from 0.83 w to w, y from 0.14 h to 0.86 h).
std::vector<WidgetSpec> classic_layout(const NavConfig& c);

struct NavState {
    double pan_x = 0.0, pan_y = 0.0;  // m/s
    double zoom = 1.0;
};

class Navigator {
public:
    Navigator(Paradigm p, const NavConfig& c = {});  // throws std::invalid_argument
    // One frame at t_s (after the previous frame's). Allocates nothing.
    const NavState& update(double t_s, std::span<const Cursor> contacts);
    // Crouch (factor > 1) or jump (< 1) zoom; ignored by classic. False if ignored or bad.
    bool zoom_by(double factor);
    void reset();

    const NavState& state() const { return state_; }
    Paradigm paradigm() const { return paradigm_; }
    const NavConfig& config() const { return config_; }
    const PivotDetector& pivot() const { return pivot_; }
    const Widgets& widgets() const { return widgets_; }
    // The tape's rectangle [x0, x1] x [y0, y1].
    std::array<double, 4> tape() const;

private:
    void pan_towards(double dx, double dy, double excess, double gain);

    Paradigm paradigm_;
    NavConfig config_;
    PivotDetector pivot_;
    Widgets widgets_;
    NavState state_;
    bool have_t_ = false;
    double last_t_ = 0.0;
    // sliding: the dragging foot
    bool dragging_ = false, drag_started_ = false;
    std::uint32_t drag_id_ = 0;
    double land_x_ = 0.0, land_y_ = 0.0;
    double drag_x_ = 0.0, drag_y_ = 0.0, drag_vx_ = 0.0, drag_vy_ = 0.0;
};

}  // namespace niw::gesture
