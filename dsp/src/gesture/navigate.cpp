#include "niw/gesture/navigate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace niw::gesture {

const char* paradigm_name(Paradigm p)
{
    switch (p) {
    case Paradigm::classic: return "classic";
    case Paradigm::bezel: return "bezel";
    case Paradigm::sliding: return "sliding";
    case Paradigm::magic_tape: return "magic-tape";
    }
    return "?";
}

bool parse_paradigm(std::string_view name, Paradigm& out)
{
    for (Paradigm p : {Paradigm::classic, Paradigm::bezel, Paradigm::sliding, Paradigm::magic_tape})
        if (name == paradigm_name(p)) {
            out = p;
            return true;
        }
    return false;
}

std::vector<WidgetSpec> classic_layout(const NavConfig& c)
{
    const double w = c.floor_w_m, h = c.floor_h_m;
    // the arrows' cross: on the NIW floor centred on tile (2, 1), one tile out, 0.26 m square
    const double cx = 0.25 * w, cy = 0.5 * h, off = w / 6.0, half = 0.13;
    const auto button = [&](const char* name, double x, double y) {
        WidgetSpec s;
        s.kind = WidgetKind::button;
        s.name = name;
        s.x0 = x - half, s.x1 = x + half, s.y0 = y - half, s.y1 = y + half;
        return s;
    };
    std::vector<WidgetSpec> out = {button("north", cx, cy + off), button("south", cx, cy - off),
                                   button("east", cx + off, cy), button("west", cx - off, cy)};
    WidgetSpec zoom;
    zoom.kind = WidgetKind::slider;
    zoom.name = "zoom";
    zoom.x0 = 0.83 * w, zoom.x1 = w, zoom.y0 = 0.14 * h, zoom.y1 = 0.86 * h;  // the last column
    zoom.value = 0.5;
    out.push_back(zoom);
    return out;
}

Navigator::Navigator(Paradigm p, const NavConfig& c)
    : paradigm_(p), config_(c), pivot_(c.pivot), widgets_(p == Paradigm::classic ? classic_layout(c) : std::vector<WidgetSpec>{})
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    widgets_.min_force_n = c.pivot.min_force_n;
}

void Navigator::reset()
{
    pivot_.reset();
    widgets_ = Widgets(paradigm_ == Paradigm::classic ? classic_layout(config_) : std::vector<WidgetSpec>{});
    widgets_.min_force_n = config_.pivot.min_force_n;
    state_ = {};
    have_t_ = dragging_ = false;
}

std::array<double, 4> Navigator::tape() const
{
    const double i = config_.tape_inset_m;
    return {i, config_.floor_w_m - i, i, config_.floor_h_m - i};
}

bool Navigator::zoom_by(double factor)
{
    if (paradigm_ == Paradigm::classic || !(std::isfinite(factor) && factor > 0.0)) return false;
    state_.zoom *= factor;
    return true;
}

// Pan along (dx, dy) at gain per metre of `excess`, at most max_speed.
void Navigator::pan_towards(double dx, double dy, double excess, double gain)
{
    const double n = std::hypot(dx, dy);
    if (!(n > 1e-9) || !(excess > 0.0)) {
        state_.pan_x = state_.pan_y = 0.0;
        return;
    }
    const double speed = std::min(config_.max_speed, gain * excess);
    state_.pan_x = speed * dx / n;
    state_.pan_y = speed * dy / n;
}

