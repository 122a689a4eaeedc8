// The aggregator's merge of several data servers' contacts (seed section 1: data servers
// on a cluster, each serving part of the floor, and the aggregator elsewhere): one set of
// contacts with one id each, whichever server saw it. A foot on the tiles of two servers is
// one contact in each; contacts of different servers within merge_m of each other are
// merged into one at their force-weighted centroid with their summed force, which by each
// tile's equilibrium is exactly the contact a single server of the whole floor would see.
// Ids: a merged contact keeps the id it had (through any of its servers' ids), or takes
// that of the last frame's merged contact within gate_m (a foot walking from one server's
// tiles onto another's), or a new one; ids are never reused and stay below 2^24.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "niw/floor/contacts.hpp"
#include "niw/util/params.hpp"

namespace niw::floor {

struct MergeConfig {
    int sources = 2;        // data servers
    double merge_m = 0.25;  // contacts of different servers closer than this may be one foot,
    double foot_radius_m = 0.09;  // if their force-weighted spread (rms) is at most this (one
                                  // foot's pressure spread: ContactConfig's bound), and they
                                  // were not two merged contacts already
    double young_s = 0.35;  // a new part joins an existing contact only this soon after it
                            // landed (a foot's toes reach the next tiles as it rolls; later
                            // a contact beside it is the other foot)
    double gate_m = 0.35;   // farthest a merged contact may move between frames and keep its id
    double stale_s = 0.1;   // a server's contacts older than this (it went quiet) are dropped
    int max_contacts = 64;  // per server
};
// The settings as data (niw/util/params.hpp), in the order [niw/merge]'s status lists them.
inline constexpr params::Table<MergeConfig, 7> kMergeParams{{
    {.name = "sources", .unit = "servers", .kind = params::Kind::integer, .lo = 1, .hi = 64,
     .desc = "the number of data servers (fixed when the merger is made)", .integer = &MergeConfig::sources,
     .arg = 1},
    {.name = "merge_m", .pd = "distance", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "contacts of different servers closer than this may be one foot", .real = &MergeConfig::merge_m},
    {.name = "foot_radius_m", .pd = "spread", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "if their force-weighted spread (rms) is at most this", .real = &MergeConfig::foot_radius_m},
    {.name = "young_s", .pd = "young", .unit = "s", .lo = 0,
     .desc = "a new part joins an existing contact only this soon after it landed", .real = &MergeConfig::young_s},
    {.name = "gate_m", .pd = "reach", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the farthest a merged contact may move between frames and keep its id", .real = &MergeConfig::gate_m},
    {.name = "stale_s", .pd = "stale", .unit = "s", .lo = 0, .lo_open = true,
     .desc = "a server quiet this long is left out until it returns", .change = params::Change::rebuild,
     .real = &MergeConfig::stale_s},
    {.name = "max_contacts", .unit = "contacts", .kind = params::Kind::integer, .lo = 1, .hi = 4096,
     .desc = "per server and frame (fixed when the merger is made)", .integer = &MergeConfig::max_contacts},
}};
static_assert(params::well_formed(kMergeParams));
// Why a configuration is refused, or nullptr.
inline const char* validate(const MergeConfig& c) { return params::validate<kMergeParams>(c); }

class ContactMerger {
public:
    explicit ContactMerger(const MergeConfig& c = {});  // throws std::invalid_argument

    // Server `source`'s contacts of its frame at t_s (its ids, its positions). Allocates
    // nothing. Throws std::out_of_range for a bad source index.
    void update(int source, double t_s, std::span<const Contact> contacts);
    // The merged contacts as of t_s (servers quiet for more than stale_s left out).
    std::span<const Contact> merged(double t_s);
    uint32_t next_id() const { return next_id_; }
    const MergeConfig& config() const { return config_; }
    // New distances and times (the same sources and max_contacts: std::invalid_argument
    // otherwise, or for a bad value); the contacts and ids go on. Allocates nothing.
    void configure(const MergeConfig& c);
    void clear();

private:
    struct Entry {
        Contact c;            // the server's contact
        uint32_t global = 0;  // the merged id it had last time (0: none yet)
    };
    struct Source {
        std::vector<Entry> entries;
        double t = -1e300;
    };
    int find(int i);
    MergeConfig config_;
    std::vector<Source> sources_;
    std::vector<Entry*> live_mut_;
    std::vector<int> parent_;
    std::vector<Contact> out_, previous_;
    std::vector<uint32_t> taken_;
    struct Birth {
        uint32_t id;
        double t;
    };
    std::vector<Birth> births_, births_next_;  // when each merged contact landed
    double birth_of(uint32_t id, double t) const;
    uint32_t next_id_ = 1;
};

}  // namespace niw::floor
