#include "niw/floor/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace niw::floor {

namespace {

constexpr uint32_t kIdLimit = 1u << 24;  // ids stay exact as Pd floats
constexpr double kInfeasible = 1e12;     // an assignment cost no gated pair reaches
constexpr int kExactMax = 8;             // larger components are grouped greedily
constexpr long kNodeBudget = 20000;      // search nodes per component before settling

double distance(Point a, Point b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

}  // namespace

ContactTracker::ContactTracker(const Geometry& g, const ContactConfig& config) : geometry_(g), config_(config)
{
    if (!g.valid()) throw std::invalid_argument("invalid floor geometry");
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    const auto tiles = static_cast<std::size_t>(g.tiles());
    // Every measured contact holds at least one tile of its own, so at most `tiles` are
    // measured at once; as many again may be missing (the oldest give way beyond that).
    tracks_.reserve(2 * tiles);
    live_.reserve(2 * tiles);
    force_.assign(tiles, 0.0);
    centroid_.assign(tiles, Point{});
    owner_.assign(tiles, -1);
    last_centroid_.assign(tiles, Point{});
    last_loaded_.assign(tiles, 0);
    free_.reserve(tiles);
    component_.reserve(tiles);
    mark_.assign(tiles, 0);
    new_groups_.reserve(tiles);
    cand_.reserve(2 * tiles);
    near_.reserve(2 * tiles);
    choice_.assign(tiles, 0);
    best_choice_.assign(tiles, 0);
    constexpr auto m = static_cast<std::size_t>(kAssignMax + 1);
    cost_.assign(m * m, 0.0);
    u_.assign(m, 0.0);
    v_.assign(m, 0.0);
    minv_.assign(m, 0.0);
    p_.assign(m, 0);
    way_.assign(m, 0);
    used_.assign(m, 0);
    tileless_.reserve(2 * tiles);
    match_.reserve(tiles);
}

void ContactTracker::configure(const ContactConfig& config)
{
    if (const char* why = validate(config)) throw std::invalid_argument(why);
    config_ = config;
}

std::span<const Contact> ContactTracker::contacts() const { return live_; }

void ContactTracker::resume_ids(uint32_t next)
{
    if (next == 0 || next >= kIdLimit) throw std::invalid_argument("ids run from 1 to 2^24 - 1");
    next_id_ = next;
}

void ContactTracker::clear()
{
    tracks_.clear();
    live_.clear();
}

double ContactTracker::spread_ss(const Group& g, int tile) const
{
    double f = 0.0, mx = 0.0, my = 0.0;
    const auto add = [&](int t) {
        const double w = force_[static_cast<std::size_t>(t)];
        f += w;
        mx += w * centroid_[static_cast<std::size_t>(t)].x_m;
        my += w * centroid_[static_cast<std::size_t>(t)].y_m;
    };
    for (int j = 0; j < g.n; ++j) add(g.tiles[static_cast<std::size_t>(j)]);
    if (tile >= 0) add(tile);
    if (!(f > 0.0)) return 0.0;
    mx /= f;
    my /= f;
    double ss = 0.0;
    const auto acc = [&](int t) {
        const Point c = centroid_[static_cast<std::size_t>(t)];
        ss += force_[static_cast<std::size_t>(t)] * ((c.x_m - mx) * (c.x_m - mx) + (c.y_m - my) * (c.y_m - my));
    };
    for (int j = 0; j < g.n; ++j) acc(g.tiles[static_cast<std::size_t>(j)]);
    if (tile >= 0) acc(tile);
    return ss;
}

// A foot in stance stays where it landed: the tiles it loads all come within its first
// moments (heel strike to foot flat), and later only the toes may reach a tile, ahead of
// the pressure's roll from heel to toe. A tile loaded beside an older contact elsewhere
// (behind it, or beside a foot standing still) is another foot landing.
bool ContactTracker::may_grow(const Track& tr, int tile) const
{
    if (tr.age < config_.grow_frames) return true;
    const Point c = centroid_[static_cast<std::size_t>(tile)];
    const double rx = tr.position.x_m - tr.origin.x_m, ry = tr.position.y_m - tr.origin.y_m;
    constexpr double kRolled_m = 0.03;  // clearly rolling, not swaying
    if (std::hypot(rx, ry) < kRolled_m) return false;
    return (c.x_m - tr.position.x_m) * rx + (c.y_m - tr.position.y_m) * ry > 0.0;
}

bool ContactTracker::fits(const Group& g, int tile) const
{
    if (g.track >= 0 && !may_grow(tracks_[static_cast<std::size_t>(g.track)], tile)) return false;
    // A new group near a contact that lost its tiles may be that foot back (a dropout).
    const double radius = g.track >= 0 || !near_.empty() ? config_.foot_radius_m : config_.birth_radius_m;
    return one_foot(g, tile, radius);
}

bool ContactTracker::one_foot(const Group& g, int tile, double radius) const
{
    if (g.n >= 4) return false;
    const int cols = geometry_.cols;
    const int r = tile / cols, c = tile % cols;
    const Point p = centroid_[static_cast<std::size_t>(tile)];
    double f = force_[static_cast<std::size_t>(tile)];
    for (int j = 0; j < g.n; ++j) {
        const int t = g.tiles[static_cast<std::size_t>(j)];
        // Pairwise neighbours in rows and columns: the group stays inside a 2 x 2 block.
        if (std::abs(t / cols - r) > 1 || std::abs(t % cols - c) > 1) return false;
        if (distance(centroid_[static_cast<std::size_t>(t)], p) > config_.foot_m) return false;
        f += force_[static_cast<std::size_t>(t)];
    }
    return spread_ss(g, tile) <= radius * radius * f;
}

bool ContactTracker::bounded(const Group& g) const
{
    Group prefix;
    for (int j = 0; j < g.n; ++j) {
        const int t = g.tiles[static_cast<std::size_t>(j)];
        if (j > 0 && !fits(prefix, t)) {
            // fits() also bounds each prefix's spread; only the whole group's spread
            // counts, so recheck the failure without it.
            const int cols = geometry_.cols;
            for (int i = 0; i < prefix.n; ++i) {
                const int s = prefix.tiles[static_cast<std::size_t>(i)];
                if (std::abs(s / cols - t / cols) > 1 || std::abs(s % cols - t % cols) > 1) return false;
                if (distance(centroid_[static_cast<std::size_t>(s)], centroid_[static_cast<std::size_t>(t)]) >
                    config_.foot_m)
                    return false;
            }
        }
        prefix.tiles[static_cast<std::size_t>(prefix.n++)] = t;
    }
    double f = 0.0;
    for (int j = 0; j < g.n; ++j) f += force_[static_cast<std::size_t>(g.tiles[static_cast<std::size_t>(j)])];
    return spread_ss(g, -1) <= config_.foot_radius_m * config_.foot_radius_m * f;
}

void ContactTracker::release_handovers()
{
    // A foot lifting off while the other foot's toes press the same tile (turning on the
    // spot): the tile's load never drops below the threshold, so it would stay with the
    // lifting foot's contact, which would then follow the other foot's toes. The sign: the
    // contact is almost gone (a small part of its peak) and its tile's centroid jumps
    // towards the other foot's contact beside it (from one foot's toes to the other's;
    // a foot rolling or unloading moves it by millimetres a frame). Such a tile goes to
    // that contact if one foot could carry them together; the lifting contact, left
    // without tiles, goes as a missing one does.
    constexpr double kLifting = 0.15;  // of its peak: the contact is lifting off
    // A tile's centroid moving farther in one frame; the noise on it goes as 1 / force
    // (a few cm at 20 N with the sensors' noise), hence the second term.
    constexpr double kJump_m = 0.02, kJumpNoise_Nm = 0.7;
    constexpr double kToward = 0.5;    // cosine of the jump's angle to the other contact
    for (Track& tr : tracks_) {
        tr.load_n = 0.0;
        for (int j = 0; j < tr.n_tiles; ++j)
            tr.load_n += force_[static_cast<std::size_t>(tr.tiles[static_cast<std::size_t>(j)])];
    }
    const auto lifting = [&](const Track& tr) { return tr.load_n < kLifting * tr.peak_n; };
    const int rows = geometry_.rows, cols = geometry_.cols;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        Track& tr = tracks_[k];
        if (tr.n_tiles == 0 || !lifting(tr)) continue;
        int n = 0;
        for (int j = 0; j < tr.n_tiles; ++j) {
            const int t = tr.tiles[static_cast<std::size_t>(j)];
            const auto T = static_cast<std::size_t>(t);
            const Point now = centroid_[T], was = last_centroid_[T];
            const double jump = distance(now, was);
            int to = -1;
            if (last_loaded_[T] && jump > std::max(kJump_m, kJumpNoise_Nm / force_[T])) {
                // The contact beside it, not lifting itself, that the tile moved towards
                // and that would spread least with it.
                double best = 0.0;
                const int r = t / cols, c = t % cols;
                for (int dr = -1; dr <= 1; ++dr)
                    for (int dc = -1; dc <= 1; ++dc) {
                        const int rr = r + dr, cc = c + dc;
                        if (rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
                        const int o = owner_[static_cast<std::size_t>(rr * cols + cc)];
                        if (o < 0 || o == static_cast<int>(k) || o == to) continue;
                        const Track& other = tracks_[static_cast<std::size_t>(o)];
                        if (lifting(other) || other.load_n <= tr.load_n) continue;
                        const Point at = other.position;
                        const double toward =
                            (now.x_m - was.x_m) * (at.x_m - was.x_m) + (now.y_m - was.y_m) * (at.y_m - was.y_m);
                        if (!(toward > kToward * jump * distance(at, was))) continue;
                        // Not a newly loaded tile (no foot landing), so no may_grow().
                        Group g;
                        g.n = other.n_tiles;
                        g.tiles = other.tiles;
                        if (!one_foot(g, t, config_.foot_radius_m)) continue;
                        const double inc = spread_ss(g, t) - spread_ss(g, -1);
                        if (to < 0 || inc < best) {
                            to = o;
                            best = inc;
                        }
                    }
            }
            if (to < 0) {
                tr.tiles[static_cast<std::size_t>(n++)] = t;
                continue;
            }
            Track& other = tracks_[static_cast<std::size_t>(to)];
            other.tiles[static_cast<std::size_t>(other.n_tiles++)] = t;
            other.load_n += force_[T];
            owner_[T] = to;
        }
        tr.n_tiles = n;
    }
}

void ContactTracker::release_overreach()
{
    // A contact whose tiles no longer look like one foot (two feet that were taken as one
    // when the second landed beside the first, then drew apart): the tile farthest from
    // where the contact was goes back to the pool and may become a contact of its own.
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        Track& tr = tracks_[k];
        while (tr.n_tiles > 1) {
            Group g;
            g.n = tr.n_tiles;
            g.tiles = tr.tiles;
            if (bounded(g)) break;
            int worst = 0;
            double far = -1.0;
            for (int j = 0; j < tr.n_tiles; ++j) {
                const double d = distance(centroid_[static_cast<std::size_t>(tr.tiles[static_cast<std::size_t>(j)])],
                                          tr.position);
                if (d > far) {
                    far = d;
                    worst = j;
                }
            }
            owner_[static_cast<std::size_t>(tr.tiles[static_cast<std::size_t>(worst)])] = -1;
            tr.tiles[static_cast<std::size_t>(worst)] = tr.tiles[static_cast<std::size_t>(tr.n_tiles - 1)];
            --tr.n_tiles;
        }
    }
}