const NavState& Navigator::update(double t, std::span<const Cursor> contacts)
{
    const double dt = have_t_ && t > last_t_ ? t - last_t_ : 0.0;
    have_t_ = true;
    last_t_ = t;
    switch (paradigm_) {
    case Paradigm::classic: {
        widgets_.update(contacts);
        const auto st = widgets_.states();
        // north, south, east, west, zoom (classic_layout's order)
        state_.pan_x = config_.classic_speed * (st[2].value - st[3].value);
        state_.pan_y = config_.classic_speed * (st[0].value - st[1].value);
        state_.zoom = std::pow(config_.zoom_range, 2.0 * st[4].value - 1.0);
        break;
    }
    case Paradigm::bezel: {
        const Pivot& p = pivot_.update(t, contacts);
        const Cursor* g = pivot_.gesture_contact();
        if (p.active && g)
            pan_towards(g->x_m - p.x_m, g->y_m - p.y_m, std::hypot(g->x_m - p.x_m, g->y_m - p.y_m) - config_.pivot.radius_m,
                        config_.bezel_gain);
        else
            state_.pan_x = state_.pan_y = 0.0;
        break;
    }
    case Paradigm::sliding: {
        const Pivot& p = pivot_.update(t, contacts);
        const Cursor* g = pivot_.gesture_contact();
        const bool outside = p.active && g && std::hypot(g->x_m - p.x_m, g->y_m - p.y_m) > config_.pivot.radius_m;
        if (outside && dragging_ && g->id == drag_id_ && !drag_started_ &&
            std::hypot(g->x_m - land_x_, g->y_m - land_y_) < config_.drag_start_m) {
            // not a drag yet: the foot only settles (an earlier glide goes on)
            const double k = std::exp(-dt / config_.inertia_s);
            state_.pan_x *= k;
            state_.pan_y *= k;
            drag_x_ = g->x_m, drag_y_ = g->y_m;
        } else if (outside && dragging_ && g->id == drag_id_) {
            drag_started_ = true;
            if (dt > 0.0) {
                const double a = dt / (dt + config_.drag_smooth_s);
                drag_vx_ += a * ((g->x_m - drag_x_) / dt - drag_vx_);
                drag_vy_ += a * ((g->y_m - drag_y_) / dt - drag_vy_);
            }
            drag_x_ = g->x_m, drag_y_ = g->y_m;
            // the content follows the foot: the view moves the other way
            double vx = -config_.drag_gain * drag_vx_, vy = -config_.drag_gain * drag_vy_;
            const double s = std::hypot(vx, vy);
            if (s > config_.max_speed) vx *= config_.max_speed / s, vy *= config_.max_speed / s;
            state_.pan_x = vx, state_.pan_y = vy;
        } else if (outside) {
            // a new drag: from where the foot lands (a landing is not a drag)
            dragging_ = true;
            drag_started_ = false;
            drag_id_ = g->id;
            drag_x_ = land_x_ = g->x_m, drag_y_ = land_y_ = g->y_m;
            drag_vx_ = drag_vy_ = 0.0;
        } else {
            // released: glide on, slowing
            dragging_ = false;
            const double k = std::exp(-dt / config_.inertia_s);
            state_.pan_x *= k;
            state_.pan_y *= k;
            if (std::hypot(state_.pan_x, state_.pan_y) < 1e-4) state_.pan_x = state_.pan_y = 0.0;
        }
        break;
    }
    case Paradigm::magic_tape: {
        double sx = 0.0, sy = 0.0, sf = 0.0;
        for (const Cursor& c : contacts)
            if (c.force_n >= config_.pivot.min_force_n && std::isfinite(c.x_m) && std::isfinite(c.y_m))
                sx += c.force_n * c.x_m, sy += c.force_n * c.y_m, sf += c.force_n;
        if (sf <= 0.0) {
            state_.pan_x = state_.pan_y = 0.0;
            break;
        }
        const double x = sx / sf, y = sy / sf;
        const auto r = tape();
        const double ex = std::max({r[0] - x, 0.0, x - r[1]}), ey = std::max({r[2] - y, 0.0, y - r[3]});
        pan_towards(x - config_.floor_w_m / 2, y - config_.floor_h_m / 2, std::hypot(ex, ey), config_.tape_gain);
        break;
    }
    }
    return state_;
}

}  // namespace niw::gesture
