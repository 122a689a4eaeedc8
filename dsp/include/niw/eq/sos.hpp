// Recursive filters as cascades of second-order sections, for the stable inverse of the
// tile's FIR model (seed section 4): the design (niw/eq/compensation.hpp) gives poles,
// this runs them. Transposed direct form II in double (poles near z = 1 at audio rates
// need it); process() allocates nothing and flushes denormals.
#pragma once

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace niw::eq {

// (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
struct Biquad {
    double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

struct SosFilter {
    double gain = 1.0;
    std::vector<Biquad> sections;
    std::complex<double> response(double omega) const;
    // The largest pole radius (0 with no sections).
    double max_pole_radius() const;
};

class SosCascade {
public:
    explicit SosCascade(std::size_t max_sections);
    // Replaces the sections at once, keeping the state of the sections that remain (a
    // coefficient change is not ramped). Throws std::invalid_argument when there are
    // too many or a pole lies on or outside the unit circle.
    void set(const SosFilter& filter);
    void reset();
    // Non-finite inputs are taken as 0 and counted.
    std::size_t process(const float* in, float* out, std::size_t n) noexcept;

private:
    double gain_ = 1.0;
    std::vector<Biquad> s_;
    std::vector<double> z1_, z2_;
    std::size_t used_ = 0;
};

}  // namespace niw::eq
