// The stance tracker (niw/track/stance.hpp): the contact table, the labellings and their
// scores; the estimators are in stance_estimate.cpp.
#include "niw/track/stance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "niw/util/curves.hpp"

namespace niw::track {

namespace {

double dist(floor::Point a, floor::Point b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }
// log(1 / (1 + e^-x)) without overflow.
double log_sigmoid(double x) { return x >= 0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x)); }

// log P(the foot is on its own side): `side` metres towards its side across a heading
// known to sigma_rad, `along` metres ahead or behind the other foot (the logistic's 1.7
// makes it close to the normal's probit).
double log_side(double side, double along, double centre, double sigma_m, double sigma_rad)
{
    const double spread = std::sqrt(sigma_m * sigma_m + along * along * sigma_rad * sigma_rad);
    return log_sigmoid(1.7 * (side - centre) / spread);
}

}  // namespace

const char* validate(const StanceConfig& c)
{
    if (const char* why = floor::validate(c.contacts)) return why;
    if (!(c.start_force_n > 0)) return "start force: must be more than 0 N";
    if (!(c.restart_after_s > 0)) return "restart: must be more than 0 s";
    if (c.hypotheses < 1 || c.hypotheses > 256) return "hypotheses: 1 to 256";
    if (c.merge_stances < 1 || c.merge_stances > 32) return "merge stances: 1 to 32";
    if (!(c.roll_min_m >= 0 && c.roll_full_m > c.roll_min_m && c.roll_max_m > c.roll_full_m))
        return "roll thresholds: 0 <= roll_min < roll_full < roll_max";
    if (!(c.heel_to_mid_m >= 0 && c.heel_to_mid_m < 0.3)) return "heel to midpoint: 0 to 0.3 m";
    if (!(c.split_m > 0 && c.reach_m > c.split_m)) return "split and reach: 0 < split < reach";
    if (!(c.swing_time_s > 0 && c.swing_speed_mps > 0)) return "swing time and speed: more than 0";
    if (!(c.grow_s > 0 && c.grow_s <= 2)) return "grow time: more than 0, at most 2 s";
    if (!(c.jump_m > 0 && c.jump_speed_mps > 0)) return "jump: distance and speed more than 0";
    if (!(c.lag_s >= 0 && c.lag_s <= StanceConfig::max_lag_s)) return "lag: 0 to 2 s";
    return nullptr;
}

StanceTracker::StanceTracker(const floor::Geometry& g, const StanceConfig& c)
    : g_(g), config_(c), features_(g), contacts_(g, c.contacts)
{
    if (!g.valid()) throw std::invalid_argument("stance tracker: bad floor geometry");
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    hyp_.resize(static_cast<std::size_t>(2 * c.hypotheses + 2));
    scratch_.resize(hyp_.size());
    order_.resize(hyp_.size());
    ring_.resize(static_cast<std::size_t>(StanceConfig::max_lag_s * StanceConfig::kMaxRate) + 2);
    reset();
}

void StanceTracker::reset()
{
    contacts_.clear();
    contacts_.configure(config_.contacts);
    for (Stance& s : stances_) s = Stance{};
    next_slot_ = 0;
    hyp_[0] = Hypothesis{};
    n_hyp_ = 1;
    shown_ = 0;
    shown_copy_ = hyp_[0];
    frames_ = 0;
    estimate_ = Estimate{};
    for (int f = 0; f < 2; ++f) {
        estimate_.feet[static_cast<std::size_t>(f)].x_m = g_.width_m() / 2;
        estimate_.feet[static_cast<std::size_t>(f)].y_m = g_.depth_m() / 2 + (f == 0 ? 0.1 : -0.1);
    }
    last_t_ = empty_since_ = swing_mean_s_ = 0;
    walker_since_ = -1e300;
    swings_seen_ = strides_seen_ = 0;
    stride_ratio_ = 0;
    started_ = false;
    empty_ = true;
}

