// Linear third-order model (Eqs. 9, 11, 12): coefficients, poles, Routh, closed form vs ODE,
// both kc sign conventions, and the Routh check of the config.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/util/input_error.hpp"
#include "models/valve_linear.hpp"

#include "config_support.hpp"

using namespace servolife;
using servolife::test::baseline_text;
using servolife::test::error_of;

namespace {
const std::string& kBaseline = servolife::test::kBaselineConfig;

// Replace the value of `key = ...` (first occurrence at a line start) by `value`.
std::string with_value(std::string text, const std::string& key, const std::string& value) {
  const auto pos = text.find("\n" + key + " = ");
  REQUIRE(pos != std::string::npos);
  const auto start = pos + key.size() + 4;
  const auto end = text.find_first_of(" \n", start);
  return text.replace(start, end - start, value);
}

// The flow gain at which k3*k2 = k1 (physical sign): k1 = E(Af kq + Kh kc)/(mv Vt).
double routh_boundary_kq(const ValveParams& v) {
  const LinearCoefficients k = linear_coefficients(v);
  return (k.k3 * k.k2 * v.mv * v.Vt / v.E - v.Kh * v.kc) / v.Af;
}

double max_real_pole(const ValveParams& v) {
  double m = -1e300;
  for (const auto& p : linear_poles(linear_coefficients(v))) m = std::max(m, p.real());
  return m;
}
}  // namespace

TEST_CASE("Eq. 12 coefficients, physical sign, by hand", "[linear]") {
  const ValveParams v = load_config(kBaseline).valve;
  const LinearCoefficients k = linear_coefficients(v);
  // Derived from Eqs. 5, 9 (physical sign), 10: s^3 + (Bv/mv + kc E/Vt) s^2 + ...
  CHECK(k.k3 == Approx(v.Bv / v.mv + v.kc * v.E / v.Vt).epsilon(1e-14));
  CHECK(k.k2 == Approx(v.Kh / v.mv + v.Bv * v.kc * v.E / (v.mv * v.Vt)).epsilon(1e-14));
  CHECK(k.k1 == Approx(v.E * (v.Af * v.kq + v.Kh * v.kc) / (v.mv * v.Vt)).epsilon(1e-14));
  CHECK(k.g == Approx(v.kc * v.Kh * v.E / (v.mv * v.Vt)).epsilon(1e-14));
  // Printed sign = physical sign with kc -> -kc (spec section 2).
  ValveParams printed = v, flipped = v;
  printed.kc_sign = KcSign::printed;
  flipped.kc = -v.kc;
  const LinearCoefficients kp = linear_coefficients(printed), kf = linear_coefficients(flipped);
  CHECK(kp.k1 == Approx(kf.k1).epsilon(1e-14));
  CHECK(kp.k3 == Approx(kf.k3).epsilon(1e-14));
  CHECK(kp.g == Approx(kf.g).epsilon(1e-14));
}

TEST_CASE("poles are the roots of s^3 + k3 s^2 + k2 s + k1", "[linear]") {
  const LinearCoefficients k = linear_coefficients(load_config(kBaseline).valve);
  const auto p = linear_poles(k);
  // Vieta: sum = -k3, product = -k1 (exact identities; 1e-9 covers eigen-solver round-off).
  CHECK((p[0] + p[1] + p[2]).real() == Approx(-k.k3).epsilon(1e-9));
  CHECK((p[0] * p[1] * p[2]).real() == Approx(-k.k1).epsilon(1e-9));
  CHECK(routh_stable(k));
  for (const auto& s : p) CHECK(s.real() < 0.0);
}

TEST_CASE("closed form (matrix exponential) equals the Odeint solution", "[linear]") {
  Config c = load_config(kBaseline);
  c.solver.abs_tol = 1e-12;
  c.solver.rel_tol = 1e-10;
  const PressureSeries exact = linear_step_response(c.valve, c.demand.current, c.solver);
  const PressureSeries ode = linear_step_response_ode(c.valve, c.demand.current, c.solver);
  REQUIRE(exact.t.size() == ode.t.size());
  const double p_inf = linear_steady_pressure(c.valve, c.demand.current);
  for (std::size_t i = 0; i < exact.t.size(); ++i) {
    // 1e-6 relative to Ps(t), with a floor of 1e-9*Ps_inf (0.02 Pa) near t = 0 where Ps ~ t^3.
    CHECK(std::abs(ode.Ps[i] - exact.Ps[i]) <= 1e-6 * std::abs(exact.Ps[i]) + 1e-9 * p_inf);
  }
}

