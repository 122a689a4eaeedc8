// The finite-difference plate (dsp/include/niw/sim/pavement_plate.hpp): the scheme's
// energy is conserved without damping and falls with it; a bending wave packet reaches a
// farther point later at the plate's group velocity; the discrete plate is reciprocal
// (source and sensor swapped, the same signal) on an inhomogeneous slab with a joint; long
// runs at the chosen step stay bounded, and 2% beyond the limit blow up; damping rises
// with frequency; on a homogeneous rectangle it agrees with the modal simulator
// (pavement_slab.hpp) below its band.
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

TEST(PavementPlate, TheStabilityLimitIsTheSchemesOwn)
{
    // On a homogeneous plate the bound is tight (the biharmonic's largest eigenvalue
    // approaches Gershgorin's 64 / h^4): 2% past it the run blows up, at it the energy holds.
    auto final_energy = [](double courant) {
        PlateParams p = small_plate();
        p.inhomogeneity = 0.0, p.subgrade_n_m3 = 0.0, p.joints.clear();
        p.loss_factor = 0.0, p.support_decay_per_s = 0.0, p.courant = courant;
        PlateGrid g(p);
        const std::vector<double> e = energies(g, 1.0, 1.0, 20000, 20000);
        g.step();
        return g.energy() / e.front();
    };
    EXPECT_NEAR(final_energy(1.0), 1.0, 5e-3);
    const double beyond = final_energy(1.02);
    EXPECT_TRUE(!std::isfinite(beyond) || beyond > 1e6) << beyond;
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

TEST(PavementPlate, OnARectangleItAgreesWithTheModalSlab)
{
    // Where the two simulators' physics coincide (a homogeneous rectangle, simply
    // supported, the same damping law sigma0 + eta omega / 2) their recordings must agree
    // below the plate's band (here under 250 Hz, 11-18 grid points per wavelength): finite
    // differences against modal synthesis, two methods, one plate.
    PlateParams p;
    p.outline = {{0, 0}, {3.1, 0}, {3.1, 2.7}, {0, 2.7}};
    p.thickness_m = 0.12, p.inhomogeneity = 0.0, p.max_hz = 1000, p.ring_s = 0.3;
    const double rate = 8000;
    const std::vector<Point2> sensors = {{0.7, 0.6}, {2.3, 1.9}};
    const PlateSlab plate(p, sensors, rate);
    // The modal rectangle between the first nodes outside the mask, along a row and a column.
    const PlateGrid& g = plate.grid();
    int x_lo = g.nx(), x_hi = -1, y_lo = g.ny(), y_hi = -1;
    for (int iy = 0; iy < g.ny(); ++iy)
        for (int ix = 0; ix < g.nx(); ++ix)
            if (g.node_inside(ix, iy)) x_lo = std::min(x_lo, ix), x_hi = std::max(x_hi, ix), y_lo = std::min(y_lo, iy), y_hi = std::max(y_hi, iy);
    SlabParams m;
    m.origin_x_m = g.origin_x_m() + (x_lo - 1) * g.spacing_m(), m.length_x_m = (x_hi - x_lo + 2) * g.spacing_m();
    m.origin_y_m = g.origin_y_m() + (y_lo - 1) * g.spacing_m(), m.length_y_m = (y_hi - y_lo + 2) * g.spacing_m();
    m.thickness_m = p.thickness_m, m.youngs_pa = p.youngs_pa, m.poisson = p.poisson, m.density_kg_m3 = p.density_kg_m3;
    m.loss_factor = p.loss_factor, m.support_decay_per_s = p.support_decay_per_s;
    const PavementSlab modal(m, sensors, rate, 1000);

    Strike s;
    s.t_s = 0.02, s.x_m = 1.6, s.y_m = 1.1;
    s.pulse = nominal_pulse(Shoe::soft);
    const std::size_t frames = 1024;  // 0.128 s
    std::vector<float> a(frames * 2), b(frames * 2);
    plate.add_strike(s, a);
    modal.add_strike(s, b);
    // Both low-passed at 250 Hz (a 2nd-order Butterworth run forwards and backwards).
    auto lowpass = [&](std::vector<float>& x, int ch) {
        const double w = std::tan(std::numbers::pi * 250 / rate), n = 1 / (1 + std::sqrt(2.0) * w + w * w);
        const double b0 = w * w * n, a1 = 2 * (w * w - 1) * n, a2 = (1 - std::sqrt(2.0) * w + w * w) * n;
        std::vector<double> y(frames);
        for (std::size_t f = 0; f < frames; ++f) y[f] = x[2 * f + ch];
        for (int pass = 0; pass < 2; ++pass) {
            double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
            for (std::size_t k = 0; k < frames; ++k) {
                const std::size_t f = pass ? frames - 1 - k : k;
                const double v = b0 * (y[f] + 2 * x1 + x2) - a1 * y1 - a2 * y2;
                x2 = x1, x1 = y[f], y2 = y1, y1 = v, y[f] = v;
            }
        }
        return y;
    };
    for (int ch = 0; ch < 2; ++ch) {
        const std::vector<double> u = lowpass(a, ch), v = lowpass(b, ch);
        double uv = 0, uu = 0, vv = 0;
        for (std::size_t f = 0; f < frames; ++f) uv += u[f] * v[f], uu += u[f] * u[f], vv += v[f] * v[f];
        ASSERT_GT(vv, 0.0);
        EXPECT_GT(uv / std::sqrt(uu * vv), 0.95) << "sensor " << ch;  // measured 0.984, 0.985
        EXPECT_NEAR(std::sqrt(uu / vv), 1.0, 0.05) << "sensor " << ch;  // 1.005, 1.003
    }
}
