// The static compensation designs (niw/eq/compensation.hpp).
#include "niw/eq/compensation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fft.hpp"
#include "levinson.hpp"
#include "niw/eq/warp.hpp"
#include "niw/eq/warped_fir.hpp"

namespace niw::eq {

namespace {

constexpr int kMaxOrder = 4096;

// What every least-squares FIR fit below needs: the tile's bins normalised to 0 dB in
// band, the per-octave in-band weights w_k (summing to 1) and an in-band flag.
struct BandBins {
    std::size_t n = 0;  // FFT size
    std::vector<std::complex<double>> h;
    std::vector<double> w;
    std::vector<bool> in;
    std::size_t inside = 0, outside = 0;
};

BandBins band_bins(const Spectrum& tile, double lo_hz, double hi_hz)
{
    BandBins b;
    b.n = tile.fft_size();
    const double scale = 1.0 / band_level(tile, lo_hz, hi_hz);
    const auto bins = tile.bins();
    b.h.resize(bins.size());
    b.w.assign(bins.size(), 0.0);
    b.in.assign(bins.size(), false);
    double sum = 0.0;
    for (std::size_t k = 0; k < bins.size(); ++k) {
        b.h[k] = bins[k] * scale;
        const double f = static_cast<double>(k) * tile.rate_hz() / static_cast<double>(b.n);
        if (f >= lo_hz && f <= hi_hz) {
            b.in[k] = true;
            b.w[k] = 1.0 / f;
            sum += b.w[k];
            ++b.inside;
        } else {
            ++b.outside;
        }
    }
    if (b.inside < 2) throw std::invalid_argument("the band holds fewer than two frequency bins of the response");
    for (double& v : b.w) v /= sum;
    return b;
}

// Gram lags R(l) = sum_k q_k cos(w_k l) for l = 0 .. order, over the full circle.
std::vector<double> gram(const std::vector<double>& q, std::size_t n, int order)
{
    std::vector<std::complex<double>> x(q.begin(), q.end());
    const auto r = detail::irfft(x, n);
    return std::vector<double>(r.begin(), r.begin() + order + 1);
}

// p(m) = Re sum_k w_k H_k e^{-j w_k m} over the full circle, for every m mod n.
std::vector<double> cross(const BandBins& b, const std::vector<double>& w)
{
    std::vector<std::complex<double>> x(b.h.size());
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::conj(w[k] * b.h[k]);
    return detail::irfft(x, b.n);
}

double at_lag(const std::vector<double>& p, long m)
{
    const long n = static_cast<long>(p.size());
    return p[static_cast<std::size_t>(((m % n) + n) % n)];
}

// The modelling or bulk delays worth trying: every one up to `limit` when few, else 64.
std::vector<int> delay_candidates(int limit)
{
    std::vector<int> d;
    const int step = std::max(1, limit / 64);
    for (int v = 0; v <= limit; v += step) d.push_back(v);
    return d;
}

int peak_index(const Spectrum& tile)
{
    // The impulse response's peak, from the bins (the IR itself is not kept).
    const auto& bins = tile.bins();
    std::vector<std::complex<double>> x(bins.begin(), bins.end());
    const auto ir = detail::irfft(x, tile.fft_size());
    std::size_t best = 0;
    for (std::size_t i = 0; i < ir.size() / 2; ++i)
        if (std::fabs(ir[i]) > std::fabs(ir[best])) best = i;
    return static_cast<int>(std::min<std::size_t>(best, 1u << 20));
}

// The least-squares FIR (Gram lags R, cross-correlation P) for the delay d, among the
// candidates up to `limit`, that fits best. The right-hand side is p_n = P(n - d) for a
// compensation (sign -1: C ~ e^{-j w d} / H) and P(-(n + d)) for a model of the tile
// (sign +1: M ~ H e^{j w d}).
std::vector<double> best_over_delays(const std::vector<double>& R, const std::vector<double>& P, int order, int limit,
                                     int sign, int& delay)
{
    std::vector<double> best_x;
    double best = -1e300;
    for (int d : delay_candidates(limit)) {
        std::vector<double> p(static_cast<std::size_t>(order + 1));
        for (int n = 0; n <= order; ++n)
            p[static_cast<std::size_t>(n)] = sign < 0 ? at_lag(P, n - d) : at_lag(P, -(n + d));
        const std::vector<double> x = detail::toeplitz_solve(R, p);
        double score = 0.0;  // the error's reduction, p . x, for this delay
        for (std::size_t i = 0; i < x.size(); ++i) score += p[i] * x[i];
        if (score > best) {
            best = score;
            best_x = x;
            delay = d;
        }
    }
    return best_x;
}

Compensation design_fir(const Spectrum& tile, const DesignOptions& o)
{
    const BandBins b = band_bins(tile, o.lo_hz, o.hi_hz);
    const double beta_in = 0.25 * std::pow(10.0, -o.max_boost_db / 10.0);
    std::vector<double> q(b.h.size());
    for (std::size_t k = 0; k < q.size(); ++k)
        q[k] = b.in[k] ? b.w[k] * (std::norm(b.h[k]) + beta_in)
                       : o.out_of_band / static_cast<double>(std::max<std::size_t>(b.outside, 1));
    const std::vector<double> R = gram(q, b.n, o.order);
    const std::vector<double> P = cross(b, b.w);
    Compensation c;
    c.method = Method::fir;
    c.rate_hz = tile.rate_hz();
    // The compensation C ~ e^{-j w d} / H: p_n = Re sum w_k H_k e^{-j w_k (n - d)}.
    c.taps = best_over_delays(R, P, o.order, o.order + std::min(peak_index(tile), 4 * o.order + 64), -1,
                              c.modelling_delay);
    return c;
}

// Zeros of m_0 + m_1 z^-1 + ... + m_N z^-N (leading and trailing zero taps dropped).
std::vector<std::complex<double>> fir_zeros(const std::vector<double>& m, double& lead)
{
    std::size_t first = 0, last = m.size();
    double big = 0.0;
    for (double v : m) big = std::max(big, std::fabs(v));
    while (first < last && std::fabs(m[first]) <= 1e-12 * big) ++first;
    while (last > first && std::fabs(m[last - 1]) <= 1e-12 * big) --last;
    if (first == last) throw std::invalid_argument("the tile model is all zeros");
    lead = m[first];
    const int deg = static_cast<int>(last - first) - 1;
    std::vector<std::complex<double>> z;
    if (deg == 0) return z;
    // Companion matrix of z^deg + (m_{first+1}/lead) z^(deg-1) + ...
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(deg, deg);
    for (int j = 0; j < deg; ++j) C(0, j) = -m[first + 1 + static_cast<std::size_t>(j)] / lead;
    for (int i = 1; i < deg; ++i) C(i, i - 1) = 1.0;
    Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
    if (es.info() != Eigen::Success) throw std::invalid_argument("the tile model's zeros could not be found");
    for (int i = 0; i < deg; ++i) z.push_back(es.eigenvalues()(i));
    return z;
}

Compensation design_inverse(const Spectrum& tile, const DesignOptions& o)
{
    const BandBins b = band_bins(tile, o.lo_hz, o.hi_hz);
    // The model follows the tile in band; a little weight out of band keeps it tame there.
    std::vector<double> w(b.h.size());
    for (std::size_t k = 0; k < w.size(); ++k)
        w[k] = b.in[k] ? b.w[k] : 1e-3 / static_cast<double>(std::max<std::size_t>(b.outside, 1));
    const std::vector<double> R = gram(w, b.n, o.order);
    const std::vector<double> P = cross(b, w);
    Compensation c;
    c.method = Method::inverse;
    c.rate_hz = tile.rate_hz();
    // The model M ~ H e^{j w d}: p_n = Re sum w_k H_k e^{j w_k (n + d)}.
    c.model = best_over_delays(R, P, o.order, std::min(peak_index(tile), 4 * o.order + 64), +1, c.modelling_delay);
    double lead = 1.0;
    std::vector<std::complex<double>> zeros = fir_zeros(c.model, lead);
    // Reflect zeros outside the unit circle: |1 - z e^{-jw}| = |z| |1 - e^{-jw}/conj(z)|.
    double gain = lead;
    for (auto& z : zeros) {
        if (std::abs(z) > 1.0) {
            gain *= std::abs(z);
            z = 1.0 / std::conj(z);
            ++c.reflected_zeros;
        }
    }
    double worst = 0.0;
    std::complex<double> worst_z = 0.0;
    for (const auto& z : zeros)
        if (std::abs(z) > worst) {
            worst = std::abs(z);
            worst_z = z;
        }
    if (worst > o.stable_radius) {
        char why[256];
        std::snprintf(why, sizeof why,
                      "the inverse would be unstable: the tile model has a zero at %.1f Hz of radius %.6f after "
                      "reflection (the margin is %.4f)",
                      to_hz(std::fabs(std::arg(worst_z)), tile.rate_hz()), worst, o.stable_radius);
        throw std::invalid_argument(why);
    }
    // Poles of 1/M_min: conjugate pairs, then real ones two by two.
    std::vector<std::complex<double>> cplx;
    std::vector<double> real;
    for (const auto& z : zeros) {
        if (std::fabs(z.imag()) <= 1e-10 * std::max(1.0, std::abs(z))) real.push_back(z.real());
        else if (z.imag() > 0) cplx.push_back(z);
    }
    c.sos.gain = 1.0 / gain;
    for (const auto& z : cplx) c.sos.sections.push_back({1.0, 0.0, 0.0, -2.0 * z.real(), std::norm(z)});
    std::sort(real.begin(), real.end());
    for (std::size_t i = 0; i < real.size(); i += 2) {
        if (i + 1 < real.size()) c.sos.sections.push_back({1.0, 0.0, 0.0, -(real[i] + real[i + 1]), real[i] * real[i + 1]});
        else c.sos.sections.push_back({1.0, 0.0, 0.0, -real[i], 0.0});
    }
    return c;
}

Compensation design_fbe(const Spectrum& tile, const DesignOptions& o)
{
    const double level = band_level(tile, o.lo_hz, o.hi_hz);
    const double beta = 0.25 * std::pow(10.0, -o.max_boost_db / 10.0);
    const double rate = tile.rate_hz();
    // The regularised inverse magnitude; out of band the band edge's value is held, so
    // the bank spends nothing on following what nobody asked for.
    auto target = [&](double w) {
        const double f = std::clamp(to_hz(w, rate), o.lo_hz, o.hi_hz);
        const double m = std::abs(tile.at(to_omega(f, rate))) / level;
        return m / (m * m + beta);
    };
    auto weight = [&](double w) {
        const double f = to_hz(w, rate);
        return f >= o.lo_hz && f <= o.hi_hz ? 1.0 : 1e-2;
    };
    Compensation c;
    c.method = o.method;
    c.rate_hz = rate;
    c.fbe = o.fbe;
    c.fbe.low_delay = o.method == Method::fbe_lowdelay;
    c.warp = c.fbe.warp;
    c.gains = fit_gains(c.fbe, target, weight);
    c.taps = fbe_taps(c.fbe, c.gains);
    return c;
}

}  // namespace

const char* method_name(Method m)
{
    switch (m) {
    case Method::fir: return "fir";
    case Method::inverse: return "inverse";
    case Method::fbe: return "fbe";
    case Method::fbe_lowdelay: return "fbe-lowdelay";
    }
    return "?";
}

bool parse_method(const std::string& text, Method& m)
{
    for (Method v : {Method::fir, Method::inverse, Method::fbe, Method::fbe_lowdelay})
        if (text == method_name(v)) {
            m = v;
            return true;
        }
    return false;
}

DesignOptions default_design_options(double rate_hz)
{
    DesignOptions o;
    o.fbe = default_fbe_config(rate_hz);
    return o;
}

DesignOptions band_design_options(double rate_hz, double lo_hz, double hi_hz)
{
    DesignOptions o = default_design_options(rate_hz);
    o.lo_hz = lo_hz;
    o.hi_hz = hi_hz;
    o.fbe.bands = kBandDesignBands;
    o.fbe.warp = warp_for(rate_hz, hi_hz, kBandWarpFraction);
    return o;
}

std::string check_options(const DesignOptions& o, double rate_hz)
{
    if (!(rate_hz > 0) || !std::isfinite(rate_hz)) return "the sample rate must be positive";
    if (!(o.lo_hz > 0) || !(o.hi_hz > o.lo_hz) || !std::isfinite(o.hi_hz))
        return "the band must be LO,HI with 0 < LO < HI";
    if (o.hi_hz >= rate_hz / 2) return "the band's upper edge must lie below half the sample rate";
    if (o.order < 1 || o.order > kMaxOrder) return "the order must be 1 to 4096";
    if (!std::isfinite(o.max_boost_db) || o.max_boost_db < 0 || o.max_boost_db > 60)
        return "the largest boost must be 0 to 60 dB";
    if (!(o.stable_radius > 0 && o.stable_radius < 1)) return "the stability margin radius must lie in (0, 1)";
    if (const char* why = validate(o.fbe)) return why;
    return "";
}

double band_level(const Spectrum& tile, double lo_hz, double hi_hz)
{
    double sum = 0.0;
    const auto grid = log_grid_hz(lo_hz, hi_hz, kBandGridPoints);
    for (double f : grid) sum += std::log(std::max(std::abs(tile.at(to_omega(f, tile.rate_hz()))), 1e-300));
    const double level = std::exp(sum / static_cast<double>(grid.size()));
    if (!(level > 1e-150)) throw std::invalid_argument("the response has no energy in the band");
    return level;
}

Compensation design_compensation(const Spectrum& tile, const DesignOptions& o)
{
    if (const std::string why = check_options(o, tile.rate_hz()); !why.empty()) throw std::invalid_argument(why);
    switch (o.method) {
    case Method::fir: return design_fir(tile, o);
    case Method::inverse: return design_inverse(tile, o);
    case Method::fbe:
    case Method::fbe_lowdelay: return design_fbe(tile, o);
    }
    throw std::invalid_argument("unknown method");
}

std::complex<double> Compensation::response(double omega) const
{
    if (method == Method::inverse) return sos.response(omega);
    return warped_fir_response(taps, warp, omega);
}

std::vector<double> Compensation::impulse_response(std::size_t max_samples) const
{
    if (method == Method::fir) return taps;
    std::vector<float> x(max_samples, 0.0f), y(max_samples, 0.0f);
    if (!x.empty()) x[0] = 1.0f;
    if (method == Method::inverse) {
        SosCascade f(sos.sections.size());
        f.set(sos);
        f.process(x.data(), y.data(), x.size());
    } else {
        WarpedFir f(taps.size(), warp, 0);
        f.set_taps_now(taps);
        f.process(x.data(), y.data(), x.size());
    }
    // Trim the tail that holds less than 1e-12 of the energy.
    double total = 0.0;
    for (float v : y) total += static_cast<double>(v) * v;
    double tail = 0.0;
    std::size_t end = y.size();
    while (end > 1) {
        const double v = y[end - 1];
        if (tail + v * v > 1e-12 * total) break;
        tail += v * v;
        --end;
    }
    end = std::max(end, taps.size());
    return std::vector<double>(y.begin(), y.begin() + static_cast<long>(std::min(end, y.size())));
}

Figures evaluate(const Spectrum& tile, const Compensation& c, double lo_hz, double hi_hz)
{
    Figures f;
    const double rate = tile.rate_hz();
    f.before = band_deviation([&](double w) { return tile.at(w); }, rate, lo_hz, hi_hz);
    f.after = band_deviation([&](double w) { return tile.at(w) * c.response(w); }, rate, lo_hz, hi_hz);
    f.group = band_delay([&](double w) { return c.response(w); }, rate, lo_hz, hi_hz);
    // Cross-correlation of tile and compensated tile: r = IDFT(|H|^2 C) over the band.
    const std::size_t n = tile.fft_size();
    const auto bins = tile.bins();
    std::vector<std::complex<double>> x(bins.size(), 0.0);
    const double edge = std::pow(2.0, 1.0 / 3.0);
    for (std::size_t k = 1; k < bins.size(); ++k) {
        const double hz = static_cast<double>(k) * rate / static_cast<double>(n);
        double taper = 1.0;
        if (hz < lo_hz) taper = hz <= lo_hz / edge ? 0.0 : 0.5 - 0.5 * std::cos(kPi * std::log(hz * edge / lo_hz) / std::log(edge));
        if (hz > hi_hz) taper = hz >= hi_hz * edge ? 0.0 : 0.5 + 0.5 * std::cos(kPi * std::log(hz / hi_hz) / std::log(edge));
        if (taper > 0) x[k] = taper * std::norm(bins[k]) * c.response(2.0 * kPi * static_cast<double>(k) / static_cast<double>(n));
    }
    const std::vector<double> r = detail::irfft(x, n);
    // Lags from -n/4 to n/2 (negative lags wrap to the end).
    long best = 0;
    double peak = -1e300;
    for (long lag = -static_cast<long>(n / 4); lag < static_cast<long>(n / 2); ++lag) {
        const double v = r[static_cast<std::size_t>(lag < 0 ? lag + static_cast<long>(n) : lag)];
        if (v > peak) {
            peak = v;
            best = lag;
        }
    }
    f.added_delay = static_cast<double>(best);
    return f;
}

}  // namespace niw::eq
