#include "niw/fusion/foot_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "niw/util/math.hpp"

namespace niw::fusion {

namespace {
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
}  // namespace

const char* validate(const FusionConfig& c)
{
    for (double v : {c.accel_sigma, c.yaw_rate_sigma, c.marker_sigma_m, c.marker_yaw_sigma, c.force_sigma_m,
                     c.force_yaw_sigma, c.gate_sigma, c.jump_m, c.disagree_m, c.contact_z_sigma_m})
        if (!positive(v)) return "fusion: noise figures, gates and distances must be more than 0";
    if (c.accept_after < 1) return "fusion: accept_after must be 1 or more";
    if (!(std::isfinite(c.floor_tolerance_m) && c.floor_tolerance_m >= 0.0)) return "fusion: floor tolerance must be 0 or more";
    if (!(std::isfinite(c.marker_offset_m) && c.marker_offset_m >= 0.0)) return "fusion: marker offset must be 0 or more";
    if (!(std::isfinite(c.marker_fresh_s) && c.marker_fresh_s >= 0.0)) return "fusion: marker freshness must be 0 s or more";
    if (!(std::isfinite(c.marker_trust_s) && c.marker_trust_s >= 0.0)) return "fusion: marker trust must be 0 s or more";
    return nullptr;
}

FootFusion::FootFusion(const FusionConfig& c) : config_(c)
{
    if (const char* why = validate(c)) throw std::invalid_argument(why);
    reset();
}

void FootFusion::reset()
{
    x_.setZero();
    P_.setIdentity();
    yaw_.setZero();
    Py_.setIdentity();
    t_ = 0.0;
    initialised_ = have_yaw_ = false;
    pending_jumps_ = 0;
    marker_t_ = -1e9;
    out_ = {};
    counters_ = {};
}

void FootFusion::init(double t, const Eigen::Vector3d& p, double yaw)
{
    x_.setZero();
    x_.head<3>() = p;
    P_.setZero();
    P_.diagonal() << 0.01, 0.01, 0.01, 1.0, 1.0, 1.0;
    yaw_ << yaw, 0.0;
    Py_ = Eigen::Vector2d(0.1, 1.0).asDiagonal();
    t_ = t;
    initialised_ = true;
    pending_jumps_ = 0;
}

void FootFusion::predict(double t)
{
    const double dt = t - t_;
    if (!(dt > 0.0)) return;
    t_ = t;
    Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
    F.topRightCorner<3, 3>().diagonal().setConstant(dt);
    const double a = config_.accel_sigma * config_.accel_sigma;
    Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
    for (int k = 0; k < 3; ++k) {
        Q(k, k) = a * dt * dt * dt * dt / 4.0;
        Q(k, k + 3) = Q(k + 3, k) = a * dt * dt * dt / 2.0;
        Q(k + 3, k + 3) = a * dt * dt;
    }
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + Q;
    Eigen::Matrix2d Fy;
    Fy << 1.0, dt, 0.0, 1.0;
    const double b = config_.yaw_rate_sigma * config_.yaw_rate_sigma;
    Eigen::Matrix2d Qy;
    Qy << b * dt * dt * dt * dt / 4.0, b * dt * dt * dt / 2.0, b * dt * dt * dt / 2.0, b * dt * dt;
    yaw_ = Fy * yaw_;
    yaw_(0) = math::wrap_angle(yaw_(0));
    Py_ = Fy * Py_ * Fy.transpose() + Qy;
}

// Measures the first `dims` position coordinates.
void FootFusion::update_position(const Eigen::Vector3d& z, double sigma, int dims)
{
    for (int k = 0; k < dims; ++k) {  // sequential scalar updates: independent noise
        const double s = P_(k, k) + sigma * sigma;
        const Eigen::Matrix<double, 6, 1> K = P_.col(k) / s;
        x_ += K * (z(k) - x_(k));
        P_ -= K * P_.row(k);
    }
}

void FootFusion::update_yaw(double yaw, double sigma)
{
    const double s = Py_(0, 0) + sigma * sigma;
    const Eigen::Vector2d K = Py_.col(0) / s;
    yaw_ += K * math::wrap_angle(yaw - yaw_(0));
    yaw_(0) = math::wrap_angle(yaw_(0));
    Py_ -= K * Py_.row(0);
    have_yaw_ = true;
}

void FootFusion::publish()
{
    out_.x_m = x_(0), out_.y_m = x_(1), out_.z_m = x_(2), out_.yaw_rad = yaw_(0);
    out_.initialised = initialised_;
}

FusedFoot FootFusion::at(double t) const
{
    FusedFoot f = out_;
    if (!initialised_) return f;
    const double dt = std::max(0.0, t - t_);
    f.x_m = x_(0) + dt * x_(3), f.y_m = x_(1) + dt * x_(4), f.z_m = x_(2) + dt * x_(5);
    f.yaw_rad = math::wrap_angle(yaw_(0) + dt * yaw_(1));
    return f;
}

bool FootFusion::markers(double t, const Eigen::Vector3d* heel, const Eigen::Vector3d* toe)
{
    const auto bad = [&](const Eigen::Vector3d* m) {
        return m && (!m->allFinite() || (*m)(2) < -config_.floor_tolerance_m);
    };
    if (bad(heel)) ++counters_.below_floor, heel = nullptr;
    if (bad(toe)) ++counters_.below_floor, toe = nullptr;
    if (!heel && !toe) return false;
    // The midpoint, and the heading when both are seen.
    const double yaw_now = initialised_ ? yaw_(0) : 0.0;
    const Eigen::Vector3d along(std::cos(yaw_now), std::sin(yaw_now), 0.0);
    Eigen::Vector3d p;
    double yaw = yaw_now;
    const bool both = heel && toe;
    if (both) {
        p = 0.5 * (*heel + *toe);
        yaw = std::atan2((*toe)(1) - (*heel)(1), (*toe)(0) - (*heel)(0));
    } else {
        p = heel ? Eigen::Vector3d(*heel + config_.marker_offset_m * along) : Eigen::Vector3d(*toe - config_.marker_offset_m * along);
    }
    if (!initialised_) {
        init(t, p, yaw);
        have_yaw_ = both;
    } else {
        predict(t);
        const Eigen::Vector3d d = p - x_.head<3>();
        double m2 = 0.0;
        for (int k = 0; k < 3; ++k) m2 += d(k) * d(k) / (P_(k, k) + config_.marker_sigma_m * config_.marker_sigma_m);
        // markers back after more than marker_trust_s unseen (or the first ones after the
        // force tracker started the filter): nothing recent to check them against, and they
        // are far better than the force estimate; a jump only within a run of markers
        const bool returning = t - marker_t_ > config_.marker_trust_s;
        if (std::sqrt(m2) > config_.gate_sigma && d.norm() > config_.jump_m) {
            ++counters_.jumps;
            if (!returning && ++pending_jumps_ < config_.accept_after) return false;
            // the markers insist: the filter had drifted (a long occlusion), start on them
            ++counters_.resets;
            init(t, p, yaw);
            have_yaw_ = both;
        } else {
            pending_jumps_ = 0;
            update_position(p, config_.marker_sigma_m, 3);
            if (both) update_yaw(yaw, config_.marker_yaw_sigma);
        }
    }
    ++counters_.marker_updates;
    marker_t_ = t;
    marker_p_ = p;
    publish();
    return true;
}

void FootFusion::force(double t, double x, double y, double yaw, bool contact, double force_n)
{
    out_.force_n = std::isfinite(force_n) ? force_n : 0.0;
    out_.contact = contact;
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw))) return;
    if (!initialised_) {
        init(t, Eigen::Vector3d(x, y, 0.0), yaw);
        have_yaw_ = true;
        publish();
        return;
    }
    predict(t);
    const bool fresh = t - marker_t_ <= config_.marker_fresh_s;
    if (fresh) {
        // markers are seen: the force estimate is only checked against them
        if (contact && std::hypot(x - marker_p_(0), y - marker_p_(1)) > config_.disagree_m) ++counters_.disagreements;
        publish();
        return;
    }
    if (t - marker_t_ <= config_.marker_trust_s && std::hypot(x - x_(0), y - x_(1)) > config_.disagree_m) {
        ++counters_.disagreements;
        publish();
        return;
    }
    update_position(Eigen::Vector3d(x, y, 0.0), config_.force_sigma_m, 2);
    if (contact) {
        // on the floor: z = 0
        const double s = P_(2, 2) + config_.contact_z_sigma_m * config_.contact_z_sigma_m;
        const Eigen::Matrix<double, 6, 1> K = P_.col(2) / s;
        x_ += K * (0.0 - x_(2));
        P_ -= K * P_.row(2);
    }
    update_yaw(yaw, config_.force_yaw_sigma);
    ++counters_.force_updates;
    publish();
}

}  // namespace niw::fusion
