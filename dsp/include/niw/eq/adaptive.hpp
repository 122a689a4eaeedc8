// Gains that follow the tile and the user (seed section 4). LoadGainTable: the subband
// gains measured (designed) at a few static loads of the tile; the load its own force
// sensors measure picks and interpolates them. PresetTable: equaliser presets for known
// users, keyed by their parameters (mass, contact area, ...); a new user gets an
// interpolated preset.
//
// Interpolation is in the log-gain (dB) domain, so that halfway between +6 dB and -6 dB
// is 0 dB. Loads: between the two nearest measured loads, held at the ends; a load moves
// the tile's modes in frequency (niw/sim/tile.hpp), so the two rows are not mixed band by
// band (which would fade one notch out and the other in, leaving neither where the mode
// is) but morphed: at table time each row's gain curve (in dB over the band index,
// upsampled) is aligned to the next row's by dynamic time warping, which pairs each
// feature (a mode's notch, a shoulder) with its moved self; at a load a fraction t of the
// way between the rows, every pair sits at (1 - t) of the way along its own position and
// carries (1 - t) of its own level plus t of its partner's (displacement interpolation).
// With identical rows it is plain interpolation; with a mode that only changes level it
// is the dB mix. Users: inverse-distance weighting (Shepard, power 2) over every preset, distances
// taken in parameters normalised by each parameter's range over the table (so kilograms
// and square metres weigh alike); a user who matches a preset exactly gets that preset.
#pragma once

#include <span>
#include <vector>

namespace niw::eq {

class LoadGainTable {
public:
    // Adds the gains measured at a load (N). Throws std::invalid_argument (a load that is
    // negative, not finite or already in the table; gains of another length than the
    // first entry's, or not finite and > 0) and leaves the table as it was.
    void add(double load_n, std::span<const double> gains);
    // The gains at a load (out.size() == bands()); no allocation. Throws
    // std::invalid_argument when the table is empty, the load not finite or out has the
    // wrong size.
    void gains_at(double load_n, std::span<double> out) const;
    std::size_t bands() const { return bands_; }
    std::size_t size() const { return loads_.size(); }
    std::span<const double> loads() const { return loads_; }

    // How a load between rows is made: `aligned` (above), `per_band` (the dB mix band by
    // band, as before the alignment), or `automatic` (the default): per pair of rows, the
    // aligned morph where the alignment moves a feature by more than kMorphBands bands,
    // else the dB mix (rows that close share their features' places; aligning them only
    // adds the alignment's own quantisation: docs/eq.md has the figures).
    enum class Blend { aligned, per_band, automatic };
    void set_blend(Blend b) { blend_ = b; }
    Blend blend() const { return blend_; }
    static constexpr double kMorphBands = 1.5;
    // The largest distance (in bands) the alignment of rows i and i + 1 moves a feature.
    double displacement(std::size_t i) const;

private:
    // The alignment of row i with row i + 1: pairs of positions (fine index units, kUp
    // per band) along the warping path, both ascending.
    struct Path {
        std::vector<double> a, b;
        double reach = 0.0;  // the largest |a - b|, in bands
    };
    void align(std::size_t i);
    std::size_t bands_ = 0;
    Blend blend_ = Blend::automatic;
    std::vector<double> loads_;           // ascending
    std::vector<std::vector<double>> db_; // per load, per band
    std::vector<Path> paths_;             // per adjacent pair of loads
};

class PresetTable {
public:
    // A known user's parameters and preset. Throws std::invalid_argument (a parameter
    // count or band count unlike the first entry's; not finite; gains not > 0).
    void add(std::span<const double> params, std::span<const double> gains);
    // The preset for a user (out.size() == bands()). Throws std::invalid_argument.
    void preset_for(std::span<const double> params, std::span<double> out) const;
    std::size_t bands() const { return bands_; }
    std::size_t parameters() const { return params_; }
    std::size_t size() const { return keys_.size(); }

private:
    std::size_t bands_ = 0, params_ = 0;
    std::vector<std::vector<double>> keys_, db_;
    std::vector<double> lo_, hi_;  // each parameter's range over the table
};

}  // namespace niw::eq
