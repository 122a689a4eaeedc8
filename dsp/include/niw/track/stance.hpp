// The stance tracker: a walker's two feet from the floor's contacts, stance by stance, with
// no model of where the walker goes (seed section 3's problem; the particles of Algorithm 1
// become hypotheses over which foot made each stance). Its parts, each a setting below:
//   observation  the data server's contact extraction (floor/contacts.hpp): each contact is
//                one stance, its pressure centroid followed frame by frame; a stance's
//                midpoint is read from the centre of pressure's roll (heel to toe: the heel
//                point and the roll's direction) or, with no roll, the centre of pressure;
//                a contact whose centre jumps (its id handed to the other foot) is a new one;
//   motion       a foot in stance stays where its load is (sliding with it); a foot in the
//                air may land anywhere it can reach: the labelling of each new stance is
//                scored by reach from the foot's last stance and the other foot, the left
//                foot lying left of the right across the rolled foot's heading, and by
//                which foot was in the air;
//   resampler    the best `hypotheses` labellings kept (ties kept apart, equal recent
//                labellings merged): a deterministic particle set over labellings;
//   estimators   causal (the best labelling now, a foot in the air carried towards its
//                mirrored step) and a fixed-lag smoother (the best labelling `lag` later: a
//                stance's midpoint from its whole roll, a swing between its lift-off and
//                the landing it ended in).
// Design and figures: docs/tracking.md.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "niw/floor/contacts.hpp"
#include "niw/floor/features.hpp"
#include "niw/track/tracker.hpp"

namespace niw::track {

struct StanceConfig {
    floor::ContactConfig contacts;  // the data server's defaults, but for grow_frames:
    // a contact may take new tiles anywhere only this long after it landed (then only ahead
    // of its roll), set in frames from the stream's rate: the data server's 30 frames are
    // 1.5 s at 20 Hz, long enough for the other foot landing beside it to join it.
    double grow_s = 0.2;
    double start_force_n = 50.0;    // the floor carries someone from this total force on
    double restart_after_s = 1.0;   // an empty floor this long: the next load is a new walker
    // Resampler: how many labellings are kept; 1 is the greedy tracker (an ablation).
    int hypotheses = 32;
    int merge_stances = 6;  // labellings equal over the last this many stances are merged
    double show_margin = 0.7;  // the estimate changes labelling when another leads by this (log)

    // Observation: the midpoint of a stance from its centre of pressure.
    bool heel_anchor = true;   // off: the midpoint is the centre of pressure (ablation)
    double heel_to_mid_m = 0.10;  // a landing heel's load centre lies this far behind the midpoint
    double roll_min_m = 0.015;    // below this the centre of pressure has not rolled (flat foot) ...
    double roll_full_m = 0.05;    // ... from this on it has (heel to toe: heel anchor and heading)
    double roll_max_m = 0.24;     // farther than a sole rolls: the foot slides (follow its load)
    double landing_heel_share = 0.6;  // before the roll shows, this share of the heel offset along the walker's heading
    // A contact's centre of pressure moving farther than this in one frame (and faster than
    // jump_speed_mps) is another foot's load handed the contact's id: a new stance. Rolls
    // and slides move at most 4-7 cm a frame at 20 Hz (tuning seeds), hand-overs 8-17 cm.
    double jump_m = 0.06;
    double jump_speed_mps = 1.5;
    double smooth_roll_m = 0.12;  // smoother: a roll this long spans the sole (midpoint = its middle)

    // Motion (log-scores of a labelling at a stance's birth and when its roll shows heading).
    double split_m = 0.32;         // two contacts of one foot lie at most this far apart ...
    double log_split = -3.0;       // ... and a foot making two contacts at once is this unlikely,
    double split_sigma_m = 0.10;   // ... and less so the farther apart they are
    double reach_m = 1.2;          // the feet are never farther apart
    double swing_slack_m = 0.25;   // a foot lands within slack + speed x time in the air ...
    double swing_speed_mps = 5.0;  // ... of where it lifted
    double log_unreachable = -8.0;
    double flight_sigma_m = 0.10;  // with no foot on the floor, a foot lands this near where it left
    double log_same_foot = -2.0;   // the foot that just stepped steps again while the other stands
    // Left of right across the heading: the sideways offset over its uncertainty (a sideways
    // spread plus the heading's error times the distance along), through a logistic.
    double side_sigma_m = 0.04;         // sideways spread of foot placement
    double roll_heading_sigma_rad = 0.25;  // error of a heading read from one roll
    double psi_heading_sigma_rad = 0.5;    // of the walker's last heading (no roll yet)
    double side_width_m = 0.02;    // the logistic's centre: feet this far apart sideways
    // A walker whose first stance is this near an edge has come in over it: until a roll
    // shows the heading, the side test takes the heading towards the floor's centre, known
    // to entry_heading_sigma_rad (0: no side test before a roll).
    double entry_edge_m = 0.4;
    double entry_heading_sigma_rad = 0.6;
    // A stance rolling forward (heel to toe) against the heading a labelling has given the
    // walker (from which foot stands left of which) tells the labelling is mirrored: weight
    // of cos(roll direction - that heading) once the roll reaches roll_full_m.
    double heading_weight = 1.0;
    // The same for a step's direction (from the foot's last stance, at least step_min_m); off:
    // at 1 it measured worse on the scenario suite's tuning seeds (114 of 264 runs meeting
    // every causal target, 120 without).
    double step_weight = 0.0;
    double step_min_m = 0.15;
    double score_roll_m = 0.13;    // the labelling is weighed once a stance has rolled this far (heel to
                                   // forefoot: earlier the load swings out to the lateral midfoot)