// The cost of a grouping: each group's force-weighted spread over the single-foot bound
// (at most 1 for any group that fits), plus for each new contact the cost of its birth: 1,
// or less when a contact that lost its tiles is near enough to be the same one coming
// back (a foot that slid, a one-frame dropout). So a tile joins a neighbour when that
// spreads it less than a new contact costs, and a foot across tiles is one contact.
double ContactTracker::birth(const Group& g, bool lower_bound) const
{
    if (near_.empty()) return 1.0;
    Point at;
    double slack = 0.0;
    if (lower_bound) {
        // The group's centroid lies within foot_m of each of its tiles' centroids.
        at = centroid_[static_cast<std::size_t>(g.tiles[0])];
        slack = config_.foot_m;
    } else {
        double f = 0.0, mx = 0.0, my = 0.0;
        for (int j = 0; j < g.n; ++j) {
            const auto t = static_cast<std::size_t>(g.tiles[static_cast<std::size_t>(j)]);
            f += force_[t];
            mx += force_[t] * centroid_[t].x_m;
            my += force_[t] * centroid_[t].y_m;
        }
        at = {mx / f, my / f};
    }
    double d = HUGE_VAL;
    for (const Point p : near_) d = std::min(d, distance(at, p));
    return std::clamp((d - slack) / config_.gate_m, 0.0, 1.0);
}

