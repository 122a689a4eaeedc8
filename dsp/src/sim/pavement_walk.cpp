// The pavement simulator's scene: area, sensors, walks, taps, recordings
// (niw/sim/pavement_walk.hpp).
#include "niw/sim/pavement_walk.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"

namespace niw::sim {

namespace {

// Streams of the counter-based generator (floor_random.hpp), one per kind of draw.
enum : std::uint64_t {
    kLane = 0x70610001,
    kPlace = 0x70610002,
    kTiming = 0x70610003,
    kRandomStep = 0x70610004,
    kPulse = 0x70610005,
    kTapPulse = 0x70610006,
    kTapPlace = 0x70610007,
    kNoise = 0x70610100,
};

double uniform(std::uint64_t seed, std::uint64_t k, std::uint64_t j, double lo, double hi)
{
    return lo + (hi - lo) * random::uniform01(seed, k, j);
}

StrikePulse varied(StrikePulse p, double variation, std::uint64_t seed, std::uint64_t stream, std::uint64_t index)
{
    p.peak_n *= std::max(0.3, 1.0 + 0.15 * variation * random::gaussian(seed, stream, 4 * index));
    p.rise_s *= std::max(0.5, 1.0 + 0.10 * variation * random::gaussian(seed, stream, 4 * index + 1));
    p.click_n *= std::max(0.0, 1.0 + 0.30 * variation * random::gaussian(seed, stream, 4 * index + 2));
    return p;
}

}  // namespace

void PavementArea::nearest_tile(double x_m, double y_m, int& row, int& col) const
{
    // On a regular grid the nearest tile is the containing one with its indices clamped.
    col = std::clamp(static_cast<int>(std::floor(x_m / tile_w())), 0, cols - 1);
    row = std::clamp(static_cast<int>(std::floor(y_m / tile_d())), 0, lines - 1);
}

std::vector<Point2> seed_sensors(const PavementArea& a, int count, double radius_m, double first_deg, double last_deg)
{
    std::vector<Point2> s;
    const double cx = a.width_m / 2.0, cy = a.depth_m / 2.0;
    for (int i = 0; i < count; ++i) {
        const double f = count > 1 ? static_cast<double>(i) / (count - 1) : 0.5;
        const double ang = (first_deg + f * (last_deg - first_deg)) * std::numbers::pi / 180.0;
        s.push_back({cx + radius_m * std::cos(ang), cy + radius_m * std::sin(ang)});
    }
    return s;
}

std::string_view shoe_name(Shoe s) { return s == Shoe::hard ? "hard" : "soft"; }

Shoe lane_shoe(const WalkParams& w, int lane)
{
    return w.shoes == WalkParams::Shoes::hard ? Shoe::hard : w.shoes == WalkParams::Shoes::soft ? Shoe::soft : (lane % 2 ? Shoe::soft : Shoe::hard);
}

StrikePulse nominal_pulse(Shoe s)
{
    StrikePulse p;
    if (s == Shoe::hard) {
        p.rise_s = 0.004;
        p.peak_n = 450.0;
        p.click_n = 120.0;
        p.click_duration_s = 0.0008;
    } else {
        p.rise_s = 0.012;
        p.peak_n = 550.0;
        p.click_n = 0.0;
    }
    return p;
}

bool parse_walk_script(std::string_view name, WalkScript& out)
{
    for (WalkScript s : {WalkScript::towards, WalkScript::along, WalkScript::random, WalkScript::mixed})
        if (walk_script_name(s) == name) {
            out = s;
            return true;
        }
    return false;
}

std::string_view walk_script_name(WalkScript s)
{
    switch (s) {
    case WalkScript::towards: return "towards";
    case WalkScript::along: return "along";
    case WalkScript::random: return "random";
    case WalkScript::mixed: return "mixed";
    }
    return "?";
}

std::vector<StepTruth> walk_steps(const PavementArea& a, const SlabParams& slab, const WalkParams& w, std::uint64_t seed)
{
    if (!(w.cadence_steps_per_min > 0.0) || !(w.step_length_m > 0.0) || w.steps < 0)
        throw std::invalid_argument("walk: cadence and step length must be > 0, steps >= 0");
    std::vector<StepTruth> out;
    const double period = 60.0 / w.cadence_steps_per_min;
    const double v = w.variation;
    double t = w.lead_in_s;
    std::uint64_t k = 0;  // step counter for the draws
    // A step at (x, y) at time t on `lane`.
    auto step = [&](double x, double y, int lane) {
        StepTruth s;
        s.x_m = x + 0.03 * v * random::gaussian(seed, kPlace, 2 * k);
        s.y_m = y + 0.03 * v * random::gaussian(seed, kPlace, 2 * k + 1);
        s.t_s = t;
        s.inside = a.inside(s.x_m, s.y_m);
        a.nearest_tile(s.x_m, s.y_m, s.row, s.col);
        s.shoe = lane_shoe(w, lane);
        out.push_back(s);
        t += period * std::max(0.5, 1.0 + 0.02 * v * random::gaussian(seed, kTiming, k));
        ++k;
    };
    const double half_width = w.step_width_m / 2.0;
    for (int lane = 0; static_cast<int>(out.size()) < w.steps; ++lane) {
        WalkScript s = w.script;
        if (s == WalkScript::mixed) s = lane % 3 == 0 ? WalkScript::towards : lane % 3 == 1 ? WalkScript::along : WalkScript::random;
        const auto lane_u = [&](int j) { return random::uniform01(seed, kLane, 4 * static_cast<std::uint64_t>(lane) + j); };
        int foot = lane % 2;
        if (s == WalkScript::towards) {
            // From 1 m behind line 6 straight at the boundary, to one step beyond it.
            const double x = 0.15 * a.width_m + 0.7 * a.width_m * lane_u(0);
            for (double y = a.depth_m + 1.0; y > -0.6 && static_cast<int>(out.size()) < w.steps; y -= w.step_length_m)
                step(x + (foot++ % 2 ? half_width : -half_width), y, lane);
        } else if (s == WalkScript::along) {
            // Along lines 1-3 from 1 m beside the area to 1 m past its other side.
            const double y = 0.1 * a.depth_m + 0.37 * a.depth_m * lane_u(0);
            const bool rightwards = lane_u(1) < 0.5;
            const double x0 = rightwards ? -1.0 : a.width_m + 1.0, dx = rightwards ? w.step_length_m : -w.step_length_m;
            for (double x = x0; (rightwards ? x < a.width_m + 1.0 : x > -1.0) && static_cast<int>(out.size()) < w.steps; x += dx)
                step(x, y + (foot++ % 2 ? half_width : -half_width), lane);
        } else {
            // Anywhere in the area and up to 0.7 m around it (beyond the boundary too).
            for (int i = 0; i < 8 && static_cast<int>(out.size()) < w.steps; ++i) {
                const std::uint64_t j = 64 * static_cast<std::uint64_t>(lane) + 2 * static_cast<std::uint64_t>(i);
                step(uniform(seed, kRandomStep, j, -0.7, a.width_m + 0.7), uniform(seed, kRandomStep, j + 1, -0.7, a.depth_m + 0.7),
                     lane);
            }
        }
        t += w.turn_pause_s;
    }
    for (const StepTruth& s : out)
        if (!(s.x_m > slab.origin_x_m && s.x_m < slab.origin_x_m + slab.length_x_m && s.y_m > slab.origin_y_m &&
              s.y_m < slab.origin_y_m + slab.length_y_m))
            throw std::invalid_argument("walk: a step falls off the slab");
    return out;
}

std::vector<Strike> step_strikes(std::span<const StepTruth> steps, const WalkParams& w, std::uint64_t seed)
{
    std::vector<Strike> out;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        Strike s;
        s.t_s = steps[i].t_s;
        s.x_m = steps[i].x_m;
        s.y_m = steps[i].y_m;
        s.pulse = varied(nominal_pulse(steps[i].shoe), w.variation, seed, kPulse, i);
        out.push_back(s);
    }
    return out;
}

