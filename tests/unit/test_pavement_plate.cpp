// The finite-difference plate (dsp/include/niw/sim/pavement_plate.hpp): the scheme's
// energy is conserved without damping and falls with it; a bending wave packet reaches a
// farther point later at the plate's group velocity; the discrete plate is reciprocal
// (source and sensor swapped, the same signal) on an inhomogeneous slab with a joint; long
// runs at the chosen step stay bounded; damping rises with frequency.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "niw/sim/pavement_plate.hpp"
#include "niw/sim/pavement_walk.hpp"

using namespace niw::sim;

namespace {

PlateParams small_plate()
{
    PlateParams p;
    p.outline = {{0, 0}, {2.1, 0.1}, {2.4, 1.9}, {0.3, 2.2}, {-0.2, 1.1}};
    p.thickness_m = 0.1;
    p.max_hz = 500;
    p.inhomogeneity = 0.2;
    p.field_scale_m = 0.5;
    p.subgrade_n_m3 = 2e7;
    p.joints = {{{1.2, -0.1}, {1.3, 2.3}, 0.05}};
    return p;
}

// A smooth 4 ms push (Hann) at a point, then `steps` free steps; the energy after each
// `every` steps.
std::vector<double> energies(PlateGrid& g, double x, double y, long steps, long every)
{
    const long push_n = static_cast<long>(0.004 / g.step_s());
    std::vector<double> e;
    for (long n = 0; n < push_n + steps; ++n) {
        if (n < push_n) g.push(x, y, 100.0 * std::pow(std::sin(std::numbers::pi * n / push_n), 2));
        g.step();
        if (n >= push_n && (n - push_n) % every == 0) e.push_back(g.energy());
    }
    return e;
}

}  // namespace

TEST(PavementPlate, EnergyIsConservedWithoutDampingAndFallsWithIt)
{
    PlateParams p = small_plate();
    p.loss_factor = 0.0, p.support_decay_per_s = 0.0;
    PlateGrid free_plate(p);
    ASSERT_GT(free_plate.nodes_inside(), 200u);
    const std::vector<double> e = energies(free_plate, 0.7, 0.9, 20000, 500);
    ASSERT_GT(e.front(), 0.0);
    for (double v : e) EXPECT_NEAR(v / e.front(), 1.0, 2e-3);

    p = small_plate();  // the default damping
    PlateGrid damped(p);
    const long steps = static_cast<long>(0.5 / damped.step_s());
    const std::vector<double> d = energies(damped, 0.7, 0.9, steps, 500);
    for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LE(d[i], d[i - 1] * (1 + 1e-9)) << "at " << i;
    // sigma0 = 8 /s alone takes the energy down by exp(-16 t) in 0.5 s.
    EXPECT_LT(d.back() / d.front(), std::exp(-16.0 * 0.49));
}

TEST(PavementPlate, AWavePacketTravelsAtTheGroupVelocity)
{
    // A homogeneous 12 cm slab, large enough that no reflection reaches the points before
    // the direct packet has passed (the first, off the edge behind the source, 28 ms at the
    // nearer point); a 300 Hz Gaussian tone burst at (8, 12), points 2 m and 8 m away.
    PlateParams p;
    p.outline = {{0, 0}, {30, 0}, {30, 24}, {0, 24}};
    p.thickness_m = 0.12;
    p.inhomogeneity = 0.0;
    p.loss_factor = 0.0, p.support_decay_per_s = 0.0;
    p.max_hz = 600;
    PlateGrid g(p);
    const double f0 = 300, sd = 0.0033, t_c = 0.01;
    const double near_x = 10, far_x = 16, y = 12;
    const long steps = static_cast<long>(0.026 / g.step_s());
    double best_near = 0, best_far = 0, t_near = 0, t_far = 0;
    for (long n = 0; n < steps; ++n) {
        const double t = n * g.step_s();
        g.push(8, y, std::exp(-0.5 * std::pow((t - t_c) / sd, 2)) * std::sin(2 * std::numbers::pi * f0 * t));
        g.step();
        // The envelope: displacement squared plus its quarter-period-delayed square
        // approximated by the velocity's (analytic-signal magnitude of a narrowband wave).
        const double a = g.displacement(near_x, y), b = g.displacement(far_x, y);
        const double va = g.acceleration(near_x, y) / std::pow(2 * std::numbers::pi * f0, 2);
        const double vb = g.acceleration(far_x, y) / std::pow(2 * std::numbers::pi * f0, 2);
        const double ea = a * a + va * va, eb = b * b + vb * vb;
        if (ea > best_near) best_near = ea, t_near = t;
        if (eb > best_far) best_far = eb, t_far = t;
    }
    const double cg = 2.0 * std::sqrt(2 * std::numbers::pi * f0 * g.kappa());  // ~970 m/s
    ASSERT_GT(t_far, t_near);
    const double measured = (far_x - near_x) / (t_far - t_near);
    EXPECT_NEAR(measured / cg, 1.0, 0.12) << "measured " << measured << " m/s, group velocity " << cg;
    // And not the phase velocity (half of it): the test tells the two apart.
    EXPECT_GT(measured, 0.75 * cg);
}

