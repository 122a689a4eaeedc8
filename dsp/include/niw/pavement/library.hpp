// The footprint library of the time-reversal localizer (issue 6; seed sections 6.1-6.3;
// format: CONTRACTS.md section 3): a folder with footprints.csv (`file,row,col,x,y`) and
// the WAVs it names, each the accelerometers' response to a tap at grid corner (row, col).
// Loading validates the whole folder (one rate and channel count, every corner of the grid
// 0..R x 0..C present, files readable, samples finite) and fails with one line naming the
// file or the corner. Each tap is found with the step detector (niw/pavement/detector.hpp)
// so that footprint and step windows are cut alike, and each window's spectrum is
// computed once here (FFTW r2c, plans made at load time).
//
// Repeated takes of a corner are kept, not averaged: their time alignment is only as good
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
};

class FootprintLibrary {
public:
    // Reads DIR/footprints.csv and its WAVs. Throws std::runtime_error (one line).
    static std::shared_ptr<const FootprintLibrary> load(const std::string& dir, const LibraryConfig& c = {});
    // The same from recordings in memory (tests, the simulator); `where` names the source.
    static std::shared_ptr<const FootprintLibrary> from_recordings(double rate_hz, int channels,
                                                                   std::vector<FootprintRecording> taps,
                                                                   const LibraryConfig& c = {},
                                                                   const std::string& where = "footprints");

    double rate_hz() const { return rate_; }
    int channels() const { return channels_; }
    int corner_rows() const { return rows_; }  // R + 1
    int corner_cols() const { return cols_; }  // C + 1
    int lines() const { return rows_ - 1; }     // tile rows
    int tile_cols() const { return cols_ - 1; }
    int corners() const { return rows_ * cols_; }
    int corner_index(int row, int col) const { return row * cols_ + col; }
    const LibraryConfig& config() const { return cfg_; }
    int window() const { return cfg_.detector.window; }
    std::size_t fft_size() const { return fft_n_; }     // >= window + max lag
    std::size_t max_lag() const { return max_lag_n_; }  // samples

    std::span<const Footprint> footprints() const { return prints_; }
    // The takes of a corner (indices into footprints()).
    std::span<const int> takes(int corner) const { return takes_[static_cast<std::size_t>(corner)]; }
    // Corner position: its first take's x, y.
    double corner_x(int corner) const { return prints_[static_cast<std::size_t>(takes_[static_cast<std::size_t>(corner)][0])].x_m; }
    double corner_y(int corner) const { return prints_[static_cast<std::size_t>(takes_[static_cast<std::size_t>(corner)][0])].y_m; }
    // The window's spectrum, fft_size() / 2 + 1 bins (unnormalised r2c of the zero-padded window).
    std::span<const std::complex<double>> spectrum(int footprint, int channel) const;
    // The window itself, window() samples.
    std::span<const float> window_samples(int footprint, int channel) const;

private:
    FootprintLibrary() = default;
    void build(std::vector<FootprintRecording>& taps, const std::string& where);

    double rate_ = 0.0;
    int channels_ = 0, rows_ = 0, cols_ = 0;
    LibraryConfig cfg_;
    std::size_t fft_n_ = 0, max_lag_n_ = 0;
    std::vector<Footprint> prints_;
    std::vector<std::vector<int>> takes_;
    std::vector<std::complex<double>> spectra_;  // [footprint][channel][bin]
    std::vector<float> windows_;                 // [footprint][channel][sample]
};

}  // namespace niw::pavement
