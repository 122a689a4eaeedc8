// Contact points with persistent ids (seed sections 1 and 2.2.1): the loaded tiles are
// grouped into contacts (a foot may rest on up to four tiles, a 2 x 2 block), each a
// punctual source at its pressure centroid with its net force; contacts are matched to
// the previous frame's by gated nearest-neighbour assignment, so an id persists while its
// contact stays on the floor. A new contact gets a new id; ids are never reused within a
// run (they stay below 2^24, exact as Pd floats); a contact missing for up to
// `max_missing_frames` frames keeps its id when it comes back.
//
// The group's centroid is the force-weighted mean of its tiles' centroids, which by each
// tile's equilibrium is the pressure centroid of everything the group carries. Grouping
// uses two bounds that hold for any one foot: its tiles' centroids lie inside its
// footprint (no two farther apart than `foot_m`), and by the law of total variance their
// force-weighted spread is at most the foot's own pressure spread (`foot_radius_m`). A
// tile stays with the contact that loaded it (a foot on the floor does not jump), a newly
// loaded tile joins a neighbouring contact if the bounds still hold, and the rest form the
// fewest new contacts that satisfy them; those are matched to the contacts that lost their
// tiles by an optimal gated assignment (Hungarian algorithm). A tile of a contact that is
// lifting off (a small part of its peak force) goes to the contact beside it when its
// centroid jumps towards that one: the other foot's toes took it over (turning on the spot).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "niw/floor/features.hpp"
#include "niw/floor/geometry.hpp"
#include "niw/util/params.hpp"

