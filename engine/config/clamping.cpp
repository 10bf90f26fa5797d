// Reading of [clamping] and its sub-tables. Keys carry their unit in the name when it is not
// SI (clearance_um, hardness_sleeve_GPa, system_flow_L_min, ...); converted to SI here.
#include "engine/config/clamping.hpp"

#include "distributions/cleanliness.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/units.hpp"
#include "models/clamping.hpp"

namespace servolife {

namespace {

using namespace units;

void read_geometry(const TableReader& g, ClampingParams& p) {
  const auto pos = Range::positive();
  p.clearance = g.number("clearance_um", "µm", pos) * kUm;
  p.eccentricity = g.number("eccentricity_um", "µm", Range::non_negative()) * kUm;
  // K above 100 is a fibre, not a particle; it also bounds the size grid d ≤ K (c + e).
  p.aspect_ratio = g.number("aspect_ratio", "-", Range::closed(1.0, 100.0));
  p.spool_diameter = g.derived_number("spool_diameter_mm", "mm", pos, kDvFormula) * kMm;
  p.land_length = g.number("land_length_mm", "mm", pos) * kMm;
}

void read_materials(const TableReader& m, ClampingParams& p) {
  // Physical: diamond's hardness is ~100 GPa; beyond 1000 GPa the GPa -> Pa product and
  // Eqs. 33-39 overflow.
  const auto pos = Range::open_closed(0.0, 1000.0);
  p.hardness_sleeve = m.number("hardness_sleeve_GPa", "GPa", pos) * kGPa;
  p.hardness_spool = m.number("hardness_spool_GPa", "GPa", pos) * kGPa;
  p.crushing_stress = m.number("crushing_stress_GPa", "GPa", pos) * kGPa;
}

void read_flow(const TableReader& f, ClampingParams& p) {
  const auto pos = Range::positive();
  p.viscosity = f.number("viscosity", "Pa·s", pos);
  p.pressure_drop = f.derived_number("pressure_drop_MPa", "MPa", pos, kPressureDropFormula) * kMPa;
  p.system_flow = f.number("system_flow_L_min", "L/min", pos) * kLitrePerMin;
}

void read_filter_cake(const TableReader& c, ClampingParams& p) {
  p.cake_void_fraction = c.number("void_fraction", "-", Range{0.0, 1.0, false, true});
  p.cake_specific_resistance = c.number("specific_resistance", "m/kg", Range::positive());
  p.cake_solids_density = c.number("solids_density", "kg/m³", Range::positive());
}

ModifiedLognormal read_particles(const TableReader& t, bool& fitted) {
  fitted = t.boolean_or("fit_B", false);
  if (!fitted) return ModifiedLognormal{t.number("B", "-", Range::open(0.0, 100.0))};
  if (t.has("B")) t.fail("B", "give either B or fit_B = true, not both");
  // Least-squares fit to the GJB420B (Table 2) shape; every class has the same shape (counts
  // double per class), so the reference class 7 stands for all.
  const auto counts = gjb420b_counts_per_100mL(GjbClass{7});
  return ModifiedLognormal{fit_modified_lognormal_B(kGjbSizes, counts)};
}

}  // namespace

ClampingConfig read_clamping(const TableReader& t) {
  ClampingConfig c;
  ClampingParams& p = c.params;
  read_geometry(t.table("geometry"), p);
  read_materials(t.table("materials"), p);
  read_flow(t.table("flow"), p);
  read_filter_cake(t.table("filter_cake"), p);
  c.particles = read_particles(t.table("particles"), c.B_fitted);

  // At least 10 nm: the grid's bin count (d_max/Δd) bounds each sample's work.
  p.diameter_step = t.number("diameter_step_um", "µm", Range::closed(0.01, 10.0)) * kUm;
  const std::string sum = t.text_or("diameter_sum", "grid", {"grid", "continuous"});
  p.diameter_sum = sum == "continuous" ? DiameterSum::continuous : DiameterSum::grid;
  p.clamping_coefficient = t.number("coefficient", "-", Range::non_negative());

  return c;
}

}  // namespace servolife
