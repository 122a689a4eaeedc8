// niw eq design: a tile's measured impulse response -> its compensation filter, written
// as the compensation's own impulse response (mono WAV at the IR's rate), with the
// corrected response's in-band deviation and the added delay printed (docs/formats.md
// section 4; seed section 4). The designs are the core's (niw/eq/compensation.hpp); this
// file is options, files and the printout.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"
#include "niw/eq/audio.hpp"
#include "niw/eq/auto_design.hpp"
#include "niw/eq/compensation.hpp"
#include "niw/eq/warp.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw eq design --ir IR.wav [--method fir|inverse|fbe|fbe-lowdelay] [--band LO,HI] -o FILTER.wav

Designs the compensation of a vibrotactile tile from its measured impulse response (a
mono sound file) and writes the compensation's own impulse response as a mono 32-bit
float WAV at the IR's rate. The compensation corrects the response's shape over the band,
at 0 dB mean gain there (it does not change the level). Prints the in-band deviation
before and after (dB, on a 400-point log grid over the band; quoted as +-X: half of
max - min, i.e. the response stays within +-X dB of the middle of its range), and the
added delay.

  --ir IR.wav         the measured impulse response (any format libsndfile reads, mono)
  -o FILTER.wav       where to write the compensation's impulse response
  --method M          (default fbe-lowdelay)
     fir              a FIR of order --order fitted to the inverse response over the
                      band: regularised least squares (Kirkeby), best modelling delay
     inverse          the stable inverse of a FIR model of order --order of the tile:
                      zeros outside the unit circle reflected inside (minimum phase), the
                      inverse an all-pole cascade; refused when a pole would lie beyond
                      --margin
     fbe              the warped filter-bank equaliser (Löllmann and Vary 2007):
                      least-squares subband gains -> one filter through the generalised
                      DFT of the prototype; --warp 0 is the uniform bank
     fbe-lowdelay     the same gains through its minimum-phase low-delay version
  --band LO,HI        the band to correct, Hz (default 20,800: the vibrotactile band)

