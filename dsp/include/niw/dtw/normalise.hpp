// Normalisation of the force stream before weight-gesture matching (seed section 2.2.2:
// gestures "vary in amplitude due both to the manner of execution and the strength ...
// of the user ... resolved through an initial normalization"). Three modes
// (template.hpp, Normalisation): none; body weight, the force divided by the user's
// standing weight (estimated from a stretch of standing still); and streaming
// z-normalisation of the candidate as in NSPRING: each sample is standardised with the
// mean and standard deviation of the last w samples (w = the template's length), and the
// template once with its own, so a gesture matches at any offset and scale. A flat
// stretch (standard deviation under flat_std) is divided by flat_std instead, so sensor
// noise on a still floor is not blown up into a shape.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "niw/dtw/template.hpp"

namespace niw::dtw {

struct StreamSettings {
    std::size_t channels = 1;                 // k: samples are k-channel frames
    Normalisation normalisation = Normalisation::none;
    double standing_weight = 0;               // body_weight: the divisor (> 0), in the input's unit
    std::uint32_t weight_channels = ~0u;      // body_weight: bit c set = channel c is divided
    double flat_std = 1e-3;                   // z_score: the smallest standard deviation used
    std::size_t z_window = 0;                 // z_score: window in samples (0 = template length)
};

// Throws std::invalid_argument with a one-line reason for a bad setting (channels 0 or
// over kMaxChannels, body_weight without a standing weight > 0, flat_std <= 0, z_window
// over kMaxTemplateLength).
void validate(const StreamSettings& s);

// The standing weight from a stretch of standing still (total normal force, newtons):
// its mean. Throws std::invalid_argument if the stretch has fewer than 2 finite samples,
// a mean <= 0, or moves more than max_relative_std (its standard deviation over its mean).
double estimate_standing_weight(std::span<const float> still, double max_relative_std = 0.05);

// The same, online: push the total force every frame; once the last `window` samples have
// stayed within max_relative_std of their mean, weight() is that mean (and updates while
// the user keeps still). O(1) per sample, no allocation after construction.
class StandingWeightEstimator {
public:
    explicit StandingWeightEstimator(std::size_t window = 100, double max_relative_std = 0.02);
    void push(float total_force);
    bool ready() const { return have_; }
    double weight() const { return weight_; }
    void reset();

private:
    std::vector<float> ring_;
    std::size_t pos_ = 0, count_ = 0, since_exact_ = 0;
    double sum_ = 0, sumsq_ = 0, tol_;
    bool have_ = false;
    double weight_ = 0;
};

// Streaming z-normalisation over the last `window` k-channel samples (fewer at the
// start). push() standardises one frame: out_c = (x_c - mean_c) / max(std_c, flat_std).
// Sums are double and recomputed exactly every window samples, so rounding cannot
// drift over a long stream.
class ZNormaliser {
public:
    ZNormaliser(std::size_t channels, std::size_t window, double flat_std);
    void push(const float* x, float* out);
    std::size_t window() const { return window_; }
    void reset();

private:
    std::size_t k_, window_;
    double flat_;
    std::vector<float> ring_;       // window x k
    std::vector<double> sum_, sumsq_;
    std::size_t pos_ = 0, count_ = 0, since_exact_ = 0;
};

// The template standardised per channel with its own mean and standard deviation (the
// same flat_std guard).
void z_normalise(std::span<float> values, std::size_t channels, double flat_std);

}  // namespace niw::dtw