TEST(PavementPlate, SourceAndSensorSwappedGiveTheSameSignal)
{
    PlateParams p = small_plate();
    p.ring_s = 0.4;
    const Point2 a{0.4, 0.5}, b{1.9, 1.6}, c{0.9, 1.8};
    const double rate = 4000;
    const std::vector<Point2> sensors = {a, b};
    const PlateSlab slab(p, sensors, rate);
    const std::size_t frames = static_cast<std::size_t>(0.6 * rate);
    Strike s;
    s.t_s = 0.05;
    s.pulse = nominal_pulse(Shoe::hard);
    std::vector<float> at_a(frames * 2), at_b(frames * 2), at_c(frames * 2);
    s.x_m = a.x_m, s.y_m = a.y_m;
    slab.add_strike(s, at_a);
    s.x_m = b.x_m, s.y_m = b.y_m;
    slab.add_strike(s, at_b);
    s.x_m = c.x_m, s.y_m = c.y_m;
    slab.add_strike(s, at_c);
    double peak = 0, diff = 0, other = 0;
    for (std::size_t f = 0; f < frames; ++f) {
        const double ab = at_a[2 * f + 1], ba = at_b[2 * f];  // strike at a heard at b, and back
        peak = std::max(peak, std::abs(ab));
        diff = std::max(diff, std::abs(ab - ba));
        other = std::max(other, std::abs(ab - at_c[2 * f]));  // from c: another signal
    }
    ASSERT_GT(peak, 0.0);
    // The scheme is exactly reciprocal (with the grid in double the two signals agree to
    // 4e-10 of the peak); its float state leaves 1e-4 (homogeneous) to 1e-3 (this slab)
    // of rounding, against a difference of 0.3 or more from another point.
    EXPECT_LT(diff / peak, 3e-3);
    EXPECT_GT(other / peak, 0.3);
}

TEST(PavementPlate, LongRunsAtTheChosenStepStayBounded)
{
    // At the full stability limit (courant 1), undamped, with every feature that changes
    // the operator (inhomogeneity, a joint, the subgrade): 100000 steps, ~3 s of slab time.
    PlateParams p = small_plate();
    p.courant = 1.0;
    p.inhomogeneity = 0.3;
    p.loss_factor = 0.0, p.support_decay_per_s = 0.0;
    PlateGrid g(p);
    EXPECT_DOUBLE_EQ(g.step_s(), g.stable_step_s());
    const std::vector<double> e = energies(g, 1.6, 0.4, 100000, 5000);
    for (double v : e) {
        ASSERT_TRUE(std::isfinite(v));
        EXPECT_NEAR(v / e.front(), 1.0, 5e-3);
    }
}

TEST(PavementPlate, DampingRisesWithFrequency)
{
    // Two tone bursts, 100 Hz and 450 Hz, of equal energy: the higher one dies faster.
    auto decay_per_s = [](double f0) {
        PlateParams p = small_plate();
        p.joints.clear();
        p.subgrade_n_m3 = 0;
        p.support_decay_per_s = 2.0;
        p.loss_factor = 0.05;
        PlateGrid g(p);
        // Over 80 ms from just after the burst (later, the burst's faint leakage into the
        // slab's lowest modes would dominate the 450 Hz energy).
        const long n_on = static_cast<long>(0.04 / g.step_s()), n_all = n_on + 100 + static_cast<long>(0.08 / g.step_s());
        double e_early = 0, e_late = 0;
        for (long n = 0; n < n_all; ++n) {
            const double t = n * g.step_s();
            if (n < n_on) g.push(0.8, 0.7, std::pow(std::sin(std::numbers::pi * n / n_on), 2) * std::sin(2 * std::numbers::pi * f0 * t));
            g.step();
            if (n == n_on + 100) e_early = g.energy();
            if (n == n_all - 1) e_late = g.energy();
        }
        return std::log(e_early / e_late) / 2.0 / ((n_all - 1 - n_on - 100) * g.step_s());
    };
    const double lo = decay_per_s(100), hi = decay_per_s(450);
    // Expected sigma0 + eta omega / 2: 2 + 15.7 = 17.7 /s at 100 Hz, 2 + 70.7 /s at 450 Hz.
    EXPECT_NEAR(lo, 2.0 + 0.05 * std::numbers::pi * 100, 6.0);
    EXPECT_NEAR(hi, 2.0 + 0.05 * std::numbers::pi * 450, 20.0);
    EXPECT_GT(hi, 2.5 * lo);
}
