// Step detection on the accelerometers (seed section 6): finds each footstep's
// onset in the multichannel input and delivers the window around it that the
// time-reversal localizer correlates with the footprints (niw/pavement/localizer.hpp).
// The envelope is the channels' summed energy after a DC-blocking high-pass, smoothed
// short (STA) and long (LTA); a step starts when the short envelope rises both above the
// noise floor (minimum statistics over a sliding window, Martin 2001) by a ratio and above
// the long envelope by another (the STA/LTA trigger of seismology: a new step is found on
// top of the previous one's reverberation), no sooner than a refractory time after the
// last. Digital silence never triggers (an absolute energy floor); nothing triggers in the
// first ten short time constants (20 ms by default), which set the envelopes' start, and
// the same after a stretch of digital silence at least that long (an input that starts
// or comes back, e.g. a sensor plugged in: its noise is not a step).
//
// Threads: process() and finish() belong to one (audio) thread; front() and pop() may be
// called from one other (worker) thread. The hand-over is a fixed set of window slots with
// atomic states; nothing allocates after construction and process() is O(frames x
// channels x slots).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace niw::pavement {

struct DetectorConfig {
    int window = 4096;          // samples per channel handed to the localizer
    int pre_trigger = 256;      // of them before the onset
    double highpass_hz = 20.0;  // DC blocker before the envelope (drift, body-weight load)
    double short_s = 0.002;     // STA time constant
    double long_s = 0.1;        // LTA time constant
    double floor_window_s = 2.0;    // minimum statistics over this long (8 sub-windows)
    double threshold_ratio = 20.0;  // STA over the noise floor to trigger (13 dB)
    double rise_ratio = 4.0;        // STA over LTA to trigger (6 dB)
    double min_energy = 1e-12;      // absolute floor on the summed squared samples
    double refractory_s = 0.25;     // no second onset sooner
    // A later onset inside a window ends that window there (the rest is zeros), so one
    // step's window does not carry the next step; off: windows overlap freely.
    bool cut_at_next_onset = true;
    int slots = 4;  // windows in flight (filling or waiting for the consumer)
};

// Returns nullptr when the configuration is usable, else why not.
const char* validate(const DetectorConfig& c, double rate_hz);

// A completed window: `samples` holds channel c at [c * window, (c + 1) * window), the
// onset at index pre_trigger of each; `onset` counts samples from the first processed.
struct StepWindow {
    std::uint64_t onset = 0;
    std::uint64_t sequence = 0;  // 0, 1, 2, ... in onset order
    int valid = 0;               // samples before the cut (window when uncut)
    std::span<const float> samples;
};

class StepDetector {
public:
    StepDetector(int channels, double rate_hz, const DetectorConfig& c = {});
    StepDetector(const StepDetector&) = delete;
    StepDetector& operator=(const StepDetector&) = delete;

    // Producer side. Planar input: channels.size() == channels(), each `frames` long.
    // Non-finite samples count as 0 (and are counted).
    void process(std::span<const float* const> channels, std::size_t frames);
    // The same from interleaved frames (frame f, channel c at f * channels + c).
    void process_interleaved(std::span<const float> interleaved);
    // End of input: windows still filling are completed with zeros.
    void finish();
    // Before the first process(): no warm-up; the envelopes and the noise floor start at
    // `noise_energy` (summed squared samples), so that a tap at the very first sample is
    // found (a trimmed footprint recording has no quiet lead-in to learn the floor from).
    void prime(double noise_energy);

    // Consumer side: the oldest completed window (nullptr if none), valid until pop().
    const StepWindow* front();
    void pop();

    int channels() const { return channels_; }
    double rate_hz() const { return rate_; }
    const DetectorConfig& config() const { return cfg_; }
    std::uint64_t position() const { return n_; }  // samples processed per channel
    std::uint64_t onsets() const { return onsets_.load(std::memory_order_relaxed); }
    // Onsets lost because every slot was busy (the consumer fell behind).
    std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
    std::uint64_t nonfinite() const { return nonfinite_.load(std::memory_order_relaxed); }
    // Producer-side state (read it on the producer thread): summed energy per sample.
    double noise_floor() const { return floor_; }
    double short_envelope() const { return sta_; }

private:
    enum State : int { kFree = 0, kFilling = 1, kReady = 2 };
    struct Slot {
        std::atomic<int> state{kFree};
        StepWindow info;
        int pos = 0;  // next sample to write
        int cut = 0;  // samples from here on are zero
        std::unique_ptr<float[]> data;
    };
    void sample(const float* x);  // one frame, x[c] for every channel
    void trigger();
    void complete(Slot& s);

    int channels_;
    double rate_;
    DetectorConfig cfg_;
    std::size_t window_, pre_;
    double hp_a_, sta_a_, lta_a_;
    std::uint64_t warmup_n_, refractory_n_, sub_n_;
    std::vector<double> hp_y_, hp_x_;  // per channel
    std::vector<float> ring_;          // last pre_ samples, planar
    std::vector<float> frame_;         // one frame, cleaned
    std::unique_ptr<Slot[]> slots_;
    int slot_count_;
    double sta_ = 0.0, lta_ = 0.0, floor_ = 0.0, warm_sum_ = 0.0;
    double sub_min_;                     // this sub-window's minimum STA
    double mins_[8];                     // the last 8 sub-windows' minima
    int mins_count_ = 0, mins_next_ = 0;
    std::uint64_t sub_pos_ = 0;
    std::uint64_t n_ = 0;                // samples processed
    std::uint64_t warm_start_ = 0;       // where the current warm-up began
    std::uint64_t silent_run_ = 0;       // samples of digital silence in a row
    std::uint64_t last_onset_ = 0;
    bool any_onset_ = false;
    bool primed_ = false;                // prime(): no warm-up at the start
    std::uint64_t next_sequence_ = 0;
    std::uint64_t consumer_sequence_ = 0;
    std::atomic<std::uint64_t> onsets_{0}, dropped_{0}, nonfinite_{0};
};

}  // namespace niw::pavement