double ContactTracker::leaf_cost() const
{
    const double r2 = config_.foot_radius_m * config_.foot_radius_m;
    double cost = 0.0;
    for (std::size_t c = 0; c < cand_.size(); ++c) {
        const Group& g = cand_[c];
        if (g.n > 1) {
            double f = 0.0;
            for (int j = 0; j < g.n; ++j) f += force_[static_cast<std::size_t>(g.tiles[static_cast<std::size_t>(j)])];
            cost += spread_ss(g, -1) / (f * r2);
        }
        if (static_cast<int>(c) >= seeds_) cost += birth(g, false);
    }
    return cost;
}

void ContactTracker::search(int depth)
{
    ++nodes_;
    if (found_) {
        double bound = 0.0;
        for (std::size_t c = static_cast<std::size_t>(seeds_); c < cand_.size(); ++c) bound += birth(cand_[c], true);
        if (bound >= best_cost_) return;
        if (nodes_ > kNodeBudget) return;
    }
    if (depth == static_cast<int>(component_.size())) {
        const double cost = leaf_cost();
        if (!found_ || cost < best_cost_) {
            found_ = true;
            best_cost_ = cost;
            std::copy(choice_.begin(), choice_.begin() + depth, best_choice_.begin());
        }
        return;
    }
    const int tile = component_[static_cast<std::size_t>(depth)];
    const int groups = static_cast<int>(cand_.size());
    for (int c = 0; c < groups; ++c) {
        Group& g = cand_[static_cast<std::size_t>(c)];
        if (!fits(g, tile)) continue;
        g.tiles[static_cast<std::size_t>(g.n++)] = tile;
        choice_[static_cast<std::size_t>(depth)] = c;
        search(depth + 1);
        --cand_[static_cast<std::size_t>(c)].n;
    }
    Group fresh;
    fresh.n = 1;
    fresh.tiles[0] = tile;
    cand_.push_back(fresh);
    choice_[static_cast<std::size_t>(depth)] = groups;
    search(depth + 1);
    cand_.pop_back();
}

