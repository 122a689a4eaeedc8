// Modal synthesis of a simply supported Kirchhoff plate (niw/sim/pavement_slab.hpp).
#include "niw/sim/pavement_slab.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace niw::sim {

double StrikePulse::force_n(double t) const
{
    double f = 0.0;
    if (t >= 0.0 && t <= 10.0 * rise_s && rise_s > 0.0) f += peak_n * (t / rise_s) * std::exp(1.0 - t / rise_s);
    if (t >= 0.0 && t <= click_duration_s && click_duration_s > 0.0) {
        const double s = std::sin(std::numbers::pi * t / click_duration_s);
        f += click_n * s * s;
    }
    return f;
}

double StrikePulse::length_s() const { return std::max(10.0 * rise_s, click_duration_s); }

PavementSlab::PavementSlab(const SlabParams& p, std::span<const Point2> sensors, double rate_hz, double max_hz)
    : p_(p), rate_(rate_hz), sensors_(sensors.size())
{
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument("pavement slab: rate must be > 0");
    if (!(p.length_x_m > 0.0 && p.length_y_m > 0.0 && p.thickness_m > 0.0 && p.youngs_pa > 0.0 &&
          p.density_kg_m3 > 0.0 && p.poisson >= 0.0 && p.poisson < 0.5 && p.loss_factor >= 0.0 &&
          p.support_decay_per_s >= 0.0))
        throw std::invalid_argument("pavement slab: dimensions, stiffness and density must be > 0, 0 <= nu < 0.5");
    if (max_hz <= 0.0) max_hz = 0.45 * rate_hz;
    max_hz = std::min(max_hz, 0.5 * rate_hz);
    const double h = p.thickness_m;
    const double d = p.youngs_pa * h * h * h / (12.0 * (1.0 - p.poisson * p.poisson));
    stiffness_ = std::sqrt(d / (p.density_kg_m3 * h));
    const double pi = std::numbers::pi;
    const double w_max = 2.0 * pi * max_hz;
    for (int m = 1;; ++m) {
        const double km = m * pi / p.length_x_m;
        if (stiffness_ * km * km > w_max) break;
        for (int n = 1;; ++n) {
            const double kn = n * pi / p.length_y_m;
            const double w = stiffness_ * (km * km + kn * kn);
            if (w > w_max) break;
            const double sigma = 0.5 * p.loss_factor * w + p.support_decay_per_s;
            if (sigma >= w) continue;  // overdamped: no oscillation to speak of
            m_.push_back(m);
            n_.push_back(n);
            omega_.push_back(w);
            sigma_.push_back(sigma);
        }
    }
    at_sensor_.resize(omega_.size() * sensors_);
    for (std::size_t k = 0; k < omega_.size(); ++k)
        for (std::size_t s = 0; s < sensors_; ++s) at_sensor_[k * sensors_ + s] = mode_shape(k, sensors[s].x_m, sensors[s].y_m);
}

double PavementSlab::mode_shape(std::size_t k, double x_m, double y_m) const
{
    const double u = (x_m - p_.origin_x_m) / p_.length_x_m, v = (y_m - p_.origin_y_m) / p_.length_y_m;
    return std::sin(m_[k] * std::numbers::pi * u) * std::sin(n_[k] * std::numbers::pi * v);
}

bool PavementSlab::on_plate(double x_m, double y_m) const
{
    return x_m > p_.origin_x_m && x_m < p_.origin_x_m + p_.length_x_m && y_m > p_.origin_y_m &&
           y_m < p_.origin_y_m + p_.length_y_m;
}

double PavementSlab::phase_speed_m_s(double hz) const { return std::sqrt(2.0 * std::numbers::pi * hz * stiffness_); }

