// Contacts as cursors, and the pivot of seed section 2.2.1: "when the user first lifts a
// foot ... the foot that remains in contact with the floor will then be constrained to its
// current position until the end of the gesture sequence ... if the user was instead
// walking or stepping ... the pivot would be released almost immediately". Here a contact
// becomes the pivot when it has stayed still (within still_m of where it settled) for
// dwell_s and has been the only contact on the floor for alone_s (the gestural foot raised
// in anticipation). It is released as soon as it lifts (its id leaves the floor) or moves
// beyond still_m: walking resumes. A walker's stance foot stays still for about 0.7 s at
// 105 steps/min, so the default dwell of 1 s sets no pivot while walking; the bezel and
// sliding paradigms' "standing still for a short period" is that dwell.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "niw/util/params.hpp"

namespace niw::gesture {

// One contact point of a frame (docs/formats.md, the floor: t,id,x,y,force): a cursor.
struct Cursor {
    std::uint32_t id = 0;
    double x_m = 0.0, y_m = 0.0, force_n = 0.0;
};

struct PivotConfig {
    double dwell_s = 1.0;      // still this long (a walker's stance is shorter)
    double alone_s = 0.15;     // and the only contact on the floor this long
    double still_m = 0.04;     // "still": within this distance of where it settled
    double radius_m = 0.25;    // the pivot area around it (the bezel's circle)
    double min_force_n = 30.0; // lighter contacts are ignored (a toe brushing the floor)
};
// The settings as data (niw/util/params.hpp), in the order [niw/pivot]'s status lists them.
inline constexpr params::Table<PivotConfig, 5> kPivotParams{{
    {.name = "dwell_s", .pd = "dwell", .cli = "--dwell", .unit = "s", .lo = 0,
     .desc = "how long a foot must stay still to become the pivot", .real = &PivotConfig::dwell_s, .arg = 1},
    {.name = "alone_s", .pd = "alone", .cli = "--alone", .unit = "s", .lo = 0,
     .desc = "and how long it must have been the only contact on the floor", .real = &PivotConfig::alone_s},
    {.name = "still_m", .pd = "still", .cli = "--still", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "still: within this distance of where it settled (beyond it the pivot is released)",
     .real = &PivotConfig::still_m},
    {.name = "radius_m", .pd = "radius", .cli = "--radius", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the pivot area's radius around it", .real = &PivotConfig::radius_m, .arg = 2},
    {.name = "min_force_n", .pd = "force", .cli = "--min-force", .unit = "N", .lo = 0,
     .desc = "contacts lighter than this are ignored (a toe brushing the floor)", .real = &PivotConfig::min_force_n},
}};
static_assert(params::well_formed(kPivotParams));
// Why a configuration is refused, or nullptr.
inline const char* validate(const PivotConfig& c) { return params::validate<kPivotParams>(c); }

struct Pivot {
    bool active = false;
    std::uint32_t id = 0;        // the pivot's contact
    double x_m = 0.0, y_m = 0.0; // where it settled
    double since_s = 0.0;        // when it was established
};

class PivotDetector {
public:
    // Up to max_contacts contacts per frame are followed; the memory is reserved here.
    explicit PivotDetector(const PivotConfig& c = {}, int max_contacts = 16);
    void configure(const PivotConfig& c);  // throws std::invalid_argument if bad

    // One frame at time t_s (after the previous frame's). Allocates nothing.
    const Pivot& update(double t_s, std::span<const Cursor> contacts);
    const Pivot& pivot() const { return pivot_; }
    const PivotConfig& config() const { return config_; }
    void reset();

    // The last frame's gesture foot: the heaviest contact other than the pivot (nullptr
    // without a pivot or without another contact).
    const Cursor* gesture_contact() const { return gesture_ >= 0 ? &current_[static_cast<std::size_t>(gesture_)] : nullptr; }

private:
    struct Track {
        std::uint32_t id = 0;
        double anchor_x = 0.0, anchor_y = 0.0;  // where it settled
        double still_since = 0.0;
    };
    PivotConfig config_;
    std::vector<Track> tracks_, next_;
    std::vector<Cursor> current_;
    int max_contacts_;
    Pivot pivot_;
    int gesture_ = -1;
    double alone_since_ = -1.0;  // < 0: not alone
    std::uint32_t alone_id_ = 0;
};

}  // namespace niw::gesture
