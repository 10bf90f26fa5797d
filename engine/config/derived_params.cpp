#include "engine/config/derived_params.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/config/config.hpp"
#include "engine/config/model_conditions.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/util/input_error.hpp"
#include "models/valve_nonlinear.hpp"

namespace servolife {

namespace {

std::vector<DerivedDefinition> make_definitions() {
  return {
      {"valve.linear.kq", "m²/s", kKqFormula,
       {"valve.flow.Cv", "valve.flow.W", "valve.flow.Ph", "valve.flow.rho"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) {
         return v.Cv * v.W * std::sqrt(v.Ph / v.rho);  // Eq. 8 at Ps = Ph/2
       },
       1.0, [](const DegradationModel& m) { return m.valve.kq; },
       [](DegradationModel& m, double x) { m.valve.kq = x; }, false, nullptr},
      {"valve.linear.kc", "m³/(s·Pa)", kKcFormula,
       {"valve.flow.W", "valve.flow.x0", "clamping.geometry.clearance_um",
        "clamping.flow.viscosity"},
       [](const ValveParams& v, const Demand&, const ClampingParams& c) {
         return v.W * c.clearance * c.clearance * c.clearance / (12.0 * c.viscosity * v.x0);
       },
       1.0, [](const DegradationModel& m) { return m.valve.kc; },
       [](DegradationModel& m, double x) { m.valve.kc = x; }, true, nullptr},
      {"life.max_friction_N", "N", kFmaxFormula,
       {"valve.spool.Av", "valve.jet_amplifier.kp", "valve.torque_motor.r",
        "valve.torque_motor.Kt", "valve.torque_motor.Ka", "valve.torque_motor.Km",
        "demand.current_mA"},
       [](const ValveParams& v, const Demand& d, const ClampingParams&) {
         return steady_drive_force(v, d.current);  // Eq. 54's Fmax = Av·kp0·xf
       },
       1.0, [](const DegradationModel& m) { return m.max_friction; },
       [](DegradationModel& m, double x) { m.max_friction = x; }, false, nullptr},
      {"clamping.geometry.spool_diameter_mm", "mm", kDvFormula, {"valve.spool.Av"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) {
         return std::sqrt(4.0 * v.Av / std::numbers::pi);
       },
       1e3, [](const DegradationModel& m) { return m.clamping.spool_diameter; },
       [](DegradationModel& m, double x) { m.clamping.spool_diameter = x; }, false, nullptr},
      {"clamping.flow.pressure_drop_MPa", "MPa", kPressureDropFormula,
       {"valve.flow.Ph", "valve.flow.Pr"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) { return v.Ph - v.Pr; },
       1e-6, [](const DegradationModel& m) { return m.clamping.pressure_drop; },
       [](DegradationModel& m, double x) { m.clamping.pressure_drop = x; }, false, nullptr},
      {"erosion.jet.inlet_pressure_MPa", "MPa", kInletFormula, {"valve.flow.Ph"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) { return v.Ph; },
       1e-6, [](const DegradationModel& m) { return m.erosion.inlet_pressure; },
       [](DegradationModel& m, double x) { m.erosion.inlet_pressure = x; }, false, nullptr},
      {"erosion.jet.outlet_pressure_MPa", "MPa", kOutletFormula, {"valve.flow.Pr"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) { return v.Pr; },
       1e-6, [](const DegradationModel& m) { return m.erosion.outlet_pressure; },
       [](DegradationModel& m, double x) { m.erosion.outlet_pressure = x; }, true, nullptr},
      {"erosion.jet.oil_density", "kg/m³", kOilDensityFormula, {"valve.flow.rho"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) { return v.rho; },
       1.0, [](const DegradationModel& m) { return m.erosion.oil_density; },
       [](DegradationModel& m, double x) { m.erosion.oil_density = x; }, false, nullptr},
      {"erosion.jet.oil_viscosity", "Pa·s", kOilViscosityFormula, {"clamping.flow.viscosity"},
       [](const ValveParams&, const Demand&, const ClampingParams& c) { return c.viscosity; },
       1.0, [](const DegradationModel& m) { return m.erosion.oil_viscosity; },
       [](DegradationModel& m, double x) { m.erosion.oil_viscosity = x; }, false, nullptr},
      // Eq32Params{} (no [pilot_gain.eq32] table) has p1 = 0, which the reader never gives.
      {"pilot_gain.eq32.p1_MPa", "MPa", kP1Formula, {"valve.flow.Ph"},
       [](const ValveParams& v, const Demand&, const ClampingParams&) { return v.Ph; },
       1e-6, [](const DegradationModel& m) { return m.gain.eq32.p1; },
       [](DegradationModel& m, double x) { m.gain.eq32.p1 = x; }, false,
       [](const DegradationModel& m) {
         return m.gain.kind == PilotGainKind::eq32 || m.gain.eq32.p1 != 0.0;
       }},
  };
}

std::string primaries_text(const DerivedDefinition& d) {
  std::string out;
  for (const std::string_view p : d.primaries) out += fmt::format("{}{}", out.empty() ? "" : ", ", p);
  return out;
}

bool derived_in_range(const DerivedDefinition& d, double x) {
  return std::isfinite(x) && (x > 0.0 || (d.may_be_zero && x == 0.0));
}

}  // namespace

const std::vector<DerivedDefinition>& derived_definitions() {
  static const std::vector<DerivedDefinition> defs = make_definitions();
  return defs;
}

std::vector<DerivedValue> resolve_derived(Config& c) {
  DegradationModel m = degradation_model(c);
  std::vector<DerivedValue> out;
  for (const DerivedDefinition& d : derived_definitions()) {
    if (d.applies != nullptr && !d.applies(m)) continue;
    DerivedValue v;
    v.definition = &d;
    v.formula_value = d.compute(m.valve, m.demand, m.clamping);
    v.overridden = !std::isnan(d.get(m));  // the readers leave an absent derived key NaN
    v.value = v.overridden ? d.get(m) : v.formula_value;
    if (!v.overridden && !derived_in_range(d, v.value)) {
      throw InputError(fmt::format(
          "{}: key '{}' is derived as {} = {} {} from {}, which is not a valid value: correct "
          "those keys or give '{}' explicitly",
          c.source, d.path, d.formula, v.value * d.to_key_unit, d.unit, primaries_text(d),
          d.path));
    }
    d.set(m, v.value);
    out.push_back(v);
  }
  c.valve = m.valve;
  c.life.max_friction = m.max_friction;
  c.clamping.params = m.clamping;
  c.erosion = m.erosion;
  c.gain.eq32 = m.gain.eq32;
  return out;
}

SampleModel nominal_sample_model(const Config& c, const std::vector<UncertainInput>& inputs) {
  SampleModel s{degradation_model(c), c.life.trajectory};
  s.conditions = conditions_of(inputs);
  const auto uncertain = [&](std::string_view path) {
    return std::any_of(inputs.begin(), inputs.end(),
                       [&](const UncertainInput& in) { return in.definition->path == path; });
  };
  for (const DerivedValue& v : c.derived) {
    const DerivedDefinition& d = *v.definition;
    if (v.overridden || uncertain(d.path)) continue;
    if (std::any_of(d.primaries.begin(), d.primaries.end(), uncertain)) {
      s.rederived.push_back(&d);
    }
  }
  return s;
}

std::string derived_source(const DerivedValue& d, const Config& c) {
  for (const UncertainParameter& p : c.uncertainty) {
    if (p.path == d.definition->path) return "uncertain";
  }
  return d.overridden ? "override" : "derived";
}

}  // namespace servolife
