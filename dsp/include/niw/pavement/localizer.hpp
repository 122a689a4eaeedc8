// The time-reversal step localizer (seed sections 6.1 and 6.3): a step's window
// is cross-correlated with every footprint, channel by channel (the impulse response of a
// reverberant plate is unique to its source point, so the footprint of the nearest corner
// correlates best: Fink's time reversal in a chaotic cavity, Ing et al., Appl. Phys. Lett.
// 87, 2005). Per accelerometer s and corner q the score S[s][q] is the peak over lags
// |tau| <= max lag of the band-limited normalised cross-correlation
//     NCC(tau) = sum_t x_s(t + tau) f_{q,s}(t) / sqrt(E_x E_f)
// (both band-passed; E the windows' band energies), the mean over the corner's takes.
// Each tile is scored from its four corners and the sensors, combined "with median and
// mean in both orders" (seed 6.3); the best tile is the step's. Steps outside the area
// land on the nearest edge tile (seed 6.2): correlation falls off smoothly with distance,
// but in the main band it is down to its floor (~0.4) 0.8 m from a corner, so a step
// farther outside scores low everywhere and its best tile is a toss-up. Such a step (best
// tile below `outside_below`) may be outside: it goes to the edge tile (line 1, the last
// line, the first or last column) that scores best in the main band plus a low band
// (10-40 Hz by default), whose bending waves (4-6 m) stay correlated well beyond the
// area's corners, so that the edge nearest the step still scores highest there. Unless
// the best tile of all by that sum is an interior one: then the step is a weak one
// inside (a soft shoe between corners) and keeps its main-band tile.
//
// The four estimators of seed 6.3 (the sensors combined with the median, or, where the
// calibration has weighed them, by a weighted mean: see sensor_weight):
//   median-of-corner-means    median over sensors of the mean over the tile's corners
//                             (the seed's Figure 6.5)
//   median-of-corner-medians  median over sensors of the median over the corners
//   mean-of-sensor-medians    mean over the corners of the median over sensors
//   median-of-sensor-medians  median over the corners of the median over sensors
// (a median of an even count is the mean of the middle two).
//
// The correlation is computed in the frequency domain: the cross-spectrum over the band
// only, inverse-transformed at a reduced length M (the correlation is band-limited, so
// it is sampled at `oversample` times its highest frequency instead of at the input rate:
// the same values at fewer lags), the peak refined by a parabola through its neighbours.
//
// Threads: a Localizer is used by one thread at a time (its buffers are its own); several
// may share one library. After construction nothing allocates (correlate, estimate).
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "niw/pavement/library.hpp"