The fbe methods choose their size for the response given: banks are tried from the
cheapest up (16, 24, 32, 48, 64, 96, 128, 192, 256 bands, the low-delay order equal to the
bands, each with the band's upper edge at 0.8, 0.7 and 0.9 of the warped axis) and the
first that keeps the corrected response within --target over the band, with an added
delay within --max-delay (fbe-lowdelay) and at most --max-taps taps, is kept; the line
"chose: ..." says which and why. Where the tile's low-frequency roll-off lies further
under its level than --max-boost allows, the target is judged from the frequency the
boost reaches (said so). --bands, --warp and --lowdelay-order fix what they name.

Extensions:
  --order N           fir and inverse: FIR order, N + 1 taps, 1 to 4096 (default 14)
  --bands K           fbe methods: subband gains from DC to Nyquist, 2 to 257 (default: chosen)
  --warp W            fbe methods: the allpass coefficient, |W| < 1; or `bark` (Smith and
                      Abel's Bark-matched value for the rate, 0.766 at 48 kHz) or `band`
                      (the band's upper edge at 0.8 of the warped axis: 0.9665 for 800 Hz
                      at 48 kHz) (default band: the vibrotactile band is far below the
                      ear's scale, and Bark spends most bands above it) (default: chosen
                      among `band`-like warps, the band's edge at 0.8, 0.7 or 0.9)
  --lowdelay-order P  fbe-lowdelay: the minimum-phase filter's order (default: K)
  --target DB         fbe methods: the band target the size is chosen for, +-DB, 0.1 to 20
                      (default 1.5)
  --max-delay MS      fbe-lowdelay: the largest added delay a chosen size may have (default 2)
  --max-taps N        fbe methods: the most taps a chosen size may run per channel, the CPU
                      limit, 2 to 4097 (default 257)
  --max-boost DB      regularisation: no more boost than this in band, 0 to 60 (default 20)
  --margin R          inverse: the largest pole radius accepted, in (0, 1) (default 0.999)
  --gains FILE        fbe methods: write the subband gains as CSV band,centre_hz,gain
  --response FILE     write CSV f_hz,tile_db,compensation_db,corrected_db (200 points,
                      log-spaced over a third of a decade around the band)
  --help              this text

"added delay" is how much later the compensated tile's in-band response arrives than the
tile's own: the lag of the peak of their cross-correlation, both limited to the band. The
compensation's group delay over the band (mean and largest) is printed beside it.
Bad input (a missing, unreadable, silent or multichannel IR, a band outside the rate)
gives a one-line error and a non-zero exit; nothing is written then.
)";

struct Options {
    std::string ir, out, gains_out, response_out;
    eq::Method method = eq::Method::fbe_lowdelay;
    double lo = 20.0, hi = 800.0;
    int order = 14, bands = 0, lowdelay_order = 0;  // bands 0: chosen
    std::string warp;                                 // "": chosen
    double target = 1.5, max_delay = 2.0;
    long max_taps = 257;
    double max_boost = 20.0, margin = 0.999;
};

Options parse(int argc, char** argv)
{
    Options o;
    std::string v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--ir", v)) {
            o.ir = v;
        } else if (take_option(argc, argv, i, "-o", v)) {
            o.out = v;
        } else if (take_option(argc, argv, i, "--method", v)) {
            if (!eq::parse_method(v, o.method))
                throw UsageError{"--method: '" + v + "' is not one of fir, inverse, fbe, fbe-lowdelay"};
        } else if (take_option(argc, argv, i, "--band", v)) {
            const auto comma = v.find(',');
            if (comma == std::string::npos) throw UsageError{"--band: '" + v + "' is not LO,HI"};
            o.lo = parse_finite("--band", v.substr(0, comma));
            o.hi = parse_finite("--band", v.substr(comma + 1));
            if (!(o.lo > 0) || !(o.hi > o.lo)) throw UsageError{"--band: '" + v + "' needs 0 < LO < HI"};
        } else if (take_option(argc, argv, i, "--order", v)) {
            const long n = parse_integer("--order", v);
            if (n < 1 || n > 4096) throw UsageError{"--order: '" + v + "' is not 1 to 4096"};
            o.order = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--bands", v)) {
            const long n = parse_integer("--bands", v);
            if (n < 2 || n > eq::kMaxBands) throw UsageError{"--bands: '" + v + "' is not 2 to 257"};
            o.bands = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--lowdelay-order", v)) {
            const long n = parse_integer("--lowdelay-order", v);
            if (n < 1 || n > eq::kMaxLowDelayOrder) throw UsageError{"--lowdelay-order: '" + v + "' is not 1 to 512"};
            o.lowdelay_order = static_cast<int>(n);
        } else if (take_option(argc, argv, i, "--warp", v)) {
            if (v != "bark" && v != "band") {
                const double w = parse_finite("--warp", v);
                if (const char* why = eq::validate_warp(w)) throw UsageError{std::string("--warp: ") + why};
            }
            o.warp = v;
        } else if (take_option(argc, argv, i, "--target", v)) {
            o.target = parse_finite("--target", v);
            if (o.target < 0.1 || o.target > 20) throw UsageError{"--target: '" + v + "' is not 0.1 to 20 dB"};
        } else if (take_option(argc, argv, i, "--max-delay", v)) {
            o.max_delay = parse_finite("--max-delay", v);
            if (!(o.max_delay > 0) || o.max_delay > 1000) throw UsageError{"--max-delay: '" + v + "' is not 0 to 1000 ms"};
        } else if (take_option(argc, argv, i, "--max-taps", v)) {
            o.max_taps = parse_integer("--max-taps", v);
            if (o.max_taps < 2 || o.max_taps > 4097) throw UsageError{"--max-taps: '" + v + "' is not 2 to 4097"};
        } else if (take_option(argc, argv, i, "--max-boost", v)) {
            o.max_boost = parse_finite("--max-boost", v);
            if (o.max_boost < 0 || o.max_boost > 60) throw UsageError{"--max-boost: '" + v + "' is not 0 to 60 dB"};
        } else if (take_option(argc, argv, i, "--margin", v)) {
            o.margin = parse_finite("--margin", v);
            if (!(o.margin > 0 && o.margin < 1)) throw UsageError{"--margin: '" + v + "' is not a radius in (0, 1)"};
        } else if (take_option(argc, argv, i, "--gains", v)) {
            o.gains_out = v;
        } else if (take_option(argc, argv, i, "--response", v)) {
            o.response_out = v;
        } else {
            throw UsageError{"unknown argument '" + a + "' (niw eq design --help)"};
        }
    }
    if (o.ir.empty()) throw UsageError{"no impulse response: give --ir IR.wav"};
    if (!o.gains_out.empty() && o.method != eq::Method::fbe && o.method != eq::Method::fbe_lowdelay)
        throw UsageError{"--gains: only the fbe methods have subband gains"};
    if (o.out.empty()) throw UsageError{"no output: give -o FILTER.wav"};
    return o;
}

void write_text(const std::string& path, const std::string& text)
{
    std::FILE* f = open_output(path);
    std::fputs(text.c_str(), f);
    const bool bad = std::ferror(f);
    close_file(f);
    if (bad) throw UsageError{"cannot write '" + path + "'"};
}

double db(double v) { return 20.0 * std::log10(std::max(v, 1e-30)); }

}  // namespace

