// The uniform, warped and low-delay filter-bank equalisers (niw/eq/filterbank.hpp).
#include "niw/eq/filterbank.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fft.hpp"
#include "levinson.hpp"
#include "niw/eq/spectrum.hpp"
#include "niw/eq/warp.hpp"

namespace niw::eq {

namespace {

int channels_of(const FbeConfig& c) { return 2 * (c.bands - 1); }

// Half the prototype's length: it has 2 H + 1 taps.
int half_length(const FbeConfig& c) { return c.prototype_span * channels_of(c) / 2; }

// Hann prototype at lag m from its centre, peak 1, zero at +-H (and so at every other
// multiple of M it reaches, which makes unity gains a pure delay).
double prototype(int m, int H) { return 0.5 + 0.5 * std::cos(kPi * m / H); }

// The GDFT weight of band i at lag m from the centre: c_i cos(2 pi i m / M) / M.
double band_weight(int i, int m, int K, int M)
{
    const double c = (i == 0 || i == K - 1) ? 1.0 : 2.0;
    return c * std::cos(2.0 * kPi * i * m / M) / M;
}

std::vector<double> linear_phase_taps(const FbeConfig& c, std::span<const double> gains)
{
    const int K = c.bands, M = channels_of(c), H = half_length(c);
    std::vector<double> h(static_cast<std::size_t>(2 * H + 1));
    for (int n = 0; n <= 2 * H; ++n) {
        const int m = n - H;
        double g = 0.0;
        for (int i = 0; i < K; ++i) g += gains[static_cast<std::size_t>(i)] * band_weight(i, m, K, M);
        h[static_cast<std::size_t>(n)] = prototype(m, H) * g;
    }
    return h;
}

// Warped-grid size for the low-delay design: the power of two >= 16 (M + p).
std::size_t lowdelay_grid(const FbeConfig& c, int p)
{
    std::size_t n = 256;
    while (n < 16u * static_cast<std::size_t>(channels_of(c) + p)) n <<= 1;
    return n;
}

std::vector<double> low_delay_taps(const FbeConfig& c, std::span<const double> gains)
{
    const int p = c.order > 0 ? c.order : c.bands;
    const std::size_t N = lowdelay_grid(c, p);
    // |R|^2 on the warped grid, floored 40 dB under its peak (a zero of R would make the
    // predictor's spectrum infinite). R is the DFT of the linear-phase taps, centred.
    const std::vector<double> h = linear_phase_taps(c, gains);
    const auto H = detail::rfft(h, N);
    const double centre = half_length(c);
    std::vector<double> power(N / 2 + 1);
    double peak = 0.0;
    for (std::size_t k = 0; k <= N / 2; ++k) {
        const double wt = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(N);
        const double r = (H[k] * std::polar(1.0, wt * centre)).real();
        power[k] = r * r;
        peak = std::max(peak, power[k]);
    }
    if (!(peak > 0)) throw std::invalid_argument("the gains are all 0");
    std::vector<std::complex<double>> inv(N / 2 + 1);
    for (std::size_t k = 0; k <= N / 2; ++k) inv[k] = 1.0 / std::max(power[k], 1e-4 * peak);
    // The autocorrelation of 1 / |R|^2: its inverse DFT (real and even).
    const std::vector<double> acf = detail::irfft(inv, N);
    std::vector<double> r(static_cast<std::size_t>(p + 1));
    for (int l = 0; l <= p; ++l) r[static_cast<std::size_t>(l)] = acf[static_cast<std::size_t>(l)] / static_cast<double>(N);
    std::vector<double> a;
    const double err = detail::levinson_durbin(r, a);
    const double s = 1.0 / std::sqrt(err);
    for (double& v : a) v *= s;
    return a;
}

}  // namespace

FbeConfig default_fbe_config(double rate_hz)
{
    FbeConfig c;
    c.warp = bark_warp(rate_hz);
    return c;
}

const char* validate(const FbeConfig& c)
{
    if (c.bands < 2 || c.bands > kMaxBands) return "bands must be 2 to 257";
    if (const char* why = validate_warp(c.warp)) return why;
    if (c.order < 0 || c.order > kMaxLowDelayOrder) return "the low-delay order must be 0 (= bands) to 512";
    if (c.prototype_span != 1 && c.prototype_span != 2) return "the prototype spans 1 or 2 times the channel count";
    return nullptr;
}

std::size_t fbe_tap_count(const FbeConfig& c)
{
    if (c.low_delay) return static_cast<std::size_t>((c.order > 0 ? c.order : c.bands) + 1);
    return static_cast<std::size_t>(2 * half_length(c) + 1);
}

std::vector<double> band_centres_hz(const FbeConfig& c, double rate_hz)
{
    std::vector<double> f(static_cast<std::size_t>(c.bands));
    for (int i = 0; i < c.bands; ++i)
        f[static_cast<std::size_t>(i)] = to_hz(unwarp_frequency(kPi * i / (c.bands - 1), c.warp), rate_hz);
    return f;
}

double fbe_zero_phase_response(const FbeConfig& c, std::span<const double> gains, double warped)
{
    const int K = c.bands, M = channels_of(c), H = half_length(c);
    // R(w~) = sum_m h(m) g(m) cos(w~ m), g the gains' GDFT at lag m.
    double acc = 0.0;
    for (int m = -H; m <= H; ++m) {
        double g = 0.0;
        for (int i = 0; i < K; ++i) g += gains[static_cast<std::size_t>(i)] * band_weight(i, m, K, M);
        acc += prototype(m, H) * g * std::cos(warped * m);
    }
    return acc;
}

std::string check_gains(const FbeConfig& c, std::span<const double> gains)
{
    if (gains.size() != static_cast<std::size_t>(c.bands))
        return "expected " + std::to_string(c.bands) + " gains (one per band), got " + std::to_string(gains.size());
    bool any = false;
    for (double g : gains) {
        if (!std::isfinite(g)) return "gains must be finite numbers";
        if (g < 0) return "gains must be >= 0 (linear amplitude factors)";
        if (g > 1e4) return "gains must be at most 10000 (+80 dB)";
        any = any || g > 0;
    }
    if (!any) return "the gains are all 0";
    return "";
}

std::vector<double> fbe_taps(const FbeConfig& c, std::span<const double> gains)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    if (const std::string why = check_gains(c, gains); !why.empty()) throw std::invalid_argument(why);
    return c.low_delay ? low_delay_taps(c, gains) : linear_phase_taps(c, gains);
}

