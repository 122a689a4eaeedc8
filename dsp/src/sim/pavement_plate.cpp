// Finite-difference thin plate and its rendering by reciprocity (niw/sim/pavement_plate.hpp).
#include "niw/sim/pavement_plate.hpp"

#include <fftw3.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"
#include "niw/io/fftw_lock.hpp"

namespace niw::sim {

namespace {

constexpr std::uint64_t kStiffField = 0x706c0001, kMassField = 0x706c0002;
constexpr int kFieldWaves = 32;

bool inside_polygon(const std::vector<Point2>& poly, double x, double y)
{
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const Point2 &a = poly[i], &b = poly[j];
        if ((a.y_m > y) != (b.y_m > y) && x < (b.x_m - a.x_m) * (y - a.y_m) / (b.y_m - a.y_m) + a.x_m) in = !in;
    }
    return in;
}

double segment_distance(const PlateJoint& j, double x, double y)
{
    const double dx = j.b.x_m - j.a.x_m, dy = j.b.y_m - j.a.y_m, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((x - j.a.x_m) * dx + (y - j.a.y_m) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(x - j.a.x_m - t * dx, y - j.a.y_m - t * dy);
}

// A smooth random field of unit variance: a sum of plane waves with random directions,
// phases and wavelengths about `scale` (a Gaussian field in the limit of many waves).
struct Field {
    double kx[kFieldWaves], ky[kFieldWaves], ph[kFieldWaves];
    Field(std::uint64_t seed, std::uint64_t stream, double scale)
    {
        for (int j = 0; j < kFieldWaves; ++j) {
            const double ang = 2.0 * std::numbers::pi * random::uniform01(seed, stream, 3 * j);
            const double kk = 2.0 * std::numbers::pi / scale * (0.5 + random::uniform01(seed, stream, 3 * j + 1));
            kx[j] = kk * std::cos(ang), ky[j] = kk * std::sin(ang);
            ph[j] = 2.0 * std::numbers::pi * random::uniform01(seed, stream, 3 * j + 2);
        }
    }
    double at(double x, double y) const
    {
        double s = 0.0;
        for (int j = 0; j < kFieldWaves; ++j) s += std::cos(kx[j] * x + ky[j] * y + ph[j]);
        return s * std::sqrt(2.0 / kFieldWaves);
    }
};

double bending_stiffness(const PlateParams& p)
{
    const double h = p.thickness_m;
    return p.youngs_pa * h * h * h / (12.0 * (1.0 - p.poisson * p.poisson));
}

}  // namespace

std::vector<Point2> default_plate_outline()
{
    // About 6.6 m x 6 m, no two sides parallel, the monitored area (0..2.5 x 0..3) off-centre.
    return {{-2.1, -1.6}, {3.9, -1.3}, {4.6, 2.2}, {3.6, 4.6}, {-0.8, 4.4}, {-2.4, 1.9}};
}

PlateGrid::PlateGrid(const PlateParams& p) : p_(p)
{
    if (p_.outline.empty()) p_.outline = default_plate_outline();
    if (p_.outline.size() < 3) throw std::invalid_argument("plate: the outline needs at least 3 corners");
    if (!(p.thickness_m > 0 && p.youngs_pa > 0 && p.density_kg_m3 > 0 && p.poisson >= 0 && p.poisson < 0.5 &&
          p.loss_factor >= 0 && p.support_decay_per_s >= 0 && p.subgrade_n_m3 >= 0 && p.inhomogeneity >= 0 &&
          p.inhomogeneity < 1 && p.field_scale_m > 0 && p.max_hz > 0 && p.points_per_wavelength >= 4 && p.courant > 0 &&
          p.courant <= 2))
        throw std::invalid_argument("plate: thickness, stiffness, density, band must be > 0, 0 <= nu < 0.5, courant in (0, 2]");
    const double d0 = bending_stiffness(p), m0 = p.density_kg_m3 * p.thickness_m;
    const double kappa0 = std::sqrt(d0 / m0);
    // Kirchhoff's plate holds while the bending wavelength sqrt(2 pi kappa / f) is at
    // least ~6 thicknesses; above, shear and rotary inertia slow the real wave.
    const double f_kirchhoff = 2.0 * std::numbers::pi * kappa0 / (36.0 * p.thickness_m * p.thickness_m);
    f_max_ = std::min(p.max_hz, f_kirchhoff);
    // The grid resolves the shortest wavelength, on the slab's slower parts (1.5 sd).
    const double kappa_lo = kappa0 * std::exp(-1.5 * p.inhomogeneity);
    h_ = std::sqrt(2.0 * std::numbers::pi * kappa_lo / f_max_) / p.points_per_wavelength;

    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const Point2& q : p_.outline) {
        xmin = std::min(xmin, q.x_m), xmax = std::max(xmax, q.x_m);
        ymin = std::min(ymin, q.y_m), ymax = std::max(ymax, q.y_m);
    }
    x0_ = xmin - 2 * h_, y0_ = ymin - 2 * h_;
    nx_ = static_cast<int>(std::ceil((xmax - xmin) / h_)) + 5;
    ny_ = static_cast<int>(std::ceil((ymax - ymin) / h_)) + 5;
    if (static_cast<double>(nx_) * ny_ > 4e6) throw std::invalid_argument("plate: more than 4 million grid nodes (lower max_hz)");
    const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
    mask_.assign(n, 0.0f), stiff_.assign(n, 0.0f), mass_.assign(n, 0.0f);
    const Field fd(p.field_seed, kStiffField, p.field_scale_m), fm(p.field_seed, kMassField, p.field_scale_m);
    double dmax = 0.0, mmin = 1e300, msum = 0.0, ksum = 0.0;
    for (int iy = 2; iy < ny_ - 2; ++iy)
        for (int ix = 2; ix < nx_ - 2; ++ix) {
            const double x = x0_ + ix * h_, y = y0_ + iy * h_;
            if (!inside_polygon(p_.outline, x, y)) continue;
            const std::size_t i = static_cast<std::size_t>(iy) * nx_ + ix;
            double d = d0 * std::exp(p.inhomogeneity * fd.at(x, y));
            const double m = m0 * std::exp(p.inhomogeneity * fm.at(x, y));
            for (const PlateJoint& j : p.joints)
                if (segment_distance(j, x, y) <= 0.75 * h_) d *= j.stiffness_ratio;
            mask_[i] = 1.0f, stiff_[i] = static_cast<float>(d), mass_[i] = static_cast<float>(m);
            dmax = std::max(dmax, d), mmin = std::min(mmin, m), msum += m, ksum += std::sqrt(d / m);
            ++inside_;
        }
    if (inside_ < 16) throw std::invalid_argument("plate: the outline holds fewer than 16 grid nodes");
    m_mean_ = msum / inside_;
    kappa_mean_ = ksum / inside_;
    sigma1_ = 0.5 * p.loss_factor * kappa_mean_;
    // Stability (von Neumann on the scalar recursion, the operators bounded by Gershgorin:
    // |lap| <= 8 / h^2, so omega_max^2 <= 64 D_max / (m_min h^4) + k_f / m_min): the step
    // must satisfy k^2 omega_max^2 + 4 k s <= 4, s = sigma1 (m_mean / m_min) 8 / h^2.
    const double h2 = h_ * h_;
    const double om2 = 64.0 * dmax / (mmin * h2 * h2) + p.subgrade_n_m3 / mmin;
    const double s = sigma1_ * (m_mean_ / mmin) * 8.0 / h2;
    k_limit_ = 2.0 * (std::sqrt(s * s + om2) - s) / om2;
    k_ = p.courant * k_limit_;
    const double sigma0 = p.support_decay_per_s;
    a0_ = static_cast<float>(1.0 / (1.0 + sigma0 * k_));
    a1_ = static_cast<float>(1.0 - sigma0 * k_);
    c_damp_.assign(n, 0.0f), c_stiff_.assign(n, 0.0f), c_sub_.assign(n, 0.0f), c_force_.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        if (mask_[i] == 0.0f) continue;
        const double m = mass_[i];
        c_damp_[i] = static_cast<float>(2.0 * sigma1_ * k_ * m_mean_ / (m * h2));
        c_stiff_[i] = static_cast<float>(k_ * k_ / (m * h2 * h2));
        c_sub_[i] = static_cast<float>(k_ * k_ * p.subgrade_n_m3 / m);
        c_force_[i] = static_cast<float>(k_ * k_ / (m * h2));
    }
    w_.assign(n, 0.0f), w1_.assign(n, 0.0f), w2_.assign(n, 0.0f), lap_.assign(n, 0.0f), lap1_.assign(n, 0.0f), v_.assign(n, 0.0f), force_.assign(n, 0.0f);
}