    // Causal estimate of a foot in the air: carried from its lift-off to the mirror of its
    // last position about the other foot (along that foot's heading), over swing_time_s
    // (or the walker's own, once seen), by a minimum-jerk profile.
    bool swing_prediction = true;  // off: held where it lifted (ablation)
    double swing_time_s = 0.40;
    double standing_offset_m = 0.02;  // a flat foot's load centre lies this far behind its midpoint
    double swing_reach = 0.9;      // the mirrored step's share of the along-heading distance

    // Smoother.
    double lag_s = 0.5;  // default; 0 to max_lag_s
    static constexpr double max_lag_s = 2.0;
    static constexpr int kMaxRate = 1000;  // frames per second the smoother's buffer is sized for
};
const char* validate(const StanceConfig& c);  // why it is refused, or nullptr

class StanceTracker final : public FeetTracker {
public:
    explicit StanceTracker(const floor::Geometry& g, const StanceConfig& c = {});

    FrameStatus update(double t_s, std::span<const float> frame) override;
    const Estimate& estimate() const override { return estimate_; }
    bool smoothed(Estimate& out, double& t_s) const override;
    // The smoothed estimate of the frame `back` frames before the last (0: the last), with
    // what has come since: for the stream's last frames, which never get a full lag.
    bool smoothed_back(long back, Estimate& out, double& t_s) const;
    double lag_s() const override { return config_.lag_s; }
    void reset() override;
    const StanceConfig& config() const { return config_; }
    // The live labellings' feet (for display), best first: how many there are.
    int hypotheses() const { return n_hyp_; }
    Estimate hypothesis(int k) const;

    static constexpr int kStances = 256;     // the stance table (a ring)
    static constexpr int kLivePerFrame = 6;  // contacts remembered per frame for the smoother

private:
    struct Stance {
        std::uint32_t id = 0;
        double t_start = 0, t_end = 0;
        bool live = false;
        floor::Point first, cop, far;  // the first and the current centre of pressure, the farthest from the first
        double roll_m = 0;             // |far - first|
        double travel_max_m = 0;       // the most the centre of pressure has been from first
        double force_n = 0;
        bool headed = false;           // roll_m has reached roll_full_m (its direction weighed)
        bool stepped = false;          // another stance was live when it began (a step, not a landing)
        bool rolled = false;           // roll_m has reached score_roll_m (its side weighed)
    };
    // One labelling: the foot (0 left, 1 right) of each stance in the table, and its score.
    struct Hypothesis {
        std::array<std::uint8_t, kStances> foot{};
        double log_score = 0;
        double psi = 0;       // the walker's heading, once known
        bool psi_known = false;
        bool psi_from_labels = false;  // psi came from the feet's places (not from a roll)
        int last_landed = -1; // the stance that began last (a table slot), or -1
    };
    struct FrameRecord {
        double t = 0;
        int n = 0;
        std::array<int, kLivePerFrame> slot{};
        std::array<floor::Point, kLivePerFrame> cop{};
        std::array<double, kLivePerFrame> force{};
        double total_n = 0;
    };
    struct FootState {  // of one foot under one labelling at one time
        floor::Point p;
        double theta = 0;
        bool contact = false;
    };

    void begin_stance(const floor::Contact& c, double t);
    void branch(int slot);
    void score_roll(int slot);
    void score_heading(int slot);
    void prune();
    bool same_recent(const Hypothesis& a, const Hypothesis& b, bool old_only) const;
    void update_headings();
    double midpoint_heading(const Stance& s, const Hypothesis& h, bool smooth, floor::Point cop, double age_s,
                            floor::Point& mid) const;
    FootState foot_at(const Hypothesis& h, int foot, double t, const FrameRecord& r, bool smooth) const;
    int last_stance_of(const Hypothesis& h, int foot, double before_t, int exclude) const;
    int next_stance_of(const Hypothesis& h, int foot, double after_t, double until_t) const;
    void fill(const Hypothesis& h, const FrameRecord& r, bool smooth, Estimate& out) const;
    void clamp_to_floor(Estimate& e) const;
    int shown() const;

    floor::Geometry g_;
    StanceConfig config_;
    floor::Features features_;
    floor::ContactTracker contacts_;
    std::array<Stance, kStances> stances_{};
    int next_slot_ = 0;
    std::vector<Hypothesis> hyp_, scratch_;
    std::vector<int> order_;
    Hypothesis shown_copy_;  // the labelling shown last frame (its labels persist unless beaten)
    int n_hyp_ = 0, n_scratch_ = 0;
    int shown_ = 0;  // index into hyp_ of the labelling the estimate shows
    std::vector<FrameRecord> ring_;  // the last frames, for the smoother
    long frames_ = 0;
    Estimate estimate_;
    double last_t_ = 0, empty_since_ = 0, swing_mean_s_ = 0, walker_since_ = -1e300;
    int swings_seen_ = 0, strides_seen_ = 0;
    double stride_ratio_ = 0;
    bool started_ = false, empty_ = true;
};

}  // namespace niw::track
