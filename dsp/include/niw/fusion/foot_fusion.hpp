// Sensor fusion for one foot (seed section 3.3: "optimally fusing information from in-floor
// force sensors with motion capture ... to resolve data loss due to camera occlusion, or to
// provide contact forces and timing information that cannot be accurately estimated from
// video"): a Kalman filter over the foot's 3D position and velocity (constant velocity,
// white-acceleration process noise) and a second one over its yaw, updated by motion
// capture markers when they are seen (heel and toe: their mean is the foot's midpoint,
// toe - heel its heading) and by the force tracker's estimate when they are not (its x, y,
// heading; z = 0 while it says the foot is in contact). Sanity checks, each counted:
//   - a marker below the floor (z < -floor_tolerance_m) is refused;
//   - a marker jump (innovation beyond gate_sigma standard deviations and jump_m) is
//     refused, unless it repeats for accept_after updates in a row (then the filter resets
//     onto the markers: they were right, the filter had drifted); markers that come back
//     after more than marker_trust_s unseen are taken at once (a reset if they jumped:
//     the force estimate that carried the filter meanwhile is the worse of the two);
//   - force and markers that disagree (both in contact, farther apart than disagree_m) are
//     counted; the force estimate is then not used (markers are trusted); nor, within
//     marker_trust_s of the last markers, is a force estimate that far from the prediction
//     (a short occlusion is carried by the markers' motion, not by a wrong tracker).
// Out: fused position, yaw and the contact force (from the floor, given per frame).
#pragma once

#include <Eigen/Dense>

namespace niw::fusion {

struct FusionConfig {
    double accel_sigma = 20.0;       // process noise: white acceleration, m/s^2 (a swinging foot)
    double yaw_rate_sigma = 20.0;    // rad/s^2
    double marker_sigma_m = 0.002;   // motion capture
    double marker_yaw_sigma = 0.02;  // rad, heading from heel and toe
    double force_sigma_m = 0.10;     // the force tracker's position error (its figure)
    double force_yaw_sigma = 0.3;    // rad
    double gate_sigma = 6.0;         // a marker beyond this many standard deviations ...
    double jump_m = 0.10;            // ... and this far from the prediction is a jump
    int accept_after = 5;            // consecutive jumps that are believed
    double floor_tolerance_m = 0.02; // markers lower than -this are below the floor
    double disagree_m = 0.15;        // force and markers farther apart than this disagree
    double marker_offset_m = 0.10;   // heel and toe markers: this far behind / ahead of the midpoint
    double marker_fresh_s = 0.03;    // markers this recent make the force estimate unneeded
    double marker_trust_s = 0.5;     // for this long after the last markers a force estimate
                                     // farther than disagree_m from the prediction is not used
    double contact_z_sigma_m = 0.01; // the force tracker's "in contact": z = 0 within this
};
const char* validate(const FusionConfig& c);

struct FusedFoot {
    double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
    double force_n = 0.0;
    bool contact = false;
    bool initialised = false;
};

struct FusionCounters {
    long marker_updates = 0, force_updates = 0;
    long below_floor = 0, jumps = 0, resets = 0, disagreements = 0;
};

class FootFusion {
public:
    explicit FootFusion(const FusionConfig& c = {});  // throws std::invalid_argument

    // Markers seen at t_s: the heel and/or the toe (nullptr if not seen). False if refused.
    bool markers(double t_s, const Eigen::Vector3d* heel, const Eigen::Vector3d* toe);
    // The force tracker's estimate at t_s and the floor's force under the foot.
    void force(double t_s, double x_m, double y_m, double yaw_rad, bool contact, double force_n);
    // The estimate predicted to t_s (no update).
    FusedFoot at(double t_s) const;
    const FusedFoot& last() const { return out_; }
    const FusionCounters& counters() const { return counters_; }
    void reset();

private:
    void predict(double t_s);
    void update_position(const Eigen::Vector3d& z, double sigma, int dims);
    void update_yaw(double yaw, double sigma);
    void init(double t_s, const Eigen::Vector3d& p, double yaw);
    void publish();

    FusionConfig config_;
    Eigen::Matrix<double, 6, 1> x_;  // x y z vx vy vz
    Eigen::Matrix<double, 6, 6> P_;
    Eigen::Vector2d yaw_;            // yaw, yaw rate
    Eigen::Matrix2d Py_;
    double t_ = 0.0;
    bool initialised_ = false;
    bool have_yaw_ = false;
    int pending_jumps_ = 0;
    double marker_t_ = -1e9;         // when markers were last accepted
    Eigen::Vector3d marker_p_ = Eigen::Vector3d::Zero();
    FusedFoot out_;
    FusionCounters counters_;
};

}  // namespace niw::fusion