FrameStatus StanceTracker::update(double t_s, std::span<const float> frame)
{
    if (frame.size() != static_cast<std::size_t>(g_.sensors())) return FrameStatus::bad_width;
    if (!std::isfinite(t_s)) return FrameStatus::not_finite;
    for (float v : frame)
        if (!std::isfinite(v)) return FrameStatus::not_finite;
    if (frames_ > 0 && !(t_s > last_t_)) return FrameStatus::time_backwards;
    if (frames_ == 1) {  // the rate is known: the contacts' growing time in frames
        floor::ContactConfig cc = config_.contacts;
        cc.grow_frames = std::max(1, static_cast<int>(std::lround(config_.grow_s / (t_s - last_t_))));
        contacts_.configure(cc);
    }
    floor::compute_features(g_, frame, features_);
    const std::span<const floor::Contact> live = contacts_.update(features_);
    const double total = features_.total_n;

    // A floor empty for long enough: whoever steps on next is a new walker.
    if (total < config_.start_force_n) {
        if (!empty_) empty_ = true, empty_since_ = t_s;
        if (started_ && t_s - empty_since_ >= config_.restart_after_s && walker_since_ < empty_since_) {
            hyp_[0] = Hypothesis{};
            n_hyp_ = 1;
            shown_ = 0;
            shown_copy_ = hyp_[0];
            walker_since_ = t_s;
        }
    } else {
        empty_ = false;
        started_ = true;
    }

    // The stance table: a contact is a stance; one not seen this frame has ended.
    for (Stance& s : stances_) s.live = s.live && s.id != 0 && s.t_end >= last_t_ && frames_ > 0;
    std::array<bool, kStances> seen{};
    for (const floor::Contact& c : live) {
        int slot = -1;
        for (int k = 0; k < kStances; ++k)
            if (stances_[static_cast<std::size_t>(k)].live && stances_[static_cast<std::size_t>(k)].id == c.id) slot = k;
        if (slot < 0) {
            begin_stance(c, t_s);
            slot = (next_slot_ + kStances - 1) % kStances;
            seen[static_cast<std::size_t>(slot)] = true;
            branch(slot);
            continue;
        }
        Stance& s = stances_[static_cast<std::size_t>(slot)];
        if (dist(c.position, s.cop) > std::max(config_.jump_m, config_.jump_speed_mps * (t_s - last_t_))) {
            // The contact extraction hands a lifting foot's last tile to the foot landing
            // beside it (floor/contacts.hpp): its centre of pressure jumps farther in one
            // frame than a foot rolls or slides. The stance ended; the load is a new one.
            s.live = false;
            begin_stance(c, t_s);
            slot = (next_slot_ + kStances - 1) % kStances;
            seen[static_cast<std::size_t>(slot)] = true;
            branch(slot);
            continue;
        }
        seen[static_cast<std::size_t>(slot)] = true;
        s.cop = c.position;
        s.force_n = c.force_n;
        s.t_end = t_s;
        const double d = dist(c.position, s.first);
        if (d > s.roll_m) s.roll_m = d, s.far = c.position;
        if (!s.headed && s.stepped && s.roll_m >= config_.roll_full_m && s.roll_m <= config_.roll_max_m) {
            s.headed = true;  // (a landing from a jump comes down on the toes: not weighed)
            score_heading(slot);
        }
        if (!s.rolled && s.roll_m >= config_.score_roll_m && s.roll_m <= config_.roll_max_m) {
            s.rolled = true;
            score_roll(slot);
        }
    }
    for (int k = 0; k < kStances; ++k)
        if (!seen[static_cast<std::size_t>(k)]) stances_[static_cast<std::size_t>(k)].live = false;
    update_headings();

    // This frame for the smoother, then the causal estimate.
    FrameRecord& r = ring_[static_cast<std::size_t>(frames_ % static_cast<long>(ring_.size()))];
    r.t = t_s;
    r.total_n = total;
    r.n = 0;
    for (int k = 0; k < kStances && r.n < kLivePerFrame; ++k) {
        const Stance& s = stances_[static_cast<std::size_t>(k)];
        if (!s.live) continue;
        r.slot[static_cast<std::size_t>(r.n)] = k;
        r.cop[static_cast<std::size_t>(r.n)] = s.cop;
        r.force[static_cast<std::size_t>(r.n)] = s.force_n;
        ++r.n;
    }
    ++frames_;
    last_t_ = t_s;
    if (!started_) return FrameStatus::waiting;
    fill(hyp_[static_cast<std::size_t>(shown_)], r, false, estimate_);
    shown_copy_ = hyp_[static_cast<std::size_t>(shown_)];
    return FrameStatus::ok;
}

