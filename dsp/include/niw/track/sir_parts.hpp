// The parts the SIR particle filter of seed section 3 (Algorithm 1) is assembled from, each
// behind a small interface so that a configuration is a choice of parts and an ablation
// is one part swapped: a motion model (the prior over the state and its propagation, 3.7-
// 3.9), an observation model (H and S of 3.1.1-3.1.2, or a likelihood of the tiles'
// forces), a resampler (3.3) and an estimator (the pose reported each frame). The cloud
// and the prepared frame are shared by all of them; SirTracker (sir.hpp) runs the loop.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "niw/floor/geometry.hpp"
#include "niw/track/tracker.hpp"

namespace niw::track {

struct SirConfig;
struct InitialPose;

// The gait model's generator (xoshiro256**, normals by a ziggurat of 256 layers: one 64-bit
// draw for 99% of them): many times quicker than std::normal_distribution on mt19937_64,
// which the seed's filter keeps (its draws stay as they were).
struct FastRng {
    std::uint64_t s[4] = {};
    const double* zx = nullptr;  // the ziggurat's layers: x_i and f(x_i), 257 each
    const double* zf = nullptr;
    void seed(std::uint64_t v);
    std::uint64_t next()
    {
        const auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
        const std::uint64_t out = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = rotl(s[3], 45);
        return out;
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    double normal()
    {
        const std::uint64_t bits = next();
        const int i = static_cast<int>(bits & 0xff);  // the layer (the low bits: xoshiro256** scrambles them)
        const double x = (static_cast<double>(bits >> 11) * 0x1.0p-52 - 1.0) * zx[i];  // in (-x_i, x_i)
        if ((x < 0.0 ? -x : x) < zx[i + 1]) return x;  // within the layer's rectangle under the curve
        return normal_edge(i, x);
    }
    double normal_edge(int i, double x);  // the wedge or (i = 0) the tail
};

// The seed's filter's generator: mt19937_64, with uniform and normal deviates drawn from it
// as libstdc++'s std::uniform_real_distribution and std::normal_distribution (Marsaglia's
// polar method, in pairs) draw them, the same values, written out: its
// std::generate_canonical takes a long-double logarithm per call, half the seed's filter's
// time.
struct SeedRng {
    std::mt19937_64 engine;
    double saved = 0.0;
    bool have_saved = false;
    void seed(std::uint64_t v)
    {
        engine.seed(v);
        have_saved = false;
    }
    double uniform()  // [0, 1)
    {
        const double u = static_cast<double>(engine()) * 0x1.0p-64;
        return u < 1.0 ? u : 0x1.fffffffffffffp-1;
    }
    double normal()
    {
        if (have_saved) {
            have_saved = false;
            return saved * 1.0 + 0.0;
        }
        double x, y, r2;
        do {
            x = 2.0 * uniform() - 1.0;
            y = 2.0 * uniform() - 1.0;
            r2 = x * x + y * y;
        } while (r2 > 1.0 || r2 == 0.0);
        const double mult = std::sqrt(-2.0 * std::log(r2) / r2);
        saved = x * mult;
        have_saved = true;
        return y * mult * 1.0 + 0.0;
    }
};

// Both generators, shared by the parts: the seed's parts draw from `seed`, the gait
// model's from `fast` (each part draws from the one it always has, so the named
// configurations give the draws they gave).
struct SirRandom {
    SeedRng seed;
    FastRng fast;
    void reseed(std::uint64_t v) { seed.seed(v), fast.seed(v); }
};

// The particle cloud: 18 x N continuous states (per foot [x y th | dx dy dth | dx' dy'
// dth'], left then right), the contact pairs beta (bit 0 left, bit 1 right in contact),
// the weights; with parts that need them, aux rows per particle (the gait model's phases
// and swings, sir_gait_detail.hpp) and the label group. Scratch copies for resampling.
struct SirCloud {
    static constexpr int kFootRows = 9;
    static constexpr int kAuxFoot = 12, kAuxHeading = 2 * kAuxFoot, kAuxRows = kAuxHeading + 3;
    Eigen::Matrix<double, 18, Eigen::Dynamic> x, x_scratch;
    std::vector<std::uint8_t> beta, beta_scratch;
    Eigen::MatrixXd aux, aux_scratch;  // kAuxRows x N, or empty
    std::vector<std::uint8_t> group, group_scratch;
    Eigen::VectorXd w, cumulative;  // w: weights, or their logarithms with log weights
    Eigen::VectorXd expw;           // with log weights: exp(w - the largest), once per frame
    Eigen::VectorXd correction;     // per particle: log prior / proposal of this frame's landings (with aux)

