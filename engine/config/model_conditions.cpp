// The cross-field conditions of the model's inputs (model_conditions.hpp) and the two checks of
// a parsed config that evaluate them: on the fixed values and at the corners of the uncertain
// inputs' sampled ranges.
#include "engine/config/model_conditions.hpp"

#include <algorithm>
#include <cassert>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "engine/config/config.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/config/life.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/units.hpp"
#include "models/clamping.hpp"
#include "models/filter_cake.hpp"
#include "models/pilot_gain.hpp"
#include "models/valve_linear.hpp"

namespace servolife {

namespace {

using namespace units;

const ValveParams& valve(const SampleModel& m) {
  return m.degradation.valve;
}
const ClampingParams& clamping(const SampleModel& m) {
  return m.degradation.clamping;
}

int lowest_class(const TrajectoryParams& t) {
  return t.kind == TrajectoryKind::markov ? t.min_class : kGjbMinCode;
}

// The life model uses Eq. 32 with model = "eq32"; a [pilot_gain.eq32] table beside a curve
// feeds the figures (its p1 is set: Eq32Params{} has p1 = 0).
bool has_eq32(const SampleModel& m) {
  return m.degradation.gain.kind == PilotGainKind::eq32 || m.degradation.gain.eq32.p1 != 0.0;
}

// Routh-Hurwitz of the linear model (Eqs. 11-12). With the printed kc sign a large kc is what
// destabilises it (k3 < 0 once kc*E/Vt > Bv/mv); otherwise it is the flow gain (k1 > k3*k2).
bool kc_destabilises(const ValveParams& v) {
  ValveParams no_kc = v;
  no_kc.kc = 0.0;
  return routh_stable(linear_coefficients(no_kc));
}

// A row whose key is a constant.
#define SERVOLIFE_KEY(k) [](const SampleModel&) { return std::string_view(k); }

std::vector<ModelCondition> make_conditions() {
  return {
      {{"life.trajectory.horizon_flights", "life.trajectory.flights_per_interval"},
       SERVOLIFE_KEY("life.trajectory.horizon_flights"),
       [](const SampleModel& m) {
         return m.trajectory.horizon / m.trajectory.flights_per_interval <= kMaxIntervals;
       },
       [](const SampleModel& m) {
         const TrajectoryParams& t = m.trajectory;
         return fmt::format(
             "horizon_flights / flights_per_interval = {} / {} = {:.4g} intervals; at most {:g} "
             "allowed (each sample walks them one by one): raise flights_per_interval or lower "
             "the horizon",
             t.horizon, t.flights_per_interval, t.horizon / t.flights_per_interval, kMaxIntervals);
       }},
      {{"life.trajectory.start_class", "life.trajectory.max_class"},
       SERVOLIFE_KEY("life.trajectory.max_class"),
       [](const SampleModel& m) { return m.trajectory.start_class <= m.trajectory.max_class; },
       [](const SampleModel& m) {
         return fmt::format(
             "start class {} is above max_class {}; allowed: start_class <= "
             "max_class (the class never exceeds max_class)",
             class_name(m.trajectory.start_class), class_name(m.trajectory.max_class));
       }},
      {{"life.trajectory.p_up", "life.trajectory.p_down"},
       SERVOLIFE_KEY("life.trajectory.p_down"),
       [](const SampleModel& m) { return m.trajectory.p_up + m.trajectory.p_down <= 1.0; },
       [](const SampleModel& m) {
         const TrajectoryParams& t = m.trajectory;
         return fmt::format(
             "p_up + p_down = {:.15g} exceeds 1 (p_up = {}, p_down = {}); allowed: p_up + "
             "p_down <= 1 (they are probabilities of exclusive moves)",
             t.p_up + t.p_down, t.p_up, t.p_down);
       }},
      {{"life.trajectory.start_class", "life.trajectory.min_class"},
       SERVOLIFE_KEY("life.trajectory.min_class"),
       [](const SampleModel& m) { return m.trajectory.start_class >= lowest_class(m.trajectory); },
       [](const SampleModel& m) {
         return fmt::format(
             "start class {} is below min_class {}; allowed: min_class <= "
             "start_class (the chain never leaves [min_class, max_class])",
             class_name(m.trajectory.start_class), class_name(lowest_class(m.trajectory)));
       }},
      {{"clamping.geometry.eccentricity_um", "clamping.geometry.clearance_um",
        "clamping.geometry.eccentricity_fraction"},
       SERVOLIFE_KEY("clamping.geometry.eccentricity_um"),
       [](const SampleModel& m) { return clamping(m).eccentricity < clamping(m).clearance; },
       [](const SampleModel& m) {
         return fmt::format(
             "eccentricity e1 = {} µm must be below the clearance h = {} µm (the local gap "
             "h − e1·cos θ of Eqs. 40-42 would close: the spool would touch the sleeve)",
             clamping(m).eccentricity / kUm, clamping(m).clearance / kUm);
       }},
      {{"clamping.materials.crushing_stress_GPa", "clamping.materials.hardness_sleeve_GPa",
        "clamping.materials.hardness_spool_GPa"},
       SERVOLIFE_KEY("clamping.materials.crushing_stress_GPa"),
       [](const SampleModel& m) { return crushing_strain(clamping(m)) < 1.0; },
       [](const SampleModel& m) {
         const ClampingParams& p = clamping(m);
         return fmt::format(
             "crushing strain s = σ(HB1 + HB2)/(2·HB1·HB2) = {:.4g} (σ = {} GPa, HB1 = {} GPa, "
             "HB2 = {} GPa) must be below 1 (Eq. 37 divides by 1 - s): lower the crushing "
             "stress or raise the hardnesses",
             crushing_strain(p), p.crushing_stress / kGPa, p.hardness_sleeve / kGPa,
             p.hardness_spool / kGPa);
       }},
      {{"pilot_gain.eq32.e0_mm", "pilot_gain.eq32.B_mm", "pilot_gain.eq32.c_mm",
        "pilot_gain.eq32.flank_angle_deg"},
       SERVOLIFE_KEY("pilot_gain.eq32.e0_mm"),
       [](const SampleModel& m) {
         const Eq32Params& g = m.degradation.gain.eq32;
         if (!has_eq32(m)) return true;
         return g.e0 > std::max(0.0, g.B - g.c) && g.e0 < g.B &&
                g.e0 >= gain_peak_spacing(g) * (1.0 - 1e-6);
       },
       [](const SampleModel& m) {
         const Eq32Params& g = m.degradation.gain.eq32;
         return fmt::format(
             "receiver spacing e0 = {} mm must lie in (max(0, B - c), B) = ({}, {}) mm and at or "
             "beyond the maximum of Eq. 32 at e = {:.4g} mm (flank angle {} deg): Eq. 31's K = "
             "2c/(B - e0) must exceed 2, and kp must fall as erosion widens e (Fig. 10)",
             g.e0 / kMm, std::max(0.0, g.B - g.c) / kMm, g.B / kMm, gain_peak_spacing(g) / kMm,
             g.flank_angle / kDeg);
       }},
      {{"valve.torque_motor.Ka", "valve.torque_motor.Km"},
       SERVOLIFE_KEY("valve.torque_motor.Ka"),
       [](const SampleModel& m) { return valve(m).Ka > valve(m).Km; },
       [](const SampleModel& m) {
         return fmt::format(
             "Ka = {} N·m/rad must exceed Km = {} N·m/rad (Eq. 2: the armature "
             "is statically unstable otherwise)",
             valve(m).Ka, valve(m).Km);
       }},
      {{"valve.flow.Ph", "valve.flow.Pr"},
       SERVOLIFE_KEY("valve.flow.Ph"),
       [](const SampleModel& m) { return valve(m).Ph > valve(m).Pr; },
       [](const SampleModel& m) {
         return fmt::format(
             "supply pressure Ph = {} Pa must exceed the return pressure Pr = {} Pa (Eq. 8: "
             "no flow through the valve otherwise)",
             valve(m).Ph, valve(m).Pr);
       }},
      {{"valve.spool.stroke", "valve.flow.x0"},
       SERVOLIFE_KEY("valve.spool.stroke"),
       [](const SampleModel& m) { return valve(m).stroke > valve(m).x0; },
       [](const SampleModel& m) {
         return fmt::format(
             "spool stroke {} m must exceed the overlap x0 = {} m (Eq. 8: the "
             "valve could never open)",
             valve(m).stroke, valve(m).x0);
       }},
      {{"valve.linear.kq",        "valve.linear.kc",
        "valve.linear.kc_sign",   "valve.flow.Cv",
        "valve.flow.W",           "valve.flow.x0",
        "valve.flow.Vt",          "valve.flow.E",
        "valve.flow.rho",         "valve.flow.Ph",
        "valve.flow.Pr",          "valve.spool.mv",
        "valve.spool.Bv",         "valve.spool.Kh",
        "valve.spool.Av",         "valve.spool.Af",
        "valve.torque_motor.Kt",  "valve.torque_motor.Ka",
        "valve.torque_motor.Km",  "valve.torque_motor.r",
        "valve.jet_amplifier.kp", "clamping.geometry.clearance_um",
        "clamping.flow.viscosity"},
       [](const SampleModel& m) {
         return std::string_view(kc_destabilises(valve(m)) ? "valve.linear.kc" : "valve.linear.kq");
       },
       [](const SampleModel& m) { return routh_violation(linear_coefficients(valve(m))).empty(); },
       [](const SampleModel& m) {
         const ValveParams& v = valve(m);
         const bool kc_is_cause = kc_destabilises(v);
         return fmt::format(
             "the linear valve model (Eqs. 11-12, kc_sign = \"{}\") is unstable: {} (Routh: need "
             "k1, k2, k3 > 0 and k3*k2 > k1); {}",
             v.kc_sign == KcSign::printed ? "printed" : "physical",
             routh_violation(linear_coefficients(v)),
             kc_is_cause ? "lower kc or use kc_sign = \"physical\""
                         : "lower kq or raise valve.spool.Bv");
       },
       false},
      {{"clamping.flow.system_flow_L_min", "clamping.geometry.clearance_um",
        "clamping.geometry.eccentricity_um", "clamping.geometry.eccentricity_fraction",
        "clamping.geometry.land_length_mm", "clamping.geometry.spool_diameter_mm",
        "clamping.flow.pressure_drop_MPa", "clamping.flow.viscosity", "valve.spool.Av",
        "valve.flow.Ph", "valve.flow.Pr"},
       SERVOLIFE_KEY("clamping.flow.system_flow_L_min"),
       [](const SampleModel& m) { return interception_efficiency(clamping(m)) <= 1.0; },
       [](const SampleModel& m) {
         const ClampingParams& p = clamping(m);
         return fmt::format(
             "ε = q0/(2·Qsys) = {:.4g} exceeds 1 (Eq. 42): the system flow Qsys = {:.4g} L/min "
             "must be at least half the clearance leakage q0 = {:.4g} L/min",
             interception_efficiency(p), p.system_flow / kLitrePerMin,
             initial_leakage(p) / kLitrePerMin);
       }},
      {{"clamping.filter_cake.specific_resistance", "clamping.filter_cake.solids_density",
        "clamping.geometry.clearance_um", "clamping.geometry.eccentricity_um",
        "clamping.geometry.eccentricity_fraction", "clamping.geometry.land_length_mm",
        "clamping.geometry.spool_diameter_mm", "clamping.flow.pressure_drop_MPa",
        "clamping.flow.viscosity", "valve.spool.Av", "valve.flow.Ph", "valve.flow.Pr"},
       SERVOLIFE_KEY("clamping.filter_cake.specific_resistance"),
       [](const SampleModel& m) {
         return cake_saturation_flow(clamping(m)) < initial_leakage(clamping(m));
       },
       [](const SampleModel& m) {
         return fmt::format(
             "the saturated-cake flow p·A/(α·μ·L·ρ) = {:.4g} m³/s must be below the clearance "
             "leakage q0 = {:.4g} m³/s (Eq. 46 needs a positive deposition flow): raise the "
             "specific resistance",
             cake_saturation_flow(clamping(m)), initial_leakage(clamping(m)));
       }},
      {{"erosion.jet.outlet_pressure_MPa", "erosion.jet.inlet_pressure_MPa", "valve.flow.Ph",
        "valve.flow.Pr"},
       SERVOLIFE_KEY("erosion.jet.outlet_pressure_MPa"),
       [](const SampleModel& m) {
         return m.degradation.erosion.outlet_pressure < m.degradation.erosion.inlet_pressure;
       },
       [](const SampleModel& m) {
         return fmt::format(
             "jet outlet pressure pout = {} MPa must be below the inlet pressure pi = {} MPa "
             "(the jet velocity v = Cvel·√(2(pi − pout)/ρ) of Eq. 29)",
             m.degradation.erosion.outlet_pressure / kMPa,
             m.degradation.erosion.inlet_pressure / kMPa);
       }},
      {{"demand.pressure_MPa", "valve.flow.Ph"},
       SERVOLIFE_KEY("demand.pressure_MPa"),
       [](const SampleModel& m) { return m.degradation.demand.pressure <= valve(m).Ph; },
       [](const SampleModel& m) {
         return fmt::format(
             "demanded pressure {} MPa exceeds the supply pressure Ph = {} MPa; allowed: at "
             "most the supply pressure",
             m.degradation.demand.pressure / kMPa, valve(m).Ph / kMPa);
       }},
  };
}

#undef SERVOLIFE_KEY

// The key path "a.b.c" as the reader of table a.b and key c.
std::pair<TableReader, std::string_view> reader_of(const TableReader& root, std::string_view key) {
  TableReader t = root;
  std::size_t dot = 0;
  while ((dot = key.find('.')) != std::string_view::npos) {
    t = t.table(key.substr(0, dot));
    key.remove_prefix(dot + 1);
  }
  return {t, key};
}

// The uncertain inputs (indices into `inputs`) that `row` involves.
std::vector<std::size_t> involved_inputs(const ModelCondition& row,
                                         const std::vector<UncertainInput>& inputs) {
  std::vector<std::size_t> involved;
  for (std::size_t j = 0; j < inputs.size(); ++j) {
    const auto& keys = row.keys;
    if (std::find(keys.begin(), keys.end(), inputs[j].definition->path) != keys.end()) {
      involved.push_back(j);
    }
  }
  return involved;
}

// The extreme values an input is ever sampled at: its quantiles at the clamped ends of u.
std::pair<double, double> sampled_extremes(const UncertainInput& in) {
  return {quantile(in.distribution, 0.0), quantile(in.distribution, 1.0)};
}

// Checks `row` at every corner of its uncertain inputs' sampled ranges: exact for a row that is
// monotone in each input (the per-sample check catches a sample of one that is not).
void check_condition_corners(const ModelCondition& row, const SampleModel& nominal,
                             const std::vector<UncertainInput>& inputs,
                             const std::vector<UncertainParameter>& list) {
  const std::vector<std::size_t> involved = involved_inputs(row, inputs);
  if (involved.empty()) return;  // the fixed values were checked by validate()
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
    if (row.holds(m)) continue;
    throw InputError(fmt::format(
        "{}: key 'uncertainty.parameter.dist': a sampled valve is invalid: with {}, {}; narrow "
        "the distribution so that every sampled value keeps the condition",
        list[involved.front()].where, values, row.message(m)));
  }
}

}  // namespace