bool PlateGrid::on_plate(double x_m, double y_m) const { return inside_polygon(p_.outline, x_m, y_m); }

void PlateGrid::clear()
{
    std::fill(w_.begin(), w_.end(), 0.0f), std::fill(w1_.begin(), w1_.end(), 0.0f), std::fill(w2_.begin(), w2_.end(), 0.0f);
    std::fill(force_.begin(), force_.end(), 0.0f);
    std::fill(lap_.begin(), lap_.end(), 0.0f), std::fill(lap1_.begin(), lap1_.end(), 0.0f);
    forced_ = false;
}

PlateGrid::Stencil PlateGrid::stencil(double x_m, double y_m) const
{
    const double u = (x_m - x0_) / h_, v = (y_m - y0_) / h_;
    const int ix = std::clamp(static_cast<int>(std::floor(u)), 0, nx_ - 2), iy = std::clamp(static_cast<int>(std::floor(v)), 0, ny_ - 2);
    const double fx = std::clamp(u - ix, 0.0, 1.0), fy = std::clamp(v - iy, 0.0, 1.0);
    const std::size_t i = static_cast<std::size_t>(iy) * nx_ + ix;
    Stencil s{{i, i + 1, i + nx_, i + nx_ + 1},
              {static_cast<float>((1 - fx) * (1 - fy)), static_cast<float>(fx * (1 - fy)), static_cast<float>((1 - fx) * fy),
               static_cast<float>(fx * fy)}};
    return s;
}

