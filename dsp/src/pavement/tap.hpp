// A footprint recording made usable (niw/pavement/library.hpp): DC and gain removed, the
// tap found wherever it is in the file (at sample 0 too), a segment around it kept.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "niw/pavement/detector.hpp"
#include "niw/pavement/library.hpp"

namespace niw::pavement::detail {

struct TapConfig {
    // A channel whose rms is below this fraction of the loudest channel's is silent (a
    // sensor unplugged or a dead cable): -120 dB, far under any real sensor's noise.
    double silent_ratio = 1e-6;
    // The noise floor the detector is primed with: this quantile of the file's 2 ms block
    // energies (the quiet before or after the tap), at least min_floor of the loudest block.
    double floor_quantile = 0.1;
    double min_floor = 1e-10;
    double strength_s = 0.05;  // a candidate tap's strength: its energy over this long
};

struct PreparedTap {
    std::vector<float> segment;  // interleaved, cleaned (DC out, peak 1)
    std::size_t onset = 0;       // the onset's frame in segment
    std::uint64_t file_onset = 0;
    std::size_t clipped = 0;
};

// Throws std::runtime_error naming t.file (and the channel or sample).
PreparedTap prepare_tap(const FootprintRecording& t, int channels, double rate_hz, const DetectorConfig& d,
                        std::size_t keep_before, std::size_t keep_after, const TapConfig& c = {});

}  // namespace niw::pavement::detail
