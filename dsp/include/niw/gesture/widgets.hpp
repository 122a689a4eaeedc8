// Absolute widgets on the floor (seed section 2.2.1: "the presence of a contact point at a
// particular spatial location can trigger an action ... knobs, sliders or switches can be
// controlled easily using absolute input"). Each widget is an area of the floor; a contact
// of at least min_force_n whose centroid lies in it presses it. A button is down while
// pressed; a switch toggles on each press; a slider's value (0..1) follows the pressing
// contact along its long axis (drag); a knob's value follows the contact's angle around
// its centre (relative: the turn since the press is added, 270 degrees = the full range).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "niw/gesture/pivot.hpp"

namespace niw::gesture {

enum class WidgetKind { button, toggle, slider, knob };
const char* widget_kind_name(WidgetKind k);
bool parse_widget_kind(std::string_view name, WidgetKind& out);  // button switch slider knob

struct WidgetSpec {
    WidgetKind kind = WidgetKind::button;
    std::string name;
    // button, switch, slider: the rectangle [x0, x1] x [y0, y1]; a slider runs along its
    // longer side (from x0 or y0: value 0). knob: centre (x0, y0), radius x1.
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    double value = 0.0;  // the starting value (slider, knob 0..1; switch 0 or 1)
};
const char* validate(const WidgetSpec& w);  // why it is refused, or nullptr

enum class WidgetEvent { none, press, release, change };

struct WidgetState {
    bool pressed = false;
    std::uint32_t by = 0;    // the pressing contact's id
    double value = 0.0;      // button: 1 while pressed; switch: 0/1; slider, knob: 0..1
    WidgetEvent event = WidgetEvent::none;  // what the last frame did
};

class Widgets {
public:
    explicit Widgets(std::vector<WidgetSpec> specs = {});  // throws std::invalid_argument
    // One frame: every widget's state and event. Allocates nothing.
    void update(std::span<const Cursor> contacts);
    std::span<const WidgetSpec> specs() const { return specs_; }
    std::span<const WidgetState> states() const { return states_; }
    int find(std::string_view name) const;  // its index, or -1
    double min_force_n = 30.0;

private:
    bool inside(const WidgetSpec& w, const Cursor& c) const;
    double slider_value(const WidgetSpec& w, const Cursor& c) const;
    std::vector<WidgetSpec> specs_;
    std::vector<WidgetState> states_;
    std::vector<double> grab_angle_;  // knob: the angle at the last frame while pressed
};

}  // namespace niw::gesture