namespace niw::pavement {

namespace fft {
class Forward;
class Inverse;
}  // namespace fft

inline constexpr int kMaxSensors = 64;

enum class Estimator { median_of_corner_means, median_of_corner_medians, mean_of_sensor_medians, median_of_sensor_medians };
inline constexpr Estimator kEstimators[4] = {Estimator::median_of_corner_means, Estimator::median_of_corner_medians,
                                            Estimator::mean_of_sensor_medians, Estimator::median_of_sensor_medians};
std::string_view estimator_name(Estimator e);
// Accepts the names above and the short ones median-of-means and mean-of-medians.
std::optional<Estimator> parse_estimator(std::string_view name);

struct LocalizerConfig {
    // The band the correlation sees, hertz, with raised-cosine edges `taper` x (hi - lo)
    // wide inside it. Bending wavelengths here should be about 2-4 tile sizes: the
    // correlation of two nearby sources then decreases steadily over a tile or two.
    double band_lo_hz = 40.0;
    double band_hi_hz = 400.0;
    double taper = 0.1;
    double max_lag_s = -1.0;  // lags searched, +-; < 0: the library's (at most that)
    int oversample = 2;       // correlation sampled at oversample x 2 x band_hi (or full rate)
    bool interpolate = true;  // parabolic refinement of the peak
    bool signed_peak = false; // peak of NCC instead of |NCC|
    // Spectral whitening (0: off): each window's and footprint's spectrum divided by the
    // square root of its channels' summed power smoothed over this many hertz, so that a
    // soft shoe and a hard tap weigh the frequencies alike. Measured on the simulated
    // pavement it does not help (tile exact 78-85% against 85-88% without), so off.
    double whiten_hz = 0.0;
    Estimator estimator = Estimator::median_of_corner_means;
    // Empty: every estimator combines the sensors by the median (seed 6.3). One weight per
    // sensor (>= 0, not all 0): by their weighted mean instead. The calibration sets them
    // to each sensor's own cross-validated reliability (the share of left-out corners it
    // alone puts on a tile with the corner): a sensor near a node line or a joint, which
    // tells little, then counts less, and the rest are averaged rather than just ranked.
    std::vector<double> sensor_weight;
    // Each step window's channels made zero-mean before correlating (the footprints' are):
    // a DC offset (ADC counts on a bias) leaks into the band through the window's edges,
    // and a bias of 2000 counts under a step of 10 would swamp it.
    bool remove_dc = true;
    // Steps outside the area (see above): a best tile score below outside_below (0: never)
    // sends the step to the edge tile best by main + outside_weight x outside-band score.
    // Measured on the simulated pavement (library seed 1, walks 2-9: 1200 steps): inside
    // the area the best tile never scored below 0.61 with the default estimator, steps
    // 0.5 m or more outside never above 0.57. The outside band gets no whitening and
    // searches the same lags, its correlation sampled at 8 x its highest frequency; it is
    // computed only for a step whose best tile scores below outside_below.
    double outside_below = 0.58;
    double outside_band_lo_hz = 10.0;
    double outside_band_hi_hz = 40.0;
    double outside_weight = 1.0;
    // A low-scoring step is sent to the edge only if the best tile of all by main +
    // outside_weight x outside band is an edge tile (off: every step below outside_below).
    // On the development slabs (seeds 1-3) a third to a half of the inside steps on the
    // plates scored below the calibrated threshold; this keeps most of them inside (line
    // exact 89.4 -> 91.1%) and every outside step on its edge line as before.
    bool outside_needs_edge = true;
    // The step's position within its tile (or among scattered points): the peak of a
    // paraboloid fitted to the corners' scores around the best tile (its 4 x 4 corners),
    // kept inside the tile; among points, the score-weighted mean of the best three. Off:
    // the tile's centre (a scattered library: the best point).
    bool interpolate_position = true;
    // Warning level per line (line 1 first; the default of docs/pavement.md); lines past
    // the end have level 0.
    std::vector<int> level_by_line = {3, 3, 2, 2, 1, 1};
};

// Returns nullptr when usable with a library of this rate, else why not.
const char* validate(const LocalizerConfig& c, double rate_hz);

// One tile's score by an estimator from s[i * 4 + j], sensor i's NCC with the tile's
// corner j (any corner order), for `sensors` sensors (1 to 64); s is used as scratch.
// With `weights` (one a sensor) the sensors' median is their weighted mean.
double tile_score(Estimator e, std::span<double> s, std::size_t sensors, std::span<const double> weights = {});

// The warning level of a line under c.level_by_line (0 past its end).
int warning_level(const LocalizerConfig& c, int line);

struct StepEstimate {
    int row = 0, col = 0;  // the tile (-1 in a scattered library)
    int line = 1;          // row + 1 (line 1 touches the boundary; -1 scattered)
    int level = 0;         // -1 scattered
    double x_m = 0.0, y_m = 0.0;  // the interpolated position (see interpolate_position)
    double centre_x_m = 0.0, centre_y_m = 0.0;  // the tile's centre, or the best point
    int point = -1;        // scattered: the best-matching point (library.takes() index)
    double score = 0.0;           // the tile's combined NCC
    // 1 - runner-up / best: 0 when another tile scores as well, towards 1 when clear.
    double confidence = 0.0;
    // The best tile scored below outside_below: the step is taken to be outside the area
    // and the tile is the edge tile chosen with the outside band.
    bool outside = false;
};

class Localizer {
public:
    Localizer(std::shared_ptr<const FootprintLibrary> lib, const LocalizerConfig& c = {});
    ~Localizer();
    Localizer(const Localizer&) = delete;
    Localizer& operator=(const Localizer&) = delete;

    // The correlations of one step window: channel c at [c * window, (c + 1) * window) (a
    // StepWindow's samples). Non-finite samples count as 0; returns how many there were.
    std::size_t correlate(std::span<const float> window);
    // The tile from the last correlate(), by an estimator (default: the configured one).
    StepEstimate estimate(Estimator e);
    StepEstimate estimate() { return estimate(cfg_.estimator); }
    StepEstimate localise(std::span<const float> window)
    {
        correlate(window);
        return estimate();
    }

