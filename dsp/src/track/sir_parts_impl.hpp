// Private to dsp/src/track: the SIR filter's concrete parts (niw/track/sir_parts.hpp) for
// seed section 3: the seed's motion (3.7-3.9, Figure 3.5) and the walking cycle, the
// similarity S (3.1.1-3.1.2) and the tile likelihood, three resamplers, three estimators.
#pragma once

#include <memory>

#include "niw/track/sir.hpp"
#include "niw/track/sir_parts.hpp"
#include "sir_gait_detail.hpp"

namespace niw::track::sir_detail {

// An angle in [-pi, pi] as the seed's filter has always wrapped them (std::remainder
// returns a itself on [-pi, pi]: the quotient rounds to 0, half to even).
inline double wrap_angle(double a)
{
    if (a >= -kPi && a <= kPi) return a;
    return std::remainder(a, 2.0 * kPi);
}

// The rolling sole's geometry (improvement 10), from the config once: its 16 points
// (4 regions x 2 x 2) from the foot's midpoint, along it and to its left, per foot (the
// right one mirrored), the regions' centres and half-spreads.
struct Sole {
    double along[2][16] = {}, left[2][16] = {};
    double centre_along[2][4] = {}, centre_left[2][4] = {};
    double half_along[4] = {}, half_across[4] = {};
    void prepare(const SirConfig& c);
    // The points carrying the load of `foot` in contact (none in the air), with weights.
    int points(const SirConfig& c, const SirCloud& cloud, int p, int foot, double* px, double* py, double* pw) const;
    // Any of the foot's midpoint, heel or toe on the floor.
    static bool on_floor(const floor::Geometry& g, const SirConfig& c, const SirCloud& cloud, int p, int foot);
};

inline void set_walker_heading(SirCloud& cl, int p, double psi)
{
    cl.aux(SirCloud::kAuxHeading, p) = psi;
    sin_cos(psi, cl.aux(SirCloud::kAuxHeading + 2, p), cl.aux(SirCloud::kAuxHeading + 1, p));
}

// A foot's heading, with its cosine and sine (kept while the foot is in contact).
inline void set_heading(SirCloud& cl, int p, int foot, double theta)
{
    cl.x(foot * kFootRows + 2, p) = theta;
    sin_cos(theta, cl.aux(foot * SirCloud::kAuxFoot + kSin, p), cl.aux(foot * SirCloud::kAuxFoot + kCos, p));
}

// The seed's dynamics (3.7-3.9 with the contact transitions of Figure 3.5; improvements 1,
// 3 and 8 as switches), started around InitialPose; its draws from the seed's generator.
class SeedMotion final : public SirMotion {
public:
    SeedMotion(const floor::Geometry& g, const SirConfig& c, const InitialPose& init, SirRandom& rng)
        : g_(g), c_(c), init_(init), rng_(rng)
    {
    }
    void start(SirCloud& cloud, SirFrame& frame, bool restarted) override;
    void propagate(SirCloud& cloud, const SirFrame& frame, double dt) override;
    double log_prior(const SirCloud& cloud, int p) const override;

private:
    floor::Geometry g_;
    const SirConfig& c_;
    const InitialPose& init_;
    SirRandom& rng_;
};

// The walking cycle (improvement 9, with the landing proposal 12 and the label groups'
// start 13); its draws from the fast generator.
class GaitMotion final : public SirMotion {
public:
    GaitMotion(const floor::Geometry& g, const SirConfig& c, const InitialPose& init, const Sole& sole, SirRandom& rng);
    void start(SirCloud& cloud, SirFrame& frame, bool restarted) override;
    void propagate(SirCloud& cloud, const SirFrame& frame, double dt) override;
    double log_prior(const SirCloud& cloud, int p) const override;
    void after_resample(SirCloud& cloud) override;  // fresh landings for the feet in the air

private:
    double gauss() { return rng_.fast.normal(); }
    double unif() { return rng_.fast.uniform(); }
    void draw_landing(SirCloud& cl, int p, int foot);
    double walker_heading_at_lift(const SirCloud& cl, int p, int foot) const;
    double landing_density(const SirCloud& cl, int p, int foot, double x, double y) const;
    double swing_duration_after(double tau);
    void flip_labels(SirCloud& cl, int p);
    double land(SirCloud& cl, const SirFrame& fr, int p, int foot, double dt, double tau);

