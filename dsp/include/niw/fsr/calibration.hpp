// ADC code -> newtons, one monotone curve per shoe channel (seed section 5.1).
// A calibration is fitted from press measurements (`channel,force,adc` rows, docs/formats.md
// section 2): isotonic regression makes the points monotone, then a monotone
// piecewise-cubic (Fritsch-Carlson) interpolant through them is tabulated for all 1024
// codes, so converting a sample is one table lookup. Without a file the physically based
// default (divider plus FSR power law, fsr_model.hpp) is used.
//
// Choices. Rows at the same code (within 1e-9) are merged into their mean force. Pool-adjacent-
// violators makes force non-decreasing in code (weighted by rows); each pooled block
// becomes one knot at the mean of its codes and forces, so strictly monotone data are
// interpolated exactly. Below the lowest knot the curve goes straight to 0 N at code 0
// (an unloaded FSR is open and reads 0); above the highest it holds the highest force
// (saturation: more force no longer moves the code). A pooling that leaves a single
// knot gives a flat curve above it.
// The physical default is DividerFrontEnd::force_for_code (the force at the centre of
// each code's voltage interval); where that centre lies past the FSR's saturation, the
// smallest force that reads the code (its lower edge) is used, and codes the divider
// cannot reach hold the last reachable force, so every table entry is finite.
// CSV: one header line `channel,force,adc` (any case), fields separated by commas,
// whitespace around fields ignored, `#` starts a comment, blank lines skipped; adc may
// be fractional (averaged readings); forces are 0..1e6 N. Errors name the file, the line
// and the problem.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "niw/fsr/decoder.hpp"

namespace niw::fsr {

struct CalibrationPoint {
    int channel;
    double force_n;
    double adc;
};

// Thrown for a missing, unreadable or malformed calibration; what() is one line that
// names the file, the line and the problem.
struct CalibrationError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class Calibration {
public:
    // The physical default for every channel.
    Calibration();

    // Identity: forces are the raw codes (useful to see the ADC directly).
    static Calibration raw_codes();
    static Calibration physical_default();
    // Fits every channel from the points; a channel without points keeps the default.
    static Calibration fit(const std::vector<CalibrationPoint>& points);
    // Reads `channel,force,adc` CSV (one header line) and fits it; a channel with no rows
    // keeps the physical default.
    static Calibration load_csv(const std::string& path);
    static std::vector<CalibrationPoint> parse_csv(std::string_view text,
                                                   std::string_view name = "<text>");

    float newtons(int channel, uint16_t code) const
    {
        return table_[static_cast<std::size_t>(channel)][code & 0x3FFu];
    }
    // forces[i] = curve of channel i applied to frame.code[i].
    void apply(const Frame& frame, std::array<float, kChannels>& forces) const;

    // One channel's whole curve: newtons for codes 0..1023.
    const std::array<float, kAdcMax + 1>& table(int channel) const
    {
        return table_[static_cast<std::size_t>(channel)];
    }
    void set_table(int channel, const std::array<float, kAdcMax + 1>& newtons_per_code);

private:
    std::array<std::array<float, kAdcMax + 1>, kChannels> table_{};
};

}  // namespace niw::fsr