void StanceTracker::begin_stance(const floor::Contact& c, double t)
{
    bool stepped = false;
    for (const Stance& o : stances_) stepped = stepped || (o.live && o.t_start < t);
    Stance& s = stances_[static_cast<std::size_t>(next_slot_)];
    s = Stance{};
    s.id = c.id;
    s.t_start = s.t_end = t;
    s.live = true;
    s.first = s.cop = s.far = c.position;
    s.force_n = c.force_n;
    s.stepped = stepped;
    next_slot_ = (next_slot_ + 1) % kStances;
}

// The previous stance of `foot` under h that ended by `before_t` (not `exclude`), or -1.
int StanceTracker::last_stance_of(const Hypothesis& h, int foot, double before_t, int exclude) const
{
    int best = -1;
    for (int k = 0; k < kStances; ++k) {
        const Stance& s = stances_[static_cast<std::size_t>(k)];
        if (k == exclude || s.id == 0 || h.foot[static_cast<std::size_t>(k)] != foot) continue;
        if (s.t_start < walker_since_ || s.t_end > before_t) continue;
        if (best < 0 || s.t_end > stances_[static_cast<std::size_t>(best)].t_end) best = k;
    }
    return best;
}

// The first stance of `foot` under h beginning after `after_t` and by `until_t`, or -1.
int StanceTracker::next_stance_of(const Hypothesis& h, int foot, double after_t, double until_t) const
{
    int best = -1;
    for (int k = 0; k < kStances; ++k) {
        const Stance& s = stances_[static_cast<std::size_t>(k)];
        if (s.id == 0 || h.foot[static_cast<std::size_t>(k)] != foot) continue;
        if (!(s.t_start > after_t) || s.t_start > until_t) continue;
        if (best < 0 || s.t_start < stances_[static_cast<std::size_t>(best)].t_start) best = k;
    }
    return best;
}