int eq_design(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    const Options o = parse(argc, argv);
    const eq::MonoAudio ir = eq::read_mono(o.ir);
    if (const std::string why = eq::check_impulse_response(ir.samples); !why.empty())
        throw std::runtime_error(o.ir + ": " + why);
    const double rate = ir.rate_hz;
    if (o.hi >= rate / 2)
    {
        char why[160];
        std::snprintf(why, sizeof why, "--band: the upper edge %g Hz is not below half the IR's rate (%g Hz)", o.hi, rate / 2);
        throw UsageError{why};
    }

    eq::DesignOptions d = eq::band_design_options(rate, o.lo, o.hi);
    d.method = o.method;
    d.order = o.order;
    d.max_boost_db = o.max_boost;
    d.stable_radius = o.margin;
    d.fbe.order = o.lowdelay_order;
    eq::AutoFixed fixed;
    if (o.bands > 0) fixed.bands = o.bands;
    if (o.lowdelay_order > 0) fixed.order = o.lowdelay_order;
    if (!o.warp.empty())
        fixed.warp = o.warp == "bark" ? eq::bark_warp(rate) : o.warp == "band" ? d.fbe.warp : std::stod(o.warp);
    const eq::Spectrum tile(ir.samples, rate);
    const bool fbe = o.method == eq::Method::fbe || o.method == eq::Method::fbe_lowdelay;
    std::string chose;
    eq::Compensation c;
    eq::Figures f;
    if (fbe) {
        eq::AutoLimits lim;
        lim.target_db = o.target;
        lim.max_delay_ms = o.max_delay;
        lim.max_taps = static_cast<std::size_t>(o.max_taps);
        eq::AutoChoice a = eq::auto_design(tile, d, fixed, lim);
        chose = a.why;
        c = std::move(a.compensation);
        f = a.figures;
    } else {
        c = eq::design_compensation(tile, d);
        f = eq::evaluate(tile, c, o.lo, o.hi);
    }
    const std::vector<double> h = c.impulse_response(std::max<std::size_t>(ir.samples.size(), std::size_t{1} << 16));
    eq::write_mono_wav(o.out, rate, h);

    if (!o.gains_out.empty()) {
        std::string s = "band,centre_hz,gain\n";
        const auto centres = eq::band_centres_hz(c.fbe, rate);
        char line[128];
        for (std::size_t i = 0; i < c.gains.size(); ++i) {
            std::snprintf(line, sizeof line, "%zu,%.3f,%.9g\n", i, centres[i], c.gains[i]);
            s += line;
        }
        write_text(o.gains_out, s);
    }
    if (!o.response_out.empty()) {
        std::string s = "f_hz,tile_db,compensation_db,corrected_db\n";
        const double level = eq::band_level(tile, o.lo, o.hi);
        char line[160];
        for (double hz : eq::log_grid_hz(o.lo / 2.0, std::min(o.hi * 2.0, rate * 0.45), 200)) {
            const double w = eq::to_omega(hz, rate);
            const auto t = tile.at(w) / level, k = c.response(w);
            std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.4f\n", hz, db(std::abs(t)), db(std::abs(k)), db(std::abs(t * k)));
            s += line;
        }
        write_text(o.response_out, s);
    }

    std::printf("method: %s", eq::method_name(c.method));
    if (c.method == eq::Method::fir)
        std::printf(" (order %d, modelling delay %d samples)\n", o.order, c.modelling_delay);
    else if (c.method == eq::Method::inverse)
        std::printf(" (order %d, %d zeros reflected, largest pole radius %.6f, bulk delay %d samples taken out)\n", o.order,
                    c.reflected_zeros, c.sos.max_pole_radius(), c.modelling_delay);
    else
        std::printf(" (%d bands, warp %.4f, %zu taps)\n", c.fbe.bands, c.warp, c.taps.size());
    std::printf("band: %g-%g Hz at %g Hz\n", o.lo, o.hi, rate);
    if (!chose.empty()) std::printf("chose: %s\n", chose.c_str() + 6);
    std::printf("in-band deviation before: +-%.2f dB (max-min %.2f dB)\n", f.before.plus_minus(), f.before.peak_to_peak());
    std::printf("in-band deviation: +-%.2f dB (max-min %.2f dB)\n", f.after.plus_minus(), f.after.peak_to_peak());
    std::printf("added delay: %.3f ms (%.0f samples)\n", 1000.0 * f.added_delay / rate, f.added_delay);
    std::printf("group delay over the band: mean %.3f ms, largest %.3f ms\n", 1000.0 * f.group.mean_samples / rate,
                1000.0 * f.group.max_samples / rate);
    std::printf("wrote %s: %zu samples at %g Hz\n", o.out.c_str(), h.size(), rate);
    return 0;
}

}  // namespace niw::cli
