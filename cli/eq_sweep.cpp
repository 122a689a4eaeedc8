// niw eq sweep / niw eq measure: measuring a tile (seed section 4) with the exponential
// sine sweep of niw/eq/sweep.hpp. `sweep` writes the sweep to play through the tile's
// actuator; `measure` turns what the tile's sensor recorded into the impulse response
// that `niw eq design --ir` takes. Both take the same sweep parameters, so the
// measurement uses exactly the sweep that was played.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/eq/audio.hpp"
#include "niw/eq/sweep.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kSweepUsage[] = R"(usage: niw eq sweep [--rate HZ] [--f1 HZ] [--f2 HZ] [--seconds S] [--fade S] -o SWEEP.wav

Writes an exponential sine sweep (Farina) as a mono 32-bit float WAV, to play through a
tile's actuator while its accelerometer (or a contact microphone) records; then
`niw eq measure` with the same options turns the recording into the tile's impulse
response. The sweep spends equal time per octave from f1 to f2, amplitude 1 (scale it on
playback), with half-Hann fades.

  -o SWEEP.wav        where to write it
  --rate HZ           sample rate (default 48000)
  --f1 HZ, --f2 HZ    the swept band (default 10 and 2000: the vibrotactile band with an
                      octave and more to spare each side); 0 < f1 < f2 < rate / 2
  --seconds S         the sweep's length (default 5; at least 0.1)
  --fade S            the fades' length (default 0.01)
  --help              this text
)";

const char kMeasureUsage[] = R"(usage: niw eq measure --recording REC.wav [sweep options] [--ir-seconds S] -o IR.wav

The impulse response of a tile from what its sensor recorded while `niw eq sweep` played:
the recording's spectrum divided by the sweep's (Farina's inverse filter without its
ripple), band-limited to f1..f2; harmonic distortion falls at negative times and is cut
away. The recording must start with the sweep's first sample (trim any playback latency
first) and run on past its end by the tile's ring-down. Writes a mono 32-bit float WAV
at the recording's rate, for `niw eq design --ir`. Prints the response's peak and its
energy decay (how long until -40 dB).

  --recording REC.wav the tile's response to the sweep (mono, any format libsndfile reads)
  -o IR.wav           where to write the impulse response
  --rate HZ, --f1 HZ, --f2 HZ, --seconds S, --fade S
                      the sweep's parameters, as given to niw eq sweep (--rate must be
                      the recording's; it defaults to it)
  --ir-seconds S      the impulse response's length (default 0.5; at most what the
                      recording holds beyond the sweep plus the sweep)
  --help              this text

Bad input (a missing, unreadable, multichannel or silent recording, one shorter than the
sweep, a rate that is not the recording's, bad sweep parameters) gives a one-line error
and a non-zero exit; nothing is written then.
)";

// The sweep options both verbs share; the rest are the caller's. Returns false for an
// option that is not a sweep option.
bool take_sweep_option(int argc, char** argv, int& i, eq::SweepParams& p, bool& rate_given)
{
    std::string v;
    if (take_option(argc, argv, i, "--rate", v)) {
        p.rate_hz = parse_finite("--rate", v);
        rate_given = true;
    } else if (take_option(argc, argv, i, "--f1", v)) {
        p.f1_hz = parse_finite("--f1", v);
    } else if (take_option(argc, argv, i, "--f2", v)) {
        p.f2_hz = parse_finite("--f2", v);
    } else if (take_option(argc, argv, i, "--seconds", v)) {
        p.seconds = parse_finite("--seconds", v);
    } else if (take_option(argc, argv, i, "--fade", v)) {
        p.fade_s = parse_finite("--fade", v);
    } else {
        return false;
    }
    return true;
}

void check_sweep(const eq::SweepParams& p)
{
    if (const char* why = eq::validate(p)) throw UsageError{std::string("sweep: ") + why};
}

}  // namespace

int eq_sweep(int argc, char** argv)
{
    if (help_requested(argc, argv, kSweepUsage)) return 0;
    eq::SweepParams p;
    bool rate_given = false;
    std::string out, v;
    for (int i = 1; i < argc; ++i) {
        if (take_sweep_option(argc, argv, i, p, rate_given)) continue;
        if (take_option(argc, argv, i, "-o", v)) {
            out = v;
            continue;
        }
        throw UsageError{"unknown argument '" + std::string(argv[i]) + "' (niw eq sweep --help)"};
    }
    if (out.empty()) throw UsageError{"no output: give -o SWEEP.wav"};
    check_sweep(p);
    const std::vector<double> x = eq::exp_sweep(p);
    eq::write_mono_wav(out, p.rate_hz, x);
    std::printf("wrote %s: a %g-%g Hz exponential sweep, %g s (%zu samples at %g Hz)\n", out.c_str(), p.f1_hz,
                p.f2_hz, p.seconds, x.size(), p.rate_hz);
    return 0;
}

