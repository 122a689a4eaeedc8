// The time-reversal localizer: band-limited FFT cross-correlation and the seed's four
// tile estimators (niw/pavement/localizer.hpp).
#include "niw/pavement/localizer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "fft.hpp"

namespace niw::pavement {

namespace {

// Median of a small array (reorders it); an even count gives the mean of the middle two.
double median(double* v, std::size_t n)
{
    if (n == 0) return 0.0;
    const std::size_t h = n / 2;
    std::nth_element(v, v + h, v + n);
    const double hi = v[h];
    if (n % 2) return hi;
    return 0.5 * (hi + *std::max_element(v, v + h));
}

double median4(double a, double b, double c, double d)
{
    // The mean of the middle two of four: (sum - max - min) / 2.
    const double mx = std::max(std::max(a, b), std::max(c, d)), mn = std::min(std::min(a, b), std::min(c, d));
    return 0.5 * (a + b + c + d - mx - mn);
}

// The peak of v[1 .. n-2] (v[0], v[n-1] are the neighbours beyond the range), refined by a
// parabola through its neighbours.
double refined_peak(const double* v, std::size_t n, bool interpolate)
{
    std::size_t best = 1;
    for (std::size_t i = 2; i + 1 < n; ++i)
        if (v[i] > v[best]) best = i;
    double peak = v[best];
    // Only a local maximum is refined: at the range's edge a neighbour beyond it may be
    // higher, and the parabola would extrapolate.
    const double lo = v[best - 1], hi = v[best + 1], den = lo - 2.0 * peak + hi;
    if (interpolate && lo <= peak && hi <= peak && den < 0.0) peak -= 0.125 * (lo - hi) * (lo - hi) / den;
    return peak;
}

// The raised-cosine band weight at f of the band lo..hi with edges `taper` hertz wide.
double band_weight(double f, double lo, double hi, double taper)
{
    double w = f < lo || f > hi ? 0.0 : 1.0;
    if (w > 0.0 && taper > 0.0) {
        if (f < lo + taper) w = 0.5 * (1.0 - std::cos(std::numbers::pi * (f - lo) / taper));
        else if (f > hi - taper) w = 0.5 * (1.0 - std::cos(std::numbers::pi * (hi - f) / taper));
    }
    return w;
}

// A channel's band energy from its weighted bins k0.. (Parseval over the Hermitian
// spectrum of size p: bins other than DC and, for even p, Nyquist count twice).
double band_energy(const std::complex<double>* v, std::size_t k0, std::size_t nb, std::size_t p)
{
    double e = 0.0;
    for (std::size_t k = 0; k < nb; ++k) {
        const std::size_t bin = k + k0;
        e += (bin == 0 || (p % 2 == 0 && bin == p / 2) ? 1.0 : 2.0) * std::norm(v[k]);
    }
    return e / static_cast<double>(p);
}

}  // namespace

std::string_view estimator_name(Estimator e)
{
    switch (e) {
    case Estimator::median_of_corner_means: return "median-of-corner-means";
    case Estimator::median_of_corner_medians: return "median-of-corner-medians";
    case Estimator::mean_of_sensor_medians: return "mean-of-sensor-medians";
    case Estimator::median_of_sensor_medians: return "median-of-sensor-medians";
    }
    return "?";
}

std::optional<Estimator> parse_estimator(std::string_view name)
{
    for (Estimator e : kEstimators)
        if (estimator_name(e) == name) return e;
    if (name == "median-of-means") return Estimator::median_of_corner_means;
    if (name == "mean-of-medians") return Estimator::mean_of_sensor_medians;
    return std::nullopt;
}

const char* validate(const LocalizerConfig& c, double rate_hz)
{
    if (!(c.band_lo_hz >= 0.0) || !std::isfinite(c.band_hi_hz) || !(c.band_hi_hz > c.band_lo_hz))
        return "the band must have 0 <= low < high";
    if (c.band_lo_hz >= rate_hz / 2) return "the band's low edge must be below half the sample rate";
    if (!(c.taper >= 0.0 && c.taper <= 0.5)) return "the band's taper must be 0 to 0.5";
    if (!std::isfinite(c.max_lag_s)) return "the maximum lag must be finite";
    if (c.oversample < 1 || c.oversample > 16) return "oversample must be 1 to 16";
    for (int l : c.level_by_line)
        if (l < 0 || l > 1000) return "warning levels must be 0 to 1000";
    if (!(c.outside_below >= 0.0 && c.outside_below <= 1.0)) return "the outside score must be 0 to 1";
    if (c.outside_below > 0.0) {
        if (!(c.outside_band_lo_hz >= 0.0) || !std::isfinite(c.outside_band_hi_hz) || !(c.outside_band_hi_hz > c.outside_band_lo_hz))
            return "the outside band must have 0 <= low < high";
        if (c.outside_band_lo_hz >= rate_hz / 2) return "the outside band's low edge must be below half the sample rate";
        if (!(c.outside_weight >= 0.0 && c.outside_weight <= 100.0)) return "the outside band's weight must be 0 to 100";
    }
    double sw = 0.0;
    for (double w : c.sensor_weight) {
        if (!(w >= 0.0 && w <= 1e6)) return "sensor weights must be 0 to 1e6";
        sw += w;
    }
    if (!c.sensor_weight.empty() && !(sw > 0.0)) return "the sensor weights must not all be 0";
    return nullptr;
}

Localizer::Localizer(std::shared_ptr<const FootprintLibrary> lib, const LocalizerConfig& c) : lib_(std::move(lib)), cfg_(c)
{
    if (!lib_) throw std::invalid_argument("localizer: no footprint library");
    const double rate = lib_->rate_hz();
    if (const char* why = validate(c, rate)) throw std::invalid_argument(std::string("localizer: ") + why);
    sensors_ = lib_->channels();
    if (sensors_ > kMaxSensors) throw std::invalid_argument("localizer: at most 64 sensors");
    if (!c.sensor_weight.empty() && c.sensor_weight.size() != static_cast<std::size_t>(sensors_))
        throw std::invalid_argument("localizer: " + std::to_string(c.sensor_weight.size()) + " sensor weights for " +
                                    std::to_string(sensors_) + " sensors");
    corners_ = lib_->corners();
    prints_ = static_cast<int>(lib_->footprints().size());
    win_ = static_cast<std::size_t>(lib_->window());
    p_ = lib_->fft_size();
    std::size_t lag = lib_->max_lag();
    if (c.max_lag_s >= 0.0) lag = std::min(lag, static_cast<std::size_t>(std::llround(c.max_lag_s * rate)));

    // The band's bins and the reduced inverse length.
    const double hi = std::min(c.band_hi_hz, rate / 2);
    k0_ = static_cast<std::size_t>(std::floor(c.band_lo_hz * static_cast<double>(p_) / rate));
    k1_ = std::min(p_ / 2, static_cast<std::size_t>(std::ceil(hi * static_cast<double>(p_) / rate)));
    m_ = fft::good_size(2 * static_cast<std::size_t>(c.oversample) * (k1_ + 1));
    if (m_ >= p_) m_ = p_;
    lags_ = lag * m_ / p_;  // correlation samples either side (lags within +-lag)
    const std::size_t nb = k1_ - k0_ + 1;
    weight_.resize(nb);
    const double taper = c.taper * (hi - c.band_lo_hz);
    for (std::size_t k = k0_; k <= k1_; ++k) weight_[k - k0_] = band_weight(static_cast<double>(k) * rate / static_cast<double>(p_), c.band_lo_hz, hi, taper);

    whiten_bins_ = c.whiten_hz > 0.0 ? static_cast<std::size_t>(std::llround(0.5 * c.whiten_hz * static_cast<double>(p_) / rate)) : 0;
    if (c.whiten_hz > 0.0) whiten_bins_ = std::max<std::size_t>(whiten_bins_, 1);
    fwd_ = std::make_unique<fft::Forward>(p_);
    inv_ = std::make_unique<fft::Inverse>(m_);
    const std::size_t ch = static_cast<std::size_t>(sensors_);
    prints_w_.resize(static_cast<std::size_t>(prints_) * ch * nb);
    prints_e_.resize(static_cast<std::size_t>(prints_) * ch);
    smooth_.assign(nb + 1, 0.0);
    power_.assign(nb, 0.0);
    for (int i = 0; i < prints_; ++i) {
        std::complex<double>* out = &prints_w_[static_cast<std::size_t>(i) * ch * nb];
        for (std::size_t s = 0; s < ch; ++s) {
            const std::span<const std::complex<double>> f = lib_->spectrum(i, static_cast<int>(s));
            // Conjugated once here, so the per-step product is X conj(F) without a sign flip.
            for (std::size_t k = k0_; k <= k1_; ++k) out[s * nb + k - k0_] = std::conj(f[k]);
        }
        shape(out, &prints_e_[static_cast<std::size_t>(i) * ch]);
    }
    x_w_.resize(ch * nb);
    x_e_.resize(ch);
    peaks_.assign(static_cast<std::size_t>(prints_) * ch, 0.0);
    curve_.assign(2 * lags_ + 3, 0.0);
    scores_.assign(ch * static_cast<std::size_t>(corners_), 0.0);
    gather_.assign(4 * ch, 0.0);
    const int lines = lib_->lines(), cols = lib_->tile_cols();
    tiles_.assign(static_cast<std::size_t>(lines * cols), 0.0);

    // The outside band: its bins, correlation length, band-weighted conjugated footprints.
    point_scores_.assign(static_cast<std::size_t>(corners_), 0.0);
    if (c.outside_below > 0.0 && !lib_->scattered()) {
        const double ohi = std::min(c.outside_band_hi_hz, rate / 2);
        ob_.k0 = static_cast<std::size_t>(std::floor(c.outside_band_lo_hz * static_cast<double>(p_) / rate));
        ob_.k1 = std::min(p_ / 2, static_cast<std::size_t>(std::ceil(ohi * static_cast<double>(p_) / rate)));
        // A power of two (FFTW's fastest) at least 8 x the band's highest bin.
        ob_.m = 1;
        while (ob_.m < 8 * (ob_.k1 + 1)) ob_.m *= 2;
        ob_.m = std::min(p_, ob_.m);
        ob_.lags = lag * ob_.m / p_;
        const std::size_t onb = ob_.k1 - ob_.k0 + 1;
        const double otaper = c.taper * (ohi - c.outside_band_lo_hz);
        ob_.weight.resize(onb);
        for (std::size_t k = ob_.k0; k <= ob_.k1; ++k)
            ob_.weight[k - ob_.k0] = band_weight(static_cast<double>(k) * rate / static_cast<double>(p_), c.outside_band_lo_hz, ohi, otaper);
        ob_.inv = std::make_unique<fft::Inverse>(ob_.m);
        ob_.prints_w.resize(static_cast<std::size_t>(prints_) * ch * onb);
        ob_.prints_e.resize(static_cast<std::size_t>(prints_) * ch);
        for (int i = 0; i < prints_; ++i)
            for (std::size_t s = 0; s < ch; ++s) {
                const std::span<const std::complex<double>> f = lib_->spectrum(i, static_cast<int>(s));
                std::complex<double>* out = &ob_.prints_w[(static_cast<std::size_t>(i) * ch + s) * onb];
                for (std::size_t k = ob_.k0; k <= ob_.k1; ++k) out[k - ob_.k0] = std::conj(f[k]) * ob_.weight[k - ob_.k0];
                ob_.prints_e[static_cast<std::size_t>(i) * ch + s] = band_energy(out, ob_.k0, onb, p_);
            }
        ob_.x_w.resize(ch * onb);
        ob_.x_e.resize(ch);
        ob_.curve.assign(2 * ob_.lags + 3, 0.0);
        out_scores_.assign(ch * static_cast<std::size_t>(corners_), 0.0);
        for (int r = 0; r < lines; ++r)
            for (int q = 0; q < cols; ++q)
                if (r == 0 || r == lines - 1 || q == 0 || q == cols - 1) edge_tiles_.push_back(r * cols + q);
        is_edge_.assign(tiles_.size(), 0);
        for (int t : edge_tiles_) is_edge_[static_cast<std::size_t>(t)] = 1;
    }
    for (int r = 0; r < lines; ++r)
        for (int q = 0; q < cols; ++q) {
            const int k[4] = {lib_->corner_index(r, q), lib_->corner_index(r, q + 1), lib_->corner_index(r + 1, q),
                              lib_->corner_index(r + 1, q + 1)};
            double x = 0.0, y = 0.0;
            for (int j : k) {
                tile_corners_.push_back(j);
                x += lib_->corner_x(j) / 4.0;
                y += lib_->corner_y(j) / 4.0;
            }
            tile_x_.push_back(x);
            tile_y_.push_back(y);
        }
}

Localizer::~Localizer() = default;

std::size_t Localizer::correlation_length() const { return m_; }
double Localizer::lag_step_samples() const { return static_cast<double>(p_) / static_cast<double>(m_); }

void Localizer::shape(std::complex<double>* bins, double* energy)
{
    const std::size_t ch = static_cast<std::size_t>(sensors_), nb = k1_ - k0_ + 1;
    // Whitening: divide by the square root of the channels' summed power, smoothed over
    // +-whiten_hz / 2 (the source's spectrum, common to all channels, goes; the modal fine
    // structure, each channel's own, stays), regularised 40 dB under its mean.
    if (whiten_bins_ > 0) {
        std::fill(power_.begin(), power_.end(), 0.0);
        for (std::size_t s = 0; s < ch; ++s)
            for (std::size_t k = 0; k < nb; ++k) power_[k] += std::norm(bins[s * nb + k]);
        smooth_[0] = 0.0;
        for (std::size_t k = 0; k < nb; ++k) smooth_[k + 1] = smooth_[k] + power_[k];
        const double mean = smooth_[nb] / static_cast<double>(nb);
        const std::size_t h = whiten_bins_;
        for (std::size_t k = 0; k < nb; ++k) {
            const std::size_t a = k > h ? k - h : 0, b = std::min(nb, k + h + 1);
            power_[k] = 1.0 / std::sqrt((smooth_[b] - smooth_[a]) / static_cast<double>(b - a) + 1e-4 * mean + 1e-300);
        }
    }
    // The band's weights, and each channel's band energy (Parseval over the Hermitian
    // spectrum: bins other than DC and, for even P, Nyquist count twice).
    for (std::size_t s = 0; s < ch; ++s) {
        for (std::size_t k = 0; k < nb; ++k) {
            const double g = weight_[k] * (whiten_bins_ > 0 ? power_[k] : 1.0);
            std::complex<double>& v = bins[s * nb + k];
            v = {v.real() * g, v.imag() * g};
        }
        energy[s] = band_energy(&bins[s * nb], k0_, nb, p_);
    }
}

std::size_t Localizer::correlate(std::span<const float> window)
{
    const std::size_t ch = static_cast<std::size_t>(sensors_), nb = k1_ - k0_ + 1;
    if (window.size() != ch * win_) throw std::invalid_argument("localizer: the window must be channels x window samples");
    std::size_t bad = 0;
    for (std::size_t s = 0; s < ch; ++s) {
        double* in = fwd_->in();
        const float* w = window.data() + s * win_;
        double mean = 0.0;
        for (std::size_t t = 0; t < win_; ++t) {
            const float v = w[t];
            if (std::isfinite(v)) {
                in[t] = v;
                mean += v;
            } else {
                in[t] = 0.0;
                ++bad;
            }
        }
        if (cfg_.remove_dc) {
            mean /= static_cast<double>(win_);
            for (std::size_t t = 0; t < win_; ++t) in[t] -= mean;
        }
        std::fill(in + win_, in + p_, 0.0);
        fwd_->run();
        const std::complex<double>* x = fwd_->out();
        std::copy(x + k0_, x + k1_ + 1, &x_w_[s * nb]);
        if (ob_.inv) {
            const std::size_t onb = ob_.k1 - ob_.k0 + 1;
            std::complex<double>* o = &ob_.x_w[s * onb];
            for (std::size_t k = 0; k < onb; ++k) {
                const double g = ob_.weight[k];
                o[k] = {x[ob_.k0 + k].real() * g, x[ob_.k0 + k].imag() * g};
            }
            ob_.x_e[s] = band_energy(o, ob_.k0, onb, p_);
        }
    }
    shape(x_w_.data(), x_e_.data());
    for (int i = 0; i < prints_; ++i)
        for (std::size_t s = 0; s < ch; ++s) peaks_[static_cast<std::size_t>(i) * ch + s] = ncc_peak(static_cast<int>(s), i);
    for (int q = 0; q < corners_; ++q) {
        const std::span<const int> takes = lib_->takes(q);
        for (std::size_t s = 0; s < ch; ++s) {
            double sum = 0.0;
            for (int i : takes) sum += peaks_[static_cast<std::size_t>(i) * ch + s];
            scores_[s * static_cast<std::size_t>(corners_) + static_cast<std::size_t>(q)] = sum / static_cast<double>(takes.size());
        }
    }
    out_fresh_ = false;  // the outside band's scores: on demand, in estimate()
    return bad;
}

void Localizer::outside_scores()
{
    if (out_fresh_ || !ob_.inv) return;
    out_fresh_ = true;
    const std::size_t ch = static_cast<std::size_t>(sensors_);
    {
        for (int i = 0; i < prints_; ++i)
            for (std::size_t s = 0; s < ch; ++s) peaks_[static_cast<std::size_t>(i) * ch + s] = outside_peak(static_cast<int>(s), i);
        for (int q = 0; q < corners_; ++q) {
            const std::span<const int> takes = lib_->takes(q);
            for (std::size_t s = 0; s < ch; ++s) {
                double sum = 0.0;
                for (int i : takes) sum += peaks_[static_cast<std::size_t>(i) * ch + s];
                out_scores_[s * static_cast<std::size_t>(corners_) + static_cast<std::size_t>(q)] = sum / static_cast<double>(takes.size());
            }
        }
    }
}

void Localizer::ncc_curve(int channel, int footprint, double* out)
{
    const std::size_t ch = static_cast<std::size_t>(sensors_), nb = k1_ - k0_ + 1, s = static_cast<std::size_t>(channel);
    const std::ptrdiff_t l = static_cast<std::ptrdiff_t>(lags_);
    const double ex = x_e_[s], ef = prints_e_[static_cast<std::size_t>(footprint) * ch + s];
    if (!(ex > 0.0) || !(ef > 0.0)) {
        std::fill(out, out + 2 * l + 3, 0.0);
        return;
    }
    // The cross-spectrum over the band; everything else zero (c2r consumed the last one).
    std::complex<double>* y = inv_->in();
    const std::size_t half = m_ / 2;
    std::fill(y, y + k0_, std::complex<double>{});
    const std::complex<double>* a = &x_w_[s * nb];
    const std::complex<double>* b = &prints_w_[(static_cast<std::size_t>(footprint) * ch + s) * nb];
    for (std::size_t k = 0; k < nb; ++k) {
        // Written out: std::complex's operator* checks for NaN (a library call without -ffast-math).
        const double re = a[k].real() * b[k].real() - a[k].imag() * b[k].imag();
        const double im = a[k].real() * b[k].imag() + a[k].imag() * b[k].real();
        y[k0_ + k] = {re, im};
    }
    if (k1_ + 1 <= half) std::fill(y + k1_ + 1, y + half + 1, std::complex<double>{});
    inv_->run();
    const double* r = inv_->out();
    const double norm = 1.0 / (static_cast<double>(p_) * std::sqrt(ex * ef));
    const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(m_);
    for (std::ptrdiff_t j = -l - 1; j <= l + 1; ++j) out[j + l + 1] = r[static_cast<std::size_t>(((j % m) + m) % m)] * norm;
}

double Localizer::ncc_peak(int channel, int footprint)
{
    const std::size_t n = 2 * lags_ + 3;
    double* c = curve_.data();
    ncc_curve(channel, footprint, c);
    if (!cfg_.signed_peak)
        for (std::size_t i = 0; i < n; ++i) c[i] = std::fabs(c[i]);
    return refined_peak(c, n, cfg_.interpolate);
}

double Localizer::outside_peak(int channel, int footprint)
{
    // As ncc_curve() and ncc_peak(), in the outside band.
    const std::size_t ch = static_cast<std::size_t>(sensors_), nb = ob_.k1 - ob_.k0 + 1, s = static_cast<std::size_t>(channel);
    const std::ptrdiff_t l = static_cast<std::ptrdiff_t>(ob_.lags);
    const double ex = ob_.x_e[s], ef = ob_.prints_e[static_cast<std::size_t>(footprint) * ch + s];
    if (!(ex > 0.0) || !(ef > 0.0)) return 0.0;
    std::complex<double>* y = ob_.inv->in();
    const std::size_t half = ob_.m / 2;
    std::fill(y, y + ob_.k0, std::complex<double>{});
    const std::complex<double>* a = &ob_.x_w[s * nb];
    const std::complex<double>* b = &ob_.prints_w[(static_cast<std::size_t>(footprint) * ch + s) * nb];
    for (std::size_t k = 0; k < nb; ++k) {
        const double re = a[k].real() * b[k].real() - a[k].imag() * b[k].imag();
        const double im = a[k].real() * b[k].imag() + a[k].imag() * b[k].real();
        y[ob_.k0 + k] = {re, im};
    }
    if (ob_.k1 + 1 <= half) std::fill(y + ob_.k1 + 1, y + half + 1, std::complex<double>{});
    ob_.inv->run();
    const double* r = ob_.inv->out();
    const double norm = 1.0 / (static_cast<double>(p_) * std::sqrt(ex * ef));
    const std::ptrdiff_t m = static_cast<std::ptrdiff_t>(ob_.m);
    double* c = ob_.curve.data();
    for (std::ptrdiff_t j = -l - 1; j <= l + 1; ++j) {
        const double v = r[static_cast<std::size_t>(((j % m) + m) % m)] * norm;
        c[j + l + 1] = cfg_.signed_peak ? v : std::fabs(v);
    }
    return refined_peak(c, ob_.curve.size(), cfg_.interpolate);
}

namespace {

// The sensors' combination: their median, or with weights their weighted mean.
double over_sensors(double* v, std::size_t n, std::span<const double> w)
{
    if (w.size() != n) return median(v, n);
    double sum = 0.0, sw = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += w[i] * v[i], sw += w[i];
    return sw > 0.0 ? sum / sw : median(v, n);
}

}  // namespace

double tile_score(Estimator e, std::span<double> s, std::size_t sensors, std::span<const double> weights)
{
    if (sensors < 1 || sensors > static_cast<std::size_t>(kMaxSensors) || s.size() < 4 * sensors) return 0.0;
    // s[i * 4 + j]: sensor i, corner j. The sensor-outer estimators reduce each sensor's
    // row first; the corner-outer ones each corner's column (in place: s is scratch).
    double c[4];
    switch (e) {
    case Estimator::median_of_corner_means:
    case Estimator::median_of_corner_medians:
        for (std::size_t i = 0; i < sensors; ++i) {
            const double* r = &s[4 * i];
            s[i] = e == Estimator::median_of_corner_means ? 0.25 * (r[0] + r[1] + r[2] + r[3]) : median4(r[0], r[1], r[2], r[3]);
        }
        return over_sensors(s.data(), sensors, weights);
    case Estimator::mean_of_sensor_medians:
    case Estimator::median_of_sensor_medians:
        for (std::size_t j = 0; j < 4; ++j) {
            double col[kMaxSensors];
            for (std::size_t i = 0; i < sensors; ++i) col[i] = s[4 * i + j];
            c[j] = over_sensors(col, sensors, weights);
        }
        return e == Estimator::mean_of_sensor_medians ? 0.25 * (c[0] + c[1] + c[2] + c[3]) : median4(c[0], c[1], c[2], c[3]);
    }
    return 0.0;
}

int warning_level(const LocalizerConfig& c, int line)
{
    return line >= 1 && static_cast<std::size_t>(line) <= c.level_by_line.size() ? c.level_by_line[static_cast<std::size_t>(line - 1)] : 0;
}

StepEstimate Localizer::estimate(Estimator e)
{
    if (lib_->scattered()) return estimate_point();
    const std::size_t ch = static_cast<std::size_t>(sensors_), nc = static_cast<std::size_t>(corners_);
    std::size_t best = 0;
    for (std::size_t t = 0; t < tiles_.size(); ++t) {
        const int* k = &tile_corners_[4 * t];
        for (std::size_t s = 0; s < ch; ++s)
            for (std::size_t j = 0; j < 4; ++j) gather_[4 * s + j] = scores_[s * nc + static_cast<std::size_t>(k[j])];
        tiles_[t] = tile_score(e, gather_, ch, cfg_.sensor_weight);
        if (tiles_[t] > tiles_[best]) best = t;
    }
    double second = 0.0;
    for (std::size_t t = 0; t < tiles_.size(); ++t)
        if (t != best) second = std::max(second, tiles_[t]);
    StepEstimate r;
    const int cols = lib_->tile_cols();
    r.row = static_cast<int>(best) / cols;
    r.col = static_cast<int>(best) % cols;
    r.line = r.row + 1;
    r.level = warning_level(cfg_, r.line);
    r.score = tiles_[best];
    r.confidence = r.score > 0.0 ? std::clamp(1.0 - second / r.score, 0.0, 1.0) : 0.0;
    if (ob_.inv && r.score < cfg_.outside_below && !edge_tiles_.empty()) {
        // Perhaps outside: the edge tile best by main + weight x outside-band score, unless
        // (outside_needs_edge) an interior tile is best of all by that sum.
        outside_scores();
        std::size_t edge = static_cast<std::size_t>(edge_tiles_[0]), any = edge;
        double edge_v = -1e300, any_v = -1e300;
        for (std::size_t t = 0; t < tiles_.size(); ++t) {
            const bool on_edge = is_edge_[t] != 0;
            if (!on_edge && !cfg_.outside_needs_edge) continue;
            const int* k = &tile_corners_[4 * t];
            for (std::size_t s = 0; s < ch; ++s)
                for (std::size_t j = 0; j < 4; ++j) gather_[4 * s + j] = out_scores_[s * nc + static_cast<std::size_t>(k[j])];
            const double v = tiles_[t] + cfg_.outside_weight * tile_score(e, gather_, ch, cfg_.sensor_weight);
            if (on_edge && v > edge_v) edge_v = v, edge = t;
            if (v > any_v) any_v = v, any = t;
        }
        if (!cfg_.outside_needs_edge || is_edge_[any]) {
            r.row = static_cast<int>(edge) / cols;
            r.col = static_cast<int>(edge) % cols;
            r.line = r.row + 1;
            r.level = warning_level(cfg_, r.line);
            r.score = tiles_[edge];
            r.outside = true;
            best = edge;
        }
    }
    tile_position(best, r);
    return r;
}

}  // namespace niw::pavement
