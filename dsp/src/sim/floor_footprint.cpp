// The sole's pressure integrated over the tiles, and the frames of the floor simulator:
// tile equilibrium to the corner sensors, then sensor noise, offsets and drift.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"
#include "niw/sim/floor_walker.hpp"
#include "niw/sim/plate_walker.hpp"

namespace niw::sim {

namespace {

using std::numbers::pi;

// The sole's outline along its length (t = 0 heel, 1 toe tip): the width of the part that
// touches the floor and the lateral offset of its middle, both in foot widths. The medial
// arch does not touch, so the midfoot band is narrow and lateral; toes lean medially.
struct Knot {
    double t, width, centre;
};
constexpr Knot kOutline[] = {
    {0.00, 0.20, 0.00},  {0.03, 0.50, 0.00},  {0.10, 0.64, 0.00}, {0.22, 0.62, 0.03},
    {0.32, 0.50, 0.14},  {0.45, 0.48, 0.18},  {0.58, 0.80, 0.08}, {0.70, 0.98, 0.00},
    {0.80, 0.96, -0.02}, {0.90, 0.82, -0.06}, {0.96, 0.58, -0.12}, {1.00, 0.15, -0.18},
};

Knot outline_at(double t)
{
    const Knot* k = kOutline;
    while (k[1].t < t && k + 2 != std::end(kOutline)) ++k;
    const double w = std::clamp((t - k[0].t) / (k[1].t - k[0].t), 0.0, 1.0);
    return {t, k[0].width + w * (k[1].width - k[0].width), k[0].centre + w * (k[1].centre - k[0].centre)};
}

// Pressure regions (heel, lateral midfoot, metatarsal heads, toes) as Gaussian patches:
// centre and spread along the foot (t) and across it (m, foot widths, lateral +), after
// plantar pressure maps of walking and standing.
struct Region {
    double t, st, m, sm;
};
constexpr Region kRegions[4] = {
    {0.12, 0.075, 0.00, 0.22},
    {0.42, 0.090, 0.17, 0.10},
    {0.71, 0.060, -0.03, 0.25},
    {0.91, 0.040, -0.14, 0.15},
};

double roll_weight(const SoleRoll& r, int k)
{
    switch (k) {
    case 0: return r.heel;
    case 1: return r.mid;
    case 2: return r.fore;
    default: return r.toe;
    }
}

}  // namespace

Footprint::Footprint(double length_m, double width_m, double spacing_m)
    : length_m_(length_m), width_m_(width_m), spacing_m_(spacing_m)
{
    if (!(std::isfinite(length_m) && std::isfinite(width_m) && std::isfinite(spacing_m) && length_m > 0 &&
          width_m > 0 && spacing_m > 0 && spacing_m <= std::min(length_m, width_m) / 4))
        throw std::invalid_argument("footprint: length, width > 0 and spacing <= a quarter of both");
    const int nu = std::max(4, static_cast<int>(std::lround(length_m / spacing_m)));
    const int nm = std::max(4, static_cast<int>(std::lround(width_m / spacing_m)));
    std::array<double, 4> total{};
    for (int i = 0; i < nu; ++i) {
        const double t = (i + 0.5) / nu;
        const Knot k = outline_at(t);
        for (int j = 0; j < nm; ++j) {
            const double m = (j + 0.5) / nm - 0.5;  // foot widths
            if (std::abs(m - k.centre) > k.width / 2) continue;
            Sample s;
            s.u = (t - 0.5) * length_m;
            s.m = m * width_m;
            for (int r = 0; r < 4; ++r) {
                const double a = (t - kRegions[r].t) / kRegions[r].st, b = (m - kRegions[r].m) / kRegions[r].sm;
                s.density[r] = std::exp(-0.5 * (a * a + b * b));
                total[r] += s.density[r];
            }
            samples_.push_back(s);
        }
    }
    for (Sample& s : samples_)
        for (int r = 0; r < 4; ++r) {
            s.density[r] /= total[r];
            lateral_moment_[r] += s.density[r] * s.m / (width_m / 2);
        }
}

double Footprint::area_m2() const
{
    const double cell = (length_m_ / std::max(4L, std::lround(length_m_ / spacing_m_))) *
                        (width_m_ / std::max(4L, std::lround(width_m_ / spacing_m_)));
    return cell * static_cast<double>(samples_.size());
}

Footprint::Load Footprint::press(const floor::Geometry& g, const Pose& pose, int side, double force_n,
                                 const SoleRoll& roll, std::span<TileSum> tiles) const
{
    Load out;
    out.centroid = {pose.x_m, pose.y_m};
    const double tilt = std::clamp(roll.tilt, -0.8, 0.8), half = width_m_ / 2;
    // The density sums to 1 per region, and the tilt adds its lateral moment: this is the
    // sum of the weights below, so the sole carries exactly force_n.
    double norm = 0.0;
    for (int r = 0; r < 4; ++r) norm += std::max(0.0, roll_weight(roll, r)) * (1.0 + tilt * lateral_moment_[r]);
    const double scale = norm > 0.0 && std::isfinite(force_n) ? force_n / norm : 0.0;
    const std::array<double, 4> w = {std::max(0.0, roll.heel), std::max(0.0, roll.mid), std::max(0.0, roll.fore),
                                     std::max(0.0, roll.toe)};
    const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
    const double lateral = side == 0 ? 1.0 : -1.0;  // the left foot's lateral edge is on its left
    Accumulator sum{tiles, out};
    for (const Sample& k : samples_) {
        const double v = lateral * k.m;
        const double x = pose.x_m + k.u * c - v * s, y = pose.y_m + k.u * s + v * c;
        const int tile = g.tile_at({x, y});
        if (tile < 0) continue;
        sum.add(tile,
                scale * (w[0] * k.density[0] + w[1] * k.density[1] + w[2] * k.density[2] + w[3] * k.density[3]) *
                    (1.0 + tilt * k.m / half),
                x, y);
    }
    sum.finish();
    return out;
}

// --- the simulator ---------------------------------------------------------------------

const char* validate(const SensorErrors& e)
{
    auto in = [](double x, double hi) { return std::isfinite(x) && x >= 0.0 && x <= hi; };
    if (!in(e.noise_n, 1000.0)) return "noise must be 0..1000 N";
    if (!in(e.offset_n, 10000.0)) return "offset must be 0..10000 N";
    if (!in(e.drift_n, 10000.0)) return "drift must be 0..10000 N";
    if (!in(e.gain, 0.5)) return "gain error must be 0..0.5";
    return nullptr;
}

FloorSimulator::FloorSimulator(const floor::Geometry& g, const FloorSimParams& p)
    : geometry_(g), params_(p), footprint_(p.walker.foot_length_m, p.walker.foot_width_m)
{
    if (!g.valid()) throw std::invalid_argument("invalid floor geometry");
    if (!(std::isfinite(p.rate_hz) && p.rate_hz > 0.0 && p.rate_hz <= 20000.0))
        throw std::invalid_argument("rate must be in (0, 20000] Hz");
    if (!(std::isfinite(p.seconds) && p.seconds > 0.0 && p.seconds <= 86400.0))
        throw std::invalid_argument("seconds must be in (0, 86400]");
    if (const char* why = validate(p.errors)) throw std::invalid_argument(why);
    if (p.model == WalkerModel::plate)
        plate_walkers_ = make_plate_walkers(p.script, p.walker, g, p.seconds, p.seed, p.at, p.lane);
    else
        walkers_ = make_walkers(p.script, p.walker, g, p.seconds, p.seed, p.at, p.lane);
    tiles_.resize(static_cast<std::size_t>(g.tiles()));
    clean_.resize(static_cast<std::size_t>(g.sensors()));
    feet_.resize(2 * (walkers_.size() + plate_walkers_.size()));
    const std::size_t n = clean_.size();
    offset_.resize(n);
    drift_amp_.resize(n);
    drift_omega_.resize(n);
    drift_phase_.resize(n);
    const std::uint64_t key = random::mix(p.seed, 3);
    for (std::size_t i = 0; i < n; ++i) {
        offset_[i] = p.errors.offset_n * (2.0 * random::uniform01(key, i, 0) - 1.0);
        drift_amp_[i] = p.errors.drift_n * random::uniform01(key, i, 1);
        drift_omega_[i] = 2.0 * pi / (60.0 + 240.0 * random::uniform01(key, i, 2));
        drift_phase_[i] = 2.0 * pi * random::uniform01(key, i, 3);
    }
    noise_key_ = random::mix(p.seed, 4);
    // gains from a key of their own, so that a run without gain errors draws as before
    gain_.assign(n, 0.0);
    const std::uint64_t gain_key = random::mix(p.seed, 5);
    if (p.errors.gain > 0.0)
        for (std::size_t i = 0; i < n; ++i) gain_[i] = p.errors.gain * (2.0 * random::uniform01(gain_key, i, 0) - 1.0);
}

FloorSimulator::~FloorSimulator() = default;

std::span<const PlateWalker> FloorSimulator::plate_walkers() const { return plate_walkers_; }

std::vector<GestureEvent> FloorSimulator::gestures(double seconds) const
{
    std::vector<GestureEvent> out;
    for (const Walker& w : walkers_)
        for (const GestureEvent& e : w.gestures(seconds)) out.push_back(e);
    for (const PlateWalker& w : plate_walkers_)
        for (const GestureEvent& e : w.gestures(seconds)) out.push_back(e);
    return out;
}

long FloorSimulator::frame_count() const
{
    return std::max(1L, static_cast<long>(std::ceil(params_.seconds * params_.rate_hz - 1e-9)));
}

void FloorSimulator::frame(long n, std::span<float> out)
{
    if (out.size() != clean_.size()) throw std::invalid_argument("frame: wrong number of sensors");
    const double t = time_s(n);
    std::fill(tiles_.begin(), tiles_.end(), Footprint::TileSum{});
    // A foot's truth: where it is and, in stance, what its sole put on the floor.
    const auto record = [&](std::size_t k, const auto& fs, auto press) {
        FootTruth& ft = feet_[k];
        ft.pose = fs.pose;
        ft.stance = fs.stance;
        ft.body_force_n = fs.force_n;
        ft.force_n = 0.0;
        ft.centroid = {fs.pose.x_m, fs.pose.y_m};
        ft.contact = false;
        if (!fs.stance) return;
        const Footprint::Load load = press();
        ft.force_n = load.force_n;
        ft.centroid = load.centroid;
        ft.contact = load.samples_on_floor > 0;
    };
    for (std::size_t w = 0; w < walkers_.size(); ++w) {
        const WalkerState st = walkers_[w].state(t);
        for (int side = 0; side < 2; ++side) {
            const FootState& fs = st.feet[static_cast<std::size_t>(side)];
            record(2 * w + static_cast<std::size_t>(side), fs,
                   [&] { return footprint_.press(geometry_, fs.pose, side, fs.force_n, fs.roll, tiles_); });
        }
    }
    for (std::size_t w = 0; w < plate_walkers_.size(); ++w) {
        const PlateState st = plate_walkers_[w].state(t);
        for (int side = 0; side < 2; ++side) {
            const PlateFoot& fs = st.feet[static_cast<std::size_t>(side)];
            record(2 * w + static_cast<std::size_t>(side), fs,
                   [&] { return plate_walkers_[w].sole().press(geometry_, fs, side, tiles_); });
        }
    }
    std::fill(clean_.begin(), clean_.end(), 0.0f);
    for (int r = 0; r < geometry_.rows; ++r)
        for (int c = 0; c < geometry_.cols; ++c) {
            const Footprint::TileSum& ts = tiles_[static_cast<std::size_t>(geometry_.tile_index(r, c))];
            if (!(ts.force_n > 0.0)) continue;
            const floor::Point at{ts.moment_x / ts.force_n, ts.moment_y / ts.force_n};
            const auto corner = floor::corner_forces(geometry_, r, c, ts.force_n, at);
            for (int k = 0; k < 4; ++k)
                clean_[static_cast<std::size_t>(geometry_.sensor_index(r, c, k >> 1, k & 1))] =
                    static_cast<float>(corner[static_cast<std::size_t>(k)]);
        }
    const double sigma = params_.errors.noise_n;
    const auto frame_key = static_cast<std::uint64_t>(n);
    for (std::size_t i = 0; i < clean_.size(); i += 2) {
        const auto [z0, z1] = random::normal_pair(noise_key_, frame_key, i / 2);
        for (std::size_t k = 0; k < 2 && i + k < clean_.size(); ++k) {
            const std::size_t j = i + k;
            const double drift = drift_amp_[j] * (std::sin(drift_omega_[j] * t + drift_phase_[j]) - std::sin(drift_phase_[j]));
            out[j] = static_cast<float>(clean_[j] * (1.0 + gain_[j]) + offset_[j] + drift + sigma * (k == 0 ? z0 : z1));
        }
    }
}

}  // namespace niw::sim
