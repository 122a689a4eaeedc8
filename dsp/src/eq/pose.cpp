// Tile pose: tilt and deflection from accelerometer and force sensors (niw/eq/pose.hpp).
#include "niw/eq/pose.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "fft.hpp"
#include "niw/eq/spectrum.hpp"

namespace niw::eq {

namespace {

using Section = TilePoseEstimator::Section;

// Second-order Butterworth, bilinear with prewarping.
Section butterworth(double hz, double rate, bool highpass)
{
    const double k = std::tan(kPi * hz / rate);
    const double q = std::sqrt(2.0);
    const double norm = 1.0 / (1.0 + q * k + k * k);
    Section s;
    if (highpass) {
        s.b0 = norm;
        s.b1 = -2.0 * norm;
        s.b2 = norm;
    } else {
        s.b0 = k * k * norm;
        s.b1 = 2.0 * s.b0;
        s.b2 = s.b0;
    }
    s.a1 = 2.0 * (k * k - 1.0) * norm;
    s.a2 = (1.0 - q * k + k * k) * norm;
    return s;
}

// The live band-limited double integrator: high-pass, integrate, high-pass, integrate,
// high-pass (trapezoidal integration).
struct BandLimitedIntegrator {
    Section hp_a, hp_v, hp_x;
    double dt, v = 0, x = 0, prev_a = 0, prev_v = 0;
    BandLimitedIntegrator(double drift_hz, double rate)
        : hp_a(butterworth(drift_hz, rate, true)),
          hp_v(hp_a),
          hp_x(hp_a),
          dt(1.0 / rate)
    {
    }
    double run(double accel)
    {
        const double a = hp_a.run(accel);
        v += 0.5 * dt * (a + prev_a);
        prev_a = a;
        const double vh = hp_v.run(v);
        x += 0.5 * dt * (vh + prev_v);
        prev_v = vh;
        return hp_x.run(x);
    }
};

std::vector<double> double_integral(std::span<const double> a, double dt)
{
    std::vector<double> x(a.size(), 0.0);
    double v = 0.0, pos = 0.0;
    for (std::size_t i = 1; i < a.size(); ++i) {
        const double nv = v + 0.5 * dt * (a[i] + a[i - 1]);
        pos += 0.5 * dt * (nv + v);
        v = nv;
        x[i] = pos;
    }
    return x;
}

}  // namespace

const char* validate(const PoseConfig& c)
{
    if (!(c.rate_hz > 0) || !std::isfinite(c.rate_hz)) return "the sample rate must be positive";
    for (double f : {c.gravity_lowpass_hz, c.drift_hz, c.crossover_hz})
        if (!(f > 0) || !(f < c.rate_hz / 4)) return "filter frequencies must lie between 0 and a quarter of the rate";
    if (!(c.stiffness_n_per_m > 0) || !(c.span_m > 0) || !(c.g > 0)) return "stiffness, span and g must be positive";
    return nullptr;
}

const char* integration_name(Integration m)
{
    switch (m) {
    case Integration::naive: return "naive";
    case Integration::highpass: return "highpass";
    case Integration::frequency_domain: return "frequency-domain";
    case Integration::detrended: return "detrended";
    case Integration::force_only: return "force-only";
    case Integration::force_fused: return "force-fused";
    }
    return "?";
}

std::vector<double> displacement(std::span<const double> accel_z, std::span<const double> total_force_n,
                                 const PoseConfig& c, Integration method)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    if (accel_z.size() < 4) throw std::invalid_argument("too short a record");
    for (double v : accel_z)
        if (!std::isfinite(v)) throw std::invalid_argument("an acceleration is not a finite number");
    const std::size_t n = accel_z.size();
    const double dt = 1.0 / c.rate_hz;
    // Downward acceleration of the tile: g0 - a_z, g0 the reading at rest (first 0.5 s).
    const std::size_t rest = std::max<std::size_t>(1, std::min(n, static_cast<std::size_t>(0.5 * c.rate_hz)));
    double g0 = 0.0;
    for (std::size_t i = 0; i < rest; ++i) g0 += accel_z[i];
    g0 /= static_cast<double>(rest);
    std::vector<double> a(n);
    for (std::size_t i = 0; i < n; ++i) a[i] = g0 - accel_z[i];

