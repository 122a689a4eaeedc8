// The small pieces of maths every domain needs, written once: angles wrapped to a half
// turn either side of 0, decibels of amplitude ratios, the turn in radians. Constants come
// from <numbers> (C++20), not a project kPi. No model of any domain in here.
#pragma once

#include <cmath>
#include <numbers>

namespace niw::math {

inline constexpr double kTurn = 2.0 * std::numbers::pi;  // one turn, radians

// a wrapped to [-pi, pi] (the nearest multiple of a turn removed; IEEE remainder, exact).
inline double wrap_angle(double a) { return std::remainder(a, kTurn); }

// The signed angle from a to b, the short way round: wrap_angle(b - a).
inline double angle_between(double a, double b) { return wrap_angle(b - a); }

// 20 log10 of an amplitude ratio; -inf for 0, NaN below.
inline double amplitude_db(double ratio) { return 20.0 * std::log10(ratio); }
// The amplitude ratio of a level in dB.
inline double db_amplitude(double db) { return std::pow(10.0, db / 20.0); }

}  // namespace niw::math