void PavementSlab::add_strike(const Strike& st, std::span<float> out, double gain) const
{
    const std::size_t s_n = sensors_;
    if (s_n == 0 || out.size() % s_n != 0) throw std::invalid_argument("pavement slab: output is not whole frames");
    const long frames = static_cast<long>(out.size() / s_n);
    const double dt = 1.0 / rate_;
    const long n0 = std::max(0L, static_cast<long>(std::ceil(st.t_s * rate_)));
    if (n0 >= frames) return;
    // The force, sampled from the strike's first sample on (sub-sample start times kept).
    const double pulse_s = st.pulse.length_s();
    const long pulse_n = static_cast<long>(std::ceil(pulse_s * rate_)) + 2;
    std::vector<double> force(static_cast<std::size_t>(pulse_n));
    for (long i = 0; i < pulse_n; ++i) force[static_cast<std::size_t>(i)] = st.pulse.force_n((n0 + i) * dt - st.t_s);

    // Each mode's displacement (impulse invariance of exp(-sigma t) sin(omega_d t) /
    // (M omega_d), M = rho h a b / 4 the modal mass), summed at the sensors; the
    // accelerations are its second difference (within 6 dB of omega^2 up to 0.45 rate).
    long longest = 0;
    for (double sg : sigma_) longest = std::max(longest, static_cast<long>(std::ceil(10.4 / sg * rate_)));
    const long len = std::min(frames - n0, longest + pulse_n) + 1;
    std::vector<double> u(static_cast<std::size_t>((len + 1) * static_cast<long>(s_n)), 0.0), q(static_cast<std::size_t>(len));
    const double modal_mass = p_.density_kg_m3 * p_.thickness_m * p_.length_x_m * p_.length_y_m / 4.0;
    for (std::size_t k = 0; k < omega_.size(); ++k) {
        const double src = mode_shape(k, st.x_m, st.y_m);
        if (src == 0.0) continue;
        const double w = omega_[k], sg = sigma_[k];
        const double wd = std::sqrt(w * w - sg * sg);
        const double r = std::exp(-sg * dt), th = wd * dt;
        const double a1 = 2.0 * r * std::cos(th), a2 = -r * r, b1 = r * std::sin(th);
        const double scale = src * dt / (modal_mass * wd);
        // 90 dB of decay (exp(-10.4)), but never shorter than the pulse.
        const long n_k = std::min(len, static_cast<long>(std::ceil(10.4 / sg * rate_)) + pulse_n);
        double y1 = 0.0, y2 = 0.0;
        for (long i = 0; i < n_k; ++i) {
            const double x_prev = i >= 1 && i - 1 < pulse_n ? force[static_cast<std::size_t>(i - 1)] : 0.0;
            const double y = a1 * y1 + a2 * y2 + b1 * x_prev;
            q[static_cast<std::size_t>(i)] = y * scale;
            y2 = y1;
            y1 = y;
        }
        // Fade the last fifth out (raised cosine): a mode cut off abruptly, even 90 dB
        // down, clicks in the second difference.
        const long fade = n_k / 5;
        for (long i = n_k - fade; i < n_k && fade > 0; ++i)
            q[static_cast<std::size_t>(i)] *= 0.5 * (1.0 + std::cos(std::numbers::pi * static_cast<double>(i - (n_k - fade)) / static_cast<double>(fade)));
        const double* phi = &at_sensor_[k * s_n];
        for (long i = 0; i < n_k; ++i) {
            double* row = &u[static_cast<std::size_t>(i) * s_n];
            const double qi = q[static_cast<std::size_t>(i)];
            for (std::size_t s = 0; s < s_n; ++s) row[s] += phi[s] * qi;
        }
    }
    // a[i] = (u[i+1] - 2 u[i] + u[i-1]) / dt^2, u[-1] = 0 (at rest before the strike).
    const double k2 = gain * rate_ * rate_;
    for (long i = 0; i + 1 <= len && n0 + i < frames; ++i) {
        for (std::size_t s = 0; s < s_n; ++s) {
            const double prev = i > 0 ? u[static_cast<std::size_t>(i - 1) * s_n + s] : 0.0;
            const double next = i + 1 < len ? u[static_cast<std::size_t>(i + 1) * s_n + s] : 0.0;
            const double a = (next - 2.0 * u[static_cast<std::size_t>(i) * s_n + s] + prev) * k2;
            out[static_cast<std::size_t>(n0 + i) * s_n + s] += static_cast<float>(a);
        }
    }
}

}  // namespace niw::sim