std::vector<double> fit_gains(const FbeConfig& c, const std::function<double(double)>& target,
                              const std::function<double(double)>& weight)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    const int K = c.bands, M = channels_of(c), H = half_length(c);
    const int rows = std::max(1024, 16 * K);
    // Kernel of band i at the warped frequency w~: sum_m h(M/2 + m) c_i cos(2 pi i m / M) cos(w~ m) / M.
    Eigen::MatrixXd A(rows, K);
    Eigen::VectorXd b(rows);
    const int L = 2 * H + 1;
    std::vector<double> bw(static_cast<std::size_t>(K * L));
    for (int i = 0; i < K; ++i)
        for (int m = -H; m <= H; ++m) bw[static_cast<std::size_t>(i * L + m + H)] = prototype(m, H) * band_weight(i, m, K, M);
    std::vector<double> cm(static_cast<std::size_t>(L));
    for (int j = 0; j < rows; ++j) {
        const double wt = kPi * (j + 0.5) / rows;
        const double w = unwarp_frequency(wt, c.warp);
        const double t = target(w);
        const double v = std::sqrt(std::max(weight(w), 0.0));
        if (!(t > 0) || !std::isfinite(t)) throw std::invalid_argument("the target response must be positive and finite");
        for (int m = -H; m <= H; ++m) cm[static_cast<std::size_t>(m + H)] = std::cos(wt * m);
        for (int i = 0; i < K; ++i) {
            double k = 0.0;
            const double* row = &bw[static_cast<std::size_t>(i * L)];
            for (int m = 0; m < L; ++m) k += row[m] * cm[static_cast<std::size_t>(m)];
            A(j, i) = v * k / t;
        }
        b(j) = v;
    }
    // A little ridge keeps bands that no weighted frequency sees at a sane value.
    Eigen::MatrixXd N = A.transpose() * A;
    const double ridge = 1e-6 * N.diagonal().maxCoeff();
    Eigen::VectorXd rhs = A.transpose() * b;
    // Pull towards the target sampled at each band centre.
    for (int i = 0; i < K; ++i) {
        N(i, i) += ridge;
        const double w = unwarp_frequency(kPi * i / (K - 1), c.warp);
        rhs(i) += ridge * target(w);
    }
    const Eigen::VectorXd g = N.ldlt().solve(rhs);
    std::vector<double> out(static_cast<std::size_t>(K));
    for (int i = 0; i < K; ++i) out[static_cast<std::size_t>(i)] = std::max(g(i), 0.0);
    return out;
}