std::vector<Tap> corner_taps(const PavementArea& a, const TapParams& p, std::uint64_t seed)
{
    std::vector<Tap> out;
    std::uint64_t k = 0;
    for (int r = 0; r <= a.lines; ++r)
        for (int c = 0; c <= a.cols; ++c)
            for (int take = 0; take < p.takes; ++take, ++k) {
                Tap t;
                t.row = r, t.col = c, t.take = take;
                const Point2 at = a.corner(r, c);
                // A tap lands within ~5 mm of the marked corner.
                t.strike.x_m = at.x_m + 0.005 * p.variation * random::gaussian(seed, kTapPlace, 2 * k);
                t.strike.y_m = at.y_m + 0.005 * p.variation * random::gaussian(seed, kTapPlace, 2 * k + 1);
                t.strike.t_s = p.lead_in_s;
                t.strike.pulse = varied(nominal_pulse(p.shoe), p.variation, seed, kTapPulse, k);
                out.push_back(t);
            }
    return out;
}

std::vector<float> render(const PavementSlab& slab, std::span<const Strike> strikes, double seconds,
                          const NoiseParams& noise, std::uint64_t seed, std::uint64_t stream)
{
    if (!(seconds >= 0.0) || !std::isfinite(seconds) || !(noise.rms_m_s2 >= 0.0))
        throw std::invalid_argument("render: seconds and noise must be >= 0");
    const std::size_t s_n = slab.sensors();
    const std::size_t frames = static_cast<std::size_t>(std::llround(seconds * slab.rate_hz()));
    std::vector<float> out(frames * s_n, 0.0f);
    for (const Strike& s : strikes) slab.add_strike(s, out, 1.0 / kStandardGravity);
    add_sensor_noise(out, noise, seed, stream);
    return out;
}

void add_sensor_noise(std::span<float> out, const NoiseParams& noise, std::uint64_t seed, std::uint64_t stream)
{
    if (!(noise.rms_m_s2 > 0.0)) return;
    const double sd = noise.rms_m_s2 / kStandardGravity;
    for (std::size_t i = 0; i < out.size(); i += 2) {
        const auto [g0, g1] = random::normal_pair(seed, kNoise + stream, i / 2);
        out[i] += static_cast<float>(sd * g0);
        if (i + 1 < out.size()) out[i + 1] += static_cast<float>(sd * g1);
    }
}

}  // namespace niw::sim
