// The midpoint rule, for the walker models' impulse balances (a jump's push-off and
// landing against its flight: floor_walker.cpp, plate_walker.cpp).
#pragma once

namespace niw::sim {

// Midpoint-rule integral of f over [a, b] in n steps.
template <class F>
double integrate(F f, double a, double b, int n = 20000)
{
    const double h = (b - a) / n;
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += f(a + (i + 0.5) * h);
    return s * h;
}

}  // namespace niw::sim
