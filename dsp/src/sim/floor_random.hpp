// Counter-based random numbers for the floor simulator: every value is a pure function of
// (seed, k, j), so any frame can be computed on its own and the same seed gives the same
// floor on every machine (<random>'s distributions are left open by the standard).
// splitmix64 (Steele, Lea & Flood 2014) as the hash; Box-Muller for normals.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

namespace niw::sim::random {

inline std::uint64_t splitmix64(std::uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

inline std::uint64_t mix(std::uint64_t seed, std::uint64_t k) { return splitmix64(splitmix64(seed) ^ splitmix64(~k)); }

// Uniform in (0, 1), never 0, so log() is safe.
inline double uniform01(std::uint64_t seed, std::uint64_t k, std::uint64_t j)
{
    const std::uint64_t r = splitmix64(mix(seed, k) + j);
    return (static_cast<double>(r >> 11) + 0.5) * 0x1.0p-53;
}

// Two independent standard normals.
inline std::pair<double, double> normal_pair(std::uint64_t seed, std::uint64_t k, std::uint64_t j)
{
    const double r = std::sqrt(-2.0 * std::log(uniform01(seed, k, 2 * j)));
    const double a = 2.0 * std::numbers::pi * uniform01(seed, k, 2 * j + 1);
    return {r * std::cos(a), r * std::sin(a)};
}

// A standard normal clipped at 3 sigma, for variations that must stay plausible.
inline double gaussian(std::uint64_t seed, std::uint64_t k, std::uint64_t j)
{
    return std::clamp(normal_pair(seed, k, j).first, -3.0, 3.0);
}

}  // namespace niw::sim::random