    floor::Geometry g_;
    const SirConfig& c_;
    const InitialPose& init_;
    const Sole& sole_;
    SirRandom& rng_;
    // Reciprocals of the config's constants divided by per particle.
    double inv_stance_sigma_ = 0, inv_angle_sigma_ = 0, inv_limit_var_ = 0, inv_toe_out_sigma_ = 0, inv_stance_roughen_time_ = 0,
           inv_apart_sigma_ = 0;
};

// S of 3.1.2 on H of 3.1.1: one centroid per touched tile (or the extended footprint, 6,
// or the rolling sole, 10), its corners by static equilibrium or inverse distance.
class SimilarityObservation final : public SirObservation {
public:
    SimilarityObservation(const floor::Geometry& g, const SirConfig& c, const Sole& sole) : g_(g), c_(c), sole_(sole) {}
    bool log_domain() const override { return false; }
    double score(const SirCloud& cloud, const SirFrame& frame, int p) const override;

private:
    floor::Geometry g_;
    const SirConfig& c_;
    const Sole& sole_;
};

// The tile likelihood (11): each tile's force and moments, the feet's loads solved per
// particle, with the gait's load prior.
class TileObservation final : public SirObservation {
public:
    TileObservation(const floor::Geometry& g, const SirConfig& c, const Sole& sole) : g_(g), c_(c), sole_(sole) {}
    bool log_domain() const override { return true; }
    double score(const SirCloud& cloud, const SirFrame& frame, int p) const override;

private:
    floor::Geometry g_;
    const SirConfig& c_;
    const Sole& sole_;
};

// Multinomial resampling every frame (3.3), from the seed's generator.
class MultinomialResampler final : public SirResampler {
public:
    explicit MultinomialResampler(SirRandom& rng) : rng_(rng) {}
    bool every_frame() const override { return true; }
    void resample(SirCloud& cloud) override;

private:
    SirRandom& rng_;
};

// Systematic resampling on a low effective sample size (2), from the seed's generator.
class SystematicResampler final : public SirResampler {
public:
    SystematicResampler(const SirConfig& c, SirRandom& rng) : c_(c), rng_(rng) {}
    bool every_frame() const override { return false; }
    void resample(SirCloud& cloud) override;

private:
    const SirConfig& c_;
    SirRandom& rng_;
};

// Systematic resampling within each label group (13), from the fast generator.
class GroupedResampler final : public SirResampler {
public:
    GroupedResampler(const SirConfig& c, SirRandom& rng) : c_(c), rng_(rng) {}
    bool every_frame() const override { return false; }
    void resample(SirCloud& cloud) override;

private:
    const SirConfig& c_;
    SirRandom& rng_;
};

// The heaviest particle (3.2's MAP estimate): the pose the loop has put in `out` already.
class MapEstimator final : public SirEstimator {
public:
    void estimate(const SirCloud&, int, double, bool, Estimate&) override {}
};

// The weighted mean of the cloud per foot (4).
class MeanEstimator final : public SirEstimator {
public:
    MeanEstimator(const floor::Geometry& g, const SirConfig& c) : g_(g), c_(c) {}
    void estimate(const SirCloud& cloud, int best, double best_w, bool log_weights, Estimate& out) override;

private:
    floor::Geometry g_;
    const SirConfig& c_;
};

// The weighted mean of the heavier of the two labellings (label groups, or the particles
// agreeing with the best one's labels and those that do not; 9 and 13).
class GroupEstimator final : public SirEstimator {
public:
    GroupEstimator(const floor::Geometry& g, const SirConfig& c) : g_(g), c_(c) {}
    void estimate(const SirCloud& cloud, int best, double best_w, bool log_weights, Estimate& out) override;
    void reset() override { shown_group_ = -1; }

private:
    floor::Geometry g_;
    const SirConfig& c_;
    int shown_group_ = -1;  // the label group the estimate came from
};

}  // namespace niw::track::sir_detail
