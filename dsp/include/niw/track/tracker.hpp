// The trackers' common face (seed section 3): force frames in, the two feet out, a causal
// estimate every frame and, for the trackers that have one, a fixed-lag smoothed estimate
// delayed by its lag. The seed's SIR filter (sir.hpp), its improved configuration and the
// stance tracker (stance.hpp) are named configurations behind it, so `niw track` and
// [niw/feet] pick one by name and every ablation is one setting of one of them.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string_view>

#include "niw/floor/geometry.hpp"

namespace niw::track {

struct FootEstimate {
    double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
    bool contact = false;
};

struct Estimate {
    std::array<FootEstimate, 2> feet;  // 0 left, 1 right
    double likelihood = 0.0;           // the filter's own score of the estimate
    bool tracking = false;             // false until the first frame with force
};

enum class FrameStatus { ok, waiting, bad_width, not_finite, time_backwards };
const char* describe(FrameStatus s);

// The named configurations: the seed's filter exactly as Table 3.2 gives it, the SIR filter
// with the improvements of sir.hpp, and the stance tracker (the default).
enum class TrackerKind { stance, seed, improved };
const char* tracker_name(TrackerKind k);
bool parse_tracker(std::string_view name, TrackerKind& out);

class FeetTracker {
public:
    virtual ~FeetTracker() = default;
    // One frame (g.sensors() values, docs/formats.md order) at time t_s; allocates nothing.
    virtual FrameStatus update(double t_s, std::span<const float> frame) = 0;
    virtual const Estimate& estimate() const = 0;
    // The estimate of the frame `lag` behind the last one, with what came since; smoothed()
    // is false until `lag` frames have come, and always for trackers without a smoother.
    virtual bool smoothed(Estimate& out, double& t_s) const
    {
        (void)out, (void)t_s;
        return false;
    }
    virtual double lag_s() const { return 0.0; }
    virtual void reset() = 0;
};

struct TrackerOptions {
    int particles = 0;         // SIR filters: 0 their default
    std::uint64_t seed = 1;    // SIR filters' random seed
    double rate_hz = 20.0;     // the first frame's step (SIR) before times are known
    double lag_s = -1.0;       // stance tracker: smoother lag, < 0 its default
};

// Throws std::invalid_argument for a bad geometry or option.
std::unique_ptr<FeetTracker> make_tracker(TrackerKind kind, const floor::Geometry& g, const TrackerOptions& o);

}  // namespace niw::track
