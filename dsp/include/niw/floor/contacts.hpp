// Contact points with persistent ids (seed sections 1 and 2.2.1): the loaded tiles are
// grouped into contacts (a foot may rest on up to four tiles, a 2 x 2 block), each a
// punctual source at its pressure centroid with its net force; contacts are matched to
// the previous frame's by gated nearest-neighbour assignment, so an id persists while its
// contact stays on the floor. A new contact gets a new id; ids are never reused within a
// run (they stay below 2^24, exact as Pd floats); a contact missing for up to
// `max_missing_frames` frames keeps its id when it comes back.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "niw/floor/features.hpp"
#include "niw/floor/geometry.hpp"

namespace niw::floor {

struct Contact {
    uint32_t id = 0;
    Point position;        // pressure centroid
    double force_n = 0.0;
    int tiles = 0;         // how many tiles carry it
};

struct ContactConfig {
    double tile_threshold_n = 20.0;  // a tile carrying less is not part of any contact
    double gate_m = 0.35;            // farthest a contact may move between frames and keep its id
    int max_missing_frames = 2;      // frames a contact may vanish and keep its id
};

const char* validate(const ContactConfig& config);  // why it is refused, or nullptr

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

private:
    Geometry geometry_;
    ContactConfig config_;
    uint32_t next_id_ = 1;
    // Implementation state (preallocated at construction); the implementer may change it.
    std::vector<Contact> live_;
    std::vector<Contact> scratch_;
    std::vector<int> missing_;
    std::vector<int> labels_;
    std::vector<int> work_;
};

}  // namespace niw::floor