void ContactTracker::group_free_tiles()
{
    const int rows = geometry_.rows, cols = geometry_.cols;
    free_.clear();
    for (std::size_t t = 0; t < force_.size(); ++t) {
        mark_[t] = force_[t] > 0.0 && owner_[t] < 0;
        if (mark_[t]) free_.push_back(static_cast<int>(t));
    }
    new_groups_.clear();
    for (const int start : free_) {
        if (!mark_[static_cast<std::size_t>(start)]) continue;
        // One 8-connected component of free tiles (component_ doubles as the queue).
        component_.clear();
        component_.push_back(start);
        mark_[static_cast<std::size_t>(start)] = 0;
        for (std::size_t head = 0; head < component_.size(); ++head) {
            const int t = component_[head], r = t / cols, c = t % cols;
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc) {
                    const int rr = r + dr, cc = c + dc;
                    if (rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
                    const auto n = static_cast<std::size_t>(rr * cols + cc);
                    if (mark_[n]) {
                        mark_[n] = 0;
                        component_.push_back(static_cast<int>(n));
                    }
                }
        }
        // Heaviest first: they settle the groups early and the search prunes sooner.
        for (std::size_t i = 1; i < component_.size(); ++i)
            for (std::size_t j = i; j > 0 && force_[static_cast<std::size_t>(component_[j])] >
                                                 force_[static_cast<std::size_t>(component_[j - 1])];
                 --j)
                std::swap(component_[j], component_[j - 1]);

        // The contacts around it, which its tiles may join.
        cand_.clear();
        for (const int t : component_) {
            const int r = t / cols, c = t % cols;
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc) {
                    const int rr = r + dr, cc = c + dc;
                    if (rr < 0 || cc < 0 || rr >= rows || cc >= cols) continue;
                    const int k = owner_[static_cast<std::size_t>(rr * cols + cc)];
                    if (k < 0) continue;
                    bool seen = false;
                    for (const Group& g : cand_) seen = seen || g.track == k;
                    if (seen) continue;
                    Group g;
                    g.n = tracks_[static_cast<std::size_t>(k)].n_tiles;
                    g.tiles = tracks_[static_cast<std::size_t>(k)].tiles;
                    g.track = k;
                    cand_.push_back(g);
                }
        }
        seeds_ = static_cast<int>(cand_.size());
        // Contacts that have lost their tiles and could come back here (see birth()).
        near_.clear();
        for (const Track& tr : tracks_) {
            if (tr.n_tiles > 0 || tr.missing > config_.max_missing_frames) continue;
            for (const int t : component_)
                if (distance(centroid_[static_cast<std::size_t>(t)], tr.position) <= config_.gate_m + config_.foot_m) {
                    near_.push_back(tr.position);
                    break;
                }
        }

        const int k = static_cast<int>(component_.size());
        if (k <= kExactMax) {
            nodes_ = 0;
            found_ = false;
            search(0);
        } else {
            // Too many free tiles at once for the exact search (a body lying down): each
            // tile, heaviest first, joins the group it spreads least, or opens one.
            for (int i = 0; i < k; ++i) {
                const int tile = component_[static_cast<std::size_t>(i)];
                int best = -1;
                double best_inc = 0.0;
                for (std::size_t c = 0; c < cand_.size(); ++c) {
                    Group& g = cand_[c];
                    if (!fits(g, tile)) continue;
                    const double inc = spread_ss(g, tile) - spread_ss(g, -1);
                    if (best < 0 || inc < best_inc) {
                        best = static_cast<int>(c);
                        best_inc = inc;
                    }
                }
                if (best < 0) {
                    Group fresh;
                    cand_.push_back(fresh);
                    best = static_cast<int>(cand_.size()) - 1;
                }
                Group& g = cand_[static_cast<std::size_t>(best)];
                g.tiles[static_cast<std::size_t>(g.n++)] = tile;
                best_choice_[static_cast<std::size_t>(i)] = best;
            }
            cand_.resize(static_cast<std::size_t>(seeds_));
        }

        // Apply the best assignment: seeds take their tiles, the rest are new groups.
        for (int i = 0; i < k; ++i) {
            const int tile = component_[static_cast<std::size_t>(i)];
            const int c = best_choice_[static_cast<std::size_t>(i)];
            if (c < seeds_) {
                Track& tr = tracks_[static_cast<std::size_t>(cand_[static_cast<std::size_t>(c)].track)];
                tr.tiles[static_cast<std::size_t>(tr.n_tiles++)] = tile;
                owner_[static_cast<std::size_t>(tile)] = cand_[static_cast<std::size_t>(c)].track;
            } else {
                while (static_cast<int>(cand_.size()) <= c) cand_.push_back(Group{});
                Group& g = cand_[static_cast<std::size_t>(c)];
                g.tiles[static_cast<std::size_t>(g.n++)] = tile;
            }
        }
        for (std::size_t c = static_cast<std::size_t>(seeds_); c < cand_.size(); ++c)
            if (cand_[c].n > 0) new_groups_.push_back(cand_[c]);
    }
}

