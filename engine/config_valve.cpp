// Reading of [valve], [demand], [criteria] and [solver]. Units are those of the config file;
// everything is SI except where the key name says otherwise (e.g. current_mA).
#include <limits>

#include <fmt/format.h>

#include "engine/config.hpp"
#include "engine/derived_params.hpp"
#include "engine/toml_reader.hpp"

namespace servolife {

ValveParams read_valve(const TableReader& t) {
  const auto pos = Range::positive();
  const auto nonneg = Range::non_negative();
  // Keys of the step response only are read through `dyn` views (kStepResponseOnly).
  const std::string step_only(kStepResponseOnly);
  ValveParams v{};
  const TableReader tm = t.table("torque_motor");
  const TableReader tm_dyn = tm.not_in_life_model(step_only);
  v.Kt = tm.number("Kt", "N·m/A", pos);
  v.Km = tm.number("Km", "N·m/rad", nonneg);
  v.Ka = tm.number("Ka", "N·m/rad", pos);
  v.Ja = tm_dyn.number("Ja", "kg·m²", pos);
  v.Ba = tm_dyn.number("Ba", "N·m·s/rad", nonneg);
  v.r = tm.number("r", "m", pos);

  const TableReader amp = t.table("jet_amplifier");
  v.kp = amp.number("kp", "Pa/m", pos);

  const TableReader sp = t.table("spool");
  const TableReader sp_dyn = sp.not_in_life_model(step_only);
  v.Av = sp.number("Av", "m²", pos);
  v.Af = sp.number("Af", "m²", pos);
  v.mv = sp_dyn.number("mv", "kg", pos);
  v.Bv = sp_dyn.number("Bv", "N·s/m", nonneg);
  v.Kh = sp.number("Kh", "N/m", nonneg);
  v.Ff1 = sp.not_in_life_model(
                "the clamping model sets Ff1 of every class (Eqs. 47-48); valve.spool.Ff1 is the "
                "clean-oil friction of the step commands")
              .number("Ff1", "N", nonneg);
  v.Ff2 = sp.number("Ff2", "N", nonneg);
  v.stroke = sp_dyn.number("stroke", "m", pos);
  const std::string friction =
      sp_dyn.text_or("friction_model", "constant", {"constant", "coulomb"});
  v.friction = friction == "coulomb" ? FrictionModel::coulomb : FrictionModel::constant;

  const TableReader fl = t.table("flow");
  const TableReader fl_dyn = fl.not_in_life_model(step_only);
  v.Cv = fl_dyn.number("Cv", "-", Range::open_closed(0.0, 1.0));
  v.W = fl_dyn.number("W", "m", pos);
  v.x0 = fl.number("x0", "m", nonneg);
  v.Vt = fl_dyn.number("Vt", "m³", pos);
  v.E = fl_dyn.number("E", "Pa", pos);
  v.rho = fl_dyn.number("rho", "kg/m³", pos);
  v.Ph = fl_dyn.number("Ph", "Pa", pos);
  v.Pr = fl.number("Pr", "Pa", nonneg);

  // Derived from the keys above unless given (engine/derived_params.hpp): NaN until then.
  const TableReader lin = t.table("linear").not_in_life_model(step_only);
  constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
  v.kq = lin.derived_number("kq", "m²/s", pos, kKqFormula).value_or(kUnset);
  v.kc = lin.derived_number("kc", "m³/(s·Pa)", nonneg, kKcFormula).value_or(kUnset);
  const std::string sign = lin.text_or("kc_sign", "physical", {"physical", "printed"});
  v.kc_sign = sign == "printed" ? KcSign::printed : KcSign::physical;
  return v;
}

Demand read_demand(const TableReader& t) {
  Demand d{};
  d.current = t.number("current_mA", "mA", Range::open_closed(0.0, 1000.0)) * 1e-3;
  d.pressure = t.number("pressure_MPa", "MPa", Range::positive()) * 1e6;
  return d;
}

FailureCriteria read_criteria(const TableReader& t) {
  FailureCriteria c{};
  // The life model's Eq. 49 is the steady-state-error criterion of the static balance.
  const TableReader dyn = t.not_in_life_model(std::string(kStepResponseOnly));
  c.settling_multiple = dyn.number("settling_multiple", "-", Range::open(1.0, 1e6));
  c.overshoot_max = dyn.number("overshoot_max", "-", Range::open(0.0, 10.0));
  c.steady_state_error_max = t.number("steady_state_error_max", "-", Range::open(0.0, 1.0));
  c.settling_band = dyn.number("settling_band", "-", Range::open(0.0, 0.5));
  return c;
}

SolverSettings read_solver(const TableReader& t) {
  SolverSettings s{};
  s.abs_tol = t.number_or("abs_tol", 1e-10, "-", Range::open(0.0, 1.0));
  s.rel_tol = t.number_or("rel_tol", 1e-8, "-", Range::open(0.0, 1.0));
  s.horizon = t.number("horizon_s", "s", Range::positive());
  s.output_step = t.number("output_step_s", "s", Range::positive());
  if (s.output_step > s.horizon) {
    t.fail("output_step_s", fmt::format("output step {} s must not exceed horizon_s = {} s",
                                        s.output_step, s.horizon));
  }
  return s;
}

}  // namespace servolife
