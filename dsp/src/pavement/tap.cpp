// Footprint recordings as they come (tap.hpp).
#include "tap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace niw::pavement::detail {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

}  // namespace

PreparedTap prepare_tap(const FootprintRecording& t, int channels, double rate_hz, const DetectorConfig& d,
                        std::size_t keep_before, std::size_t keep_after, const TapConfig& c)
{
    const std::size_t ch = static_cast<std::size_t>(channels);
    if (t.samples.size() % ch != 0) fail(t.file + ": the samples are not whole frames of " + std::to_string(ch) + " channels");
    const std::size_t frames = t.samples.size() / ch;
    if (frames == 0) fail(t.file + ": no samples");
    for (std::size_t k = 0; k < t.samples.size(); ++k)
        if (!std::isfinite(t.samples[k]))
            fail(t.file + ": sample " + std::to_string(k / ch) + " of channel " + std::to_string(k % ch) + " is not finite");

    // DC: each channel's median (robust to the tap itself); clipping: samples at the
    // channel's extreme value more than twice.
    std::vector<float> x(t.samples);
    std::vector<float> col(frames);
    std::vector<double> rms(ch, 0.0);
    PreparedTap out;
    for (std::size_t s = 0; s < ch; ++s) {
        for (std::size_t f = 0; f < frames; ++f) col[f] = x[f * ch + s];
        std::nth_element(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(frames / 2), col.end());
        const float dc = col[frames / 2];
        float hi = 0.0f;
        for (std::size_t f = 0; f < frames; ++f) hi = std::max(hi, std::fabs(x[f * ch + s]));
        std::size_t at_hi = 0;
        double e = 0.0;
        for (std::size_t f = 0; f < frames; ++f) {
            float& v = x[f * ch + s];
            at_hi += hi > 0.0f && std::fabs(v) == hi;
            v -= dc;
            e += static_cast<double>(v) * v;
        }
        if (at_hi > 2) out.clipped += at_hi;
        rms[s] = std::sqrt(e / static_cast<double>(frames));
    }
    const double loudest = *std::max_element(rms.begin(), rms.end());
    if (!(loudest > 0.0)) fail(t.file + ": no tap found (every channel is silent)");
    for (std::size_t s = 0; s < ch; ++s)
        if (rms[s] <= c.silent_ratio * loudest)
            fail(t.file + ": channel " + std::to_string(s) + " (counting from 0) is silent: a dead sensor or cable? every footprint needs every channel");
    float peak = 0.0f;
    for (float v : x) peak = std::max(peak, std::fabs(v));
    for (float& v : x) v /= peak;

    // Leading digital silence (zero padding) is skipped: the detector would take what
    // follows for a sensor coming back and wait out a warm-up.
    std::size_t lead = 0;
    while (lead < frames && std::all_of(x.begin() + static_cast<std::ptrdiff_t>(lead * ch),
                                        x.begin() + static_cast<std::ptrdiff_t>((lead + 1) * ch), [](float v) { return v == 0.0f; }))
        ++lead;

    // The noise floor from the file's quiet part.
    const std::size_t block = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.002 * rate_hz)));
    std::vector<double> energies;
    for (std::size_t f = lead; f + block <= frames; f += block) {
        double e = 0.0;
        for (std::size_t k = f * ch; k < (f + block) * ch; ++k) e += static_cast<double>(x[k]) * x[k];
        energies.push_back(e / static_cast<double>(block));
    }
    double floor = 0.0;
    if (!energies.empty()) {
        const double top = *std::max_element(energies.begin(), energies.end());
        const std::size_t q = static_cast<std::size_t>(c.floor_quantile * static_cast<double>(energies.size() - 1));
        std::nth_element(energies.begin(), energies.begin() + static_cast<std::ptrdiff_t>(q), energies.end());
        floor = std::max(energies[q], c.min_floor * top);
    }

    StepDetector det(channels, rate_hz, d);
    det.prime(floor);
    det.process_interleaved(std::span<const float>(x).subspan(lead * ch));
    det.finish();
    const std::size_t strength_n = std::max<std::size_t>(1, static_cast<std::size_t>(c.strength_s * rate_hz));
    const std::size_t win = static_cast<std::size_t>(d.window), pre = static_cast<std::size_t>(d.pre_trigger);
    double best = -1.0;
    std::uint64_t onset = 0;
    while (const StepWindow* w = det.front()) {
        double e = 0.0;
        for (std::size_t s = 0; s < ch; ++s)
            for (std::size_t k = pre; k < std::min(win, pre + strength_n); ++k) e += static_cast<double>(w->samples[s * win + k]) * w->samples[s * win + k];
        if (e > best) best = e, onset = w->onset;
        det.pop();
    }
    if (best < 0.0) fail(t.file + ": no tap found (nothing rises above the noise floor)");
    out.file_onset = lead + onset;
    out.onset = std::min<std::size_t>(keep_before, out.file_onset);
    const std::size_t from = out.file_onset - out.onset;
    const std::size_t to = std::min(frames, static_cast<std::size_t>(out.file_onset) + keep_after);
    out.segment.assign(x.begin() + static_cast<std::ptrdiff_t>(from * ch), x.begin() + static_cast<std::ptrdiff_t>(to * ch));
    return out;
}

}  // namespace niw::pavement::detail
