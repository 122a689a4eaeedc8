// niw sim tile: the simulated vibrotactile tile's impulse response at a load, as a mono
// WAV (test input for niw eq design; docs/formats.md, the command line allows simulator verbs). The
// model is the core's (niw/sim/tile.hpp).
#include <cstdio>
#include <string>

#include "common.hpp"
#include "niw/eq/audio.hpp"
#include "niw/sim/tile.hpp"
#include "niw/sim/tile_family.hpp"
#include "verbs.hpp"

namespace niw::cli {

namespace {

const char kUsage[] = R"(usage: niw sim tile [--load N] [--family SEED] [--seconds S] [--rate HZ] -o IR.wav

Writes the impulse response of a simulated vibrotactile floor tile and its actuator at a
load, as a mono 32-bit float WAV. The actuator is a resonant high-pass (35 Hz, Q 0.8) with
a coil low-pass (1.5 kHz); the tile has five damped plate modes (unloaded 85, 190, 340,
560 and 900 Hz, damping ratios 0.08-0.10) and a broadband share. A load adds 8% of the
user's mass (N / 9.81) to the tile's 12 kg in every mode, which lowers the modal
frequencies and peaks, and adds 0.10 of damping ratio per kN.

  --load N        newtons on the tile, >= 0 (default 0)
  --family SEED   instead of the tile above, member SEED (a whole number >= 0) of the
                  random tile family: 5-12 damped modes log-uniform over 20-800 Hz, Q
                  2-25, peaks -10 to +10 dB against a broadband share, an actuator
                  roll-off at 15-45 Hz (Q 0.5-1); a load shifts its modes as above
  --seconds S     length of the response, 0 to 60 (default 1)
  --rate HZ       sample rate, at least 1000 (default 48000)
  -o IR.wav       where to write it
  --help          this text
)";

}  // namespace

int sim_tile(int argc, char** argv)
{
    if (help_requested(argc, argv, kUsage)) return 0;
    sim::TileParams p;
    double load = 0.0, seconds = 1.0;
    long family = -1;
    std::string out, v;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (take_option(argc, argv, i, "--load", v)) {
            load = parse_finite("--load", v);
            if (load < 0) throw UsageError{"--load: '" + v + "' is not a load >= 0 N"};
        } else if (take_option(argc, argv, i, "--family", v)) {
            family = parse_integer("--family", v);
            if (family < 0) throw UsageError{"--family: '" + v + "' is not a seed >= 0"};
        } else if (take_option(argc, argv, i, "--seconds", v)) {
            seconds = parse_finite("--seconds", v);
            if (!(seconds > 0) || seconds > 60) throw UsageError{"--seconds: '" + v + "' is not 0 to 60"};
        } else if (take_option(argc, argv, i, "--rate", v)) {
            p.rate_hz = parse_finite("--rate", v);
            if (p.rate_hz < 1000 || p.rate_hz > 768000) throw UsageError{"--rate: '" + v + "' is not 1000 to 768000 Hz"};
        } else if (take_option(argc, argv, i, "-o", v)) {
            out = v;
        } else {
            throw UsageError{"unknown argument '" + a + "' (niw sim tile --help)"};
        }
    }
    if (out.empty()) throw UsageError{"no output: give -o IR.wav"};
    if (family >= 0) p = sim::family_tile(static_cast<std::uint64_t>(family), p.rate_hz);
    if (const char* why = sim::validate(p)) throw UsageError{why};
    const auto h = sim::tile_impulse_response(p, load, seconds);
    eq::write_mono_wav(out, p.rate_hz, h);
    return 0;
}

}  // namespace niw::cli
