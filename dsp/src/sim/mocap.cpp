#include "niw/sim/mocap.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"

namespace niw::sim {

const char* validate(const MocapParams& p)
{
    for (double v : {p.noise_m, p.marker_height_m, p.swing_height_m, p.offset_m})
        if (!(std::isfinite(v) && v >= 0.0)) return "mocap: noise, heights and offset must be 0 or more";
    if (!(p.occlusion >= 0.0 && p.occlusion <= 1.0)) return "mocap: occlusion is a probability, 0 to 1";
    return nullptr;
}

void MocapRecorder::add(double t, std::span<const FootTruth> feet)
{
    times_.push_back(t);
    feet_.emplace_back(feet.begin(), feet.end());
}

std::vector<std::vector<Marker>> MocapRecorder::markers(const MocapParams& p) const
{
    if (const char* why = validate(p)) throw std::invalid_argument(why);
    const std::size_t n = times_.size();
    std::vector<std::vector<Marker>> out(n);
    const std::size_t nf = n ? feet_[0].size() : 0;
    for (std::size_t f = 0; f < nf; ++f) {
        // each swing: from the last frame in stance to the next
        std::vector<double> height(n, 0.0);
        std::size_t k = 0;
        while (k < n) {
            if (feet_[k][f].stance) {
                ++k;
                continue;
            }
            std::size_t e = k;
            while (e < n && !feet_[e][f].stance) ++e;
            const double t0 = k > 0 ? times_[k - 1] : times_[k], t1 = e < n ? times_[e] : times_[n - 1];
            for (std::size_t j = k; j < e; ++j)
                height[j] = t1 > t0 ? p.swing_height_m * std::sin(std::numbers::pi * (times_[j] - t0) / (t1 - t0)) : 0.0;
            k = e;
        }
        for (std::size_t j = 0; j < n; ++j) {
            const auto u = static_cast<std::uint64_t>(j);
            if (random::uniform01(p.seed, 1000 + f, u) < p.occlusion) continue;
            const Pose& pose = feet_[j][f].pose;
            const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
            for (int m = 0; m < 2; ++m) {  // heel, toe
                const double along = m == 0 ? -p.offset_m : p.offset_m;
                const std::uint64_t key = 10 * u + static_cast<std::uint64_t>(m);
                Marker mk;
                mk.id = static_cast<int>(2 * f + static_cast<std::size_t>(m) + 1);
                mk.x_m = pose.x_m + along * c + p.noise_m * random::gaussian(p.seed, 2000 + 4 * f, key);
                mk.y_m = pose.y_m + along * s + p.noise_m * random::gaussian(p.seed, 2001 + 4 * f, key);
                mk.z_m = p.marker_height_m + height[j] + p.noise_m * random::gaussian(p.seed, 2002 + 4 * f, key);
                out[j].push_back(mk);
            }
        }
    }
    return out;
}

}  // namespace niw::sim