int eq_measure(int argc, char** argv)
{
    if (help_requested(argc, argv, kMeasureUsage)) return 0;
    eq::SweepParams p;
    bool rate_given = false;
    std::string rec_path, out, v;
    double ir_seconds = 0.5;
    for (int i = 1; i < argc; ++i) {
        if (take_sweep_option(argc, argv, i, p, rate_given)) continue;
        if (take_option(argc, argv, i, "--recording", v)) {
            rec_path = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            out = v;
        } else if (take_option(argc, argv, i, "--ir-seconds", v)) {
            ir_seconds = parse_finite("--ir-seconds", v);
            if (!(ir_seconds > 0)) throw UsageError{"--ir-seconds: '" + v + "' is not a length more than 0"};
        } else {
            throw UsageError{"unknown argument '" + std::string(argv[i]) + "' (niw eq measure --help)"};
        }
    }
    if (rec_path.empty()) throw UsageError{"no recording: give --recording REC.wav"};
    if (out.empty()) throw UsageError{"no output: give -o IR.wav"};
    const eq::MonoAudio rec = eq::read_mono(rec_path);
    if (!rate_given) p.rate_hz = rec.rate_hz;
    if (p.rate_hz != rec.rate_hz) {
        char why[160];
        std::snprintf(why, sizeof why, "%s: recorded at %g Hz, not the sweep's --rate %g Hz", rec_path.c_str(),
                      rec.rate_hz, p.rate_hz);
        throw UsageError{why};
    }
    check_sweep(p);
    double peak = 0.0;
    for (double s : rec.samples) peak = std::max(peak, std::fabs(s));
    if (peak < 1e-9) throw UsageError{rec_path + ": silent (peak below 1e-9): nothing was recorded"};
    const std::size_t sweep_n = eq::exp_sweep(p).size();
    if (rec.samples.size() < sweep_n) {
        char why[200];
        std::snprintf(why, sizeof why, "%s: %zu samples, shorter than the %zu-sample sweep (%g s at %g Hz)",
                      rec_path.c_str(), rec.samples.size(), sweep_n, p.seconds, p.rate_hz);
        throw UsageError{why};
    }
    const auto n = static_cast<std::size_t>(std::llround(ir_seconds * p.rate_hz));
    if (n < 1 || n > rec.samples.size()) {
        char why[160];
        std::snprintf(why, sizeof why, "--ir-seconds %g: 1 sample to the recording's %zu", ir_seconds,
                      rec.samples.size());
        throw UsageError{why};
    }
    const std::vector<double> h = eq::deconvolve(rec.samples, p, n);
    if (const std::string why = eq::check_impulse_response(h); !why.empty())
        throw std::runtime_error(rec_path + ": the deconvolved response is " + why);
    eq::write_mono_wav(out, p.rate_hz, h);

    // the peak, and how long the energy takes to fall 40 dB (Schroeder's backward integral)
    std::size_t at = 0;
    for (std::size_t k = 0; k < h.size(); ++k)
        if (std::fabs(h[k]) > std::fabs(h[at])) at = k;
    std::vector<double> tail(h.size() + 1, 0.0);
    for (std::size_t k = h.size(); k-- > 0;) tail[k] = tail[k + 1] + h[k] * h[k];
    std::size_t decay = h.size();
    for (std::size_t k = 0; k < h.size(); ++k)
        if (tail[k] < 1e-4 * tail[0]) {
            decay = k;
            break;
        }
    std::printf("wrote %s: %zu samples at %g Hz; peak %.4g at %.3f ms; energy down 40 dB after %.1f ms%s\n",
                out.c_str(), h.size(), p.rate_hz, h[at], 1000.0 * static_cast<double>(at) / p.rate_hz,
                1000.0 * static_cast<double>(decay) / p.rate_hz,
                decay == h.size() ? " (not within the response: give a longer --ir-seconds)" : "");
    return 0;
}

}  // namespace niw::cli