    void allocate(int n, bool with_aux);
    int size() const { return static_cast<int>(x.cols()); }
    bool has_aux() const { return aux.size() > 0; }
    void copy_to_scratch(int to, int from)
    {
        x_scratch.col(to) = x.col(from);
        beta_scratch[static_cast<std::size_t>(to)] = beta[static_cast<std::size_t>(from)];
        if (has_aux())
            aux_scratch.col(to) = aux.col(from), group_scratch[static_cast<std::size_t>(to)] = group[static_cast<std::size_t>(from)];
    }
    void take_scratch()
    {
        x.swap(x_scratch);
        beta.swap(beta_scratch);
        if (has_aux()) aux.swap(aux_scratch), group.swap(group_scratch);
    }
};

// One frame as the parts read it, prepared once (sir_frame.cpp): the readings (negatives and
// those at or below the reading floor as 0) with S's terms for sensors where H predicts
// nothing; with tiles, each tile's net force and moments and their inverse variances, the
// tiles that gained load since the last frame (where feet land), and the body weight.
struct SirFrame {
    Eigen::VectorXd z, zero_term;
    double zero_sum = 0.0;
    double total_n = 0.0;   // the frame's force
    double body_n = 0.0;    // F of S: given, or the frame's force
    double dt = 0.05;       // this frame's step
    bool loaded = false;    // the walker is on the floor
    bool empty_floor = false;  // after the start: this frame carries less than start_force_n
    bool proposals_on = true;  // this step of the motion may use the frame's landings
    // With tiles.
    Eigen::Matrix<double, 5, Eigen::Dynamic> tile_obs;  // F, Mx, My, 1/var F, 1/var M
    Eigen::VectorXd tile_prev_f, gain_cumulative, gain_x, gain_y;
    std::vector<int> gain_tiles;
    int gain_count = 0;
    bool have_prev_tiles = false;
    double body_seen_n = 0.0;  // the largest total force seen
    double body_n_est = 0.0;   // the body weight followed (load prior)
    double load_ref_n = 0.0;   // the most one foot may carry
    double load_lam[2] = {0.0, 0.0};  // the load prior's inverse variances, walking and standing
    std::vector<floor::Point> sensor_pos;

    void allocate(const floor::Geometry& g, bool with_tiles);
    void reset();
    // Reads the frame; false (nothing changed) for a value that is not finite.
    bool read(const SirConfig& c, std::span<const float> frame);
    void prepare_tiles(const floor::Geometry& g, const SirConfig& c, std::span<const float> frame);
    void prepare_similarity();  // zero_term and zero_sum from z
};

// The motion model: where the particles start, how they move between frames, and the
// prior over a state that weighs them.
class SirMotion {
public:
    virtual ~SirMotion() = default;
    virtual void start(SirCloud& cloud, SirFrame& frame, bool restarted) = 0;
    virtual void propagate(SirCloud& cloud, const SirFrame& frame, double dt) = 0;
    virtual double log_prior(const SirCloud& cloud, int p) const = 0;
    virtual void after_resample(SirCloud& cloud) { (void)cloud; }
    virtual void reset() {}
};

// The observation model: how well particle p explains the frame, as a similarity in
// [0, 1] (S of 3.1.2) or, with log_domain(), a log-likelihood.
class SirObservation {
public:
    virtual ~SirObservation() = default;
    virtual bool log_domain() const = 0;
    virtual double score(const SirCloud& cloud, const SirFrame& frame, int p) const = 0;
};

// The resampler: every frame (3.3), or when the effective sample size falls low; the
// weights are normalised to the largest before (exp'd in cloud.expw with log weights).
class SirResampler {
public:
    virtual ~SirResampler() = default;
    virtual bool every_frame() const = 0;  // false: weights accumulate, resample on low ESS
    virtual void resample(SirCloud& cloud) = 0;
};

// The estimator: the feet reported from the weighed cloud (best: the heaviest particle,
// whose pose `out` already holds).
class SirEstimator {
public:
    virtual ~SirEstimator() = default;
    virtual void estimate(const SirCloud& cloud, int best, double best_w, bool log_weights, Estimate& out) = 0;
    virtual void reset() {}
};

// The parts by name. SirConfig's switches name the seed's filter's parts (seed motion,
// similarity, multinomial, MAP) and SirConfig::improved()'s (gait motion, tiles, grouped,
// groups); any one can be swapped for an ablation (`niw track --sir-part`).
struct SirParts {
    enum class Motion { seed, gait } motion = Motion::seed;
    enum class Observation { similarity, tiles } observation = Observation::similarity;
    enum class Resampler { multinomial, systematic, grouped } resampler = Resampler::multinomial;
    enum class Estimator { map, mean, groups } estimator = Estimator::map;
};
SirParts parts_of(const SirConfig& c);  // the parts the config's switches name
const char* validate(const SirConfig& c, const SirParts& parts);  // why refused, or nullptr
// "motion=gait" and the like: false (and why) for an unknown part or name.
bool parse_part(std::string_view assignment, SirParts& parts, const char*& why);
const char* describe(const SirParts& parts, char* buf, std::size_t size);  // "motion=... observation=..."

}  // namespace niw::track