void ContactTracker::hungarian(int n)
{
    // Kuhn-Munkres with potentials, O(n^3), on the 1-based square matrix cost_; leaves in
    // p_[j] the row assigned to column j.
    const auto at = [&](int i, int j) -> double& {
        return cost_[static_cast<std::size_t>(i) * (kAssignMax + 1) + static_cast<std::size_t>(j)];
    };
    const auto N = static_cast<std::size_t>(n + 1);
    std::fill(u_.begin(), u_.begin() + static_cast<long>(N), 0.0);
    std::fill(v_.begin(), v_.begin() + static_cast<long>(N), 0.0);
    std::fill(p_.begin(), p_.begin() + static_cast<long>(N), 0);
    std::fill(way_.begin(), way_.begin() + static_cast<long>(N), 0);
    for (int i = 1; i <= n; ++i) {
        p_[0] = i;
        int j0 = 0;
        std::fill(minv_.begin(), minv_.begin() + static_cast<long>(N), HUGE_VAL);
        std::fill(used_.begin(), used_.begin() + static_cast<long>(N), uint8_t{0});
        do {
            used_[static_cast<std::size_t>(j0)] = 1;
            const int i0 = p_[static_cast<std::size_t>(j0)];
            double delta = HUGE_VAL;
            int j1 = 0;
            for (int j = 1; j <= n; ++j) {
                const auto J = static_cast<std::size_t>(j);
                if (used_[J]) continue;
                const double cur = at(i0, j) - u_[static_cast<std::size_t>(i0)] - v_[J];
                if (cur < minv_[J]) {
                    minv_[J] = cur;
                    way_[J] = j0;
                }
                if (minv_[J] < delta) {
                    delta = minv_[J];
                    j1 = j;
                }
            }
            for (int j = 0; j <= n; ++j) {
                const auto J = static_cast<std::size_t>(j);
                if (used_[J]) {
                    u_[static_cast<std::size_t>(p_[J])] += delta;
                    v_[J] -= delta;
                } else {
                    minv_[J] -= delta;
                }
            }
            j0 = j1;
        } while (p_[static_cast<std::size_t>(j0)] != 0);
        do {
            const int j1 = way_[static_cast<std::size_t>(j0)];
            p_[static_cast<std::size_t>(j0)] = p_[static_cast<std::size_t>(j1)];
            j0 = j1;
        } while (j0 != 0);
    }
}

