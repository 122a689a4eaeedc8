// Private to dsp/src/track: the SIR gait model's helpers shared by sir_observe.cpp (the
// rolling sole and the tile likelihood) and sir_gait_motion.cpp, sir_gait_start.cpp (the
// walking cycle): seed section 3's improved filter (niw/track/sir.hpp, improvements 9-13).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "niw/util/curves.hpp"

namespace niw::track::sir_detail {

constexpr int kFootRows = 9;  // as in sir.cpp
// (kCos and kSin: of the heading of a foot in contact, kept by set_heading; a foot in the
// air has its heading only, the swing's path sets it every step)
enum AuxRow { kTau = 0, kStartX, kStartY, kStartTh, kLandX, kLandY, kLandTh, kSwingDur, kStanceDur, kSeen, kCos, kSin };
constexpr double kStanding = 1e9;
constexpr int kMaxGains = 64;  // gaining tiles considered by the landing proposal  // the stance duration of a standing foot
constexpr double kPi = std::numbers::pi;

// An angle in [-pi, pi] (quicker than std::remainder; the angles here are near that range).
inline double wrap(double a)
{
    if (a >= -kPi && a <= kPi) return a;
    return a - 2.0 * kPi * std::nearbyint(a * (0.5 / kPi));
}

// sin and cos of a heading a (a few pi at most; the reduction holds to |a| ~1e6): a reduced
// by the nearest multiple k of pi/2 (pi/2 in two parts, the first with 33 bits: k pi/2
// exact), then their Taylor series to the 15th and 16th power on [-pi/4, pi/4] (truncation
// below 1e-16), swapped by the quadrant: within 2.3e-16 of std::sin and std::cos (measured
// on 2e7 angles in [-25, 25] and at the quadrants' edges), with no call into libm.
inline void sin_cos(double a, double& s, double& c)
{
    constexpr double kPio2Hi = 1.57079632673412561417, kPio2Lo = 6.07710050650619224932e-11;
    const long k = static_cast<long>(a * (2.0 / kPi) + (a >= 0.0 ? 0.5 : -0.5));
    const double r = (a - static_cast<double>(k) * kPio2Hi) - static_cast<double>(k) * kPio2Lo;
    const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    // (the polynomials in r2 by Estrin's scheme: pairs, then pairs of pairs)
    const double ps = (-1.0 / 6 + r2 * (1.0 / 120)) + r4 * (-1.0 / 5040 + r2 * (1.0 / 362880)) +
                      r8 * ((-1.0 / 39916800 + r2 * (1.0 / 6227020800.0)) + r4 * (-1.0 / 1307674368000.0));
    const double pc = (-0.5 + r2 * (1.0 / 24)) + r4 * (-1.0 / 720 + r2 * (1.0 / 40320)) +
                      r8 * ((-1.0 / 3628800 + r2 * (1.0 / 479001600.0)) + r4 * (-1.0 / 87178291200.0 + r2 * (1.0 / 20922789888000.0)));
    const double sr = r + r * r2 * ps, cr = 1.0 + r2 * pc;
    const bool odd = k & 1;
    const double a0 = odd ? cr : sr, b0 = odd ? sr : cr;
    s = k & 2 ? -a0 : a0;
    c = (k + 1) & 2 ? -b0 : b0;
}

using curves::min_jerk;
using curves::smoothstep;

// The sole's pressure regions (heel, lateral midfoot, metatarsal heads, toes): centre along
// the foot (fraction of its length, heel -) and towards its lateral edge (fraction of its
// width), and spread along and across; after plantar pressure maps of walking (the
// centroids and spreads of the regions the floor simulator uses, clipped to the sole).
struct Region {
    double along, lateral, sd_along, sd_across;
};
constexpr Region kRegions[4] = {
    {-0.368, 0.007, 0.065, 0.153},
    {-0.079, 0.169, 0.090, 0.096},
    {0.211, -0.019, 0.059, 0.214},
    {0.407, -0.135, 0.038, 0.139},
};

// Weights of the regions at stance phase s (0 heel strike, 1 toe off): heel, foot flat,
// forefoot, push-off over the toes. Past the stance the foot stands (41% of its length).
inline void roll_weights(double s, double* w)
{
    const double a[4] = {1.0 - smoothstep(0.15, 0.55, s), 0.3 * smoothstep(0.05, 0.30, s) * (1.0 - smoothstep(0.45, 0.75, s)),
                         smoothstep(0.20, 0.55, s) * (1.0 - 0.55 * smoothstep(0.80, 1.0, s)), 0.9 * smoothstep(0.60, 0.98, s)};
    constexpr double stand[4] = {0.55, 0.10, 0.40, 0.08};
    const double b = smoothstep(1.0, 1.3, s);
    double sum = 0.0;
    for (int r = 0; r < 4; ++r) sum += w[r] = (1.0 - b) * a[r] + b * stand[r];
    for (int r = 0; r < 4; ++r) w[r] /= sum;
}

// roll_weights and the centre of pressure they give (fractions of the foot's length and
// width), tabulated over s in [0, 1.3] (past it the foot stands) and interpolated.
struct RollTable {
    static constexpr int kSteps = 1300;
    std::array<std::array<double, 6>, kSteps + 1> v{};
    RollTable()
    {
        for (int i = 0; i <= kSteps; ++i) {
            double w[4];
            roll_weights(1.3 * i / kSteps, w);
            auto& e = v[static_cast<std::size_t>(i)];
            for (int r = 0; r < 4; ++r) e[static_cast<std::size_t>(r)] = w[r], e[4] += w[r] * kRegions[r].along, e[5] += w[r] * kRegions[r].lateral;
        }
    }
    // out[k] for k in [k0, k1): the regions' weights 0-3, the centre of pressure 4-5
    void at(double s, double* out, int k0 = 0, int k1 = 6) const
    {
        const double x = std::clamp(s, 0.0, 1.3) * (kSteps / 1.3);
        const int i = std::min(kSteps - 1, static_cast<int>(x));
        const double f = x - i;
        const auto& a = v[static_cast<std::size_t>(i)];
        const auto& b = v[static_cast<std::size_t>(i) + 1];
        for (int k = k0; k < k1; ++k) out[k] = a[static_cast<std::size_t>(k)] + f * (b[static_cast<std::size_t>(k)] - a[static_cast<std::size_t>(k)]);
    }
};
inline const RollTable& roll_table()
{
    static const RollTable t;
    return t;
}

// The centre of pressure of a foot at stance phase s, from its midpoint: along the foot
// and towards its lateral edge (metres).
inline void cop_offset(double s, double length, double width, double& along, double& lateral)
{
    double e[6];
    roll_table().at(s, e, 4, 6);
    along = e[4] * length;
    lateral = e[5] * width;
}

// The vertical force of one foot over its stance (s 0 to 1), in body weights: the double
// hump of gait analysis (peaks ~1.1 at 22% and 78%, valley ~0.74), stance 62% of a stride.
inline double gait_force(double s)
{
    if (!(s >= 0.0 && s <= 1.0)) return 0.0;
    constexpr double a3 = 0.35, a = 1.0 / (2.0 * 0.62 * (2.0 / kPi) * (1.0 + a3 / 3.0));
    return a * (std::sin(kPi * s) + a3 * std::sin(3.0 * kPi * s));
}

// gait_force tabulated over [0, 1] (linear interpolation: within 1e-5 body weights).
struct GaitForceTable {
    static constexpr int kSteps = 1024;
    std::array<double, kSteps + 2> v{};
    GaitForceTable()
    {
        for (int i = 0; i <= kSteps; ++i) v[static_cast<std::size_t>(i)] = gait_force(static_cast<double>(i) / kSteps);
        v[kSteps + 1] = v[kSteps];
    }
    double at(double s) const  // s in [0, 1]
    {
        const double x = s * kSteps;
        const int i = static_cast<int>(x);
        const double f = x - i;
        return v[static_cast<std::size_t>(i)] + f * (v[static_cast<std::size_t>(i) + 1] - v[static_cast<std::size_t>(i)]);
    }
};
inline const GaitForceTable& gait_force_table()
{
    static const GaitForceTable t;
    return t;
}

inline double gauss2(double dx, double dy, double sx, double sy)
{
    const double a = dx / sx, b = dy / sy;
    return std::exp(-0.5 * (a * a + b * b)) / (2.0 * kPi * sx * sy);
}

}  // namespace niw::track::sir_detail
