#include "niw/gesture/widgets.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "niw/util/math.hpp"

namespace niw::gesture {

const char* widget_kind_name(WidgetKind k)
{
    switch (k) {
    case WidgetKind::button: return "button";
    case WidgetKind::toggle: return "switch";
    case WidgetKind::slider: return "slider";
    case WidgetKind::knob: return "knob";
    }
    return "?";
}

bool parse_widget_kind(std::string_view name, WidgetKind& out)
{
    for (WidgetKind k : {WidgetKind::button, WidgetKind::toggle, WidgetKind::slider, WidgetKind::knob})
        if (name == widget_kind_name(k)) {
            out = k;
            return true;
        }
    return false;
}

const char* validate(const WidgetSpec& w)
{
    for (double v : {w.x0, w.y0, w.x1, w.y1, w.value})
        if (!std::isfinite(v)) return "widget: a coordinate or value that is not finite";
    if (w.kind == WidgetKind::knob) {
        if (!(w.x1 > 0.0)) return "knob: the radius (third number) must be more than 0";
    } else if (!(w.x1 > w.x0 && w.y1 > w.y0)) {
        return "widget: the rectangle needs x0 < x1 and y0 < y1";
    }
    if ((w.kind == WidgetKind::slider || w.kind == WidgetKind::knob) && !(w.value >= 0.0 && w.value <= 1.0))
        return "slider, knob: the value must be 0 to 1";
    if (w.kind == WidgetKind::toggle && w.value != 0.0 && w.value != 1.0) return "switch: the value must be 0 or 1";
    return nullptr;
}

Widgets::Widgets(std::vector<WidgetSpec> specs) : specs_(std::move(specs))
{
    for (const WidgetSpec& w : specs_)
        if (const char* why = validate(w)) throw std::invalid_argument(why);
    states_.resize(specs_.size());
    grab_angle_.assign(specs_.size(), 0.0);
    for (std::size_t k = 0; k < specs_.size(); ++k)
        states_[k].value = specs_[k].kind == WidgetKind::button ? 0.0 : specs_[k].value;
}

int Widgets::find(std::string_view name) const
{
    for (std::size_t k = 0; k < specs_.size(); ++k)
        if (specs_[k].name == name) return static_cast<int>(k);
    return -1;
}

bool Widgets::inside(const WidgetSpec& w, const Cursor& c) const
{
    if (w.kind == WidgetKind::knob) return std::hypot(c.x_m - w.x0, c.y_m - w.y0) <= w.x1;
    return c.x_m >= w.x0 && c.x_m <= w.x1 && c.y_m >= w.y0 && c.y_m <= w.y1;
}

double Widgets::slider_value(const WidgetSpec& w, const Cursor& c) const
{
    const bool along_x = w.x1 - w.x0 >= w.y1 - w.y0;
    const double v = along_x ? (c.x_m - w.x0) / (w.x1 - w.x0) : (c.y_m - w.y0) / (w.y1 - w.y0);
    return std::clamp(v, 0.0, 1.0);
}

void Widgets::update(std::span<const Cursor> contacts)
{
    for (std::size_t k = 0; k < specs_.size(); ++k) {
        const WidgetSpec& w = specs_[k];
        WidgetState& s = states_[k];
        s.event = WidgetEvent::none;
        // The contact pressing it: the one that pressed it, while it stays on it (a
        // slider or knob keeps it while it drags outside); else the heaviest one on it.
        const Cursor* by = nullptr;
        if (s.pressed)
            for (const Cursor& c : contacts)
                if (c.id == s.by && c.force_n >= min_force_n &&
                    (inside(w, c) || w.kind == WidgetKind::slider || w.kind == WidgetKind::knob))
                    by = &c;
        if (!by)
            for (const Cursor& c : contacts)
                if (c.force_n >= min_force_n && inside(w, c) && (!by || c.force_n > by->force_n)) by = &c;
        if (!by) {
            if (s.pressed) {
                s.pressed = false;
                s.event = WidgetEvent::release;
                if (w.kind == WidgetKind::button) s.value = 0.0;
            }
            continue;
        }
        const double angle = std::atan2(by->y_m - w.y0, by->x_m - w.x0);
        if (!s.pressed || s.by != by->id) {
            const bool was = s.pressed;
            s.pressed = true;
            s.by = by->id;
            s.event = was ? WidgetEvent::change : WidgetEvent::press;
            if (w.kind == WidgetKind::button) s.value = 1.0;
            if (w.kind == WidgetKind::toggle && !was) s.value = s.value != 0.0 ? 0.0 : 1.0;
            grab_angle_[k] = angle;
        }
        double v = s.value;
        if (w.kind == WidgetKind::slider) {
            v = slider_value(w, *by);
        } else if (w.kind == WidgetKind::knob) {
            // counter-clockwise turns it up; 270 degrees is the whole range
            const double turn = math::angle_between(grab_angle_[k], angle);
            grab_angle_[k] = angle;
            v = std::clamp(s.value + turn / (1.5 * std::numbers::pi), 0.0, 1.0);
        }
        if (v != s.value) {
            s.value = v;
            if (s.event == WidgetEvent::none) s.event = WidgetEvent::change;
        }
    }
}

}  // namespace niw::gesture
