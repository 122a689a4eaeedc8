// dsp/gesture: the pivot of seed 2.2.1 (stand, lift a foot: the other is the pivot;
// walking sets none; released when the pivot lifts or moves), the floor widgets (button,
// switch, slider, knob), and the four paradigms of 2.1 on synthetic contact streams with
// known answers (direction, speed, zoom), bad settings refused, nothing allocated per
// frame.
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_count.hpp"
#include "niw/gesture/navigate.hpp"

namespace g = niw::gesture;

namespace {

constexpr double kDt = 0.01;  // 100 frames per second
constexpr double kFoot = 350.0;

// Feeds `frames` frames of the same contacts from time t (advanced).
template <class F>
void feed(F& f, double& t, int frames, const std::vector<g::Cursor>& cs)
{
    for (int k = 0; k < frames; ++k, t += kDt) f.update(t, cs);
}

// A walker: each foot on the floor for 0.7 s at a new place 0.65 m on, the feet
// overlapping 0.1 s (double support), ids new per stance.
std::vector<std::vector<g::Cursor>> walk_frames()
{
    std::vector<std::vector<g::Cursor>> out;
    for (int n = 0; n < 400; ++n) {
        const double t = n * kDt;
        std::vector<g::Cursor> cs;
        for (int step = 0; step < 8; ++step) {
            const double on = step * 0.6, off = on + 0.7;
            if (t >= on && t < off)
                cs.push_back({static_cast<std::uint32_t>(step + 1), 0.2 + 0.3 * step, step % 2 ? 0.85 : 1.0, kFoot});
        }
        out.push_back(cs);
    }
    return out;
}

}  // namespace

TEST(GesturePivot, StandThenLiftSetsThePivot)
{
    g::PivotDetector p;
    double t = 0.0;
    const g::Cursor left{1, 0.8, 1.0, kFoot}, right{2, 0.8, 0.8, kFoot};
    feed(p, t, 150, {left, right});
    EXPECT_FALSE(p.pivot().active) << "two feet: no pivot yet";
    feed(p, t, 10, {right});  // the left foot lifts: alone 0.1 s < alone_s
    EXPECT_FALSE(p.pivot().active);
    feed(p, t, 10, {right});
    ASSERT_TRUE(p.pivot().active);
    EXPECT_EQ(p.pivot().id, 2u);
    EXPECT_NEAR(p.pivot().x_m, 0.8, 1e-12);
    // the gesture foot lands away: it is the gesture contact, the pivot stays
    const g::Cursor out{3, 1.2, 1.1, kFoot};
    feed(p, t, 50, {right, out});
    ASSERT_TRUE(p.pivot().active);
    ASSERT_NE(p.gesture_contact(), nullptr);
    EXPECT_EQ(p.gesture_contact()->id, 3u);
    // the pivot foot lifts: released at once
    feed(p, t, 1, {out});
    EXPECT_FALSE(p.pivot().active);
    EXPECT_EQ(p.gesture_contact(), nullptr);
}

TEST(GesturePivot, WalkingSetsNoPivot)
{
    g::PivotDetector p;
    int active = 0;
    const auto frames = walk_frames();
    for (std::size_t n = 0; n < frames.size(); ++n) active += p.update(n * kDt, frames[n]).active;
    EXPECT_EQ(active, 0);
}

TEST(GesturePivot, ReleasedWhenThePivotMoves)
{
    g::PivotDetector p;
    double t = 0.0;
    feed(p, t, 120, {{2, 0.8, 0.8, kFoot}});
    ASSERT_TRUE(p.pivot().active);
    feed(p, t, 1, {{2, 0.83, 0.8, kFoot}});  // within still_m
    EXPECT_TRUE(p.pivot().active);
    feed(p, t, 1, {{2, 0.9, 0.8, kFoot}});  // beyond: walking resumes
    EXPECT_FALSE(p.pivot().active);
    feed(p, t, 50, {{2, 0.9, 0.8, kFoot}});
    EXPECT_FALSE(p.pivot().active) << "a new dwell is needed";
}

TEST(GesturePivot, LightContactsAndBadSettings)
{
    g::PivotDetector p;
    double t = 0.0;
    feed(p, t, 200, {{2, 0.8, 0.8, 10.0}});  // under min_force_n
    EXPECT_FALSE(p.pivot().active);
    g::PivotConfig bad;
    bad.radius_m = 0.0;
    EXPECT_THROW(p.configure(bad), std::invalid_argument);
    bad = {};
    bad.dwell_s = NAN;
    EXPECT_THROW(g::PivotDetector{bad}, std::invalid_argument);
}

