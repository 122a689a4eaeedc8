// The family of simulated pavements and their scenes (niw/sim/pavement_family.hpp).
#include "niw/sim/pavement_family.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "floor_random.hpp"

namespace niw::sim {

namespace {

enum : std::uint64_t { kTourLane = 0x74720001, kTourStep = 0x74720002, kTourPlace = 0x74720003, kTourTiming = 0x74720004,
                       kScatter = 0x74720005, kStretch = 0x74720100 };

// Materials (typical values): concrete E 30 GPa, 2400 kg/m^3; asphalt (at ~20 C) E ~5 GPa,
// 2300 kg/m^3, viscoelastic: a loss factor ten times concrete's; a wooden deck (boards on
// joists, smeared) E ~11 GPa along the boards, 550 kg/m^3.
struct Material {
    double youngs, poisson, density, loss, support;
};
Material material(std::string_view m)
{
    if (m == "asphalt") return {5e9, 0.35, 2300, 0.12, 12.0};
    if (m == "wood") return {11e9, 0.3, 550, 0.04, 10.0};
    return {30e9, 0.2, 2400, 0.015, 8.0};
}

SlabSpec modal_slab(std::string name, std::string role, std::string mat, double thick, double rate, PavementArea area, int sensors,
                    SensorLayout layout, double r, Point2 origin, double len_x, double len_y, std::string about)
{
    SlabSpec s;
    s.name = std::move(name), s.role = std::move(role), s.material = mat, s.about = std::move(about);
    s.model = SlabModel::modal, s.rate_hz = rate, s.area = area, s.sensors = sensors, s.layout = layout, s.sensor_r_m = r;
    const Material m = material(mat);
    s.modal.thickness_m = thick, s.modal.youngs_pa = m.youngs, s.modal.poisson = m.poisson, s.modal.density_kg_m3 = m.density;
    s.modal.loss_factor = m.loss, s.modal.support_decay_per_s = m.support;
    s.modal.origin_x_m = origin.x_m, s.modal.origin_y_m = origin.y_m, s.modal.length_x_m = len_x, s.modal.length_y_m = len_y;
    // Modes up to 2.5 kHz: a heel strike has little above, and the synthesis stays quick.
    s.modal_max_hz = std::min(2500.0, 0.45 * rate);
    return s;
}

SlabSpec plate_slab(std::string name, std::string role, std::string mat, double thick, double rate, PavementArea area, int sensors,
                    SensorLayout layout, double r, std::vector<Point2> outline, std::vector<PlateJoint> joints,
                    double inhomogeneity, double subgrade, double max_hz, std::uint64_t field_seed, std::string about)
{
    SlabSpec s;
    s.name = std::move(name), s.role = std::move(role), s.material = mat, s.about = std::move(about);
    s.model = SlabModel::plate, s.rate_hz = rate, s.area = area, s.sensors = sensors, s.layout = layout, s.sensor_r_m = r;
    const Material m = material(mat);
    PlateParams& p = s.plate;
    p.outline = std::move(outline), p.joints = std::move(joints);
    p.thickness_m = thick, p.youngs_pa = m.youngs, p.poisson = m.poisson, p.density_kg_m3 = m.density;
    p.loss_factor = m.loss, p.support_decay_per_s = m.support, p.subgrade_n_m3 = subgrade;
    p.inhomogeneity = inhomogeneity, p.field_seed = field_seed, p.max_hz = max_hz;
    return s;
}

PavementArea area(int lines, int cols, double width, double depth)
{
    PavementArea a;
    a.lines = lines, a.cols = cols, a.width_m = width, a.depth_m = depth;
    return a;
}

std::vector<SlabSpec> make_family()
{
    using L = SensorLayout;
    std::vector<SlabSpec> f;
    // Today's slab, exactly `niw sim pavement` without options.
    SlabSpec seed;
    seed.name = "c12-modal-seed", seed.role = "dev", seed.material = "concrete";
    seed.about = "the seed's set-up: 12 cm concrete, 7.3 x 6.5 m, 8 sensors on an arc beyond the boundary";
    f.push_back(seed);
    f.push_back(modal_slab("c20-modal-hall", "dev", "concrete", 0.20, 16000, area(5, 5, 3.0, 3.0), 6, L::arc, 2.4, {-3.0, -2.5}, 9.7,
                           8.3, "a hall floor: 20 cm concrete, 9.7 x 8.3 m, 6 sensors on a wider arc"));
    f.push_back(modal_slab("w6-modal-deck", "dev", "wood", 0.06, 22050, area(4, 4, 2.4, 2.4), 4, L::around, 0.6, {-1.5, -1.4}, 5.3,
                           4.9, "a wooden deck, 6 cm, 5.3 x 4.9 m, 4 sensors around the area"));
    f.push_back(modal_slab("c25-modal-thick", "heldout", "concrete", 0.25, 48000, area(6, 5, 3.5, 3.0), 8, L::around, 0.7,
                           {-2.8, -2.2}, 9.1, 7.7, "a 25 cm structural slab, 9.1 x 7.7 m, 8 sensors all round"));
    f.push_back(modal_slab("a8-modal-asphalt", "heldout", "asphalt", 0.08, 8000, area(6, 4, 2.5, 3.0), 5, L::line, 0.35, {-1.9, -1.7},
                           6.4, 5.8, "8 cm asphalt (high loss), 6.4 x 5.8 m, 5 sensors in a row beyond the boundary"));
    f.push_back(modal_slab("c10-modal-lobby", "heldout", "concrete", 0.10, 12000, area(4, 4, 3.2, 2.8), 7, L::around, 0.8,
                           {-2.6, -1.8}, 8.1, 6.9, "a lobby, 10 cm concrete, 8.1 x 6.9 m, 7 sensors around, 0.8 x 0.7 m tiles"));
    // A slab a user met: 8 cm, inhomogeneous, an expansion joint 0.8 m beside the area, an
    // irregular outline, 8 sensors at 44.1 kHz, 35 corners.
    f.push_back(plate_slab("c8-plate-joint", "dev", "concrete", 0.08, 44100, PavementArea{}, 8, L::arc, 2.0, default_plate_outline(),
                           {{{3.3, -1.5}, {3.2, 4.6}, 0.05}}, 0.15, 0.0, 1000, 11,
                           "8 cm concrete, irregular hexagon, 15% inhomogeneity, a joint 0.8 m beside the area"));
    f.push_back(plate_slab("a10-plate-street", "dev", "asphalt", 0.10, 16000, area(5, 4, 3.0, 3.0), 7, L::line, 0.4,
                           {{-2.5, -1.6}, {5.2, -2.0}, {5.6, 4.6}, {-2.0, 5.0}}, {}, 0.1, 5e7, 900, 12,
                           "10 cm asphalt on a subgrade (50 MN/m^3), skewed quadrilateral, 7 sensors in a row"));
    f.push_back(plate_slab("c25-plate-terrace", "dev", "concrete", 0.25, 24000, area(6, 5, 3.5, 3.5), 5, L::arc, 2.6,
                           {{-3.0, -2.5}, {6.5, -2.2}, {7.0, 5.5}, {-2.5, 6.0}}, {{{-2.8, 4.7}, {6.8, 4.6}, 0.1}, {{-1.6, -2.4}, {-1.5, 5.9}, 0.1}},
                           0.2, 0.0, 1000, 13, "25 cm concrete, 20% inhomogeneity, joints behind and beside the area, 5 sensors"));
    f.push_back(plate_slab("c15-plate-courtyard", "heldout", "concrete", 0.15, 32000, area(4, 5, 3.0, 2.4), 6, L::around, 0.6,
                           {{-2.2, -1.8}, {6.0, -1.8}, {6.0, 2.0}, {4.4, 2.0}, {4.4, 5.0}, {-2.2, 5.0}}, {}, 0.12, 0.0, 1000, 14,
                           "an L-shaped courtyard, 15 cm concrete, 6 sensors around the area"));
    f.push_back(plate_slab("a6-plate-path", "heldout", "asphalt", 0.06, 8000, area(5, 4, 2.0, 2.5), 4, L::arc, 1.7,
                           {{-1.8, -1.5}, {4.0, -1.7}, {4.2, 3.0}, {1.0, 4.4}, {-1.6, 3.8}}, {}, 0.1, 3e7, 700, 15,
                           "a 6 cm asphalt path on a soft subgrade, pentagon, 4 sensors"));
    std::vector<PlateJoint> seams;  // the deck's board seams, every 0.9 m, stiff-ish (screwed)
    for (double x = -0.7; x < 4.3; x += 0.9) seams.push_back({{x, -1.5}, {x, 4.3}, 0.3});
    f.push_back(plate_slab("w6-plate-deck", "heldout", "wood", 0.06, 48000, area(4, 4, 2.4, 2.4), 6, L::line, 0.3,
                           {{-1.6, -1.4}, {4.4, -1.4}, {4.4, 3.6}, {3.8, 4.2}, {-1.6, 4.2}}, std::move(seams), 0.1, 0.0, 900, 16,
                           "a wooden deck, 6 cm, seams every 0.9 m across the boundary, 6 sensors in a row"));
    return f;
}

}  // namespace

std::string_view slab_model_name(SlabModel m) { return m == SlabModel::modal ? "modal" : "plate"; }

std::string_view sensor_layout_name(SensorLayout l)
{
    return l == SensorLayout::arc ? "arc" : l == SensorLayout::around ? "around" : "line";
}

const std::vector<SlabSpec>& slab_family()
{
    static const std::vector<SlabSpec> family = make_family();
    return family;
}

const SlabSpec* find_slab(std::string_view name)
{
    for (const SlabSpec& s : slab_family())
        if (s.name == name) return &s;
    return nullptr;
}

std::string slab_family_csv()
{
    std::string out = "name,role,model,material,thickness_cm,rate_hz,lines,cols,width_m,depth_m,sensors,layout,about\n";
    for (const SlabSpec& s : slab_family()) {
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s,%s,%s,%s,%g,%g,%d,%d,%g,%g,%d,%s,\"%s\"\n", s.name.c_str(), s.role.c_str(),
                      std::string(slab_model_name(s.model)).c_str(), s.material.c_str(), s.thickness_m() * 100, s.rate_hz, s.area.lines,
                      s.area.cols, s.area.width_m, s.area.depth_m, s.sensors, std::string(sensor_layout_name(s.layout)).c_str(),
                      s.about.c_str());
        out += buf;
    }
    return out;
}