    switch (method) {
    case Integration::naive: return double_integral(a, dt);
    case Integration::highpass: {
        BandLimitedIntegrator bl(c.drift_hz, c.rate_hz);
        std::vector<double> x(n);
        for (std::size_t i = 0; i < n; ++i) x[i] = bl.run(a[i]);
        return x;
    }
    case Integration::frequency_domain: {
        std::size_t N = 1;
        while (N < 2 * n) N <<= 1;
        auto A = detail::rfft(a, N);
        for (std::size_t k = 0; k < A.size(); ++k) {
            const double hz = static_cast<double>(k) * c.rate_hz / static_cast<double>(N);
            const double w = 2.0 * kPi * hz;
            A[k] = (hz >= c.drift_hz && hz <= c.rate_hz / 4) ? -A[k] / (w * w) / static_cast<double>(N) : 0.0;
        }
        // x'' = a, so X = -A / w^2.
        auto x = detail::irfft(A, N);
        x.resize(n);
        return x;
    }
    case Integration::detrended: {
        std::vector<double> x = double_integral(a, dt);
        Eigen::MatrixXd T(static_cast<Eigen::Index>(n), 3);
        Eigen::VectorXd y(static_cast<Eigen::Index>(n));
        for (std::size_t i = 0; i < n; ++i) {
            const double t = static_cast<double>(i) / static_cast<double>(n);
            T(static_cast<Eigen::Index>(i), 0) = 1.0;
            T(static_cast<Eigen::Index>(i), 1) = t;
            T(static_cast<Eigen::Index>(i), 2) = t * t;
            y(static_cast<Eigen::Index>(i)) = x[i];
        }
        const Eigen::VectorXd coef = T.colPivHouseholderQr().solve(y);
        for (std::size_t i = 0; i < n; ++i) {
            const double t = static_cast<double>(i) / static_cast<double>(n);
            x[i] -= coef(0) + coef(1) * t + coef(2) * t * t;
        }
        return x;
    }
    case Integration::force_only: {
        if (total_force_n.size() != n) throw std::invalid_argument("force_only needs the total force, one per sample");
        std::vector<double> x(n);
        for (std::size_t i = 0; i < n; ++i) x[i] = total_force_n[i] / c.stiffness_n_per_m;
        return x;
    }
    case Integration::force_fused: {
        if (total_force_n.size() != n) throw std::invalid_argument("force_fused needs the total force, one per sample");
        BandLimitedIntegrator bl(c.drift_hz, c.rate_hz);
        Section lp = butterworth(c.crossover_hz, c.rate_hz, false);
        std::vector<double> x(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double fast = bl.run(a[i]);
            const double slow = total_force_n[i] / c.stiffness_n_per_m;
            // Complementary: fast + LP(slow - fast) = LP(slow) + (1 - LP)(fast).
            x[i] = fast + lp.run(slow - fast);
        }
        return x;
    }
    }
    throw std::invalid_argument("unknown integration");
}

TilePoseEstimator::TilePoseEstimator(const PoseConfig& c) : c_(c)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    lp_ax_ = butterworth(c.gravity_lowpass_hz, c.rate_hz, false);
    lp_ay_ = lp_ax_;
    lp_az_ = lp_ax_;
    lp_tx_ = lp_ax_;
    lp_ty_ = lp_ax_;
    hp_a_ = butterworth(c.drift_hz, c.rate_hz, true);
    hp_v_ = hp_a_;
    hp_x_ = hp_a_;
    lp_def_ = butterworth(c.crossover_hz, c.rate_hz, false);
}

const Pose& TilePoseEstimator::update(const std::array<double, 3>& a, const std::array<double, 4>& f)
{
    const double kc = c_.stiffness_n_per_m / 4.0;
    // Corner deflections (downward) and the plane through them.
    const double d00 = f[0] / kc, d01 = f[1] / kc, d10 = f[2] / kc, d11 = f[3] / kc;
    pose_.force_slope_x = -((d01 + d11) - (d00 + d10)) / (2.0 * c_.span_m);
    pose_.force_slope_y = -((d10 + d11) - (d00 + d01)) / (2.0 * c_.span_m);
    if (!primed_) {
        // Start the gravity filters at the first reading, not at 0.
        for (Section* b : {&lp_ax_, &lp_ay_, &lp_az_}) b->z1 = b->z2 = 0;
        primed_ = true;
        g0_ = a[2];
        for (int i = 0; i < 2000; ++i) {
            lp_ax_.run(a[0]);
            lp_ay_.run(a[1]);
            lp_az_.run(a[2]);
            lp_tx_.run(a[0] / a[2] - pose_.force_slope_x);
            lp_ty_.run(a[1] / a[2] - pose_.force_slope_y);
        }
    }
    const double gx = lp_ax_.run(a[0]), gy = lp_ay_.run(a[1]), gz = lp_az_.run(a[2]);
    pose_.accel_slope_x = gx / gz;
    pose_.accel_slope_y = gy / gz;
    const double az = std::fabs(a[2]) > 1e-9 ? a[2] : 1e-9;
    pose_.slope_x = pose_.force_slope_x + lp_tx_.run(a[0] / az - pose_.force_slope_x);
    pose_.slope_y = pose_.force_slope_y + lp_ty_.run(a[1] / az - pose_.force_slope_y);
    // Deflection: band-limited double integral of g0 - a_z, fused with total force / k.
    const double acc = hp_a_.run(g0_ - a[2]);
    const double dt = 1.0 / c_.rate_hz;
    v_ += 0.5 * dt * (acc + prev_a_);
    prev_a_ = acc;
    const double vh = hp_v_.run(v_);
    x_ += 0.5 * dt * (vh + prev_v_);
    prev_v_ = vh;
    const double fast = hp_x_.run(x_);
    const double slow = (f[0] + f[1] + f[2] + f[3]) / c_.stiffness_n_per_m;
    pose_.deflection_m = fast + lp_def_.run(slow - fast);
    return pose_;
}

}  // namespace niw::eq