TEST(GestureWidgets, ButtonSwitchSliderKnob)
{
    std::vector<g::WidgetSpec> specs(4);
    specs[0] = {g::WidgetKind::button, "b", 0.0, 0.0, 0.3, 0.3, 0.0};
    specs[1] = {g::WidgetKind::toggle, "s", 0.5, 0.0, 0.8, 0.3, 0.0};
    specs[2] = {g::WidgetKind::slider, "z", 1.5, 0.2, 1.8, 1.6, 0.5};
    specs[3] = {g::WidgetKind::knob, "k", 1.0, 1.0, 0.3, 0.0, 0.5};
    g::Widgets w(specs);
    EXPECT_EQ(w.find("z"), 2);
    EXPECT_EQ(w.find("nothing"), -1);
    const auto st = [&](int k) { return w.states()[static_cast<std::size_t>(k)]; };

    w.update(std::vector<g::Cursor>{{1, 0.1, 0.1, kFoot}, {2, 0.6, 0.1, kFoot}});
    EXPECT_TRUE(st(0).pressed);
    EXPECT_EQ(st(0).event, g::WidgetEvent::press);
    EXPECT_EQ(st(0).value, 1.0);
    EXPECT_EQ(st(1).value, 1.0) << "the switch toggled on";
    w.update(std::vector<g::Cursor>{{1, 0.1, 0.1, kFoot}, {2, 0.6, 0.1, kFoot}});
    EXPECT_EQ(st(0).event, g::WidgetEvent::none);
    EXPECT_EQ(st(1).value, 1.0) << "held: no second toggle";
    w.update(std::vector<g::Cursor>{});
    EXPECT_EQ(st(0).event, g::WidgetEvent::release);
    EXPECT_EQ(st(0).value, 0.0);
    EXPECT_EQ(st(1).value, 1.0);
    w.update(std::vector<g::Cursor>{{3, 0.6, 0.1, kFoot}});
    EXPECT_EQ(st(1).value, 0.0) << "pressed again: off";

    // slider along y: the value follows the foot, even when it drags out sideways
    w.update(std::vector<g::Cursor>{{4, 1.6, 0.2 + 0.35, kFoot}});
    EXPECT_NEAR(st(2).value, 0.25, 1e-12);
    w.update(std::vector<g::Cursor>{{4, 1.9, 0.2 + 1.05, kFoot}});
    EXPECT_NEAR(st(2).value, 0.75, 1e-12);
    EXPECT_EQ(st(2).event, g::WidgetEvent::change);
    w.update(std::vector<g::Cursor>{});
    EXPECT_NEAR(st(2).value, 0.75, 1e-12) << "released: it stays";

    // knob: a quarter turn counter-clockwise is a sixth of its range up (270 degrees)
    w.update(std::vector<g::Cursor>{{5, 1.2, 1.0, kFoot}});
    const double v0 = st(3).value;
    for (int k = 1; k <= 10; ++k) {
        const double a = k * std::numbers::pi / 20.0;
        w.update(std::vector<g::Cursor>{{5, 1.0 + 0.2 * std::cos(a), 1.0 + 0.2 * std::sin(a), kFoot}});
    }
    EXPECT_NEAR(st(3).value - v0, 1.0 / 3.0, 1e-9);

    std::vector<g::WidgetSpec> bad(1);
    bad[0] = {g::WidgetKind::button, "b", 0.3, 0.0, 0.0, 0.3, 0.0};
    EXPECT_THROW(g::Widgets{bad}, std::invalid_argument);
    bad[0] = {g::WidgetKind::slider, "z", 0.0, 0.0, 0.3, 0.3, 2.0};
    EXPECT_THROW(g::Widgets{bad}, std::invalid_argument);
    g::WidgetKind k;
    EXPECT_TRUE(g::parse_widget_kind("switch", k));
    EXPECT_EQ(k, g::WidgetKind::toggle);
    EXPECT_FALSE(g::parse_widget_kind("dial", k));
}

TEST(GestureNavigate, BezelPansFromThePivotTowardsTheFoot)
{
    g::Navigator nav(g::Paradigm::bezel);
    double t = 0.0;
    const g::Cursor pivot{2, 0.8, 0.8, kFoot};
    feed(nav, t, 120, {pivot, {1, 0.8, 1.0, kFoot}});
    feed(nav, t, 30, {pivot});
    EXPECT_EQ(nav.state().pan_x, 0.0);
    // inside the pivot area: nothing
    feed(nav, t, 10, {pivot, {3, 0.9, 0.9, kFoot}});
    EXPECT_EQ(nav.state().pan_x, 0.0);
    // north-east, 0.4 m out: 0.15 m beyond the area at 4 m/s per m = 0.6 m/s at 45 degrees
    const double d = 0.4 / std::numbers::sqrt2;
    feed(nav, t, 10, {pivot, {4, 0.8 + d, 0.8 + d, kFoot}});
    EXPECT_NEAR(std::hypot(nav.state().pan_x, nav.state().pan_y), 0.6, 1e-9);
    EXPECT_NEAR(std::atan2(nav.state().pan_y, nav.state().pan_x), std::numbers::pi / 4, 1e-9);
    // far out: capped at max_speed
    feed(nav, t, 10, {pivot, {4, 0.8 - 1.0, 0.8, kFoot}});
    EXPECT_NEAR(nav.state().pan_x, -2.0, 1e-9);
    EXPECT_EQ(nav.zoom_by(2.0), true);
    EXPECT_EQ(nav.state().zoom, 2.0);
    EXPECT_EQ(nav.zoom_by(NAN), false);
}

