// A tile under a user's feet, as its sensors see it (niw/sim/tile_pose.hpp).
#include "niw/sim/tile_pose.hpp"

#include <cmath>
#include <random>

namespace niw::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

// The foot's force (N) at time t: on at 2 s, off at 6 s, on at 8 s, off at 11 s.
double foot_force(double t, double weight)
{
    struct Stance {
        double on, off;
    };
    const Stance stances[] = {{2.0, 6.0}, {8.0, 11.0}};
    for (const Stance& s : stances) {
        if (t < s.on || t > s.off + 0.1) continue;
        const double tau = t - s.on;
        double f = weight * (1.0 - std::exp(-tau / 0.03));
        f += 0.6 * weight * (tau / 0.008) * std::exp(1.0 - tau / 0.008);  // heel impact
        f *= 1.0 + 0.05 * std::sin(2.0 * kPi * 0.4 * tau);               // sway
        if (t > s.off) f *= 0.5 + 0.5 * std::cos(kPi * (t - s.off) / 0.1);  // step off
        return f;
    }
    return 0.0;
}

}  // namespace

TilePoseRecord simulate_tile_pose(const TilePoseSimParams& p)
{
    std::mt19937_64 rng(p.seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    const int over = 16;
    const double dt = 1.0 / (p.rate_hz * over);
    const double m = p.tile_mass_kg, k = p.stiffness_n_per_m;
    const double c = 2.0 * p.damping_ratio * std::sqrt(k * m);
    const double weight = p.body_mass_kg * kG;
    const std::size_t n = static_cast<std::size_t>(std::llround(p.seconds * p.rate_hz));
    TilePoseRecord r;
    double x = 0.0, v = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        double acc = 0.0, reaction = 0.0;
        for (int s = 0; s < over; ++s) {
            const double t = (static_cast<double>(i) + static_cast<double>(s) / over) / p.rate_hz;
            reaction = k * x + c * v;
            acc = (foot_force(t, weight) - reaction) / m;
            v += dt * acc;
            x += dt * v;
        }
        const double t = static_cast<double>(i) / p.rate_hz;
        reaction = k * x + c * v;
        acc = (foot_force(t, weight) - reaction) / m;
        // Centre of pressure on the tile (fractions of the span) with a slow sway.
        const double u = 0.40 + 0.06 * std::sin(2.0 * kPi * 0.3 * t);
        const double w = 0.55 + 0.06 * std::cos(2.0 * kPi * 0.25 * t);
        const double wts[4] = {(1 - u) * (1 - w), u * (1 - w), (1 - u) * w, u * w};
        std::array<double, 4> forces{};
        double d[4];
        for (int j = 0; j < 4; ++j) {
            d[j] = 4.0 * wts[j] * x;
            forces[static_cast<std::size_t>(j)] = reaction * wts[j] * (1.0 + p.force_gain_error) + p.force_noise_n * unit(rng);
        }
        const double sx = p.install_slope_x - ((d[1] + d[3]) - (d[0] + d[2])) / (2.0 * p.span_m);
        const double sy = p.install_slope_y - ((d[2] + d[3]) - (d[0] + d[1])) / (2.0 * p.span_m);
        r.accel.push_back({kG * sx + p.accel_noise * unit(rng), kG * sy + p.accel_noise * unit(rng),
                           kG - acc + p.accel_bias + p.accel_noise * unit(rng)});
        r.forces.push_back(forces);
        r.deflection_m.push_back(x);
        r.slope_x.push_back(sx);
        r.slope_y.push_back(sy);
    }
    return r;
}

}  // namespace niw::sim
