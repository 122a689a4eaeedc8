// Self-calibration of the time-reversal localizer from its footprint library alone (seed
// section 6.3's estimators; docs/pavement.md): the band, the lag range, the window,
// whitening, the estimator and the outside threshold are chosen by cross-validation over
// the library's own taps. Each corner is left out in turn (all its takes) and its taps
// are located against the rest: a good setting puts them on a tile that has the corner
// (the left-out corner is farther from the remaining footprints than any step inside the
// area is from its nearest corner: a harder test than a step). Where a corner has several
// takes, each take is also left out alone and located against everything else. The
// search is coordinate-wise (band, then lags, window, whitening, then the band again
// around its choice); the four estimators are compared on every setting's correlations.
// Nothing here sees a walk.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "niw/pavement/library.hpp"
#include "niw/pavement/localizer.hpp"

namespace niw::pavement {

// Raised whenever calibrate() would choose otherwise for the same library and options
// (kept calibrations, such as niw locate's cache, are keyed by it). 2: sensors weighed by
// their cross-validated reliability.
inline constexpr int kCalibrationVersion = 2;

struct CalibrationConfig {
    // Candidate band edges, Hz (those at or above 0.45 x rate are dropped); a band needs
    // hi >= min_band_ratio x lo.
    std::vector<double> band_lo_hz = {10.0, 20.0, 40.0, 80.0, 160.0};
    std::vector<double> band_hi_hz = {100.0, 200.0, 400.0, 800.0, 1600.0};
    double min_band_ratio = 2.5;
    // ... and a low edge with at least this many periods in the window (0: no limit; 4
    // was tried on the development slabs and lost the wooden deck, which needs 10 Hz).
    double min_cycles = 0.0;
    std::vector<double> max_lag_s = {0.0025, 0.005, 0.01, 0.02};
    // Windows as multiples of the given library's window (powers of two stay powers of two).
    std::vector<double> window_scale = {0.5, 1.0};
    double max_window_s = 0.6;  // longer windows would carry the next step (~0.57 s at 105/min)
    std::vector<double> whiten_hz = {0.0, 20.0, 60.0};
    // The outside threshold: this fraction of the outside_quantile of the left-out corners'
    // best-tile scores (a left-out corner is 0.5-0.6 m from the nearest remaining
    // footprint, like a step that far outside; a step inside is at most half a tile
    // diagonal from a corner). The median (0.5) sends 10-15% of the inside steps of the
    // development plates below the threshold; the localizer's outside_needs_edge keeps
    // most of them inside. 0.1 was tried (development slabs, seeds 1-3: line exact +0.7
    // points, edge line the same) and not taken: docs/pavement.md says why.
    double outside_fraction = 1.0;
    double outside_quantile = 0.5;
    // The objective per left-out tap: its tile right 1, its line right 1, within one line
    // 0.5, plus margin_weight x the margin (best right tile - best wrong tile) / best ...
    double margin_weight = 0.25;
    // ... minus position_weight x the error of its interpolated position over the tile's
    // diagonal (what separates settings once every left-out corner finds its tile).
    double position_weight = 1.0;
    // ... plus sharpness_weight x how sharply the remaining corners' scores fall with the
    // distance from the left-out one (a d': near ring less far ring over their spread).
    double sharpness_weight = 0.25;
    // An estimator other than the given one (by default the seed's Figure 6.5) is taken
    // only if it gains this much: the four differ by a tap or two on a library, and the
    // outside rule was measured with the default (on the seed's slab another choice cost
    // 8 points of outside steps on their nearest edge line).
    double estimator_gain = 0.05;
    // The library's taps are all one kind of impact; steps come in other shoes. Each
    // left-out tap is also located low-passed at this frequency (one pole: a softer,
    // longer impact) and the objective is the mean of both (0: off). Tried at 60 Hz on the
    // development slabs: no better on the whole, at twice the time; off.
    double soft_query_hz = 0.0;
    // A setting replaces the one in hand only if it gains more than this (of the objective
    // per left-out tap). Tried at 0.1 on the development slabs: no better on the whole.
    double min_gain = 1e-9;
    // Once the setting is chosen, each sensor is weighed by its own cross-validated
    // reliability (LocalizerConfig::sensor_weight); off: the sensors' median (seed 6.3).
    // On the development slabs (seeds 1-3) line exact 90.8 -> 92.5%, tile 85.2 -> 86.7%,
    // steps beside the area on their edge line 62 -> 70%.
    bool weigh_sensors = true;
};

// Which settings the user fixed (they are kept as given).
struct CalibrationFixed {
    bool band = false, lag = false, window = false, whiten = false, estimator = false, outside = false;
    bool sensor_weight = false;  // the given LocalizerConfig::sensor_weight kept (empty: the median)
};

struct CalibrationFigures {
    int queries = 0;                   // taps located
    double tile = 0.0, line = 0.0, within_one = 0.0;  // fractions
    double objective = 0.0;
    double median_best = 0.0;          // median best-tile score
    double low_best = 0.0;             // its outside_quantile
    double median_error_m = 0.0;       // median error of the interpolated position
};

struct Calibration {
    LibraryConfig library;
    LocalizerConfig localizer;
    CalibrationFigures corners;        // leave one corner out
    CalibrationFigures takes;          // leave one take out (queries 0: one take per corner)
    int settings_tried = 0;
    double seconds = 0.0;
    // One line: what was chosen and the cross-validated figures.
    std::string summary() const;
    // The library recut to the chosen window and lags (the one to locate with).
    std::shared_ptr<const FootprintLibrary> calibrated;
};

// Throws std::runtime_error (one line) if the library cannot be calibrated (a scattered
// library is calibrated on its points: the best point must be the left-out point's
// nearest).
Calibration calibrate(const std::shared_ptr<const FootprintLibrary>& lib, const LocalizerConfig& base,
                      const CalibrationFixed& fixed = {}, const CalibrationConfig& c = {});

}  // namespace niw::pavement