double PlateGrid::read(const Stencil& s) const
{
    double a = 0.0;
    for (int j = 0; j < 4; ++j) a += s.w[j] * w_[s.i[j]];
    return a;
}
double PlateGrid::read_prev(const Stencil& s) const
{
    double a = 0.0;
    for (int j = 0; j < 4; ++j) a += s.w[j] * w1_[s.i[j]];
    return a;
}
double PlateGrid::read_prev2(const Stencil& s) const
{
    double a = 0.0;
    for (int j = 0; j < 4; ++j) a += s.w[j] * w2_[s.i[j]];
    return a;
}

void PlateGrid::push(double x_m, double y_m, double force_n)
{
    const Stencil s = stencil(x_m, y_m);
    for (int j = 0; j < 4; ++j) force_[s.i[j]] += static_cast<float>(force_n) * s.w[j];
    forced_ = true;
}

double PlateGrid::displacement(double x_m, double y_m) const { return read(stencil(x_m, y_m)); }

double PlateGrid::acceleration(double x_m, double y_m) const
{
    const Stencil s = stencil(x_m, y_m);
    return (read(s) - 2.0 * read_prev(s) + read_prev2(s)) / (k_ * k_);
}

void PlateGrid::laplacian(const std::vector<float>& in, std::vector<float>& out) const
{
    // The 5-point stencil without its 1 / h^2 (folded into the coefficients); the two-node
    // empty border keeps every index in range.
    const int nx = nx_;
    for (int iy = 1; iy < ny_ - 1; ++iy) {
        const float* a = &in[static_cast<std::size_t>(iy) * nx];
        float* o = &out[static_cast<std::size_t>(iy) * nx];
        for (int ix = 1; ix < nx - 1; ++ix) o[ix] = a[ix - 1] + a[ix + 1] + a[ix - nx] + a[ix + nx] - 4.0f * a[ix];
    }
}

