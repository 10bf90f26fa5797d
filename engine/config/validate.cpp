// Cross-field checks of a parsed config: the one place where fields are checked against
// each other. Single-field ranges are checked where each value is read.
#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "engine/config/config.hpp"
#include "engine/config/clamping.hpp"
#include "engine/config/erosion.hpp"
#include "engine/util/input_error.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/toml/reader.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/util/units.hpp"
#include "models/clamping.hpp"
#include "models/filter_cake.hpp"
#include "models/valve_linear.hpp"

namespace servolife {

namespace {

// Routh-Hurwitz of the linear model (Eqs. 11-12). With the printed kc sign a large kc is what
// destabilises it (k3 < 0 once kc*E/Vt > Bv/mv); otherwise it is the flow gain (k1 > k3*k2).
void validate_linear_stability(const ValveParams& v, const TableReader& linear) {
  const LinearCoefficients k = linear_coefficients(v);
  const std::string why = routh_violation(k);
  if (why.empty()) return;
  ValveParams no_kc = v;
  no_kc.kc = 0.0;
  const bool kc_is_cause = routh_stable(linear_coefficients(no_kc));
  linear.fail(kc_is_cause ? "kc" : "kq",
              fmt::format("the linear valve model (Eqs. 11-12, kc_sign = \"{}\") is unstable: {} "
                          "(Routh: need k1, k2, k3 > 0 and k3*k2 > k1); {}",
                          v.kc_sign == KcSign::printed ? "printed" : "physical", why,
                          kc_is_cause ? "lower kc or use kc_sign = \"physical\""
                                      : "lower kq or raise valve.spool.Bv"));
}

}  // namespace

void validate(const Config& c, const TableReader& root) {
  const TableReader tm = root.table("valve").table("torque_motor");
  if (!(c.valve.Ka > c.valve.Km)) {
    tm.fail("Ka", fmt::format("Ka = {} N·m/rad must exceed Km = {} N·m/rad (Eq. 2: the armature "
                              "is statically unstable otherwise)",
                              c.valve.Ka, c.valve.Km));
  }
  const TableReader flow = root.table("valve").table("flow");
  if (!(c.valve.Ph > c.valve.Pr)) {
    flow.fail("Ph", fmt::format("supply pressure Ph = {} Pa must exceed return pressure Pr = {} Pa",
                                c.valve.Ph, c.valve.Pr));
  }
  if (!(c.valve.stroke > c.valve.x0)) {
    root.table("valve").table("spool").fail(
        "stroke", fmt::format("spool stroke {} m must exceed the overlap x0 = {} m (Eq. 8: the "
                              "valve could never open)",
                              c.valve.stroke, c.valve.x0));
  }
  validate_linear_stability(c.valve, root.table("valve").table("linear"));
  // After resolve_derived: Dv, Δp and the jet pressures may be derived.
  validate_clamping(c.clamping.params, root.table("clamping"));
  validate_jet(c.erosion, root.table("erosion").table("jet"));
  if (c.demand.pressure > c.valve.Ph) {
    root.table("demand").fail(
        "pressure_MPa", fmt::format("demanded pressure {} MPa exceeds the supply pressure {} MPa",
                                    c.demand.pressure * 1e-6, c.valve.Ph * 1e-6));
  }
}

namespace {

// A cross-field condition on the per-sample model, with the uncertain-input paths it depends
// on. Each condition is monotone in each of its inputs, so it holds for every sampled valve
// exactly when it holds at every corner of the sampled ranges of those inputs.
struct SampledCondition {
  std::vector<std::string_view> paths;
  std::string (*violation)(const SampleModel& m);  // empty when the condition holds
};

const std::vector<SampledCondition>& sampled_conditions() {
  static const std::vector<SampledCondition> conditions = {
      {{"valve.torque_motor.Ka", "valve.torque_motor.Km"},
       [](const SampleModel& m) {
         const ValveParams& v = m.degradation.valve;
         return v.Ka > v.Km ? std::string()
                            : fmt::format("Ka = {} N·m/rad must exceed Km = {} N·m/rad (Eq. 2)",
                                          v.Ka, v.Km);
       }},
      {{"valve.flow.Pr"},
       [](const SampleModel& m) {
         const ValveParams& v = m.degradation.valve;
         return v.Ph > v.Pr ? std::string()
                            : fmt::format(
                                  "supply pressure Ph = {} Pa must exceed return "
                                  "pressure Pr = {} Pa",
                                  v.Ph, v.Pr);
       }},
      {{"valve.flow.x0"},
       [](const SampleModel& m) {
         const ValveParams& v = m.degradation.valve;
         return v.stroke > v.x0
                    ? std::string()
                    : fmt::format("spool stroke {} m must exceed the overlap x0 = {} m (Eq. 8)",
                                  v.stroke, v.x0);
       }},
      {{"clamping.geometry.clearance_um", "clamping.geometry.eccentricity_um",
        "clamping.geometry.eccentricity_fraction"},
       [](const SampleModel& m) {
         const ClampingParams& p = m.degradation.clamping;
         return p.eccentricity < p.clearance
                    ? std::string()
                    : fmt::format("eccentricity {} µm must be below the clearance {} µm",
                                  p.eccentricity / units::kUm, p.clearance / units::kUm);
       }},
      {{"clamping.materials.hardness_sleeve_GPa", "clamping.materials.hardness_spool_GPa",
        "clamping.materials.crushing_stress_GPa"},
       [](const SampleModel& m) {
         const double s = crushing_strain(m.degradation.clamping);
         return s < 1.0 ? std::string()
                        : fmt::format("crushing strain s = {:.4g} must be below 1 (Eq. 37)", s);
       }},
      {{"clamping.geometry.clearance_um", "clamping.geometry.eccentricity_um",
        "clamping.geometry.eccentricity_fraction", "clamping.geometry.land_length_mm",
        "clamping.flow.system_flow_L_min", "valve.spool.Av", "valve.flow.Pr"},  // Av, Pr: Dv, Δp
       [](const SampleModel& m) {
         const ClampingParams& p = m.degradation.clamping;
         if (!(interception_efficiency(p) <= 1.0)) {
           return fmt::format("ε = q0/(2·Qsys) = {:.4g} exceeds 1 (Eq. 42)",
                              interception_efficiency(p));
         }
         if (!(cake_saturation_flow(p) < initial_leakage(p))) {
           return fmt::format(
               "the saturated-cake flow {:.4g} m³/s is not below the clearance "
               "leakage q0 = {:.4g} m³/s (Eq. 46)",
               cake_saturation_flow(p), initial_leakage(p));
         }
         return std::string();
       }},
      {{"erosion.jet.inlet_pressure_MPa", "valve.flow.Pr"},  // Pr: a derived pout
       [](const SampleModel& m) {
         const ErosionParams& e = m.degradation.erosion;
         return e.outlet_pressure < e.inlet_pressure
                    ? std::string()
                    : fmt::format(
                          "jet outlet pressure {} MPa must be below the inlet pressure "
                          "{} MPa",
                          e.outlet_pressure / units::kMPa, e.inlet_pressure / units::kMPa);
       }},
      {{"life.trajectory.flights_per_interval"},
       [](const SampleModel& m) {
         const TrajectoryParams& t = m.trajectory;
         return t.horizon / t.flights_per_interval <= kMaxIntervals
                    ? std::string()
                    : fmt::format(
                          "horizon / flights_per_interval = {:.4g} intervals exceeds "
                          "{:g}",
                          t.horizon / t.flights_per_interval, kMaxIntervals);
       }},
      {{"life.trajectory.p_up", "life.trajectory.p_down"},
       [](const SampleModel& m) {
         const TrajectoryParams& t = m.trajectory;
         return t.p_up + t.p_down <= 1.0
                    ? std::string()
                    : fmt::format("p_up + p_down = {:.15g} exceeds 1", t.p_up + t.p_down);
       }},
      {{"life.trajectory.start_class"},
       [](const SampleModel& m) {
         const TrajectoryParams& t = m.trajectory;
         const int lo = t.kind == TrajectoryKind::markov ? t.min_class : kGjbMinCode;
         return t.start_class >= lo && t.start_class <= t.max_class
                    ? std::string()
                    : fmt::format("start class {} outside [{}, {}]", class_name(t.start_class),
                                  class_name(lo), class_name(t.max_class));
       }},
  };
  return conditions;
}

// The extreme values an input is ever sampled at: its quantiles at the clamped ends of u.
std::pair<double, double> sampled_extremes(const UncertainInput& in) {
  return {quantile(in.distribution, 0.0), quantile(in.distribution, 1.0)};
}

// Checks `condition` at every corner of its uncertain inputs' sampled ranges.
void check_condition_corners(const SampledCondition& condition, const SampleModel& nominal,
                             const std::vector<UncertainInput>& inputs,
                             const std::vector<UncertainParameter>& list) {
  std::vector<std::size_t> involved;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const auto& paths = condition.paths;
    if (std::find(paths.begin(), paths.end(), inputs[j].definition->path) != paths.end()) {
      involved.push_back(j);
    }
  }
  if (involved.empty()) return;  // the fixed values were checked when the config was read
  for (std::size_t corner = 0; corner < (std::size_t{1} << involved.size()); ++corner) {
    SampleModel m = nominal;
    std::string values;
    for (std::size_t k = 0; k < involved.size(); ++k) {
      const UncertainInput& in = inputs[involved[k]];
      const bool upper = (corner >> k) & 1U;
      const auto [lo, hi] = sampled_extremes(in);
      const double v = upper ? hi : lo;
      in.definition->apply(m, v);
      values += fmt::format("{}\"{}\" = {:.6g} {} (the {} end of {})", values.empty() ? "" : ", ",
                            in.definition->path, v, in.definition->unit, upper ? "upper" : "lower",
                            describe(in.distribution));
    }
    finish_inputs(m);
    const std::string why = condition.violation(m);
    if (why.empty()) continue;
    throw InputError(fmt::format(
        "{}: key 'uncertainty.parameter.dist': a sampled valve is invalid: with {}, {}; narrow "
        "the distribution so that every sampled value keeps the condition",
        list[involved.front()].where, values, why));
  }
}

}  // namespace

void validate_sampled_inputs(const Config& c, const std::vector<UncertainInput>& inputs) {
  if (inputs.empty()) return;
  const SampleModel nominal = nominal_sample_model(c, inputs);
  for (const SampledCondition& condition : sampled_conditions()) {
    check_condition_corners(condition, nominal, inputs, c.uncertainty);
  }
}

}  // namespace servolife
