// A family of simulated pavements (seed section 6; docs/pavement-slabs.md): slabs of both
// simulators (modal, pavement_slab.hpp; finite differences, pavement_plate.hpp) in
// concrete, asphalt and wood, 6-25 cm, of different sizes, outlines, monitored areas and
// sensor layouts, at 8-48 kHz, each with a fixed role: `dev` (a localizer may be developed
// on it) or `heldout` (only reported on). Also the scenes the family is judged on: a tour
// walk (steps inside, beyond, behind and beside the area up to 1 m out, and stretches of
// silence and of noise with no step) and a scattered library's points.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "niw/sim/pavement_plate.hpp"
#include "niw/sim/pavement_slab.hpp"
#include "niw/sim/pavement_walk.hpp"

namespace niw::sim {

enum class SlabModel { modal, plate };
std::string_view slab_model_name(SlabModel m);

// Where the accelerometers go: `arc` as in seed Figure 6.1 (just beyond the boundary on an
// arc about the area's centre, radius `sensor_r_m`), `around` (evenly on an ellipse
// `sensor_r_m` outside the area, all sides), `line` (a row along the boundary, `sensor_r_m`
// beyond it).
enum class SensorLayout { arc, around, line };
std::string_view sensor_layout_name(SensorLayout l);

struct SlabSpec {
    std::string name, role, material, about;
    SlabModel model = SlabModel::modal;
    double rate_hz = 8000.0;
    PavementArea area;
    int sensors = 8;
    SensorLayout layout = SensorLayout::arc;
    double sensor_r_m = 2.0;
    SlabParams modal;  // the modal slab (model modal)
    double modal_max_hz = 0.0;  // 0: 0.45 x rate
    PlateParams plate;  // the plate (model plate)

    double thickness_m() const { return model == SlabModel::modal ? modal.thickness_m : plate.thickness_m; }
};

// The family, in a fixed order; the first is today's default slab.
const std::vector<SlabSpec>& slab_family();
const SlabSpec* find_slab(std::string_view name);
// The family as CSV: name,role,model,material,thickness_cm,rate_hz,lines,cols,width_m,
// depth_m,sensors,layout,about.
std::string slab_family_csv();

// Where a sensor layout puts `count` sensors about an area.
std::vector<Point2> layout_sensors(const PavementArea& a, SensorLayout l, int count, double r_m);

// Either simulator behind one face. Recordings in g (1.0 = 9.80665 m/s^2) with the white
// sensor noise of pavement_walk.hpp; for the modal slab byte for byte what render() gives.
class SimulatedSlab {
public:
    explicit SimulatedSlab(const SlabSpec& spec);

    struct NoiseStretch {
        double t0_s = 0.0, t1_s = 0.0;  // fades in and out over 0.3 s
        double rms_m_s2 = 0.0;          // added noise, low-passed (one pole) at lowpass_hz
        double lowpass_hz = 150.0;
    };
    struct Recording {
        std::vector<Strike> strikes;
        double seconds = 1.0;
        std::uint64_t stream = 0;  // the noise stream (render's)
        std::vector<NoiseStretch> stretches;
    };
    // All recordings at once (the plate runs its grid once per sensor for all of them).
    std::vector<std::vector<float>> render(std::span<const Recording> recs, const NoiseParams& noise, std::uint64_t seed) const;

    bool on_slab(double x_m, double y_m) const;
    const SlabSpec& spec() const { return spec_; }
    const std::vector<Point2>& sensor_points() const { return sensors_; }
    // For the summary: modes (modal) or grid nodes (plate).
    std::string describe() const;

private:
    SlabSpec spec_;
    std::vector<Point2> sensors_;
    std::vector<PavementSlab> modal_;  // one or none
    std::vector<PlateSlab> plate_;     // one or none
};

// Where a step outside the area lies: beyond (y < 0, the forbidden side), behind (y >
// depth), beside (x < 0 or x > width, 0 <= y <= depth); inside.
std::string_view step_zone(const PavementArea& a, double x_m, double y_m);

// The tour: in turn a lane straight at the boundary (from 1 m behind the last line to 1 m
// beyond the boundary), a lane along lines 1-3 (from 1 m beside to 1 m past the area),
// a stretch of silence, steps anywhere inside, a stretch of noise, steps 0.1-1 m outside
// all round; repeated (lanes moved) until `steps`. Steps off the slab are dropped.
struct TourParams {
    int steps = 40;
    double silence_s = 3.0, noise_s = 3.0;
    double noise_rms_m_s2 = 0.005;  // the noise stretch: five times the default sensor noise, below 150 Hz
};
struct Tour {
    std::vector<StepTruth> steps;
    std::vector<SimulatedSlab::NoiseStretch> stretches;  // noise (rms > 0) and silence (rms 0)
    double seconds = 0.0;
};
Tour tour_walk(const SimulatedSlab& slab, const WalkParams& w, const TourParams& t, std::uint64_t seed);

// Points for a scattered library: `count` points in the area, at least `min_gap_m` apart.
std::vector<Point2> scattered_points(const PavementArea& a, int count, double min_gap_m, std::uint64_t seed);

}  // namespace niw::sim