void PlateGrid::step()
{
    // A wavefront's leading edge is a tail of ever smaller numbers: without flushing them
    // to zero the denormals cost ten times the arithmetic.
    const unsigned csr = _mm_getcsr();
    _mm_setcsr(csr | 0x8040);  // flush to zero, denormals are zero
    const int nx = nx_;
    // Pass 1: lap(w), kept for the next step's damping term (lap is linear: lap(w^n -
    // w^{n-1}) = lap w^n - lap w^{n-1}), and v = D lap(w) (D is 0 off the plate, so lap(v)
    // sees the simply supported edge). The stencils lack their 1 / h^2 (in the coefficients);
    // the two-node empty border keeps every index in range.
    for (int iy = 1; iy < ny_ - 1; ++iy) {
        const std::size_t r = static_cast<std::size_t>(iy) * nx;
        const float* a = &w_[r];
        const float* d = &stiff_[r];
        float* l = &lap_[r];
        float* v = &v_[r];
        for (int ix = 1; ix < nx - 1; ++ix) {
            const float lw = a[ix - 1] + a[ix + 1] + a[ix - nx] + a[ix + nx] - 4.0f * a[ix];
            l[ix] = lw;
            v[ix] = d[ix] * lw;
        }
    }
    // Pass 2: the update, into the oldest buffer.
    for (int iy = 2; iy < ny_ - 2; ++iy) {
        const std::size_t r = static_cast<std::size_t>(iy) * nx;
        const float *v = &v_[r], *w = &w_[r], *w1 = &w1_[r], *l = &lap_[r], *l1 = &lap1_[r];
        const float *cd = &c_damp_[r], *cs = &c_stiff_[r], *cb = &c_sub_[r], *m = &mask_[r];
        float* out = &w2_[r];
        for (int ix = 2; ix < nx - 2; ++ix) {
            const float lv = v[ix - 1] + v[ix + 1] + v[ix - nx] + v[ix + nx] - 4.0f * v[ix];
            const float next = a0_ * (2.0f * w[ix] - a1_ * w1[ix] + cd[ix] * (l[ix] - l1[ix]) - cs[ix] * lv - cb[ix] * w[ix]);
            out[ix] = m[ix] * next;
        }
    }
    if (forced_) {
        for (std::size_t i = 0; i < force_.size(); ++i) w2_[i] += mask_[i] * a0_ * c_force_[i] * force_[i];
        std::fill(force_.begin(), force_.end(), 0.0f);
        forced_ = false;
    }
    std::swap(lap_, lap1_);
    std::swap(w2_, w1_);  // w1_: the new state ...
    std::swap(w1_, w_);   // ... now w_; w1_ the previous, w2_ the one before
    _mm_setcsr(csr);
}

double PlateGrid::energy() const
{
    // H = 1/2 |w^{n+1} - w^n|^2_M / k^2 + 1/2 <w^{n+1}, K w^n>, K = lap D lap + k_f; the
    // second term written <lap w^{n+1}, D lap w^n> (lap is symmetric on the masked grid).
    std::vector<float> la(w_.size()), lb(w_.size());
    laplacian(w_, la);
    laplacian(w1_, lb);
    const double h2 = h_ * h_;
    double kin = 0.0, pot = 0.0;
    for (std::size_t i = 0; i < w_.size(); ++i) {
        if (mask_[i] == 0.0f) continue;
        const double dw = static_cast<double>(w_[i]) - w1_[i];
        kin += mass_[i] * dw * dw;
        pot += static_cast<double>(stiff_[i]) * la[i] * lb[i] / (h2 * h2) + p_.subgrade_n_m3 * w_[i] * static_cast<double>(w1_[i]);
    }
    return 0.5 * h2 * (kin / (k_ * k_) + pot);
}

