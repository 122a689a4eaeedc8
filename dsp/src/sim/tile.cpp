// The simulated tile (niw/sim/tile.hpp).
#include "niw/sim/tile.hpp"

#include <cmath>
#include <stdexcept>

namespace niw::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

struct Biquad {
    double b0, b1, b2, a1, a2;
    double z1 = 0.0, z2 = 0.0;
    double run(double x)
    {
        const double y = b0 * x + z1;
        z1 = b1 * x - a1 * y + z2;
        z2 = b2 * x - a2 * y;
        return y;
    }
};

// Bilinear transform of (B0 + B1 s + B2 s^2) / (A0 + A1 s + A2 s^2), with s scaled so
// that the analogue frequency w0 maps onto itself.
Biquad bilinear(double B0, double B1, double B2, double A0, double A1, double A2, double w0, double rate)
{
    const double k = w0 / std::tan(w0 / (2.0 * rate));  // s = k (1 - z^-1) / (1 + z^-1)
    const double a0 = A0 + A1 * k + A2 * k * k;
    Biquad b{};
    b.b0 = (B0 + B1 * k + B2 * k * k) / a0;
    b.b1 = (2.0 * B0 - 2.0 * B2 * k * k) / a0;
    b.b2 = (B0 - B1 * k + B2 * k * k) / a0;
    b.a1 = (2.0 * A0 - 2.0 * A2 * k * k) / a0;
    b.a2 = (A0 - A1 * k + A2 * k * k) / a0;
    return b;
}

}  // namespace

const char* validate(const TileParams& p)
{
    if (!(p.rate_hz >= 1000.0) || !std::isfinite(p.rate_hz)) return "the sample rate must be at least 1000 Hz";
    if (!(p.actuator_hz > 0) || !(p.actuator_hz < p.rate_hz / 2) || !(p.actuator_q > 0))
        return "the actuator resonance must lie below half the rate, with Q > 0";
    if (!(p.coil_lowpass_hz > 0) || !(p.coil_lowpass_hz < p.rate_hz / 2)) return "the coil low-pass must lie below half the rate";
    if (p.modes.empty()) return "a tile needs at least one mode";
    for (const TileMode& m : p.modes)
        if (!(m.freq_hz > 0) || !(m.freq_hz < p.rate_hz / 2) || !(m.damping > 0) || !(m.damping < 1) ||
            !std::isfinite(m.gain))
            return "every mode needs 0 < frequency < rate/2, 0 < damping < 1 and a finite gain";
    if (!(p.moving_mass_kg > 0) || !(p.coupled_fraction >= 0) || !(p.damping_per_kn >= 0) || !std::isfinite(p.direct))
        return "mass, coupled fraction and damping per kN must be positive";
    return nullptr;
}

std::vector<TileMode> loaded_modes(const TileParams& p, double load_n)
{
    if (!(load_n >= 0) || !std::isfinite(load_n)) throw std::invalid_argument("the load must be a finite number of newtons >= 0");
    const double added = p.coupled_fraction * load_n / kG;
    const double shift = 1.0 / std::sqrt(1.0 + added / p.moving_mass_kg);
    std::vector<TileMode> out;
    for (const TileMode& m : p.modes)
        out.push_back({m.freq_hz * shift, std::min(0.95, m.damping + p.damping_per_kn * load_n / 1000.0),
                       m.gain * shift * shift});
    return out;
}

std::vector<double> tile_impulse_response(const TileParams& p, double load_n, double seconds)
{
    if (const char* why = validate(p)) throw std::invalid_argument(why);
    if (!(seconds > 0) || seconds > 60) throw std::invalid_argument("the response length must be 0 to 60 s");
    const double rate = p.rate_hz;
    const std::vector<TileMode> modes = loaded_modes(p, load_n);
    const double wa = 2.0 * kPi * p.actuator_hz;
    // Actuator: s^2 / (s^2 + wa/Q s + wa^2); coil: 1 / (1 + s/wc) (as a biquad).
    Biquad act = bilinear(0, 0, 1, wa * wa, wa / p.actuator_q, 1, wa, rate);
    const double wc = 2.0 * kPi * p.coil_lowpass_hz;
    Biquad coil = bilinear(1, 0, 0, 1, 1.0 / wc, 0, wc, rate);
    std::vector<Biquad> mode_filters;
    for (std::size_t i = 0; i < modes.size(); ++i) {
        const double w = 2.0 * kPi * modes[i].freq_hz;
        const double w0 = 2.0 * kPi * p.modes[i].freq_hz;
        // Peak g w0 / (2 zeta w) at resonance: 1/(2 zeta) times the gain, unloaded.
        mode_filters.push_back(bilinear(0, modes[i].gain * w0, 0, w * w, 2.0 * modes[i].damping * w, 1, w, rate));
    }
    const std::size_t n = static_cast<std::size_t>(std::llround(seconds * rate));
    std::vector<double> h(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = act.run(i == 0 ? 1.0 : 0.0);
        double y = p.direct * x;
        for (Biquad& b : mode_filters) y += b.run(x);
        h[i] = coil.run(y);
    }
    return h;
}

}  // namespace niw::sim
