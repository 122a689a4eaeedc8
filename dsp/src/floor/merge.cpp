#include "niw/floor/merge.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace niw::floor {

namespace {
constexpr uint32_t kMaxId = 16777215;  // 2^24 - 1: exact as a Pd float
double dist(const Point& a, const Point& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }
}  // namespace

ContactMerger::ContactMerger(const MergeConfig& c) : config_(c)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    const auto n = static_cast<std::size_t>(c.sources * c.max_contacts);
    sources_.resize(static_cast<std::size_t>(c.sources));
    for (Source& s : sources_) s.entries.reserve(static_cast<std::size_t>(c.max_contacts));
    live_mut_.reserve(n);
    parent_.reserve(n);
    out_.reserve(n);
    previous_.reserve(n);
    taken_.reserve(n);
    births_.reserve(n);
    births_next_.reserve(n);
}

void ContactMerger::configure(const MergeConfig& c)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    if (c.sources != config_.sources || c.max_contacts != config_.max_contacts)
        throw std::invalid_argument("merge: the number of servers and contacts per server are fixed at creation");
    config_ = c;
}

double ContactMerger::birth_of(uint32_t id, double t) const
{
    for (const Birth& b : births_)
        if (b.id == id) return b.t;
    return t;
}

void ContactMerger::clear()
{
    for (Source& s : sources_) s.entries.clear(), s.t = -1e300;
    out_.clear();
    previous_.clear();
    births_.clear();
}

void ContactMerger::update(int source, double t, std::span<const Contact> contacts)
{
    if (source < 0 || source >= config_.sources) throw std::out_of_range("merge: no such data server");
    Source& s = sources_[static_cast<std::size_t>(source)];
    // keep each contact's merged id from its last frame (same server id)
    std::size_t n = 0;
    for (const Contact& c : contacts) {
        if (static_cast<int>(n) == config_.max_contacts) break;
        uint32_t global = 0;
        for (const Entry& e : s.entries)
            if (e.c.id == c.id) global = e.global;
        if (n < s.entries.size()) s.entries[n] = {c, global};
        else s.entries.push_back({c, global});
        ++n;
    }
    s.entries.resize(n);
    s.t = t;
}

int ContactMerger::find(int i)
{
    while (parent_[static_cast<std::size_t>(i)] != i) i = parent_[static_cast<std::size_t>(i)] = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(i)])];
    return i;
}

std::span<const Contact> ContactMerger::merged(double t)
{
    // the live contacts of every server heard from lately
    live_mut_.clear();
    std::vector<int>& par = parent_;
    par.clear();
    int first_of[65] = {};
    for (std::size_t s = 0; s < sources_.size(); ++s) {
        first_of[s] = static_cast<int>(live_mut_.size());
        if (t - sources_[s].t > config_.stale_s) continue;
        for (Entry& e : sources_[s].entries) live_mut_.push_back(&e);
    }
    first_of[sources_.size()] = static_cast<int>(live_mut_.size());
    const int n = static_cast<int>(live_mut_.size());
    for (int i = 0; i < n; ++i) par.push_back(i);
    const auto source_of = [&](int i) {
        int s = 0;
        while (first_of[s + 1] <= i) ++s;
        return s;
    };
    // different servers' contacts close together, within one foot's pressure spread, and
    // not already two: one foot
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const Entry& a = *live_mut_[i];
            const Entry& b = *live_mut_[j];
            if (source_of(i) == source_of(j) || find(i) == find(j)) continue;
            const double d = dist(a.c.position, b.c.position), f = a.c.force_n + b.c.force_n;
            const double spread = f > 0.0 ? std::sqrt(a.c.force_n * b.c.force_n) / f * d : 0.0;
            if (d >= config_.merge_m || spread > config_.foot_radius_m) continue;
            if (a.global && b.global && a.global != b.global) continue;
            const uint32_t g = a.global ? a.global : b.global;
            if ((a.global == 0) != (b.global == 0) && t - birth_of(g, t) > config_.young_s) continue;
            par[static_cast<std::size_t>(find(i))] = find(j);
        }
    // one merged contact per cluster, its id kept, followed or new
    previous_.swap(out_);
    out_.clear();
    taken_.clear();
    births_next_.clear();
    for (int r = 0; r < n; ++r) {
        if (find(r) != r) continue;
        Contact m;
        double fx = 0.0, fy = 0.0, f = 0.0;
        uint32_t id = 0;
        for (int i = 0; i < n; ++i) {
            if (find(i) != r) continue;
            const Contact& c = live_mut_[i]->c;
            fx += c.force_n * c.position.x_m, fy += c.force_n * c.position.y_m, f += c.force_n;
            m.tiles += c.tiles;
            const uint32_t g = live_mut_[i]->global;
            if (g && (id == 0 || g < id) && std::find(taken_.begin(), taken_.end(), g) == taken_.end()) id = g;
        }
        if (f > 0.0) m.position = {fx / f, fy / f};
        else m.position = live_mut_[r]->c.position;
        m.force_n = f;
        if (id == 0) {
            double best = config_.gate_m;
            for (const Contact& p : previous_)
                if (std::find(taken_.begin(), taken_.end(), p.id) == taken_.end() && dist(p.position, m.position) < best)
                    best = dist(p.position, m.position), id = p.id;
        }
        if (id == 0) {
            id = next_id_;
            if (next_id_ < kMaxId) ++next_id_;
        }
        m.id = id;
        taken_.push_back(id);
        births_next_.push_back({id, birth_of(id, t)});
        for (int i = 0; i < n; ++i)
            if (find(i) == r) live_mut_[i]->global = id;
        out_.push_back(m);
    }
    std::sort(out_.begin(), out_.end(), [](const Contact& a, const Contact& b) { return a.id < b.id; });
    births_.swap(births_next_);
    return out_;
}

}  // namespace niw::floor
