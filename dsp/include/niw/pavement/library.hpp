// The footprint library of the time-reversal localizer (seed sections 6.1-6.3; the format
// in docs/pavement.md): a folder with footprints.csv and the WAVs it names, each the
// accelerometers' response to a tap at a known point. Two kinds: a grid (`file,row,col,
// x,y`: every corner (row, col) of 0..R x 0..C) or scattered points (`file,x,y`: taps at
// any known places, no tiles). Loading validates the whole folder (one rate and channel
// count, the grid complete, files readable, samples finite, no silent channel) and fails
// with one line naming the file, channel or corner.
//
// Recordings are taken as they come: the tap may start at the first sample or late in a
// long file, at any gain (ADC counts or volts), on a DC offset, with a few clipped
// samples. Each file's DC (the channel's median) is removed and its gain normalised; the
// tap is found with the step detector (niw/pavement/detector.hpp), primed with the file's
// own noise floor so that a tap at sample 0 is found, and the strongest onset is taken;
// footprint and step windows are then cut alike. A segment around each tap is kept so
// that the calibration (niw/pavement/calibrate.hpp) can cut other windows (recut()).
//
// Repeated takes of a point are kept, not averaged: their time alignment is only as good
// as the detector's, and an average of misaligned taps blurs; the localizer averages the
// takes' correlation peaks instead.
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "niw/pavement/detector.hpp"

namespace niw::pavement {

struct LibraryConfig {
    DetectorConfig detector;  // finds each tap; its window and pre-trigger cut the windows
    double max_lag_s = 0.005;  // correlation lags searched, +-; sets the FFT length
};

// One tap recording as given: interleaved samples (frame f, channel c at f * channels + c).
// row and col are -1 in a scattered library.
struct FootprintRecording {
    std::string file;  // for messages
    int row = 0, col = 0;
    double x_m = 0.0, y_m = 0.0;
    std::vector<float> samples;
};

struct Footprint {
    std::string file;
    int row = 0, col = 0;
    double x_m = 0.0, y_m = 0.0;
    std::uint64_t onset = 0;  // sample of the tap's onset in its file
    int point = 0;            // index of its corner (grid) or point (scattered)
};

class FootprintLibrary {
public:
    // Reads DIR/footprints.csv and its WAVs. Throws std::runtime_error (one line). With
    // rate_hz > 0 the taps are resampled to that rate as they are read (band-limited:
    // niw/util/resample.hpp), so that a library recorded at one rate serves a stream at
    // another; rate_hz() is then that rate and recorded_rate_hz() the files'.
    static std::shared_ptr<const FootprintLibrary> load(const std::string& dir, const LibraryConfig& c = {}, double rate_hz = 0.0);
    // The same from recordings in memory (tests, the simulator); `where` names the source.
    static std::shared_ptr<const FootprintLibrary> from_recordings(double rate_hz, int channels,
                                                                   std::vector<FootprintRecording> taps,
                                                                   const LibraryConfig& c = {},
                                                                   const std::string& where = "footprints");

    // The same taps cut with another detector window, pre-trigger or lag range (the
    // onsets stay; nothing is read again). Throws as load() does.
    std::shared_ptr<const FootprintLibrary> recut(const LibraryConfig& c) const;

    double rate_hz() const { return rate_; }
    double recorded_rate_hz() const { return recorded_rate_; }
    int channels() const { return channels_; }
    // A scattered library has points and no grid: corner_rows() etc. are 0, corners() the
    // number of points, corner_index() meaningless.
    bool scattered() const { return scattered_; }
    int corner_rows() const { return rows_; }  // R + 1
    int corner_cols() const { return cols_; }  // C + 1
    int lines() const { return rows_ > 0 ? rows_ - 1 : 0; }  // tile rows
    int tile_cols() const { return cols_ > 0 ? cols_ - 1 : 0; }
    int corners() const { return static_cast<int>(takes_.size()); }
    int points() const { return corners(); }
    int corner_index(int row, int col) const { return row * cols_ + col; }
    const LibraryConfig& config() const { return cfg_; }
    int window() const { return cfg_.detector.window; }
    std::size_t fft_size() const { return fft_n_; }     // >= window + max lag
    std::size_t max_lag() const { return max_lag_n_; }  // samples

    std::span<const Footprint> footprints() const { return prints_; }
    // The takes of a corner or point (indices into footprints()).
    std::span<const int> takes(int corner) const { return takes_[static_cast<std::size_t>(corner)]; }
    // Corner position: its first take's x, y.
    double corner_x(int corner) const { return prints_[static_cast<std::size_t>(takes_[static_cast<std::size_t>(corner)][0])].x_m; }
    double corner_y(int corner) const { return prints_[static_cast<std::size_t>(takes_[static_cast<std::size_t>(corner)][0])].y_m; }
    // The window's spectrum, fft_size() / 2 + 1 bins (unnormalised r2c of the zero-padded window).
    std::span<const std::complex<double>> spectrum(int footprint, int channel) const;
    // The window itself, window() samples.
    std::span<const float> window_samples(int footprint, int channel) const;

    // Clipped samples found (runs at the file's extreme value): counted, not refused.
    std::size_t clipped() const { return clipped_; }

private:
    FootprintLibrary() = default;
    static std::shared_ptr<const FootprintLibrary> make(double rate_hz, double recorded_hz, int channels,
                                                        std::vector<FootprintRecording>& taps, const LibraryConfig& c,
                                                        const std::string& where);
    void build(std::vector<FootprintRecording>& taps, const std::string& where);
    void group(const std::vector<FootprintRecording>& taps, const std::string& where);
    void cut();  // windows_ and spectra_ from segments_

    double rate_ = 0.0, recorded_rate_ = 0.0;
    int channels_ = 0, rows_ = 0, cols_ = 0;
    bool scattered_ = false;
    std::size_t clipped_ = 0;
    // Per footprint, the cleaned samples around the tap (interleaved) and where in them
    // the onset is.
    struct Segment {
        std::vector<float> samples;
        std::size_t onset = 0;
    };
    std::vector<Segment> segments_;
    LibraryConfig cfg_;
    std::size_t fft_n_ = 0, max_lag_n_ = 0;
    std::vector<Footprint> prints_;
    std::vector<std::vector<int>> takes_;
    std::vector<std::complex<double>> spectra_;  // [footprint][channel][bin]
    std::vector<float> windows_;                 // [footprint][channel][sample]
};

}  // namespace niw::pavement