void ContactTracker::associate()
{
    tileless_.clear();
    for (std::size_t k = 0; k < tracks_.size(); ++k)
        if (tracks_[k].n_tiles == 0 && tracks_[k].missing <= config_.max_missing_frames)
            tileless_.push_back(static_cast<int>(k));
    const int m = static_cast<int>(new_groups_.size()), n = static_cast<int>(tileless_.size());
    match_.assign(static_cast<std::size_t>(m), -1);

    // Each new group's force and centroid (the force-weighted mean of its tiles').
    const auto centroid_of = [&](const int* tiles, int count, double& f) {
        double mx = 0.0, my = 0.0;
        f = 0.0;
        for (int j = 0; j < count; ++j) {
            const auto t = static_cast<std::size_t>(tiles[j]);
            f += force_[t];
            mx += force_[t] * centroid_[t].x_m;
            my += force_[t] * centroid_[t].y_m;
        }
        return Point{mx / f, my / f};
    };
    const auto group_at = [&](int i) {
        double f;
        const Group& g = new_groups_[static_cast<std::size_t>(i)];
        return centroid_of(g.tiles.data(), g.n, f);
    };
    const auto dist = [&](int i, int j) {
        return distance(group_at(i), tracks_[static_cast<std::size_t>(tileless_[static_cast<std::size_t>(j)])].position);
    };

    if (m > 0 && n > 0 && m + n <= kAssignMax) {
        // Rows: groups, then one "unmatched" row per track; columns: tracks, then one
        // "unmatched" column per group. Leaving a pair unmatched costs half a gate on each
        // side, so any pair within the gate is better matched than not.
        const int N = m + n;
        const double half = config_.gate_m / 2.0;
        const auto at = [&](int i, int j) -> double& {
            return cost_[static_cast<std::size_t>(i) * (kAssignMax + 1) + static_cast<std::size_t>(j)];
        };
        for (int i = 1; i <= N; ++i)
            for (int j = 1; j <= N; ++j) {
                double c;
                if (i <= m && j <= n) {
                    const double d = dist(i - 1, j - 1);
                    c = d <= config_.gate_m ? d : kInfeasible;
                } else if (i <= m) {
                    c = j - n == i ? half : kInfeasible;
                } else if (j <= n) {
                    c = i - m == j ? half : kInfeasible;
                } else {
                    c = 0.0;
                }
                at(i, j) = c;
            }
        hungarian(N);
        for (int j = 1; j <= n; ++j) {
            const int i = p_[static_cast<std::size_t>(j)];
            if (i >= 1 && i <= m && at(i, j) < kInfeasible)
                match_[static_cast<std::size_t>(i - 1)] = tileless_[static_cast<std::size_t>(j - 1)];
        }
    } else if (m > 0 && n > 0) {
        // Many at once (not a floor of feet): closest gated pairs first.
        for (;;) {
            int bi = -1, bj = -1;
            double bd = config_.gate_m;
            for (int i = 0; i < m; ++i) {
                if (match_[static_cast<std::size_t>(i)] >= 0) continue;
                for (int j = 0; j < n; ++j) {
                    const int k = tileless_[static_cast<std::size_t>(j)];
                    if (k < 0) continue;
                    const double d = dist(i, j);
                    if (d <= bd) {
                        bd = d;
                        bi = i;
                        bj = j;
                    }
                }
            }
            if (bi < 0) break;
            match_[static_cast<std::size_t>(bi)] = tileless_[static_cast<std::size_t>(bj)];
            tileless_[static_cast<std::size_t>(bj)] = -1;
        }
    }

    for (int i = 0; i < m; ++i) {
        const int k = match_[static_cast<std::size_t>(i)];
        if (k < 0) continue;
        const Group& g = new_groups_[static_cast<std::size_t>(i)];
        Track& tr = tracks_[static_cast<std::size_t>(k)];
        tr.n_tiles = g.n;
        tr.tiles = g.tiles;
    }
    // Measured tracks take their tiles' force and centroid; the others age, and go.
    std::size_t keep = 0;
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        Track& tr = tracks_[k];
        if (tr.n_tiles > 0) {
            tr.position = centroid_of(tr.tiles.data(), tr.n_tiles, tr.force_n);
            tr.missing = 0;
            tr.peak_n = std::max(tr.peak_n, tr.force_n);
            if (tr.age < 1000000) ++tr.age;
        } else {
            ++tr.missing;
        }
        if (tr.n_tiles > 0 || tr.missing <= config_.max_missing_frames) tracks_[keep++] = tr;
    }
    tracks_.resize(keep);
    for (int i = 0; i < m; ++i) {
        if (match_[static_cast<std::size_t>(i)] >= 0) continue;
        const Group& g = new_groups_[static_cast<std::size_t>(i)];
        Track& tr = tracks_[static_cast<std::size_t>(add_track())];
        tr.n_tiles = g.n;
        tr.tiles = g.tiles;
        tr.position = centroid_of(g.tiles.data(), g.n, tr.force_n);
        tr.origin = tr.position;
        tr.peak_n = tr.force_n;
        tr.missing = 0;
        tr.age = 0;
    }
}