std::vector<Point2> layout_sensors(const PavementArea& a, SensorLayout l, int count, double r_m)
{
    if (l == SensorLayout::arc) return seed_sensors(a, count, r_m);
    std::vector<Point2> s;
    const double cx = a.width_m / 2.0, cy = a.depth_m / 2.0;
    for (int i = 0; i < count; ++i) {
        if (l == SensorLayout::around) {
            // Evenly by angle, starting off-axis so that no two sit symmetrically about the area.
            const double ang = 2.0 * std::numbers::pi * (i + 0.37) / count;
            s.push_back({cx + (cx + r_m) * std::cos(ang), cy + (cy + r_m) * std::sin(ang)});
        } else {
            const double f = count > 1 ? static_cast<double>(i) / (count - 1) : 0.5;
            s.push_back({-0.3 + f * (a.width_m + 0.6), -r_m});
        }
    }
    return s;
}

SimulatedSlab::SimulatedSlab(const SlabSpec& spec)
    : spec_(spec), sensors_(layout_sensors(spec.area, spec.layout, spec.sensors, spec.sensor_r_m))
{
    if (spec.model == SlabModel::modal) {
        modal_.emplace_back(spec.modal, sensors_, spec.rate_hz, spec.modal_max_hz);
        for (const Point2& p : sensors_)
            if (!modal_[0].on_plate(p.x_m, p.y_m)) throw std::invalid_argument("slab " + spec.name + ": a sensor is off the slab");
    } else {
        plate_.emplace_back(spec.plate, sensors_, spec.rate_hz);
    }
}