namespace niw::floor {

struct Contact {
    uint32_t id = 0;
    Point position;        // pressure centroid
    double force_n = 0.0;
    int tiles = 0;         // how many tiles carry it
    int missing_frames = 0;  // 0: measured this frame; > 0 only with hold_missing
};

struct ContactConfig {
    double tile_threshold_n = 20.0;  // a tile carrying less is not part of any contact
    double gate_m = 0.35;            // farthest a contact may move between frames and keep its id
    int max_missing_frames = 2;      // frames a contact may vanish and keep its id
    double foot_m = 0.25;            // farthest apart two tile centroids of one contact may be
    double foot_radius_m = 0.09;     // largest force-weighted spread (rms) of one contact's tiles
    double birth_radius_m = 0.05;    // the same for tiles loaded together with no contact near:
                                     // two feet put down at once side by side are two contacts
    int grow_frames = 30;            // frames after its landing a contact may take new tiles
                                     // anywhere; later only ahead of its roll (the toes)
    bool hold_missing = false;       // report a missing contact (force 0, at its last position)
                                     // until it is dropped, so that its id stays alive
};

// The settings as data (niw/util/params.hpp), in the order [niw/contacts]' status lists
// them: validate(), the object's methods and `niw contacts`' options come from here.
inline constexpr params::Table<ContactConfig, 8> kContactParams{{
    {.name = "tile_threshold_n", .pd = "threshold", .cli = "--threshold", .unit = "N", .lo = 0, .lo_open = true,
     .desc = "a tile carrying less is part of no contact", .real = &ContactConfig::tile_threshold_n},
    {.name = "gate_m", .pd = "reach", .cli = "--gate-m", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the farthest a contact may move between frames and keep its id", .real = &ContactConfig::gate_m},
    {.name = "max_missing_frames", .pd = "missing", .cli = "--max-missing", .unit = "frames",
     .kind = params::Kind::integer, .lo = 0, .hi = 1000,
     .desc = "frames a contact may vanish and come back with its id", .integer = &ContactConfig::max_missing_frames},
    {.name = "foot_m", .pd = "foot", .cli = "--foot", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the farthest apart two tile centroids of one foot can be", .real = &ContactConfig::foot_m},
    {.name = "foot_radius_m", .pd = "spread", .cli = "--spread", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the largest force-weighted spread (rms) of one foot's tiles", .real = &ContactConfig::foot_radius_m},
    {.name = "hold_missing", .pd = "hold", .cli = "--hold", .kind = params::Kind::flag,
     .desc = "report a missing contact (force 0, at its last place) until it is dropped, so that its id stays "
             "alive",
     .flag = &ContactConfig::hold_missing},
    {.name = "birth_radius_m", .pd = "birth", .cli = "--birth-spread", .unit = "m", .lo = 0, .lo_open = true,
     .desc = "the largest spread of tiles loaded together with no contact near (two feet put down at once side "
             "by side are two contacts)",
     .real = &ContactConfig::birth_radius_m},
    {.name = "grow_frames", .pd = "grow", .cli = "--grow", .unit = "frames", .kind = params::Kind::integer,
     .lo = 0, .hi = 100000,
     .desc = "frames after its landing a contact may take new tiles anywhere; later only ahead of its roll",
     .integer = &ContactConfig::grow_frames},
}};
static_assert(params::well_formed(kContactParams));

// Why a configuration is refused (the first setting kContactParams refuses), or nullptr.
inline const char* validate(const ContactConfig& config) { return params::validate<kContactParams>(config); }

class ContactTracker {
public:
    ContactTracker(const Geometry& g, const ContactConfig& config);

    void configure(const ContactConfig& config);  // throws std::invalid_argument if bad
    const ContactConfig& config() const { return config_; }

    // One frame's features in, the live contacts out (valid until the next update).
    // Allocates nothing after construction.
    std::span<const Contact> update(const Features& features);
    std::span<const Contact> contacts() const;

    // Forgets every contact; ids keep counting up (never reused within a run).
    void clear();
    uint32_t next_id() const { return next_id_; }
    // Continues the numbering at `next` (1 to 2^24 - 1), e.g. where a data server that
    // restarted left off, so that its clients never see an id again. Throws
    // std::invalid_argument outside that range.
    void resume_ids(uint32_t next);

private:
    struct Track {
        uint32_t id = 0;
        Point position;
        double force_n = 0.0;
        int missing = 0;             // frames since last measured
        int n_tiles = 0;             // tiles it carries this frame
        int age = 0;                 // frames since it landed
        double peak_n = 0.0;         // the most it has carried
        double load_n = 0.0;         // its tiles' force this frame, before regrouping
        Point origin;                // where it landed
        std::array<int, 4> tiles{};  // a 2 x 2 block at most
    };
    // A set of tiles being built into one contact during the search.
    struct Group {
        int n = 0;
        std::array<int, 4> tiles{};
        int track = -1;  // index into tracks_, or -1 for a new contact
    };

    bool fits(const Group& g, int tile) const;      // one foot could carry g plus tile
    bool one_foot(const Group& g, int tile, double radius) const;  // the bounds alone
    bool may_grow(const Track& tr, int tile) const; // its foot could reach that tile now
    double spread_ss(const Group& g, int tile) const;  // sum of F |c - mean|^2 with tile
    bool bounded(const Group& g) const;             // g itself satisfies the bounds
    void release_handovers();                       // tiles the other foot took over
    void release_overreach();                       // tracks' tiles that broke the bounds
    void group_free_tiles();                        // joins and new groups
    void search(int depth);
    double birth(const Group& g, bool lower_bound) const;  // cost of g as a new contact
    double leaf_cost() const;
    void associate();                               // new groups to tileless tracks
    void hungarian(int n);
    int add_track();
    void publish();

    Geometry geometry_;
    ContactConfig config_;
    uint32_t next_id_ = 1;
    // Implementation state (preallocated at construction); the implementer may change it.
    std::vector<Track> tracks_;       // ordered by id
    std::vector<Contact> live_;       // the published contacts
    std::vector<double> force_;       // per tile, this frame (0 if not loaded)
    std::vector<Point> centroid_;
    std::vector<int> owner_;          // per tile: index into tracks_, or -1
    std::vector<Point> last_centroid_;  // per tile, last frame (valid where last_loaded_)
    std::vector<uint8_t> last_loaded_;
    std::vector<int> free_;           // loaded tiles nobody carries yet
    std::vector<int> component_;      // one 8-connected component of free_
    std::vector<uint8_t> mark_;
    std::vector<Group> new_groups_;   // this frame's new contacts (observations)
    // Search state for one component: candidate groups (the neighbouring tracks' first,
    // then new ones), the current and best assignment of the component's tiles.
    std::vector<Group> cand_;
    std::vector<int> choice_, best_choice_;
    std::vector<Point> near_;         // tracks without tiles near the component
    int seeds_ = 0;
    double best_cost_ = 0.0;
    long nodes_ = 0;
    bool found_ = false;
    // Assignment (square, at most kAssignMax rows): costs, potentials, matching.
    static constexpr int kAssignMax = 16;
    std::vector<double> cost_;
    std::vector<double> u_, v_, minv_;
    std::vector<int> p_, way_;
    std::vector<uint8_t> used_;
    std::vector<int> tileless_;       // indices of tracks without tiles this frame
    std::vector<int> match_;          // per new group: track index or -1
};

}  // namespace niw::floor
