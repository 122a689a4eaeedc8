// The SIR filter's loop (niw/track/sir.hpp, seed Algorithm 1): read the frame, propagate
// the cloud by the motion model, weigh each particle by its prior and the observation
// model, report the estimator's feet, resample. The parts are in sir_*.cpp.
#include "niw/track/sir.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sir_parts_impl.hpp"

namespace niw::track {

using namespace sir_detail;

struct SirTracker::Parts {
    Sole sole;
    std::unique_ptr<SirMotion> motion;
    std::unique_ptr<SirObservation> observation;
    std::unique_ptr<SimilarityObservation> similarity;  // S, reported as the estimate's likelihood
    std::unique_ptr<SirResampler> resampler;
    std::unique_ptr<SirEstimator> estimator;
};

SirTracker::SirTracker(const floor::Geometry& g, const SirConfig& c, const InitialPose& init)
    : SirTracker(g, c, parts_of(c), init)
{
}

SirTracker::SirTracker(const floor::Geometry& g, const SirConfig& c, const SirParts& parts, const InitialPose& init)
    : g_(g), config_(c), parts_(parts), init_(init), p_(std::make_unique<Parts>())
{
    rng_.reseed(c.seed);
    if (!g.valid()) throw std::invalid_argument("SirTracker: invalid floor geometry");
    if (const char* why = validate(c, parts)) throw std::invalid_argument(std::string("SirTracker: ") + why);
    const bool gait = parts.motion == SirParts::Motion::gait, tiles = parts.observation == SirParts::Observation::tiles;
    const bool aux = gait || c.rolling_sole || tiles;
    cloud_.allocate(c.particles, aux);
    frame_.allocate(g, aux);
    Parts& p = *p_;
    p.sole.prepare(config_);
    if (gait) p.motion = std::make_unique<GaitMotion>(g_, config_, init_, p.sole, rng_);
    else p.motion = std::make_unique<SeedMotion>(g_, config_, init_, rng_);
    p.similarity = std::make_unique<SimilarityObservation>(g_, config_, p.sole);
    if (tiles) p.observation = std::make_unique<TileObservation>(g_, config_, p.sole);
    switch (parts.resampler) {
    case SirParts::Resampler::multinomial: p.resampler = std::make_unique<MultinomialResampler>(rng_); break;
    case SirParts::Resampler::systematic: p.resampler = std::make_unique<SystematicResampler>(config_, rng_); break;
    case SirParts::Resampler::grouped: p.resampler = std::make_unique<GroupedResampler>(config_, rng_); break;
    }
    switch (parts.estimator) {
    case SirParts::Estimator::map: p.estimator = std::make_unique<MapEstimator>(); break;
    case SirParts::Estimator::mean: p.estimator = std::make_unique<MeanEstimator>(g_, config_); break;
    case SirParts::Estimator::groups: p.estimator = std::make_unique<GroupEstimator>(g_, config_); break;
    }
}

SirTracker::~SirTracker() = default;

void SirTracker::reset()
{
    rng_.reseed(config_.seed);
    cloud_.x.setZero();
    std::fill(cloud_.beta.begin(), cloud_.beta.end(), 0);
    estimate_ = Estimate{};
    started_ = false;
    restarted_ = false;
    empty_s_ = 0.0;
    last_t_ = 0.0;
    if (cloud_.has_aux()) cloud_.aux.setZero(), cloud_.correction.setZero(), std::fill(cloud_.group.begin(), cloud_.group.end(), 0);
    frame_.reset();
    p_->motion->reset();
    p_->estimator->reset();
}

void SirTracker::start(std::span<const float> frame)
{
    (void)frame;  // (read into frame_)
    p_->motion->start(cloud_, frame_, restarted_);
    p_->estimator->reset();
    cloud_.w.setConstant(config_.log_weights ? 0.0 : 1.0);
    started_ = true;
    since_start_s_ = 0.0;
}

FrameStatus SirTracker::update(double t_s, std::span<const float> frame)
{
    if (frame.size() != static_cast<std::size_t>(g_.sensors())) return FrameStatus::bad_width;
    if (!std::isfinite(t_s)) return FrameStatus::not_finite;
    if (!frame_.read(config_, frame)) return FrameStatus::not_finite;
    const double total = frame_.total_n;
    if ((started_ || restarted_) && !(t_s > last_t_)) return FrameStatus::time_backwards;
    const bool gait = parts_.motion == SirParts::Motion::gait;
    frame_.dt = started_ ? t_s - last_t_ : config_.default_dt_s;
    if (parts_.observation == SirParts::Observation::tiles || gait) frame_.prepare_tiles(g_, config_, frame);
    // The walker is on the floor: start_force_n in all, or (gait motion, start_tile_n > 0)
    // that much on one tile: a walker's first toes.
    bool loaded = total >= config_.start_force_n;
    if (gait && config_.start_tile_n > 0.0)
        for (int t = 0; t < g_.tiles() && !loaded; ++t) loaded = frame_.tile_obs(0, t) >= config_.start_tile_n;
    frame_.loaded = loaded;
    if (started_ && config_.restart_after_s > 0.0) {
        empty_s_ = !loaded ? empty_s_ + (t_s - last_t_) : 0.0;
        if (empty_s_ >= config_.restart_after_s) {  // the walker has left: start afresh
            started_ = false;
            restarted_ = true;
            empty_s_ = 0.0;
        }
    }
    if (!started_ && restarted_) last_t_ = t_s;
    const double dt = started_ ? t_s - last_t_ : config_.default_dt_s;
    if (cloud_.has_aux()) cloud_.correction.setZero();
    if (!started_) {
        if (!loaded) return FrameStatus::waiting;
        start(frame);
    } else {
        since_start_s_ += dt;
        frame_.empty_floor = !loaded;
        if (gait) {
            // A long gap (missing frames) is walked through in steps of at most
            // max_step_dt default_dt_s, the frame's landing proposal in the last one only.
            const int steps = std::max(1, static_cast<int>(std::ceil(dt / (config_.max_step_dt * config_.default_dt_s))));
            for (int k = 0; k < steps; ++k) {
                frame_.proposals_on = k == steps - 1;
                p_->motion->propagate(cloud_, frame_, dt / steps);
            }
        } else {
            p_->motion->propagate(cloud_, frame_, dt);
        }
    }
    last_t_ = t_s;
    frame_.body_n = config_.body_weight_n > 0.0 ? config_.body_weight_n : std::max(0.0, total);
    frame_.prepare_similarity();

    int best = 0;
    double best_w = -std::numeric_limits<double>::infinity(), best_s = 0.0;
    weigh(best, best_w, best_s);
    Estimate& e = estimate_;
    for (int foot = 0; foot < 2; ++foot) {
        FootEstimate& f = e.feet[static_cast<std::size_t>(foot)];
        const int o = foot * kFootRows;
        f.x_m = cloud_.x(o + 0, best);
        f.y_m = cloud_.x(o + 1, best);
        f.theta_rad = wrap_angle(cloud_.x(o + 2, best));
        f.contact = (cloud_.beta[static_cast<std::size_t>(best)] >> foot) & 1u;
    }
    if (p_->observation) best_s = p_->similarity->score(cloud_, frame_, best);
    p_->estimator->estimate(cloud_, best, best_w, config_.log_weights, e);
    e.likelihood = best_s;
    e.tracking = true;

    SirResampler& resampler = *p_->resampler;
    if (resampler.every_frame() && !config_.log_weights) {
        resampler.resample(cloud_);
        return FrameStatus::ok;
    }
    // Normalise to the largest weight, then resample (the seed's way every frame, or when
    // the effective sample size is low).
    const bool usable = std::isfinite(best_w) && (config_.log_weights || best_w > 0.0);
    const int n = config_.particles;
    double sum = 0.0, squares = 0.0;
    for (int p = 0; p < n; ++p) {
        double v = 1.0;
        if (usable) v = config_.log_weights ? cloud_.expw(p) : cloud_.w(p) / best_w;
        if (config_.log_weights) cloud_.w(p) = usable ? cloud_.w(p) - best_w : 0.0;
        else cloud_.w(p) = v;
        sum += v;
        squares += v * v;
        cloud_.cumulative(p) = sum;
    }
    if (resampler.every_frame()) {
        for (int p = 0; p < n; ++p) cloud_.w(p) = config_.log_weights ? cloud_.expw(p) : cloud_.w(p);
        resampler.resample(cloud_);
    } else if (sum * sum < config_.ess_fraction * n * squares) {
        resampler.resample(cloud_);
        p_->motion->after_resample(cloud_);
    }
    return FrameStatus::ok;
}

// Each particle's weight: its prior times the observation's score (as logarithms with
// log weights; accumulated over frames when the resampler does not resample every frame).
void SirTracker::weigh(int& best, double& best_w, double& best_s)
{
    const bool keep = !p_->resampler->every_frame();
    const bool gait = parts_.motion == SirParts::Motion::gait;
    const SirMotion& motion = *p_->motion;
    // With the gait motion the likelihood is tempered for anneal_s after a (re)start,
    // rising linearly from anneal_from: the cloud stays wide while the first frames come in.
    double power = p_->observation ? config_.tile_power : config_.likelihood_power;
    if (gait && config_.anneal_s > 0.0)
        power *= std::min(1.0, config_.anneal_from + (1.0 - config_.anneal_from) * since_start_s_ / config_.anneal_s);
    // The model's errors are alike from one frame to the next: frames closer than
    // error_time_s count for their share of it (the same evidence per second at any rate).
    if (gait && config_.error_time_s > 0.0) power *= std::min(1.0, frame_.dt / config_.error_time_s);
    // A frame that reads (next to) nothing tells nothing with the gait motion: the walker is
    // off the floor or the sensors dropped out; the walking cycle goes on unweighed.
    if (gait && !frame_.loaded) power = 0.0;
    Eigen::VectorXd& w = cloud_.w;
    const bool with_correction = cloud_.has_aux();
    if (const SirObservation* obs = p_->observation.get()) {
        for (int p = 0; p < config_.particles; ++p) {
            // The tile likelihood is a logarithm already (S of the MAP particle is reported).
            const double l = obs->score(cloud_, frame_, p);
            if (config_.log_weights)
                w(p) = (keep ? w(p) : 0.0) + cloud_.correction(p) + motion.log_prior(cloud_, p) + power * l;
            else
                w(p) = (keep ? w(p) : 1.0) * std::exp(motion.log_prior(cloud_, p)) * std::exp(power * l);
            if (w(p) > best_w) best_w = w(p), best = p;
        }
    } else {
        const SimilarityObservation& sim = *p_->similarity;
        for (int p = 0; p < config_.particles; ++p) {
            const double s = sim.score(cloud_, frame_, p);
            if (config_.log_weights)
                w(p) = (keep ? w(p) : 0.0) + (with_correction ? cloud_.correction(p) : 0.0) + motion.log_prior(cloud_, p) +
                       config_.likelihood_power * std::log(std::max(s, std::numeric_limits<double>::min()));
            else
                w(p) = (keep ? w(p) : 1.0) * std::exp(motion.log_prior(cloud_, p)) *
                       (config_.likelihood_power == 1.0 ? s : std::pow(s, config_.likelihood_power));  // 3.2
            if (w(p) > best_w) best_w = w(p), best = p, best_s = s;
        }
    }
    // With log weights, each particle's weight relative to the largest, once (the estimate,
    // the effective sample size and the resampling use it).
    const bool usable = std::isfinite(best_w) && (config_.log_weights || best_w > 0.0);
    if (config_.log_weights)
        for (int p = 0; p < config_.particles; ++p) cloud_.expw(p) = usable ? std::exp(w(p) - best_w) : 1.0;
}

}  // namespace niw::track
