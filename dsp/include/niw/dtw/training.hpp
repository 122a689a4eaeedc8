// Training weight-gesture templates (seed section 2.2.2: reference waveforms "generated
// beforehand from a training data set"): from several recorded examples of a gesture, a
// reference waveform (the medoid under DTW, or DTW barycentre averaging: Petitjean,
// Ketterlin and Gancarski, "A global averaging method for dynamic time warping",
// Pattern Recognition 44(3), 2011) and an acceptance threshold from the costs the
// streaming matcher gives the examples and the non-gesture recordings.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "niw/dtw/normalise.hpp"
#include "niw/dtw/template.hpp"

namespace niw::dtw {

// A recording: frames of k channels, sample-major (x0c0, x0c1, ..., x1c0, ...).
using Recording = std::vector<float>;

// Full DTW of a against b (both ends anchored), local cost sum_c |a_c - b_c|, steps of
// weight 1: the cost docs/formats.md, the command line uses, without free ends. O(|a| |b|).
double dtw_distance(std::span<const float> a, std::span<const float> b, std::size_t channels);
// The optimal warping path of the same, as (index in a, index in b) pairs from (0,0).
std::vector<std::pair<std::size_t, std::size_t>> dtw_path(std::span<const float> a, std::span<const float> b,
                                                          std::size_t channels);
// Index of the example with the least summed DTW distance to all others.
std::size_t medoid(std::span<const Recording> examples, std::size_t channels);
// DBA from `initial` (its length is kept), `iterations` rounds or until it stops moving.
Recording dba(std::span<const Recording> examples, std::size_t channels, Recording initial, int iterations = 10);

enum class Reference { medoid, dba };

struct TrainingOptions {
    std::string name;
    Reference reference = Reference::medoid;
    int dba_iterations = 10;
    double margin = 0.25;       // threshold = worst example cost x (1 + margin), at most
    MatchOptions match;         // stretch and length limits (the threshold is computed)
    StreamSettings settings;    // the normalisation the template will be matched with
};

struct TrainingResult {
    Template reference;                   // threshold and options filled in
    std::vector<double> example_costs;    // the matcher's best cost in each example
    double worst_example = 0;
    double best_rejected = std::numeric_limits<double>::infinity();  // lowest cost in the rejected data
    bool separable = true;                // every example beats every rejected stretch
};

// Examples: recordings that each hold one performance of the gesture (trimmed or with a
// little still floor around it). Rejected: recordings of non-gestures (walking, standing,
// shifting weight). The reference is built from the examples normalised as the stream
// will be (divided by the standing weight, or each z-normalised); the costs come from
// running the real matcher over each recording, so they are exactly what matching will
// see. Threshold: the worst example cost x (1 + margin), lowered to halfway between that
// cost and the best rejected cost when the rejected data come closer. Throws
// std::invalid_argument for fewer than 2 examples, an empty or ragged recording, or bad
// settings.
TrainingResult train(std::span<const Recording> examples, std::span<const Recording> rejected,
                     const TrainingOptions& options);

}  // namespace niw::dtw