int ContactTracker::add_track()
{
    if (tracks_.size() == tracks_.capacity()) {
        // Full (only with very many contacts missing at once): the longest-missing goes.
        std::size_t oldest = tracks_.size();
        for (std::size_t k = 0; k < tracks_.size(); ++k)
            if (tracks_[k].n_tiles == 0 && (oldest == tracks_.size() || tracks_[k].missing > tracks_[oldest].missing))
                oldest = k;
        tracks_.erase(tracks_.begin() + static_cast<long>(oldest));
    }
    // Past 2^24 ids (months of continuous use) the count starts again at 1, passing over
    // the ids still held (a chair leg that has stood there since the start).
    const auto held = [&](uint32_t id) {
        for (const Track& t : tracks_)
            if (t.id == id) return true;
        return false;
    };
    while (held(next_id_)) next_id_ = next_id_ + 1 >= kIdLimit ? 1 : next_id_ + 1;
    Track tr;
    tr.id = next_id_;
    next_id_ = next_id_ + 1 >= kIdLimit ? 1 : next_id_ + 1;
    tracks_.push_back(tr);
    return static_cast<int>(tracks_.size()) - 1;
}

void ContactTracker::publish()
{
    live_.clear();
    for (const Track& tr : tracks_) {
        if (tr.n_tiles > 0) {
            live_.push_back(Contact{tr.id, tr.position, tr.force_n, tr.n_tiles, 0});
        } else if (config_.hold_missing) {
            live_.push_back(Contact{tr.id, tr.position, 0.0, 0, tr.missing});
        }
    }
}

