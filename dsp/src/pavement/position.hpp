// The paraboloid fit behind interpolated step positions (position.cpp), shared with the
// calibration, which scores left-out corners by the position it gives them.
#pragma once

#include <cstddef>

namespace niw::pavement::detail {

// The peak of v = a + bx x + by y - b (x^2 + y^2) fitted by least squares to n points;
// false when the fit is degenerate or has no peak (b <= 0). Allocates nothing.
bool paraboloid_peak(const double* x, const double* y, const double* v, std::size_t n, double& px, double& py);

}  // namespace niw::pavement::detail