bool SimulatedSlab::on_slab(double x_m, double y_m) const
{
    return modal_.empty() ? plate_[0].on_plate(x_m, y_m) : modal_[0].on_plate(x_m, y_m);
}

std::string SimulatedSlab::describe() const
{
    char buf[200];
    if (!modal_.empty()) {
        std::snprintf(buf, sizeof buf, "%zu modes", modal_[0].modes());
    } else {
        const PlateGrid& g = plate_[0].grid();
        std::snprintf(buf, sizeof buf, "plate grid %zu nodes at %.1f cm, step %.1f us, up to %.0f Hz", g.nodes_inside(),
                      100 * g.spacing_m(), 1e6 * g.step_s(), g.max_hz());
    }
    return buf;
}

std::vector<std::vector<float>> SimulatedSlab::render(std::span<const Recording> recs, const NoiseParams& noise, std::uint64_t seed) const
{
    const std::size_t s_n = sensors_.size();
    std::vector<std::vector<float>> out;
    if (!modal_.empty()) {
        for (const Recording& r : recs) out.push_back(sim::render(modal_[0], r.strikes, r.seconds, noise, seed, r.stream));
    } else {
        std::vector<PlateSlab::Job> jobs;
        for (const Recording& r : recs) {
            if (!(r.seconds >= 0.0) || !std::isfinite(r.seconds)) throw std::invalid_argument("render: seconds must be >= 0");
            out.emplace_back(static_cast<std::size_t>(std::llround(r.seconds * spec_.rate_hz)) * s_n, 0.0f);
        }
        for (std::size_t i = 0; i < recs.size(); ++i) jobs.push_back({recs[i].strikes, out[i], 1.0 / kStandardGravity});
        plate_[0].add_strikes(jobs);
        for (std::size_t i = 0; i < recs.size(); ++i) add_sensor_noise(out[i], noise, seed, recs[i].stream);
    }
    // Noise stretches: white noise through a one-pole low-pass, faded in and out.
    for (std::size_t i = 0; i < recs.size(); ++i)
        for (std::size_t k = 0; k < recs[i].stretches.size(); ++k) {
            const NoiseStretch& st = recs[i].stretches[k];
            if (!(st.rms_m_s2 > 0.0)) continue;
            const double rate = spec_.rate_hz, a = std::exp(-2.0 * std::numbers::pi * st.lowpass_hz / rate);
            const double norm = std::sqrt((1 + a) / (1 - a)) * st.rms_m_s2 / kStandardGravity;  // unit-variance output
            const long f0 = std::max(0L, static_cast<long>(st.t0_s * rate));
            const long f1 = std::min(static_cast<long>(out[i].size() / s_n), static_cast<long>(st.t1_s * rate));
            for (std::size_t c = 0; c < s_n; ++c) {
                double y = 0.0;
                for (long f = f0; f < f1; ++f) {
                    const double t = f / rate, fade = std::clamp(std::min(t - st.t0_s, st.t1_s - t) / 0.3, 0.0, 1.0);
                    const double g = random::normal_pair(seed, kStretch + 64 * recs[i].stream + k, static_cast<std::uint64_t>(f) * s_n + c).first;
                    y = a * y + (1 - a) * g;
                    out[i][static_cast<std::size_t>(f) * s_n + c] += static_cast<float>(norm * y * fade);
                }
            }
        }
    return out;
}