PlateSlab::PlateSlab(const PlateParams& p, std::span<const Point2> sensors, double rate_hz)
    : p_(p), sensors_(sensors.begin(), sensors.end()), rate_(rate_hz), grid_([&] {
          if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw std::invalid_argument("plate: rate must be > 0");
          PlateParams q = p;
          q.max_hz = std::min(q.max_hz, 0.45 * rate_hz);
          return q;
      }())
{
    for (const Point2& s : sensors_)
        if (!grid_.on_plate(s.x_m, s.y_m)) throw std::invalid_argument("plate: a sensor is off the slab");
    ring_s_ = p.ring_s > 0 ? p.ring_s : std::min(1.2, 6.9 / std::max(p.support_decay_per_s, 1e-3));
}

void PlateSlab::add_strike(const Strike& s, std::span<float> out, double gain) const
{
    const Job j{std::span<const Strike>(&s, 1), out, gain};
    add_strikes(std::span<const Job>(&j, 1));
}

void PlateSlab::add_strikes(std::span<const Job> jobs) const
{
    const std::size_t s_n = sensors_.size();
    struct Point {
        const Strike* strike;
        const Job* job;
        PlateGrid::Stencil at;
    };
    std::vector<Point> pts;
    for (const Job& j : jobs) {
        if (s_n == 0 || j.out.size() % s_n != 0) throw std::invalid_argument("plate: output is not whole frames");
        for (const Strike& s : j.strikes) {
            if (!grid_.on_plate(s.x_m, s.y_m)) throw std::invalid_argument("plate: a strike falls off the slab");
            pts.push_back({&s, &j, grid_.stencil(s.x_m, s.y_m)});
        }
    }
    if (pts.empty()) return;
    const double k = grid_.step_s(), f_c = grid_.max_hz();
    // The source: a unit impulse (1 N s) low-passed at the simulated band's top (windowed
    // sinc, Blackman, +-3 / f_c), so the grid is never driven where it is not accurate.
    const double half_s = 3.0 / f_c;
    const long half_n = static_cast<long>(std::ceil(half_s / k));
    std::vector<double> src(static_cast<std::size_t>(2 * half_n + 1));
    double sum = 0.0;
    for (long i = -half_n; i <= half_n; ++i) {
        const double t = i * k, x = 2.0 * f_c * t;
        const double sinc = i == 0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
        const double wn = 0.42 + 0.5 * std::cos(std::numbers::pi * i / half_n) + 0.08 * std::cos(2 * std::numbers::pi * i / half_n);
        src[static_cast<std::size_t>(i + half_n)] = sinc * wn;
        sum += sinc * wn;
    }
    for (double& v : src) v /= sum * k;
    // The impulse responses are kept at a work rate of >= 10 f_c (a whole fraction of the
    // grid's): their content ends at f_c, so every d-th sample is all there is.
    const long dec = std::max(1L, static_cast<long>(std::floor(1.0 / (k * 10.0 * f_c))));
    const double work_rate = 1.0 / (k * dec);
    const long run_n = static_cast<long>(std::ceil((2.0 * half_s + ring_s_) / k));
    const long ir_n = run_n / dec;
    // Each strike's force at the work rate, and the FFT size that holds force * response.
    long pulse_max = 1;
    for (const Point& q : pts) pulse_max = std::max(pulse_max, static_cast<long>(std::ceil(q.strike->pulse.length_s() * work_rate)) + 1);
    int fft_n = 256;
    while (fft_n < ir_n + pulse_max) fft_n *= 2;
    const int bins = fft_n / 2 + 1;
    std::vector<double> buf(static_cast<std::size_t>(fft_n));
    std::vector<std::complex<double>> spec(static_cast<std::size_t>(bins)), pulse_spec(static_cast<std::size_t>(bins) * pts.size());
    fftw_plan fwd, inv;
    {
        std::lock_guard<std::mutex> lock(io::fftw_planner_mutex());
        fwd = fftw_plan_dft_r2c_1d(fft_n, buf.data(), reinterpret_cast<fftw_complex*>(spec.data()), FFTW_ESTIMATE);
        inv = fftw_plan_dft_c2r_1d(fft_n, reinterpret_cast<fftw_complex*>(spec.data()), buf.data(), FFTW_ESTIMATE);
    }
    for (std::size_t q = 0; q < pts.size(); ++q) {
        std::fill(buf.begin(), buf.end(), 0.0);
        for (long i = 0; i < pulse_max; ++i) buf[static_cast<std::size_t>(i)] = pts[q].strike->pulse.force_n(i / work_rate) / work_rate;
        fftw_execute(fwd);
        std::copy(spec.begin(), spec.end(), pulse_spec.begin() + static_cast<long>(q * bins));
    }
    // One run per sensor: by reciprocity, the acceleration at every strike's point under an
    // impulse at the sensor is the sensor's under an impulse at that point.
    std::vector<float> rec(static_cast<std::size_t>(ir_n) * pts.size());
    for (std::size_t s = 0; s < s_n; ++s) {
        grid_.clear();
        std::fill(rec.begin(), rec.end(), 0.0f);
        for (long n = 0; n < run_n; ++n) {
            if (n < static_cast<long>(src.size())) grid_.push(sensors_[s].x_m, sensors_[s].y_m, src[static_cast<std::size_t>(n)]);
            grid_.step();
            if (n % dec != 0 || n / dec >= ir_n) continue;
            const double inv_k2 = 1.0 / (k * k);
            for (std::size_t q = 0; q < pts.size(); ++q) {
                const PlateGrid::Stencil& st = pts[q].at;
                rec[static_cast<std::size_t>(n / dec) * pts.size() + q] =
                    static_cast<float>((grid_.read(st) - 2.0 * grid_.read_prev(st) + grid_.read_prev2(st)) * inv_k2);
            }
        }
        // Sample j of a strike's response is at t = j / work_rate - half_s (the source's centre
        // at 0) after the strike's start; the last fifth of the followed time fades out.
        const long fade = ir_n / 5;
        for (std::size_t q = 0; q < pts.size(); ++q) {
            std::fill(buf.begin(), buf.end(), 0.0);
            for (long j = 0; j < ir_n; ++j) {
                double g = rec[static_cast<std::size_t>(j) * pts.size() + q];
                if (j >= ir_n - fade) g *= 0.5 * (1.0 + std::cos(std::numbers::pi * static_cast<double>(j - (ir_n - fade)) / fade));
                buf[static_cast<std::size_t>(j)] = g;
            }
            fftw_execute(fwd);
            for (int b = 0; b < bins; ++b) spec[static_cast<std::size_t>(b)] *= pulse_spec[q * bins + static_cast<std::size_t>(b)] / static_cast<double>(fft_n);
            fftw_execute(inv);
            // Into the recording at its rate (4-point Lagrange interpolation of the work-rate response).
            const Job& job = *pts[q].job;
            const long frames = static_cast<long>(job.out.size() / s_n);
            const double t0 = pts[q].strike->t_s - half_s;  // time of response sample 0
            const long span_n = ir_n + pulse_max;
            const long f_first = std::max(0L, static_cast<long>(std::ceil(t0 * rate_)));
            const long f_last = std::min(frames - 1, static_cast<long>(std::floor((t0 + (span_n - 2) / work_rate) * rate_)));
            for (long f = f_first; f <= f_last; ++f) {
                const double u = (f / rate_ - t0) * work_rate;
                const long j = static_cast<long>(std::floor(u));
                const double x = u - j;
                auto at = [&](long i) { return i >= 0 && i < fft_n ? buf[static_cast<std::size_t>(i)] : 0.0; };
                const double ym = at(j - 1), y0 = at(j), y1 = at(j + 1), y2 = at(j + 2);
                const double v = -x * (x - 1) * (x - 2) / 6 * ym + (x + 1) * (x - 1) * (x - 2) / 2 * y0 -
                                 (x + 1) * x * (x - 2) / 2 * y1 + (x + 1) * x * (x - 1) / 6 * y2;
                job.out[static_cast<std::size_t>(f) * s_n + s] += static_cast<float>(v * job.gain);
            }
        }
    }
    std::lock_guard<std::mutex> lock(io::fftw_planner_mutex());
    fftw_destroy_plan(fwd);
    fftw_destroy_plan(inv);
}

}  // namespace niw::sim
