#include "niw/fsr/fsr_model.hpp"

#include <algorithm>
#include <cmath>

namespace niw::fsr {

double FsrModel::resistance_ohm(double force) const
{
    if (!(force >= actuation_n)) return r_open_ohm;
    return r_sat_ohm + k_ohm * std::pow(force, -exponent);
}

double FsrModel::force_n(double r) const
{
    if (!(r < resistance_ohm(actuation_n))) return 0.0;
    const double excess = r - r_sat_ohm;
    if (excess <= 0.0) return 1e6;  // at or beyond saturation: the force is unbounded
    return std::pow(excess / k_ohm, -1.0 / exponent);
}

// Shapes read off Interlink's force-resistance curves: the 5 mm 400 has the higher
// resistance and saturates at a few tens of newtons; the 13 mm 402 keeps falling.
FsrModel interlink_400() { return {12e3, 1.0, 1.0e3, 0.2, 10e6}; }
FsrModel interlink_402() { return {6e3, 0.9, 250.0, 0.1, 10e6}; }

double DividerFrontEnd::pin_voltage(double force) const
{
    const double r = fsr.resistance_ohm(force);
    return vcc_v * r1_ohm / (r1_ohm + r);
}

uint16_t DividerFrontEnd::adc_code(double force) const
{
    const double c = std::floor(pin_voltage(force) / vref_v * 1024.0);
    return static_cast<uint16_t>(std::clamp(c, 0.0, 1023.0));
}

double DividerFrontEnd::force_for_code(double code) const
{
    if (code <= 0.0) return 0.0;
    const double v = std::min(code + 0.5, 1023.999) / 1024.0 * vref_v;
    if (v >= vcc_v) return fsr.force_n(0.0);
    return fsr.force_n(r1_ohm * (vcc_v - v) / v);
}

DividerFrontEnd default_front_end(int channel)
{
    const bool heel = (channel % 2) == 0;
    DividerFrontEnd fe{heel ? interlink_400() : interlink_402()};
    fe.r1_ohm = heel ? 10e3 : 4.7e3;
    return fe;
}

}  // namespace niw::fsr
