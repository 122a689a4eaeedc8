// Generic movement curves (smoothstep, minimum jerk) shared by the floor simulator's walker
// (dsp/src/sim/floor_walker.cpp) and the trackers (dsp/src/track): plain maths with no
// model of gait in it, so neither side's assumptions leak into the other through here.
#pragma once

#include <algorithm>

namespace niw::curves {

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

}  // namespace niw::curves

// The name the simulator's walker has used for them.
namespace niw {
namespace gait_curves = curves;
}
