#include "niw/gesture/pivot.hpp"

#include <cmath>
#include <stdexcept>

namespace niw::gesture {

PivotDetector::PivotDetector(const PivotConfig& c, int max_contacts) : max_contacts_(max_contacts)
{
    if (max_contacts < 1) throw std::invalid_argument("pivot: at least one contact");
    configure(c);
    tracks_.reserve(static_cast<std::size_t>(max_contacts));
    next_.reserve(static_cast<std::size_t>(max_contacts));
    current_.reserve(static_cast<std::size_t>(max_contacts));
}

void PivotDetector::configure(const PivotConfig& c)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    config_ = c;
}

void PivotDetector::reset()
{
    tracks_.clear();
    current_.clear();
    pivot_ = {};
    gesture_ = -1;
    alone_since_ = -1.0;
}

const Pivot& PivotDetector::update(double t, std::span<const Cursor> contacts)
{
    // The frame's contacts heavy enough to count, at most max_contacts_.
    current_.clear();
    for (const Cursor& c : contacts)
        if (c.force_n >= config_.min_force_n && std::isfinite(c.x_m) && std::isfinite(c.y_m) &&
            static_cast<int>(current_.size()) < max_contacts_)
            current_.push_back(c);

    // Each contact's stillness: it settles where it is first seen, and again wherever it
    // has moved beyond still_m.
    next_.clear();
    for (const Cursor& c : current_) {
        Track tr{c.id, c.x_m, c.y_m, t};
        for (const Track& old : tracks_)
            if (old.id == c.id && std::hypot(c.x_m - old.anchor_x, c.y_m - old.anchor_y) <= config_.still_m) {
                tr = old;
                break;
            }
        next_.push_back(tr);
    }
    tracks_.swap(next_);

    // Alone on the floor: since when, and which contact.
    if (current_.size() == 1) {
        if (alone_since_ < 0.0 || alone_id_ != current_[0].id) alone_since_ = t, alone_id_ = current_[0].id;
    } else {
        alone_since_ = -1.0;
    }

    // Release: the pivot lifted, or moved (walking resumes).
    if (pivot_.active) {
        bool kept = false;
        for (const Track& tr : tracks_)
            if (tr.id == pivot_.id && std::hypot(tr.anchor_x - pivot_.x_m, tr.anchor_y - pivot_.y_m) <= config_.still_m)
                kept = true;
        if (!kept) pivot_.active = false;
    }
    // Establish: the only contact, still for dwell_s, alone for alone_s.
    if (!pivot_.active && alone_since_ >= 0.0 && t - alone_since_ >= config_.alone_s - 1e-9) {
        const Track& tr = tracks_[0];
        if (t - tr.still_since >= config_.dwell_s - 1e-9) pivot_ = {true, tr.id, tr.anchor_x, tr.anchor_y, t};
    }

    // The gesture foot: the heaviest other contact.
    gesture_ = -1;
    if (pivot_.active)
        for (std::size_t k = 0; k < current_.size(); ++k)
            if (current_[k].id != pivot_.id &&
                (gesture_ < 0 || current_[k].force_n > current_[static_cast<std::size_t>(gesture_)].force_n))
                gesture_ = static_cast<int>(k);
    return pivot_;
}

}  // namespace niw::gesture