TEST(GestureNavigate, SlidingDragsAndGlides)
{
    g::Navigator nav(g::Paradigm::sliding);
    double t = 0.0;
    const g::Cursor pivot{2, 0.8, 0.8, kFoot};
    feed(nav, t, 120, {pivot, {1, 0.8, 1.0, kFoot}});
    feed(nav, t, 30, {pivot});
    // the other foot lands 0.5 m north and slides east at 0.5 m/s for 0.8 s (the drag
    // starts once it has moved 3 cm)
    feed(nav, t, 5, {pivot, {3, 0.8, 1.3, kFoot}});
    EXPECT_EQ(nav.state().pan_x, 0.0) << "landing is not dragging";
    for (int k = 1; k <= 5; ++k, t += kDt) nav.update(t, std::vector<g::Cursor>{pivot, {3, 0.8 + 0.005 * k, 1.3, kFoot}});
    EXPECT_EQ(nav.state().pan_x, 0.0) << "2.5 cm: not a drag yet";
    for (int k = 6; k <= 80; ++k, t += kDt) nav.update(t, std::vector<g::Cursor>{pivot, {3, 0.8 + 0.005 * k, 1.3, kFoot}});
    EXPECT_NEAR(nav.state().pan_x, -0.5, 1e-3) << "the view moves against the drag";
    EXPECT_NEAR(nav.state().pan_y, 0.0, 1e-9);
    // lifted: it glides on, slowing with the time constant (0.8 s)
    const double v0 = nav.state().pan_x;
    feed(nav, t, 80, {pivot});
    EXPECT_NEAR(nav.state().pan_x, v0 * std::exp(-0.8 / 0.8), 1e-3);
}

TEST(GestureNavigate, MagicTapeAndClassic)
{
    g::Navigator tape(g::Paradigm::magic_tape);
    double t = 0.0;
    feed(tape, t, 10, {{1, 0.9, 0.9, kFoot}, {2, 1.0, 0.9, kFoot}});
    EXPECT_EQ(tape.state().pan_x, 0.0) << "inside the tape";
    const double x1 = tape.tape()[1];
    feed(tape, t, 10, {{1, x1 + 0.2, 0.9144, kFoot}, {2, x1 + 0.2, 0.9144, kFoot}});
    EXPECT_NEAR(tape.state().pan_x, 3.0 * 0.2, 1e-9);
    EXPECT_NEAR(tape.state().pan_y, 0.0, 1e-9);
    EXPECT_FALSE(tape.zoom_by(0.0));

    g::Navigator classic(g::Paradigm::classic);
    const auto layout = g::classic_layout(classic.config());
    ASSERT_EQ(layout.size(), 5u);
    const auto centre = [&](int k) {
        return g::Cursor{9, (layout[k].x0 + layout[k].x1) / 2, (layout[k].y0 + layout[k].y1) / 2, kFoot};
    };
    feed(classic, t, 5, {centre(0)});  // north
    EXPECT_EQ(classic.state().pan_y, 0.5);
    EXPECT_EQ(classic.state().pan_x, 0.0);
    feed(classic, t, 5, {centre(3)});  // west
    EXPECT_EQ(classic.state().pan_x, -0.5);
    feed(classic, t, 5, {});
    EXPECT_EQ(classic.state().pan_x, 0.0);
    // the slider's top: zoom 4; its middle: 1
    feed(classic, t, 5, {{9, layout[4].x0 + 0.1, layout[4].y1, kFoot}});
    EXPECT_NEAR(classic.state().zoom, 4.0, 1e-9);
    feed(classic, t, 5, {{9, layout[4].x0 + 0.1, (layout[4].y0 + layout[4].y1) / 2, kFoot}});
    EXPECT_NEAR(classic.state().zoom, 1.0, 1e-9);
    EXPECT_FALSE(classic.zoom_by(2.0)) << "crouch and jump do not zoom the classic interface";

    g::Paradigm p;
    EXPECT_TRUE(g::parse_paradigm("magic-tape", p));
    EXPECT_FALSE(g::parse_paradigm("teleport", p));
    g::NavConfig bad;
    bad.tape_inset_m = 1.0;
    EXPECT_THROW(g::Navigator(g::Paradigm::magic_tape, bad), std::invalid_argument);
}

TEST(GestureNavigate, NoAllocationPerFrame)
{
    for (g::Paradigm p : {g::Paradigm::classic, g::Paradigm::bezel, g::Paradigm::sliding, g::Paradigm::magic_tape}) {
        g::Navigator nav(p);
        const auto frames = walk_frames();
        nav.update(0.0, frames[0]);
        niw::test::AllocationCounter count;
        for (std::size_t n = 1; n < frames.size(); ++n) nav.update(n * kDt, frames[n]);
        EXPECT_EQ(count.allocations(), 0u) << g::paradigm_name(p);
    }
}