TEST_CASE("analytic steady state is the limit of the closed form", "[linear]") {
  const Config c = load_config(kBaseline);
  const LinearCoefficients k = linear_coefficients(c.valve);
  const double u = linear_forcing(k, c.demand.current, c.valve.Ff(), c.valve.Pr, c.valve.Ph);
  const double p_inf = linear_steady_pressure(c.valve, c.demand.current);
  // Slowest pole ~ -195/s: at t = 1 s the transient is e^-195 of the final value.
  CHECK(linear_state(k, u, 1.0)[0] == Approx(p_inf).epsilon(1e-12));
  // Hand value: Ps_inf = (kq(Av kp xf - Ff + Af Pr) + kc Kh Ph)/(Af kq + Kh kc), xf = r Kt
  // ic/(Ka-Km)
  const ValveParams& v = c.valve;
  const double xf = v.r * v.Kt * c.demand.current / (v.Ka - v.Km);
  const double hand = (v.kq * (v.Av * v.kp * xf - v.Ff() + v.Af * v.Pr) + v.kc * v.Kh * v.Ph) /
                      (v.Af * v.kq + v.Kh * v.kc);
  CHECK(p_inf == Approx(hand).epsilon(1e-12));
}

TEST_CASE("baseline: both kc sign conventions agree closely", "[linear]") {
  const Config c = load_config(kBaseline);
  ValveParams printed = c.valve;
  printed.kc_sign = KcSign::printed;
  const double ic = c.demand.current;
  const double p_phys = linear_steady_pressure(c.valve, ic);
  // kc*Kh / (Af*kq) = 1.2 % moves k1 by +-1.2 %, Ps_inf by ~0.3 % (computed: 0.30 %).
  CHECK(linear_steady_pressure(printed, ic) == Approx(p_phys).epsilon(0.005));
  const PressureSeries a = linear_step_response(c.valve, ic, c.solver);
  const PressureSeries b = linear_step_response(printed, ic, c.solver);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.t.size(); ++i) worst = std::max(worst, std::abs(a.Ps[i] - b.Ps[i]));
  CHECK(worst < 0.01 * p_phys);  // computed 0.71 % of Ps_inf
  // The spool pair moves by < 0.1 % (kc*E/Vt = 2.2/s against Bv/mv = 5000/s).
  const auto pa = linear_poles(linear_coefficients(c.valve));
  const auto pb = linear_poles(linear_coefficients(printed));
  double fast_a = 0.0, fast_b = 0.0;
  for (int i = 0; i < 3; ++i) fast_a = std::max(fast_a, std::abs(pa[i]));
  for (int i = 0; i < 3; ++i) fast_b = std::max(fast_b, std::abs(pb[i]));
  CHECK(fast_b == Approx(fast_a).epsilon(1e-3));
}

TEST_CASE("Routh boundary k3*k2 = k1 is detected on either side", "[linear]") {
  ValveParams v = load_config(kBaseline).valve;
  const double kq_star = routh_boundary_kq(v);
  ValveParams below = v, above = v;
  below.kq = kq_star * (1.0 - 1e-6);
  above.kq = kq_star * (1.0 + 1e-6);
  CHECK(routh_stable(linear_coefficients(below)));
  CHECK_FALSE(routh_stable(linear_coefficients(above)));
  // Independent check by the eigenvalues: the complex pair crosses the imaginary axis.
  CHECK(max_real_pole(below) < 0.0);
  CHECK(max_real_pole(above) > 0.0);
  CHECK_THAT(routh_violation(linear_coefficients(above)), Catch::Contains("k3*k2"));
  // Printed sign: kc destabilises through k3 < 0 once kc*E/Vt > Bv/mv.
  ValveParams printed = v;
  printed.kc_sign = KcSign::printed;
  printed.kc = 1.001 * v.Bv * v.Vt / (v.mv * v.E);
  CHECK_THAT(routh_violation(linear_coefficients(printed)), Catch::Contains("k3 = "));
}

TEST_CASE("config with an unstable linear model is an input error naming the key", "[linear]") {
  const ValveParams v = load_config(kBaseline).valve;
  const double kq_star = routh_boundary_kq(v);
  const std::string text = baseline_text();
  // Just below the boundary the config loads; just above it names valve.linear.kq.
  CHECK(error_of(with_value(text, "kq", fmt::format("{:.10g}", kq_star * (1.0 - 1e-6)))).empty());
  const std::string msg =
      error_of(with_value(text, "kq", fmt::format("{:.10g}", kq_star * (1.0 + 1e-6))));
  CHECK_THAT(msg, Catch::Contains("valve.linear.kq"));
  CHECK_THAT(msg, Catch::Contains("unstable"));
  CHECK_THAT(msg, Catch::Contains("bad.toml:"));
  // The paper's printed sign with a large kc: the key named is kc.
  const std::string printed =
      with_value(with_value(text, "kc_sign", "\"printed\""), "kc", "1.0e-9");
  const std::string msg_kc = error_of(printed);
  CHECK_THAT(msg_kc, Catch::Contains("valve.linear.kc"));
  CHECK_THAT(msg_kc, Catch::Contains("k3 = "));
}
