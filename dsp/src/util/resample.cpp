// Windowed-sinc sample-rate conversion (niw/util/resample.hpp).
#include "niw/util/resample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace niw::util {

namespace {

// The kernel's shape against u = time x cutoff (its zero crossings at whole u), sampled
// `oversample` times per crossing, with one zero past the end so that interpolation
// never reads beyond it.
std::vector<double> kernel_table(const ResampleConfig& c)
{
    const std::size_t n = static_cast<std::size_t>(c.zero_crossings) * static_cast<std::size_t>(c.oversample);
    std::vector<double> k(n + 2, 0.0);
    const double norm = std::cyl_bessel_i(0.0, c.kaiser_beta);
    for (std::size_t j = 0; j <= n; ++j) {
        const double u = static_cast<double>(j) / c.oversample;
        const double x = u / c.zero_crossings;
        const double sinc = j == 0 ? 1.0 : std::sin(std::numbers::pi * u) / (std::numbers::pi * u);
        k[j] = sinc * std::cyl_bessel_i(0.0, c.kaiser_beta * std::sqrt(std::max(0.0, 1.0 - x * x))) / norm;
    }
    return k;
}

}  // namespace

const char* validate(const ResampleConfig& c)
{
    if (!(c.cutoff > 0.0 && c.cutoff <= 1.0)) return "resampling: the cutoff must be > 0 and at most 1 (of the lower Nyquist)";
    if (c.zero_crossings < 2 || c.zero_crossings > 1024) return "resampling: 2 to 1024 zero crossings";
    if (!(c.kaiser_beta >= 0.0 && c.kaiser_beta <= 50.0)) return "resampling: the Kaiser beta must be 0 to 50";
    if (c.oversample < 16 || c.oversample > 65536) return "resampling: the table's oversampling must be 16 to 65536";
    return nullptr;
}

std::size_t resampled_frames(std::size_t frames, double from_hz, double to_hz)
{
    return static_cast<std::size_t>(std::llround(static_cast<double>(frames) * to_hz / from_hz));
}

std::vector<float> resample(std::span<const float> in, int channels, double from_hz, double to_hz, const ResampleConfig& c)
{
    if (!(from_hz > 0.0) || !std::isfinite(from_hz) || !(to_hz > 0.0) || !std::isfinite(to_hz))
        throw std::invalid_argument("resampling: both rates must be finite and > 0");
    if (channels < 1) throw std::invalid_argument("resampling: at least one channel");
    const std::size_t ch = static_cast<std::size_t>(channels);
    if (in.size() % ch != 0) throw std::invalid_argument("resampling: the samples are not whole frames");
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    if (from_hz == to_hz) return {in.begin(), in.end()};

    const std::size_t frames = in.size() / ch, out_frames = resampled_frames(frames, from_hz, to_hz);
    std::vector<float> out(out_frames * ch, 0.0f);
    if (frames == 0) return out;
    const std::vector<double> table = kernel_table(c);
    // The cutoff in cycles per input sample over Nyquist: below the output's Nyquist too
    // when the rate goes down.
    const double w = c.cutoff * std::min(1.0, to_hz / from_hz);
    const double half = c.zero_crossings / w;  // input samples either side
    const double step = from_hz / to_hz;
    std::vector<double> weight;
    std::vector<double> acc(ch);
    for (std::size_t n = 0; n < out_frames; ++n) {
        const double p = static_cast<double>(n) * step;
        const long lo = std::max<long>(0, static_cast<long>(std::ceil(p - half)));
        const long hi = std::min<long>(static_cast<long>(frames) - 1, static_cast<long>(std::floor(p + half)));
        if (hi < lo) continue;
        weight.resize(static_cast<std::size_t>(hi - lo + 1));
        for (long k = lo; k <= hi; ++k) {
            const double u = std::fabs(p - static_cast<double>(k)) * w * c.oversample;
            const std::size_t j = static_cast<std::size_t>(u);
            const double frac = u - static_cast<double>(j);
            weight[static_cast<std::size_t>(k - lo)] =
                j + 1 < table.size() ? w * (table[j] + frac * (table[j + 1] - table[j])) : 0.0;
        }
        std::fill(acc.begin(), acc.end(), 0.0);
        for (long k = lo; k <= hi; ++k) {
            const double g = weight[static_cast<std::size_t>(k - lo)];
            const float* x = &in[static_cast<std::size_t>(k) * ch];
            for (std::size_t q = 0; q < ch; ++q) acc[q] += g * x[q];
        }
        for (std::size_t q = 0; q < ch; ++q) out[n * ch + q] = static_cast<float>(acc[q]);
    }
    return out;
}

}  // namespace niw::util
