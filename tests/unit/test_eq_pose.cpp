// Tile pose (niw/eq/pose.hpp) on the simulated tile under a user's feet
// (niw/sim/tile_pose.hpp): the integration techniques compared on noisy data, each one's
// error printed; the drift of naive double integration; the force sensors carrying the
// quasi-static deflection; the fused tilt better than either sensor alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "alloc_count.hpp"
#include "niw/eq/pose.hpp"
#include "niw/sim/tile_pose.hpp"

using namespace niw::eq;

namespace {

double rms_after(const std::vector<double>& a, const std::vector<double>& b, std::size_t from)
{
    double s = 0.0;
    for (std::size_t i = from; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s / static_cast<double>(a.size() - from));
}

}  // namespace

TEST(EqPose, IntegrationTechniquesComparedOnNoisyData)
{
    const niw::sim::TilePoseSimParams p;
    const auto r = niw::sim::simulate_tile_pose(p);
    PoseConfig c;
    std::vector<double> az, total;
    for (std::size_t i = 0; i < r.accel.size(); ++i) {
        az.push_back(r.accel[i][2]);
        total.push_back(r.forces[i][0] + r.forces[i][1] + r.forces[i][2] + r.forces[i][3]);
    }
    double peak = 0.0;
    for (double d : r.deflection_m) peak = std::max(peak, std::fabs(d));
    std::printf("deflection peak %.3f mm; accelerometer noise %.3f m/s^2 rms, bias %.3f; force noise %.1f N, gain +%.0f%%\n",
                peak * 1e3, p.accel_noise, p.accel_bias, p.force_noise_n, 100 * p.force_gain_error);
    std::map<Integration, double> err;
    for (Integration m : kIntegrations) {
        err[m] = rms_after(displacement(az, total, c, m), r.deflection_m, 1000);
        std::printf("  %-17s rms deflection error %10.4f mm\n", integration_name(m), err[m] * 1e3);
    }
    EXPECT_GT(err[Integration::naive], 10 * err[Integration::highpass]);     // drift
    EXPECT_GT(err[Integration::detrended], err[Integration::highpass]);
    EXPECT_LT(err[Integration::force_fused], err[Integration::highpass]);
    EXPECT_LT(err[Integration::force_only], 0.05 * peak);
}

TEST(EqPose, FusedTiltBeatsEitherSensorAlone)
{
    const auto r = niw::sim::simulate_tile_pose(niw::sim::TilePoseSimParams{});
    TilePoseEstimator est{PoseConfig{}};
    double ea = 0, ef = 0, eu = 0;
    std::size_t n = 0;
    niw::test::AllocationCounter count;
    for (std::size_t i = 0; i < r.accel.size(); ++i) {
        const Pose& q = est.update(r.accel[i], r.forces[i]);
        if (i < 1000) continue;
        ++n;
        ea += std::pow(q.accel_slope_x - r.slope_x[i], 2) + std::pow(q.accel_slope_y - r.slope_y[i], 2);
        ef += std::pow(q.force_slope_x - r.slope_x[i], 2) + std::pow(q.force_slope_y - r.slope_y[i], 2);
        eu += std::pow(q.slope_x - r.slope_x[i], 2) + std::pow(q.slope_y - r.slope_y[i], 2);
    }
    EXPECT_EQ(count.allocations(), 0u);
    ea = std::sqrt(ea / n);
    ef = std::sqrt(ef / n);
    eu = std::sqrt(eu / n);
    std::printf("tilt rms error (slope): accelerometer %.2e, force sensors %.2e (blind to the floor's own tilt), fused %.2e\n",
                ea, ef, eu);
    EXPECT_LT(eu, ea);
    EXPECT_LT(eu, ef);
}