std::span<const Contact> ContactTracker::update(const Features& features)
{
    if (features.tiles.size() != force_.size())
        throw std::invalid_argument("ContactTracker::update: features not sized for the geometry");
    const double threshold = config_.tile_threshold_n;
    for (std::size_t t = 0; t < force_.size(); ++t) {
        const TileLoad& tl = features.tiles[t];
        const bool on = std::isfinite(tl.force_n) && tl.force_n >= threshold && std::isfinite(tl.centroid.x_m) &&
                        std::isfinite(tl.centroid.y_m);
        force_[t] = on ? tl.force_n : 0.0;
        centroid_[t] = tl.centroid;
        owner_[t] = -1;
    }
    // A tile stays with the contact that carried it last frame while it stays loaded.
    for (std::size_t k = 0; k < tracks_.size(); ++k) {
        Track& tr = tracks_[k];
        int n = 0;
        if (tr.missing == 0)
            for (int j = 0; j < tr.n_tiles; ++j) {
                const auto t = static_cast<std::size_t>(tr.tiles[static_cast<std::size_t>(j)]);
                if (force_[t] > 0.0 && owner_[t] < 0) {
                    tr.tiles[static_cast<std::size_t>(n++)] = static_cast<int>(t);
                    owner_[t] = static_cast<int>(k);
                }
            }
        tr.n_tiles = n;
    }
    release_handovers();
    release_overreach();
    group_free_tiles();
    associate();
    publish();
    for (std::size_t t = 0; t < force_.size(); ++t) {
        last_loaded_[t] = force_[t] > 0.0;
        last_centroid_[t] = centroid_[t];
    }
    return live_;
}

}  // namespace niw::floor