// Each labelling splits in two: the new stance is the left foot's or the right foot's.
void StanceTracker::branch(int slot)
{
    const Stance& s = stances_[static_cast<std::size_t>(slot)];
    const double t = s.t_start;
    n_scratch_ = 0;
    for (int i = 0; i < n_hyp_; ++i) {
        const Hypothesis& h = hyp_[static_cast<std::size_t>(i)];
        for (int f = 0; f < 2; ++f) {
            Hypothesis& c = scratch_[static_cast<std::size_t>(n_scratch_++)];
            c = h;
            c.foot[static_cast<std::size_t>(slot)] = static_cast<std::uint8_t>(f);
            double score = 0;
            int other_live = -1;
            bool same_live = false;
            for (int k = 0; k < kStances; ++k) {
                const Stance& o = stances_[static_cast<std::size_t>(k)];
                if (k == slot || !o.live || o.t_start < walker_since_) continue;
                if (h.foot[static_cast<std::size_t>(k)] == f) {
                    // A foot across a tile edge makes two contacts, heel and toe, close together.
                    const double d = dist(s.first, o.cop), z = d / config_.split_sigma_m;
                    if (!same_live) score += d > config_.split_m ? 2 * config_.log_unreachable : config_.log_split - 0.5 * z * z;
                    same_live = true;
                } else if (other_live < 0 || o.force_n > stances_[static_cast<std::size_t>(other_live)].force_n) {
                    other_live = k;
                }
            }
            const int prev = last_stance_of(h, f, t, slot);
            if (!same_live && prev >= 0) {
                const Stance& p = stances_[static_cast<std::size_t>(prev)];
                const double gap = t - p.t_end;
                if (dist(s.first, p.cop) > config_.swing_slack_m + config_.swing_speed_mps * gap) score += config_.log_unreachable;
            }
            if (!same_live && prev >= 0 && h.psi_known && h.psi_from_labels) {
                // People step forwards more than backwards: a step against the heading the
                // labelling gives the walker (from which foot stands left) is less likely.
                const Stance& p = stances_[static_cast<std::size_t>(prev)];
                const double dx = s.first.x_m - p.cop.x_m, dy = s.first.y_m - p.cop.y_m, d = std::hypot(dx, dy);
                if (d > config_.step_min_m)
                    score += config_.step_weight * std::min(1.0, d / (2 * config_.step_min_m)) *
                             (dx * std::cos(h.psi) + dy * std::sin(h.psi)) / d;
            }
            if (other_live < 0 && !same_live && prev >= 0 && t - stances_[static_cast<std::size_t>(prev)].t_end < 2.0) {
                // Nothing on the floor (a jump, a hop): each foot comes down near where it left.
                const double d = dist(s.first, stances_[static_cast<std::size_t>(prev)].cop) / config_.flight_sigma_m;
                score -= 0.5 * d * d;
            }
            if (other_live >= 0) {
                const Stance& o = stances_[static_cast<std::size_t>(other_live)];
                if (dist(s.first, o.cop) > config_.reach_m) score += config_.log_unreachable;
                // The heading: the labelling's, or for a walker who has just come in over an
                // edge (nothing rolled yet) towards the floor's centre, known less well.
                double psi = h.psi, psi_sigma = config_.psi_heading_sigma_rad;
                bool heading = h.psi_known;
                if (!heading && config_.entry_heading_sigma_rad > 0) {
                    const double ex = std::min(o.first.x_m, g_.width_m() - o.first.x_m);
                    const double ey = std::min(o.first.y_m, g_.depth_m() - o.first.y_m);
                    if (std::min(ex, ey) < config_.entry_edge_m) {
                        psi = std::atan2(g_.depth_m() / 2 - o.first.y_m, g_.width_m() / 2 - o.first.x_m);
                        psi_sigma = config_.entry_heading_sigma_rad;
                        heading = true;
                    }
                }
                if (heading) {
                    const double dx = s.first.x_m - o.cop.x_m, dy = s.first.y_m - o.cop.y_m;
                    const double lat = -dx * std::sin(psi) + dy * std::cos(psi);
                    const double along = dx * std::cos(psi) + dy * std::sin(psi);
                    score += log_side(f == 0 ? lat : -lat, along, config_.side_width_m, config_.side_sigma_m, psi_sigma);
                }
                if (h.last_landed >= 0 && h.foot[static_cast<std::size_t>(h.last_landed)] == f &&
                    !stances_[static_cast<std::size_t>(h.last_landed)].live)
                    score += config_.log_same_foot;
            }
            c.log_score += score;
            c.last_landed = slot;
        }
    }
    prune();
    // The walker's swing time and stride, from the best labelling's step into this stance:
    // how long the foot was in the air, and how far it went of the mirrored step the causal
    // estimate carries a foot towards (walking: about all of it; stopping: half).
    const Hypothesis& best = hyp_[0];
    const int f = best.foot[static_cast<std::size_t>(slot)];
    const int prev = last_stance_of(best, f, t, slot);
    if (prev >= 0) {
        const Stance& p = stances_[static_cast<std::size_t>(prev)];
        const double gap = t - p.t_end;
        if (gap > 0.1 && gap < 1.0) {
            swing_mean_s_ = swings_seen_ == 0 ? gap : 0.8 * swing_mean_s_ + 0.2 * gap;
            ++swings_seen_;
            int other = -1;
            for (int k = 0; k < kStances; ++k) {
                const Stance& o = stances_[static_cast<std::size_t>(k)];
                if (o.live && k != slot && best.foot[static_cast<std::size_t>(k)] != f && o.rolled) other = k;
            }
            if (other >= 0) {
                const Stance& o = stances_[static_cast<std::size_t>(other)];
                const double r = std::max(o.roll_m, 1e-9);
                const double ux = (o.far.x_m - o.first.x_m) / r, uy = (o.far.y_m - o.first.y_m) / r;
                const double qx = o.first.x_m + config_.heel_to_mid_m * ux, qy = o.first.y_m + config_.heel_to_mid_m * uy;
                const double px = p.first.x_m + (p.rolled ? config_.heel_to_mid_m * (p.far.x_m - p.first.x_m) / p.roll_m : 0.0);
                const double py = p.first.y_m + (p.rolled ? config_.heel_to_mid_m * (p.far.y_m - p.first.y_m) / p.roll_m : 0.0);
                const double along = (qx - px) * ux + (qy - py) * uy;
                const double went = (s.first.x_m + config_.heel_to_mid_m * ux - px) * ux + (s.first.y_m + config_.heel_to_mid_m * uy - py) * uy;
                if (along > 0.1) {
                    const double ratio = std::clamp(went / (2 * along), 0.0, 1.3);
                    stride_ratio_ = strides_seen_ == 0 ? ratio : 0.7 * stride_ratio_ + 0.3 * ratio;
                    ++strides_seen_;
                }
            }
        }
    }
}

