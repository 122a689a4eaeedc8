// The curves a step is made of: the simulator's walker moves by them (floor_walker.cpp)
// and the tracker's gait model assumes them (track/sir_gait.cpp), so both use these.
#pragma once

#include <algorithm>

namespace niw::gait_curves {

// 0 below a, 1 above b, the cubic Hermite step between.
inline double smoothstep(double a, double b, double x)
{
    if (x <= a) return 0.0;
    if (x >= b) return 1.0;
    const double u = (x - a) / (b - a);
    return u * u * (3.0 - 2.0 * u);
}

// Minimum-jerk position profile on [0, 1] (zero velocity and acceleration at both ends),
// the usual model of a voluntary point-to-point movement; and its second derivative.
inline double min_jerk(double u)
{
    u = std::clamp(u, 0.0, 1.0);
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
inline double min_jerk_acc(double u)
{
    if (u <= 0.0 || u >= 1.0) return 0.0;
    return u * (60.0 + u * (-180.0 + 120.0 * u));
}

}  // namespace niw::gait_curves