std::string_view step_zone(const PavementArea& a, double x_m, double y_m)
{
    if (a.inside(x_m, y_m)) return "inside";
    if (y_m < 0) return "beyond";
    if (y_m > a.depth_m) return "behind";
    return "beside";
}

Tour tour_walk(const SimulatedSlab& slab, const WalkParams& w, const TourParams& tp, std::uint64_t seed)
{
    if (!(w.cadence_steps_per_min > 0.0) || !(w.step_length_m > 0.0) || tp.steps < 0)
        throw std::invalid_argument("tour: cadence and step length must be > 0, steps >= 0");
    const PavementArea& a = slab.spec().area;
    Tour tour;
    const double period = 60.0 / w.cadence_steps_per_min, v = w.variation, half = w.step_width_m / 2.0;
    double t = w.lead_in_s;
    std::uint64_t k = 0;
    auto full = [&] { return static_cast<int>(tour.steps.size()) >= tp.steps; };
    auto step = [&](double x, double y, int lane) {
        StepTruth s;
        s.x_m = x + 0.03 * v * random::gaussian(seed, kTourPlace, 2 * k);
        s.y_m = y + 0.03 * v * random::gaussian(seed, kTourPlace, 2 * k + 1);
        ++k;
        if (full() || !slab.on_slab(s.x_m, s.y_m)) return;
        s.t_s = t;
        s.inside = a.inside(s.x_m, s.y_m);
        a.nearest_tile(s.x_m, s.y_m, s.row, s.col);
        s.shoe = lane_shoe(w, lane);
        tour.steps.push_back(s);
        t += period * std::max(0.5, 1.0 + 0.02 * v * random::gaussian(seed, kTourTiming, k));
    };
    auto u = [&](int lane, int j) { return random::uniform01(seed, kTourLane, 8 * static_cast<std::uint64_t>(lane) + j); };
    for (int lane = 0; !full() && lane < 10000; ++lane) {
        const int phase = lane % 4;
        int foot = lane % 2;
        if (phase == 0) {  // straight at the boundary, from 1 m behind to 1 m beyond
            const double x = a.width_m * (0.1 + 0.8 * u(lane, 0));
            for (double y = a.depth_m + 1.0; y > -1.05 && !full(); y -= w.step_length_m) step(x + (foot++ % 2 ? half : -half), y, lane);
        } else if (phase == 1) {  // along lines 1-3, from 1 m beside to 1 m past
            const double y = a.depth_m * (0.05 + 0.45 * u(lane, 0));
            const bool right = u(lane, 1) < 0.5;
            for (double d = 0; d <= a.width_m + 2.0 && !full(); d += w.step_length_m)
                step(right ? -1.0 + d : a.width_m + 1.0 - d, y + (foot++ % 2 ? half : -half), lane);
            // Then silence: nothing but the sensors' noise.
            tour.stretches.push_back({t, t + tp.silence_s, 0.0, 150.0});
            t += tp.silence_s;
        } else if (phase == 2) {  // anywhere inside, then a stretch of noise
            for (int i = 0; i < 8 && !full(); ++i)
                step(a.width_m * random::uniform01(seed, kTourStep, 2 * k), a.depth_m * random::uniform01(seed, kTourStep, 2 * k + 1), lane);
            tour.stretches.push_back({t, t + tp.noise_s, tp.noise_rms_m_s2, 150.0});
            t += tp.noise_s;
        } else {  // 0.1-1 m outside, all round: beyond, beside, behind in turn
            for (int i = 0; i < 8 && !full(); ++i) {
                const double d = 0.1 + 0.9 * random::uniform01(seed, kTourStep, 2 * k);
                const double along = random::uniform01(seed, kTourStep, 2 * k + 1);
                const int side = i % 4;
                if (side == 0) step(-0.5 + (a.width_m + 1.0) * along, -d, lane);                    // beyond
                else if (side == 1) step(-d, a.depth_m * along, lane);                              // beside, left
                else if (side == 2) step(-0.5 + (a.width_m + 1.0) * along, a.depth_m + d, lane);    // behind
                else step(a.width_m + d, a.depth_m * along, lane);                                  // beside, right
            }
        }
        t += w.turn_pause_s;
    }
    tour.seconds = t + w.tail_s;
    return tour;
}

std::vector<Point2> scattered_points(const PavementArea& a, int count, double min_gap_m, std::uint64_t seed)
{
    std::vector<Point2> pts;
    for (std::uint64_t j = 0; static_cast<int>(pts.size()) < count; ++j) {
        if (j > 100000) throw std::invalid_argument("scattered library: the points do not fit in the area");
        const Point2 p{a.width_m * random::uniform01(seed, kScatter, 2 * j), a.depth_m * random::uniform01(seed, kScatter, 2 * j + 1)};
        bool ok = true;
        for (const Point2& q : pts) ok = ok && std::hypot(p.x_m - q.x_m, p.y_m - q.y_m) >= min_gap_m;
        if (ok) pts.push_back(p);
    }
    return pts;
}

}  // namespace niw::sim