// A stance whose load has rolled heel to toe shows its foot's heading: the left foot lies
// to the left of the right one across it. Every labelling is weighed by that.
void StanceTracker::score_roll(int slot)
{
    const Stance& s = stances_[static_cast<std::size_t>(slot)];
    const double th = std::atan2(s.far.y_m - s.first.y_m, s.far.x_m - s.first.x_m);
    const double nx = -std::sin(th), ny = std::cos(th);
    n_scratch_ = 0;
    for (int i = 0; i < n_hyp_; ++i) {
        Hypothesis& c = scratch_[static_cast<std::size_t>(n_scratch_++)];
        c = hyp_[static_cast<std::size_t>(i)];
        const int f = c.foot[static_cast<std::size_t>(slot)];
        // The other foot: in stance now (the heaviest), else where it last stood lately.
        int other = -1;
        for (int k = 0; k < kStances; ++k) {
            const Stance& o = stances_[static_cast<std::size_t>(k)];
            if (k == slot || !o.live || c.foot[static_cast<std::size_t>(k)] == f || o.t_start < walker_since_) continue;
            if (other < 0 || o.force_n > stances_[static_cast<std::size_t>(other)].force_n) other = k;
        }
        if (other < 0) {
            other = last_stance_of(c, 1 - f, s.t_end, slot);
            if (other >= 0 && s.t_end - stances_[static_cast<std::size_t>(other)].t_end > config_.swing_time_s * 3) other = -1;
        }
        if (other >= 0) {
            const Stance& o = stances_[static_cast<std::size_t>(other)];
            const floor::Point q = o.rolled ? o.first : o.cop;
            // Both feet's rolls, when the other has rolled too: a heading known better.
            double hx = ny, hy = -nx, sigma = config_.roll_heading_sigma_rad;
            if (o.rolled) {
                const double r = std::hypot(o.far.x_m - o.first.x_m, o.far.y_m - o.first.y_m);
                const double ox = (o.far.x_m - o.first.x_m) / r, oy = (o.far.y_m - o.first.y_m) / r;
                if (ox * hx + oy * hy > 0.5) {
                    const double m = std::hypot(hx + ox, hy + oy);
                    hx = (hx + ox) / m, hy = (hy + oy) / m;
                    sigma /= std::sqrt(2.0);
                }
            }
            const double dx = s.first.x_m - q.x_m, dy = s.first.y_m - q.y_m;
            const double lat = -dx * hy + dy * hx, along = dx * hx + dy * hy;
            c.log_score += log_side(f == 0 ? lat : -lat, along, config_.side_width_m, config_.side_sigma_m, sigma);
        }
        c.psi = th;
        c.psi_known = true;
        c.psi_from_labels = false;
    }
    prune();
}

// Two labellings that agree on every live stance and the last few are one for what follows.
bool StanceTracker::same_recent(const Hypothesis& a, const Hypothesis& b, bool old_only) const
{
    const auto differ = [&](std::size_t k) {
        const Stance& s = stances_[k];
        return s.id != 0 && !(old_only && frames_ > 0 && s.t_start > last_t_) && a.foot[k] != b.foot[k];
    };
    for (int back = 1; back <= config_.merge_stances; ++back)
        if (differ(static_cast<std::size_t>((next_slot_ - back + kStances) % kStances))) return false;
    for (int k = 0; k < kStances; ++k)
        if (stances_[static_cast<std::size_t>(k)].live && differ(static_cast<std::size_t>(k))) return false;
    return true;
}