FilterBankEqualiser::FilterBankEqualiser(double rate_hz, const FbeConfig& config, double ramp_s)
    : rate_hz_(rate_hz),
      ramp_s_(ramp_s),
      config_(config),
      fir_(validate(config) ? 1 : fbe_tap_count(config), validate(config) ? 0.0 : config.warp,
           static_cast<std::size_t>(std::max(0.0, ramp_s * rate_hz)))
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("the sample rate must be positive");
    gains_.assign(static_cast<std::size_t>(config.bands), 1.0);
    taps_ = fbe_taps(config_, gains_);
    fir_.set_taps_now(taps_);
}

void FilterBankEqualiser::configure(const FbeConfig& config)
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    std::vector<double> gains = gains_;
    if (config.bands != config_.bands) gains.assign(static_cast<std::size_t>(config.bands), 1.0);
    std::vector<double> taps = fbe_taps(config, gains);
    WarpedFir fir(fbe_tap_count(config), config.warp, static_cast<std::size_t>(std::max(0.0, ramp_s_ * rate_hz_)));
    fir.set_taps_now(taps);
    config_ = config;
    gains_ = std::move(gains);
    taps_ = std::move(taps);
    fir_ = std::move(fir);
}

void FilterBankEqualiser::set_gains(std::span<const double> gains)
{
    std::vector<double> taps = fbe_taps(config_, gains);  // throws before anything changes
    fir_.set_taps(taps);
    gains_.assign(gains.begin(), gains.end());
    taps_ = std::move(taps);
}

std::complex<double> FilterBankEqualiser::response(double omega) const
{
    return warped_fir_response(taps_, config_.warp, omega);
}

FilterBankEqualiserBank::FilterBankEqualiserBank(double rate_hz, const FbeConfig& config, int channels, double ramp_s)
    : rate_hz_(rate_hz), ramp_s_(ramp_s), config_(config), channels_(channels)
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("the sample rate must be positive");
    if (channels < 1 || channels > kMaxChannels) throw std::invalid_argument("channels must be 1 to 256");
    configure(config);
}

void FilterBankEqualiserBank::configure(const FbeConfig& config)
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    std::vector<std::vector<double>> gains = gains_;
    if (gains.empty() || config.bands != config_.bands)
        gains.assign(static_cast<std::size_t>(channels_), std::vector<double>(static_cast<std::size_t>(config.bands), 1.0));
    auto bank = std::make_unique<WarpedFirBank>(channels_, fbe_tap_count(config), config.warp,
                                                static_cast<std::size_t>(std::max(0.0, ramp_s_ * rate_hz_)));
    for (int c = 0; c < channels_; ++c) bank->set_taps_now(c, fbe_taps(config, gains[static_cast<std::size_t>(c)]));
    config_ = config;
    gains_ = std::move(gains);
    bank_ = std::move(bank);
}

void FilterBankEqualiserBank::set_gains(int channel, std::span<const double> gains)
{
    if (channel < 0 || channel >= channels_) throw std::invalid_argument("no such channel");
    const std::vector<double> taps = fbe_taps(config_, gains);  // throws before anything changes
    bank_->set_taps(channel, taps);
    gains_[static_cast<std::size_t>(channel)].assign(gains.begin(), gains.end());
}

}  // namespace niw::eq
