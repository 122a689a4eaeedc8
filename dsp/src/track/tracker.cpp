// The named tracker configurations behind niw/track/tracker.hpp.
#include "niw/track/tracker.hpp"

#include <stdexcept>

#include "niw/track/sir.hpp"
#include "niw/track/stance.hpp"

namespace niw::track {

const char* tracker_name(TrackerKind k)
{
    switch (k) {
    case TrackerKind::stance: return "stance";
    case TrackerKind::seed: return "seed";
    case TrackerKind::improved: return "improved";
    }
    return "?";
}

bool parse_tracker(std::string_view name, TrackerKind& out)
{
    for (TrackerKind k : {TrackerKind::stance, TrackerKind::seed, TrackerKind::improved})
        if (name == tracker_name(k)) {
            out = k;
            return true;
        }
    return false;
}

std::unique_ptr<FeetTracker> make_tracker(TrackerKind kind, const floor::Geometry& g, const TrackerOptions& o)
{
    if (!(o.rate_hz > 0)) throw std::invalid_argument("rate: must be more than 0 Hz");
    if (kind == TrackerKind::stance) {
        StanceConfig c;
        if (o.lag_s >= 0) c.lag_s = o.lag_s;
        return std::make_unique<StanceTracker>(g, c);
    }
    SirConfig c = kind == TrackerKind::improved ? SirConfig::improved() : SirConfig{};
    if (o.particles > 0) c.particles = o.particles;
    c.seed = o.seed;
    c.default_dt_s = 1.0 / o.rate_hz;
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    return std::make_unique<SirTracker>(g, c);
}

}  // namespace niw::track
