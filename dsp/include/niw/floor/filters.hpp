// The data server's configurable discrete filters on raw force frames (seed section 1):
// a spike (median) filter, per-sensor offset removal that re-zeroes a sensor while it is
// unloaded, a one-pole low-pass, and a noise gate, applied in that order. Every stage is
// switchable; a frame is filtered in place without allocation. The low-pass is the
// impulse-invariant one-pole y += (1 - exp(-2 pi fc / rate)) (x - y); the re-zero is the
// same one-pole on the offset, run only while the sensor reads within a band of it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "niw/util/params.hpp"

namespace niw::floor {

struct FilterConfig {
    double rate_hz = 100.0;        // frame rate, for the time constants below
    int median_window = 3;         // spike filter over this many frames (odd; 1 = off)
    bool remove_offsets = true;    // subtract each sensor's offset
    double rezero_below_n = 2.0;   // a sensor reading within this of its offset, ...
    double rezero_after_s = 0.5;   // ... for this long, counts as unloaded ...
    double rezero_tau_s = 2.0;     // ... and its offset follows its reading with this time constant
    double lowpass_hz = 0.0;       // one-pole low-pass cut-off (0 = off)
    double gate_n = 0.5;           // values within +-gate_n of 0 become 0 (0 = off)
};


// The longest median window (the history is preallocated for it, so that configure()
// never allocates).
inline constexpr int kMaxMedianWindow = 31;
// A reading larger than this in magnitude is no force a floor sensor can carry: it is
// treated as a dropped reading, like a non-finite one.
inline constexpr float kMaxReadingN = 1e6f;

// The settings as data (niw/util/params.hpp), in the order [niw/floor]'s status lists them:
// validate(), the object's methods and `niw contacts`' options come from here.
inline constexpr params::Table<FilterConfig, 8> kFilterParams{{
    {.name = "rate_hz", .pd = "rate", .cli = "--rate", .unit = "Hz", .lo = 0, .lo_open = true,
     .desc = "the frame rate, for the time constants", .real = &FilterConfig::rate_hz},
    {.name = "median_window", .pd = "median", .cli = "--median", .unit = "frames", .kind = params::Kind::odd,
     .lo = 1, .hi = kMaxMedianWindow, .off = 1,
     .desc = "spike filter: the median over this many frames (it delays the output by (N - 1) / 2 frames)",
     .change = params::Change::rebuild, .integer = &FilterConfig::median_window},
    {.name = "lowpass_hz", .pd = "lowpass", .cli = "--lowpass", .unit = "Hz", .lo = 0, .off = 0,
     .desc = "one-pole low-pass cut-off", .real = &FilterConfig::lowpass_hz, .below = [](const FilterConfig& c) { return 0.5 * c.rate_hz; },
     .below_text = "half the frame rate"},
    {.name = "gate_n", .pd = "gate", .cli = "--gate", .unit = "N", .lo = 0, .off = 0,
     .desc = "noise gate: sensor values within +- this of 0 become 0", .real = &FilterConfig::gate_n},
    {.name = "remove_offsets", .pd = "offsets", .cli = "--no-rezero", .kind = params::Kind::flag,
     .desc = "subtract each sensor's offset, re-zeroed while the sensor looks unloaded",
     .flag = &FilterConfig::remove_offsets},
    {.name = "rezero_below_n", .pd = "band", .cli = "--band", .unit = "N", .lo = 0,
     .desc = "a sensor reading within this of its offset, for settle seconds, counts as unloaded",
     .real = &FilterConfig::rezero_below_n},
    {.name = "rezero_after_s", .pd = "settle", .cli = "--settle", .unit = "s", .lo = 0,
     .desc = "how long a sensor must read within band of its offset to count as unloaded",
     .real = &FilterConfig::rezero_after_s},
    {.name = "rezero_tau_s", .pd = "tau", .cli = "--tau", .unit = "s", .lo = 0,
     .desc = "the time constant with which an unloaded sensor's offset follows its reading (0: at once)",
     .real = &FilterConfig::rezero_tau_s},
}};
static_assert(params::well_formed(kFilterParams));

// Why a configuration is refused (the first setting kFilterParams refuses, with its
// range), or nullptr when it is fine.
inline const char* validate(const FilterConfig& config) { return params::validate<kFilterParams>(config); }

class FrameFilter {
public:
    FrameFilter(int sensors, const FilterConfig& config);

    // Keeps the sensors' state (offsets, history) where it can; throws
    // std::invalid_argument (with validate()'s reason) and keeps the old one if bad.
    void configure(const FilterConfig& config);
    const FilterConfig& config() const { return config_; }

    // Filters one frame in place (frame.size() == sensors(), else std::invalid_argument).
    // Non-finite inputs, and readings beyond kMaxReadingN, are treated as a dropped
    // reading of that sensor: its previous output is held (0 before its first reading),
    // its state does not move, and the value is counted. The output is always finite.
    void process(std::span<float> frame);

    // Takes the next frame's raw readings as every sensor's offset (a manual tare; a
    // sensor whose next reading is dropped takes its first good one). Offsets start at 0.
    void rezero();
    // A new stream from the same floor (the sensors restarted their frame count): the
    // spike filter's window and the low-pass start again from each sensor's next reading,
    // so nothing of the last stream's loads carries over; the offsets (the floor's
    // calibration) are kept. No allocation.
    void restart();
    std::span<const float> offsets() const { return offsets_; }
    int sensors() const { return static_cast<int>(offsets_.size()); }
    uint64_t nonfinite_values() const { return nonfinite_; }
    uint64_t out_of_range_values() const { return out_of_range_; }

private:
    void prime(int sensor, float value);  // fills the sensor's median window with value
    float median(int sensor) const;
    void derive();                        // per-frame constants from config_

    FilterConfig config_;
    std::vector<float> offsets_;
    std::vector<uint32_t> unloaded_frames_;  // how long each sensor has looked unloaded
    std::vector<float> history_;             // median windows, sensors x kMaxMedianWindow
    std::vector<float> lowpass_;
    std::vector<float> last_out_;
    std::vector<float> last_in_;             // last accepted reading, NaN before the first
    std::vector<uint8_t> tare_pending_;
    std::vector<uint8_t> restart_pending_;   // restart(): the low-pass starts from the next reading
    int history_pos_ = 0;
    int window_ = 1;                         // median window the history is primed for
    uint32_t rezero_after_frames_ = 0;
    float rezero_alpha_ = 1.0f;
    float lowpass_alpha_ = 1.0f;             // 1: off
    uint64_t nonfinite_ = 0;
    uint64_t out_of_range_ = 0;
};

}  // namespace niw::floor