// A roll's direction against each labelling's heading of the walker, where that heading came
// from the labels (the feet side by side): a mirrored labelling has the walker facing back.
void StanceTracker::score_heading(int slot)
{
    const Stance& s = stances_[static_cast<std::size_t>(slot)];
    const double th = std::atan2(s.far.y_m - s.first.y_m, s.far.x_m - s.first.x_m);
    n_scratch_ = 0;
    for (int i = 0; i < n_hyp_; ++i) {
        Hypothesis& c = scratch_[static_cast<std::size_t>(n_scratch_++)];
        c = hyp_[static_cast<std::size_t>(i)];
        if (c.psi_known && c.psi_from_labels) c.log_score += config_.heading_weight * std::cos(th - c.psi);
    }
    prune();
}

// Keeps the best labellings, one of each recent labelling.
void StanceTracker::prune()
{
    const int n = n_scratch_;
    for (int i = 0; i < n; ++i) order_[static_cast<std::size_t>(i)] = i;
    // Insertion sort (a few dozen, stable: equal scores keep their order, so ties resolve
    // the same way every frame; std::stable_sort may allocate).
    for (int i = 1; i < n; ++i) {
        const int v = order_[static_cast<std::size_t>(i)];
        const double key = scratch_[static_cast<std::size_t>(v)].log_score;
        int j = i - 1;
        for (; j >= 0 && scratch_[static_cast<std::size_t>(order_[static_cast<std::size_t>(j)])].log_score < key; --j)
            order_[static_cast<std::size_t>(j + 1)] = order_[static_cast<std::size_t>(j)];
        order_[static_cast<std::size_t>(j + 1)] = v;
    }
    int kept = 0;
    const double top = n > 0 ? scratch_[static_cast<std::size_t>(order_[0])].log_score : 0.0;
    for (int i = 0; i < n && kept < config_.hypotheses; ++i) {
        const Hypothesis& c = scratch_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
        bool dup = false;
        for (int j = 0; j < kept && !dup; ++j) dup = same_recent(hyp_[static_cast<std::size_t>(j)], c, false);
        if (dup) continue;
        hyp_[static_cast<std::size_t>(kept)] = c;
        hyp_[static_cast<std::size_t>(kept)].log_score -= top;
        ++kept;
    }
    n_hyp_ = std::max(kept, 1);
    shown_ = shown();
}

// The labelling to show: the best, unless the one shown so far (same labels on every live
// stance) is within show_margin of it; flipping labels back and forth costs more than a lag.
int StanceTracker::shown() const
{
    for (int i = 0; i < n_hyp_; ++i) {
        const Hypothesis& h = hyp_[static_cast<std::size_t>(i)];
        if (h.log_score < -config_.show_margin) break;
        const bool same = same_recent(h, shown_copy_, true);  // (this frame's new stances: anyone's)
        if (same) return i;
    }
    return 0;
}

// With both feet flat on the floor and nothing rolled, the walker faces across the line
// from the right foot to the left: the labelling says which way.
void StanceTracker::update_headings()
{
    for (int i = 0; i < n_hyp_; ++i) {
        Hypothesis& h = hyp_[static_cast<std::size_t>(i)];
        int foot_slot[2] = {-1, -1};
        bool any_rolled = false;
        for (int k = 0; k < kStances; ++k) {
            const Stance& s = stances_[static_cast<std::size_t>(k)];
            if (!s.live) continue;
            any_rolled = any_rolled || s.rolled;
            const int f = h.foot[static_cast<std::size_t>(k)];
            if (foot_slot[f] < 0 || s.force_n > stances_[static_cast<std::size_t>(foot_slot[f])].force_n) foot_slot[f] = k;
        }
        if (any_rolled || foot_slot[0] < 0 || foot_slot[1] < 0) continue;
        const floor::Point l = stances_[static_cast<std::size_t>(foot_slot[0])].cop, r = stances_[static_cast<std::size_t>(foot_slot[1])].cop;
        if (dist(l, r) < 0.1) continue;
        h.psi = std::atan2(l.y_m - r.y_m, l.x_m - r.x_m) - 1.5707963267948966;
        h.psi_known = true;
        h.psi_from_labels = true;
    }
}

}  // namespace niw::track
