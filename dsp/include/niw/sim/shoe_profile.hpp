// Force profiles for the shoe simulator: the newtons on each of the four FSRs over time
// (seed section 5; channel order of docs/formats.md, the shoes). A walking gait model, a
// recorded or hand-made CSV, and the calibration press of seed section 5.1.
// Gait shape after the usual description of the vertical load under heel and forefoot
// (heel strike, roll to the toe, push-off; stance about 60% of a stride, the two feet
// half a stride apart), scaled to the share of body weight a small insole FSR carries.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace niw::sim {

inline constexpr int kShoeChannels = 4;
// Newtons per channel: 0 left heel, 1 left toe, 2 right heel, 3 right toe.
using ShoeForces = std::array<double, kShoeChannels>;

class ShoeProfile {
public:
    virtual ~ShoeProfile() = default;
    // Forces at time t_s (seconds from the start); a pure function of t_s.
    virtual ShoeForces forces(double t_s) const = 0;
    // An offset added to the pin voltage, in ADC steps (LSB); 0 unless a profile dithers.
    virtual double dither_lsb(int /*channel*/, double /*t_s*/) const { return 0.0; }
};

struct GaitParams {
    double cadence_steps_per_min = 105.0;  // both feet together
    double body_mass_kg = 70.0;
    double stance_fraction = 0.62;         // of a stride, for each foot
    // Share of body weight on the sensor at its peak: an FSR of 5 mm (heel, 400) or
    // 13 mm (toe, 402) under an insole carries a few percent of the foot's load.
    double heel_share = 0.045;
    double toe_share = 0.040;
    double variation = 0.05;               // relative standard deviation between steps
    std::uint64_t seed = 1;
};

// Walking, already under way at t = 0 (the right foot in mid-stance).
class WalkingProfile final : public ShoeProfile {
public:
    struct Step {
        int foot;               // 0 left, 1 right
        double strike_s;        // heel strike
        double stance_s;        // heel strike to toe off
        double heel_peak_n;
        double toe_peak_n;
    };

    // Steps are drawn for [0, duration_s]; after that both feet are unloaded.
    // Throws std::invalid_argument for parameters outside a walking gait.
    explicit WalkingProfile(const GaitParams& params = {}, double duration_s = 3600.0);

    ShoeForces forces(double t_s) const override;
    std::span<const Step> steps() const { return steps_; }
    const GaitParams& params() const { return params_; }

    // Normalised load under the heel and toe at stance phase s in [0, 1], peak 1.
    static double heel_shape(double s);
    static double toe_shape(double s);

private:
    GaitParams params_;
    std::vector<Step> steps_;
};

// `t,left_heel,left_toe,right_heel,right_toe` (seconds, newtons; one header line), linearly
// interpolated, held constant before the first and after the last row.
class CsvProfile final : public ShoeProfile {
public:
    // Throw std::invalid_argument naming the line for malformed input (wrong column count,
    // not a number, non-finite, negative force, t not increasing, no rows).
    static CsvProfile parse(std::string_view text);
    static CsvProfile load(const std::string& path);  // also throws if it cannot be read

    ShoeForces forces(double t_s) const override;
    double end_s() const { return t_.back(); }
    std::size_t rows() const { return t_.size(); }

private:
    std::vector<double> t_;
    std::vector<ShoeForces> f_;
};

// The calibration press (seed section 5.1, a press on a weighing scale): one channel at a
// time, a staircase of static forces held for `dwell_s` each, the others unloaded.
// While a force is held the pin voltage is swept across one ADC step (a ramp from -0.5 to
// +0.5 LSB, as a dithered measurement does), so the mean of the readings of one step is
// the voltage's position in codes minus one half: a fractional `adc` whose calibration
// curve, read at an integer code, gives the force at the centre of that code's interval.
class PressProfile final : public ShoeProfile {
public:
    struct Segment {
        int channel;    // -1 outside the sweep
        int index;      // position in the channel's sweep
        double force_n;
    };

    // Forces log-spaced from each channel's actuation force up to where its reading comes
    // within 1% of full scale (10 codes) of the reading at infinite force.
    PressProfile(int points, double dwell_s, double start_s = 0.0);

    ShoeForces forces(double t_s) const override;
    double dither_lsb(int channel, double t_s) const override;
    Segment segment(double t_s) const;
    double end_s() const;
    int points() const { return points_; }
    const std::vector<double>& sweep(int channel) const { return sweeps_[channel]; }

private:
    int points_;
    double dwell_s_, start_s_;
    std::array<std::vector<double>, kShoeChannels> sweeps_;
};

// The press's forces for one channel of the default front end (fsr_model.hpp).
std::vector<double> press_forces(int channel, int points);

}  // namespace niw::sim
