// The data server's configurable discrete filters on raw force frames (seed section 1):
// a spike (median) filter, per-sensor offset removal that re-zeroes a sensor while it is
// unloaded, a one-pole low-pass, and a noise gate, applied in that order. Every stage is
// switchable; a frame is filtered in place without allocation.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace niw::floor {

struct FilterConfig {
    double rate_hz = 100.0;        // frame rate, for the time constants below
    int median_window = 3;         // spike filter over this many frames (odd; 1 = off)
    bool remove_offsets = true;    // subtract each sensor's offset
    double rezero_below_n = 2.0;   // a sensor reading within this of its offset, ...
    double rezero_after_s = 0.5;   // ... for this long, counts as unloaded ...
    double rezero_tau_s = 2.0;     // ... and its offset follows its reading with this time constant
    double lowpass_hz = 0.0;       // one-pole low-pass cut-off (0 = off)
    double gate_n = 0.5;           // values below this become 0 (0 = off)
};

// Why a configuration is refused, or nullptr when it is fine.
const char* validate(const FilterConfig& config);

class FrameFilter {
public:
    FrameFilter(int sensors, const FilterConfig& config);

    // Keeps the sensors' state (offsets, history) where it can; throws
    // std::invalid_argument (with validate()'s reason) and keeps the old one if bad.
    void configure(const FilterConfig& config);
    const FilterConfig& config() const { return config_; }

    // Filters one frame in place (frame.size() == sensors()). Non-finite inputs are
    // treated as a dropped reading of that sensor: its previous output is held.
    void process(std::span<float> frame);

    // Takes the next frame's raw readings as every sensor's offset (a manual tare).
    void rezero();
    std::span<const float> offsets() const { return offsets_; }
    int sensors() const { return static_cast<int>(offsets_.size()); }
    uint64_t nonfinite_values() const { return nonfinite_; }

private:
    FilterConfig config_;
    std::vector<float> offsets_;
    std::vector<float> unloaded_s_;   // how long each sensor has looked unloaded
    std::vector<float> history_;      // median window, sensors x window
    std::vector<float> lowpass_;
    std::vector<float> last_out_;
    int history_pos_ = 0;
    int history_fill_ = 0;
    bool rezero_next_ = false;
    uint64_t nonfinite_ = 0;
};

}  // namespace niw::floor
