// Reading of [erosion] (with [erosion.jet], [erosion.geometry], [erosion.particles]) and
// [pilot_gain] (with [pilot_gain.eq32], [pilot_gain.curve]). Keys carry their unit in the
// name when it is not SI (boss_width_mm, characteristic_diameter_um, inlet_pressure_MPa, ..._deg);
// converted to SI here.
#include "engine/config/erosion.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/units.hpp"

namespace servolife {

namespace {

using namespace units;

void read_jet(const TableReader& j, ErosionParams& p) {
  const auto pos = Range::positive();
  p.inlet_pressure = j.derived_number("inlet_pressure_MPa", "MPa", pos, kInletFormula) * kMPa;
  p.outlet_pressure =
      j.derived_number("outlet_pressure_MPa", "MPa", Range::non_negative(), kOutletFormula) * kMPa;
  p.oil_density = j.derived_number("oil_density", "kg/m³", pos, kOilDensityFormula);
  p.oil_viscosity = j.derived_number("oil_viscosity", "Pa·s", pos, kOilViscosityFormula);
  p.velocity_coefficient = j.number("velocity_coefficient", "-", Range::open_closed(0.0, 1.0));
}

// `boss_view` reads the boss width: inert for the life model when the offset it evaluates the
// rate at lies on the boss whatever its width (read_erosion).
void read_geometry(const TableReader& g, const TableReader& boss_view, ErosionParams& p) {
  const auto pos = Range::positive();
  p.nozzle_width = g.number("nozzle_width_mm", "mm", pos) * kMm;
  // Eq. 29 per unit boss area: the particle mass flow through the jet (∝ its area Cc·w·H) and
  // the rate per unit mass flow (∝ 1/area) cancel H; it sets the pilot flow of the figures.
  p.nozzle_depth = g.not_in_life_model(
                        "the erosion rate of a class does not depend on it: the particle mass "
                        "flow through the jet (∝ its area Cc·w·H) and the rate per unit mass "
                        "flow (∝ 1/area) cancel H (Eq. 29 per unit boss area); it sets the pilot "
                        "flow of the figures")
                       .number("nozzle_depth_mm", "mm", pos) *
                   kMm;
  p.contraction_coefficient =
      g.number("contraction_coefficient", "-", Range::open_closed(0.0, 1.0));
  p.boss_width = boss_view.number("boss_width_mm", "mm", pos) * kMm;
  p.standoff = g.number("standoff_mm", "mm", pos) * kMm;
  p.mixing_layer_spread = g.number("mixing_layer_spread", "-", pos);
}

void read_particles(const TableReader& t, ErosionParams& p) {
  const auto pos = Range::positive();
  p.size.characteristic_diameter = t.number("characteristic_diameter_um", "µm", pos) * kUm;
  p.size.spread = t.number("spread", "-", Range::open(0.0, 20.0));
  // A solid's density (silica 2650, steel 7800): 1-1e5 kg/m³ keeps the impaction terms finite.
  p.particle_density = t.number("density", "kg/m³", Range::closed(1.0, 1e5));
  const double ref_um = t.number("count_reference_size_um", "µm", pos);
  for (const double s : kGjbSizes) {
    if (std::abs(ref_um * kUm - s) <= 1e-9 * s) {
      p.count_reference_size = s;
      return;
    }
  }
  t.fail("count_reference_size_um",
         fmt::format("{} µm is not a size of the GJB420B table; allowed: 1, 5, 15, 25, 50, 100",
                     ref_um));
}

ImpactAngleFunction read_angle_function(const TableReader& t) {
  ImpactAngleFunction f;
  f.angle = t.numbers("impact_angle_deg", "deg", Range::closed(0.0, 90.0));
  f.value = t.numbers("f_alpha", "-", Range::non_negative());
  if (f.angle.size() < 2) t.fail("impact_angle_deg", "needs at least two angles (Table 1)");
  if (f.value.size() != f.angle.size()) {
    t.fail("f_alpha", fmt::format("has {} values but impact_angle_deg has {} angles",
                                  f.value.size(), f.angle.size()));
  }
  for (std::size_t i = 1; i < f.angle.size(); ++i) {
    if (!(f.angle[i] > f.angle[i - 1])) {
      t.fail(
          "impact_angle_deg",
          fmt::format("angles must be strictly increasing (element {} = {} deg)", i, f.angle[i]));
    }
  }
  if (f.angle.front() != 0.0 || f.angle.back() != 90.0) {
    t.fail("impact_angle_deg", "must start at 0 deg and end at 90 deg (Table 1)");
  }
  for (auto& a : f.angle) a *= kDeg;
  return f;
}

Eq32Params read_eq32(const TableReader& t) {
  const auto pos = Range::positive();
  Eq32Params g{};
  g.p1 = t.derived_number("p1_MPa", "MPa", pos, kP1Formula) * kMPa;
  g.B = t.number("B_mm", "mm", pos) * kMm;
  g.c = t.number("c_mm", "mm", pos) * kMm;
  g.e0 = t.number("e0_mm", "mm", pos) * kMm;
  g.flank_angle = t.number("flank_angle_deg", "deg", Range::open(0.0, 90.0)) * kDeg;
  return g;
}

// Every value is range-checked on reading; e0 against B, c and the flank angle is a row of
// engine/config/model_conditions.cpp (checked once a derived p1 is set).
PilotGainModel eq32_gain(const Eq32Params& g) {
  PilotGainModel m;
  m.kind = PilotGainKind::eq32;
  m.eq32 = g;
  return m;
}

PilotGainModel read_curve(const TableReader& t) {
  std::vector<double> le = t.numbers("erosion_length_mm", "mm", Range::non_negative());
  const std::vector<double> kp = t.numbers("kp_Pa_per_m", "Pa/m", Range::positive());
  if (le.size() < 2) t.fail("erosion_length_mm", "needs at least two points");
  if (kp.size() != le.size()) {
    t.fail("kp_Pa_per_m",
           fmt::format("has {} values but erosion_length_mm has {}", kp.size(), le.size()));
  }
  if (le.front() != 0.0) {
    t.fail("erosion_length_mm", "must start at 0 (the healthy valve's gain kp0)");
  }
  for (std::size_t i = 1; i < le.size(); ++i) {
    if (!(le[i] > le[i - 1])) {
      t.fail("erosion_length_mm",
             fmt::format("must be strictly increasing (element {} = {} mm)", i, le[i]));
    }
    if (!(kp[i] < kp[i - 1])) {
      t.fail("kp_Pa_per_m",
             fmt::format("must be strictly decreasing in the erosion length (element {} = {} "
                         "Pa/m after {} Pa/m): erosion can only lower the gain",
                         i, kp[i], kp[i - 1]));
    }
  }
  for (auto& v : le) v *= kMm;
  return make_curve_gain(std::move(le), kp);
}

}  // namespace

ErosionParams read_erosion(const TableReader& t) {
  ErosionParams p{};
  p.operating_offset = t.number("deflector_offset_mm", "mm", Range::closed(-1.0, 1.0)) * kMm;
  // C of Eq. 29: Edwards' sand on steel is 1.8e-9; up to 1 keeps C*v^b finite for b < 10.
  p.C = t.number("C", "(kg/kg)/(m/s)^b", Range::open_closed(0.0, 1.0));
  p.velocity_exponent = t.number("b", "-", Range::open(0.0, 10.0));
  p.f_alpha = read_angle_function(t);
  p.max_rebounds = t.integer<int>("max_rebounds", Range::closed(0.0, 20.0), "rebounds");
  read_jet(t.table("jet"), p);
  // The peak rate is at the boss point nearest the jet axis, xi = max(0, |offset| - width/2)
  // (make_erosion_kernel): at offset 0 that is the axis for every boss width.
  const TableReader g = t.table("geometry");
  const TableReader boss_view =
      p.operating_offset == 0.0
          ? g.not_in_life_model(fmt::format(
                "erosion.deflector_offset_mm = 0 ({}) evaluates the rate on the jet axis, which "
                "lies on the boss for every boss width (the peak is at max(0, |offset| - "
                "width/2) from the axis)",
                t.line_of("deflector_offset_mm")))
          : g;
  read_geometry(g, boss_view, p);
  read_particles(t.table("particles"), p);
  return p;
}

PilotGainModel read_pilot_gain(const TableReader& t) {
  const std::string model = t.text("model", {"eq32", "curve"});
  std::optional<PilotGainModel> eq32;
  std::optional<PilotGainModel> curve;
  // The table the model does not use is read for the figures (Fig. 10): inert for the life.
  const std::string unused = fmt::format(
      "pilot_gain.model = \"{}\" ({}) takes the gain from [pilot_gain.{}]; this table only "
      "feeds the figures (`servolife curves ... gain`)",
      model, t.line_of("model"), model);
  if (const auto e = t.optional_table("eq32")) {
    const TableReader r = model == "eq32" ? *e : e->not_in_life_model(unused);
    eq32 = eq32_gain(read_eq32(r));
  }
  if (const auto c = t.optional_table("curve")) {
    curve = read_curve(model == "curve" ? *c : c->not_in_life_model(unused));
  }
  if (model == "eq32") {
    if (!eq32) t.fail("model", "model = \"eq32\" needs a [pilot_gain.eq32] table");
    return *eq32;
  }
  if (!curve) t.fail("model", "model = \"curve\" needs a [pilot_gain.curve] table");
  if (eq32) curve->eq32 = eq32->eq32;  // kept for Fig. 10 (`servolife curves ... gain`)
  return *curve;
}

}  // namespace servolife
