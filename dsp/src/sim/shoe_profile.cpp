#include "niw/sim/shoe_profile.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "niw/fsr/fsr_model.hpp"

namespace niw::sim {

namespace {

constexpr double kGravity = 9.80665;

// A raised-cosine rise from `a` to a peak of 1 at `p` and fall back to 0 at `b`: smooth
// (zero slope) at both ends and at the peak, like a load that builds and releases.
double bump(double s, double a, double p, double b)
{
    if (!(s > a && s < b)) return 0.0;
    if (s <= p) return 0.5 * (1.0 - std::cos(std::numbers::pi * (s - a) / (p - a)));
    return 0.5 * (1.0 + std::cos(std::numbers::pi * (s - p) / (b - p)));
}

// Step-to-step variation must be the same on every machine and library, so the random
// numbers are made here (splitmix64 and Box-Muller) rather than by <random>'s
// distributions, whose algorithms the standard leaves open.
std::uint64_t splitmix64(std::uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

double uniform01(std::uint64_t seed, std::uint64_t k, std::uint64_t j)
{
    const std::uint64_t r = splitmix64(splitmix64(seed ^ splitmix64(k)) + j);
    return (static_cast<double>(r >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
}

// Standard normal, clipped at 3 sigma so that no step is absurd.
double gaussian(std::uint64_t seed, std::uint64_t k, std::uint64_t j)
{
    const double u1 = uniform01(seed, k, 2 * j), u2 = uniform01(seed, k, 2 * j + 1);
    const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    return std::clamp(g, -3.0, 3.0);
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

// Heel: loaded from heel strike, peak at about 13% of stance (loading response), off the
// ground by mid-stance (heel off). Toe: from foot flat, peak at push-off, off at toe off.
double WalkingProfile::heel_shape(double s) { return bump(s, 0.0, 0.13, 0.55); }
double WalkingProfile::toe_shape(double s) { return bump(s, 0.15, 0.80, 1.0); }

WalkingProfile::WalkingProfile(const GaitParams& p, double duration_s) : params_(p)
{
    if (!(std::isfinite(p.cadence_steps_per_min) && p.cadence_steps_per_min >= 30.0 &&
          p.cadence_steps_per_min <= 200.0))
        throw std::invalid_argument("cadence must be 30..200 steps per minute");
    if (!(finite_positive(p.body_mass_kg) && p.body_mass_kg <= 300.0))
        throw std::invalid_argument("body mass must be in (0, 300] kg");
    if (!(p.stance_fraction >= 0.5 && p.stance_fraction <= 0.8))
        throw std::invalid_argument("stance fraction must be 0.5..0.8 of a stride");
    if (!(finite_positive(p.heel_share) && finite_positive(p.toe_share) &&
          p.heel_share <= 1.0 && p.toe_share <= 1.0))
        throw std::invalid_argument("heel and toe shares must be in (0, 1]");
    if (!(p.variation >= 0.0 && p.variation <= 0.1))
        throw std::invalid_argument("step variation must be 0..0.1");
    if (!(std::isfinite(duration_s) && duration_s >= 0.0 && duration_s <= 1e6))
        throw std::invalid_argument("duration must be 0..1e6 s");

    const double interval = 60.0 / p.cadence_steps_per_min;
    const double weight_n = p.body_mass_kg * kGravity;
    const double v = p.variation;
    double t = -0.5 * interval;  // the left foot strikes first, at half a step
    for (std::uint64_t k = 0; t <= duration_s; ++k) {
        Step s;
        s.foot = static_cast<int>((k + 1) % 2);  // k = 0 is the right foot, already down
        s.strike_s = t;
        const double stride = 2.0 * interval;
        s.stance_s = p.stance_fraction * stride * (1.0 + 0.5 * v * gaussian(p.seed, k, 0));
        s.heel_peak_n = p.heel_share * weight_n * (1.0 + v * gaussian(p.seed, k, 1));
        s.toe_peak_n = p.toe_share * weight_n * (1.0 + v * gaussian(p.seed, k, 2));
        steps_.push_back(s);
        t += interval * (1.0 + 0.5 * v * gaussian(p.seed, k, 3));
    }
}

ShoeForces WalkingProfile::forces(double t) const
{
    ShoeForces f{};
    if (!std::isfinite(t)) return f;
    // Only the last few steps struck at or before t can still be on the ground; a foot's
    // earlier stance has ended (its shapes are zero past toe off), so adding them is safe
    // and keeps the load continuous even if a long stance meets the foot's next strike.
    auto it = std::upper_bound(steps_.begin(), steps_.end(), t,
                               [](double x, const Step& s) { return x < s.strike_s; });
    for (int back = 0; back < 4 && it != steps_.begin(); ++back) {
        const Step& s = *--it;
        const double phase = (t - s.strike_s) / s.stance_s;
        f[2 * s.foot] += s.heel_peak_n * heel_shape(phase);
        f[2 * s.foot + 1] += s.toe_peak_n * toe_shape(phase);
    }
    return f;
}

CsvProfile CsvProfile::parse(std::string_view text)
{
    CsvProfile p;
    std::size_t pos = 0;
    int line_no = 0;
    bool header_seen = false;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
        const auto where = "line " + std::to_string(line_no) + ": ";
        double v[5];
        int n = 0;
        bool numeric = true;
        std::size_t c = 0;
        while (true) {
            std::size_t comma = line.find(',', c);
            std::string_view field = line.substr(c, comma == std::string_view::npos ? line.npos : comma - c);
            while (!field.empty() && (field.front() == ' ' || field.front() == '\t')) field.remove_prefix(1);
            while (!field.empty() && (field.back() == ' ' || field.back() == '\t')) field.remove_suffix(1);
            if (n < 5) {
                auto [q, ec] = std::from_chars(field.data(), field.data() + field.size(), v[n]);
                if (ec != std::errc() || q != field.data() + field.size() || field.empty())
                    numeric = false;
            }
            ++n;
            if (comma == std::string_view::npos) break;
            c = comma + 1;
        }
        if (n != 5)
            throw std::invalid_argument(where + "expected 5 columns t,left_heel,left_toe,right_heel,right_toe, got " +
                                        std::to_string(n));
        if (!numeric) {
            if (!header_seen && p.t_.empty()) {  // the header line
                header_seen = true;
                continue;
            }
            throw std::invalid_argument(where + "not a number");
        }
        for (double x : v)
            if (!std::isfinite(x)) throw std::invalid_argument(where + "not a finite number");
        for (int i = 1; i < 5; ++i)
            if (v[i] < 0.0) throw std::invalid_argument(where + "negative force");
        if (!p.t_.empty() && !(v[0] > p.t_.back()))
            throw std::invalid_argument(where + "t must increase from row to row");
        p.t_.push_back(v[0]);
        p.f_.push_back({v[1], v[2], v[3], v[4]});
        header_seen = true;
    }
    if (p.t_.empty()) throw std::invalid_argument("no data rows");
    return p;
}

CsvProfile CsvProfile::load(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::invalid_argument("cannot read '" + path + "'");
    std::ostringstream s;
    s << in.rdbuf();
    try {
        return parse(s.str());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(path + ": " + e.what());
    }
}

ShoeForces CsvProfile::forces(double t) const
{
    if (!(t > t_.front())) return f_.front();
    if (!(t < t_.back())) return f_.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
    const double a = (t - t_[i - 1]) / (t_[i] - t_[i - 1]);
    ShoeForces f;
    for (int c = 0; c < kShoeChannels; ++c) f[c] = f_[i - 1][c] + a * (f_[i][c] - f_[i - 1][c]);
    return f;
}

std::vector<double> press_forces(int channel, int points)
{
    if (channel < 0 || channel >= kShoeChannels) throw std::invalid_argument("channel must be 0..3");
    if (points < 2 || points > 10000) throw std::invalid_argument("press points must be 2..10000");
    const fsr::DividerFrontEnd fe = fsr::default_front_end(channel);
    const double lo = fe.fsr.actuation_n;
    const int saturated_code = fe.adc_code(1e12);
    const double hi = fe.force_for_code(saturated_code - 10);
    std::vector<double> f(static_cast<std::size_t>(points));
    for (int k = 0; k < points; ++k)
        f[static_cast<std::size_t>(k)] = lo * std::pow(hi / lo, static_cast<double>(k) / (points - 1));
    return f;
}

PressProfile::PressProfile(int points, double dwell_s, double start_s)
    : points_(points), dwell_s_(dwell_s), start_s_(start_s)
{
    if (!finite_positive(dwell_s)) throw std::invalid_argument("press dwell must be positive");
    if (!(std::isfinite(start_s) && start_s >= 0.0)) throw std::invalid_argument("press start must be >= 0");
    for (int c = 0; c < kShoeChannels; ++c) sweeps_[c] = press_forces(c, points);
}

PressProfile::Segment PressProfile::segment(double t) const
{
    const double k = std::floor((t - start_s_) / dwell_s_);
    if (!(k >= 0.0 && k < static_cast<double>(kShoeChannels) * points_)) return {-1, -1, 0.0};
    const int i = static_cast<int>(k);
    const int c = i / points_, j = i % points_;
    return {c, j, sweeps_[c][static_cast<std::size_t>(j)]};
}

ShoeForces PressProfile::forces(double t) const
{
    ShoeForces f{};
    const Segment s = segment(t);
    if (s.channel >= 0) f[s.channel] = s.force_n;
    return f;
}

double PressProfile::dither_lsb(int channel, double t) const
{
    const Segment s = segment(t);
    if (s.channel != channel) return 0.0;
    const double k = (t - start_s_) / dwell_s_;
    return (k - std::floor(k)) - 0.5;
}

double PressProfile::end_s() const { return start_s_ + kShoeChannels * points_ * dwell_s_; }

}  // namespace niw::sim