    // S[s][q] of the last correlate(); the tiles' scores of the last estimate() (row-major,
    // lines x tile_cols).
    double corner_score(int sensor, int corner) const { return scores_[static_cast<std::size_t>(sensor * corners_ + corner)]; }
    // The same in the outside band (computed on demand: only for a step whose best tile
    // scores below outside_below; 0 when outside_below is 0).
    double outside_corner_score(int sensor, int corner)
    {
        outside_scores();
        return out_scores_.empty() ? 0.0 : out_scores_[static_cast<std::size_t>(sensor * corners_ + corner)];
    }
    std::span<const double> tile_scores() const { return tiles_; }
    // One footprint's peak NCC with the last correlate()'s window on one sensor (before
    // the takes are averaged; valid until the next estimate() of an outside step).
    double footprint_peak(int footprint, int sensor) const
    {
        return peaks_[static_cast<std::size_t>(footprint) * static_cast<std::size_t>(sensors_) + static_cast<std::size_t>(sensor)];
    }
    // The peak NCC of one channel of a window against one footprint's (in correlate(),
    // exposed for tests): the window channel must have been loaded by correlate().
    double ncc_peak(int channel, int footprint);
    // The NCC of one channel against one footprint at lags -L-1 .. L+1 (correlation samples).
    void ncc_curve(int channel, int footprint, double* out);

    const FootprintLibrary& library() const { return *lib_; }
    const LocalizerConfig& config() const { return cfg_; }
    std::size_t correlation_length() const;  // M
    double lag_step_samples() const;          // input samples per correlation sample

private:
    // Whitening (optional), band weights and band energies of ch x nb spectrum bins.
    void shape(std::complex<double>* bins, double* energy);
    double corner_median(int corner);  // median over sensors of scores_ (uses gather_)
    void tile_position(std::size_t tile, StepEstimate& r);
    StepEstimate estimate_point();

    std::shared_ptr<const FootprintLibrary> lib_;
    LocalizerConfig cfg_;
    int sensors_ = 0, corners_ = 0, prints_ = 0;
    std::size_t win_ = 0, p_ = 0, m_ = 0, k0_ = 0, k1_ = 0, lags_ = 0;
    std::unique_ptr<fft::Forward> fwd_;
    std::unique_ptr<fft::Inverse> inv_;
    std::size_t whiten_bins_ = 0;                // half-width of the whitening's smoothing
    std::vector<double> weight_;                 // W[k], k0..k1
    std::vector<double> power_, smooth_;         // whitening scratch
    std::vector<std::complex<double>> prints_w_;  // [footprint][channel][k - k0]: conj(F) W
    std::vector<double> prints_e_;               // [footprint][channel]: band energies
    std::vector<std::complex<double>> x_w_;      // [channel][k - k0]: X W of the window
    std::vector<double> x_e_;                    // [channel]
    std::vector<double> peaks_;                  // [footprint][channel]
    std::vector<double> curve_;                  // [lag]: one NCC curve
    std::vector<double> scores_;                 // [sensor][corner]
    std::vector<double> gather_;                 // one tile's [sensor][4 corners]
    std::vector<double> tiles_;                  // [tile]
    std::vector<int> tile_corners_;              // [tile][4]
    std::vector<double> tile_x_, tile_y_;
    std::vector<double> point_scores_;           // scattered: [point]
    // The outside band (allocated only when outside_below > 0).
    struct OutsideBand {
        std::size_t k0 = 0, k1 = 0, m = 0, lags = 0;
        std::vector<double> weight;
        std::unique_ptr<fft::Inverse> inv;
        std::vector<std::complex<double>> prints_w;  // [footprint][channel][k - k0]
        std::vector<double> prints_e;                // [footprint][channel]
        std::vector<std::complex<double>> x_w;       // [channel][k - k0]
        std::vector<double> x_e;
        std::vector<double> curve;  // [lag]
    };
    OutsideBand ob_;
    std::vector<double> out_scores_;  // [sensor][corner]
    std::vector<int> edge_tiles_;
    std::vector<char> is_edge_;  // [tile]
    double outside_peak(int channel, int footprint);
    void outside_scores();    // out_scores_ for the last correlate(), once
    bool out_fresh_ = false;
};

}  // namespace niw::pavement
