#pragma once
// Config values that are functions of other config values (derived parameters): by default
// computed from their primary inputs when the config is read, and again per sample when one of
// those primaries is uncertain; a value written in the config is an explicit override, reported
// as such in summary.json ("derived_parameters").
//
//   valve.linear.kq    = Cv·W·√(Ph/ρ)        Eq. 9's flow gain: ∂QL/∂xv of Eq. 8 at Ps = Ph/2
//   valve.linear.kc    = W·h³/(12·μ·x0)      Eq. 9's flow-pressure coefficient: laminar leakage
//                                            of the clearance h over the overlap x0 (μ, h from
//                                            [clamping])
//   life.max_friction_N = Av·kp·r·Kt·ic/(Ka − Km)  Fmax of Eq. 54: the full-command drive force
//                                            Av·kp0·xf, xf of Eqs. 1-4 at rest (ic: the demand)
//   clamping.geometry.spool_diameter_mm = √(4·Av/π)   Dv of Eq. 42 from the spool end area
//   clamping.flow.pressure_drop_MPa = Ph − Pr        Δp across the land (Eq. 42, static phase)
//   erosion.jet.inlet_pressure_MPa = Ph, outlet_pressure_MPa = Pr   pi, pout of the jet velocity
//                                            Cvel·√(2(pi − pout)/ρ) (spec 6)
//   erosion.jet.oil_density = valve.flow.rho, oil_viscosity = clamping.flow.viscosity  one oil
//   pilot_gain.eq32.p1_MPa = Ph                      p1 of Eq. 32: the nozzle is fed at supply
#include <string>
#include <string_view>
#include <vector>

#include "models/clamping_params.hpp"
#include "models/valve_params.hpp"

namespace servolife {

struct Config;
struct DegradationModel;
struct SampleModel;
struct UncertainInput;

// The formulas as the config reference prints them (the readers pass them to derived_number).
inline constexpr std::string_view kKqFormula = "Cv·W·√(Ph/ρ) (Eq. 8 linearised at Ps = Ph/2, Eq. 9)";
inline constexpr std::string_view kKcFormula =
    "W·h³/(12·μ·x0), h = clamping.geometry.clearance_um, μ = clamping.flow.viscosity (laminar "
    "leakage over the overlap, Eq. 9)";
inline constexpr std::string_view kFmaxFormula =
    "Av·kp·xf, xf = r·Kt·ic/(Ka − Km) (full-command drive force, Eqs. 1-4 at rest, Eq. 54)";

inline constexpr std::string_view kDvFormula = "√(4·Av/π), Av = valve.spool.Av (Eq. 42)";
inline constexpr std::string_view kPressureDropFormula =
    "Ph − Pr, valve.flow.Ph and valve.flow.Pr (Eq. 42, static phase)";
inline constexpr std::string_view kInletFormula =
    "Ph = valve.flow.Ph (pi of v = Cvel·√(2(pi − pout)/ρ): fed at supply)";
inline constexpr std::string_view kOutletFormula =
    "Pr = valve.flow.Pr (pout of the jet velocity: drains to return)";
inline constexpr std::string_view kOilDensityFormula = "ρ = valve.flow.rho (the same oil)";
inline constexpr std::string_view kOilViscosityFormula =
    "μ = clamping.flow.viscosity (the same oil)";
inline constexpr std::string_view kP1Formula = "Ph = valve.flow.Ph (Eq. 32: nozzle at supply)";

struct DerivedDefinition {
  std::string_view path;     // the config key
  std::string_view unit;     // of the key
  std::string_view formula;  // as in the config reference
  std::vector<std::string_view> primaries;  // config keys the formula reads
  double (*compute)(const ValveParams& v, const Demand& d, const ClampingParams& c);  // SI
  double to_key_unit;                                  // SI value * this = value in `unit`
  double (*get)(const DegradationModel& m);            // SI
  void (*set)(DegradationModel& m, double x);  // x in SI
  bool may_be_zero;                            // 0 is valid (else the value must be positive)
  bool (*applies)(const DegradationModel& m);  // nullptr: always (else: only if its table is)
};

const std::vector<DerivedDefinition>& derived_definitions();

// One derived parameter of a loaded config.
struct DerivedValue {
  const DerivedDefinition* definition = nullptr;
  double value = 0.0;          // what the model uses (SI)
  double formula_value = 0.0;  // what the formula gives from the config's primaries (SI)
  bool overridden = false;     // the config writes the key
};

// After the section readers: every derived key the config leaves out gets its formula's value;
// a computed value that is not finite or not in the key's range is an InputError naming the
// formula and its primaries. Returns one entry per definition that applies.
std::vector<DerivedValue> resolve_derived(Config& c);

// The run's nominal per-sample model: the config's model, with every derived parameter that
// is not overridden (nor itself uncertain) and reads an uncertain input recomputed per sample
// (finish_inputs).
SampleModel nominal_sample_model(const Config& c, const std::vector<UncertainInput>& inputs);

// "derived" (from its formula), "override" (written in the config) or "uncertain" (sampled).
std::string derived_source(const DerivedValue& d, const Config& c);

}  // namespace servolife