const std::vector<ModelCondition>& model_conditions() {
  static const std::vector<ModelCondition> rows = make_conditions();
  return rows;
}

ConditionMask conditions_of(const std::vector<UncertainInput>& inputs) {
  const auto& rows = model_conditions();
  assert(rows.size() <= sizeof(ConditionMask) * 8);
  ConditionMask mask = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].sampled && !involved_inputs(rows[i], inputs).empty()) {
      mask |= ConditionMask{1} << i;
    }
  }
  return mask;
}

std::string sampled_model_violation(const SampleModel& m) {
  const auto& rows = model_conditions();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!((m.conditions >> i) & 1U) || !rows[i].sampled || rows[i].holds(m)) continue;
    return rows[i].message(m);
  }
  return {};
}

void validate(const Config& c, const TableReader& root) {
  const SampleModel m{degradation_model(c), c.life.trajectory};
  for (const ModelCondition& row : model_conditions()) {
    if (row.holds(m)) continue;
    const auto [table, key] = reader_of(root, row.key(m));
    table.fail(key, row.message(m));
  }
}

void validate_sampled_inputs(const Config& c, const std::vector<UncertainInput>& inputs) {
  if (inputs.empty()) return;
  const SampleModel nominal = nominal_sample_model(c, inputs);
  for (const ModelCondition& row : model_conditions()) {
    if (row.sampled) check_condition_corners(row, nominal, inputs, c.uncertainty);
  }
}

}  // namespace servolife
