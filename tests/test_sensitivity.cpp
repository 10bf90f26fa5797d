// Trajectory sensitivities (Eqs. 13-22) of the linear model against central finite differences
// of the closed-form response, and their steady values.
#include <algorithm>
#include <cmath>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "models/trajectory_sensitivity.hpp"
#include "models/valve_linear.hpp"

using namespace servolife;

namespace {
const std::string kBaseline = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml";

// Closed-form Ps(t) of the linear model with parameter i of alpha set to `value`.
double ps_at(const ValveParams& v, double ic, int i, double value, double t) {
  LinearParams<double> p = linear_params(v);
  p.*kLinearParamMembers<double>[i] = value;
  const LinearCoefficients k = linear_coefficients(p, v.kc_sign);
  return linear_state(k, linear_forcing(k, p, ic), t)[0];
}
}  // namespace

TEST_CASE("all 17 sensitivities equal central finite differences", "[sensitivity]") {
  const Config base = load_config(kBaseline);
  // Tight tolerances test the sensitivity equations (floor 1e-4 of the peak where lambda
  // crosses zero); the config's tolerances (1e-9/1e-7 local) test what the CLI prints, with
  // the floor at 1e-3 of the peak (global error ~1e-7 of the peak on decaying lambdas).
  struct Run {
    double abs_tol, rel_tol, floor;
  };
  for (const Run run :
       {Run{1e-12, 1e-12, 1e-4}, Run{base.solver.abs_tol, base.solver.rel_tol, 1e-3}}) {
    Config c = base;
    c.solver.output_step = 2e-3;  // 76 sampled times over 0.15 s
    c.solver.abs_tol = run.abs_tol;
    c.solver.rel_tol = run.rel_tol;
    const double ic = c.demand.current;
    std::vector<int> all(kLinearParamCount);
    for (int i = 0; i < kLinearParamCount; ++i) all[i] = i;
    const SensitivitySeries s = trajectory_sensitivity(c.valve, ic, c.solver, all);
    const LinearParams<double> alpha = linear_params(c.valve);
    for (int i = 0; i < kLinearParamCount; ++i) {
      INFO("parameter " << kLinearParamNames[i] << ", rel_tol " << run.rel_tol);
      const double a = alpha.*kLinearParamMembers<double>[i];
      const double h = 1e-4 * std::abs(a);  // central FD: truncation ~h^2, round-off ~1e-15/h
      std::vector<double> fd(s.t.size());
      for (std::size_t k = 0; k < s.t.size(); ++k) {
        fd[k] = (ps_at(c.valve, ic, i, a + h, s.t[k]) - ps_at(c.valve, ic, i, a - h, s.t[k])) /
                (2.0 * h);
      }
      double peak = 0.0;
      for (double x : fd) peak = std::max(peak, std::abs(x));
      REQUIRE(peak > 0.0);
      for (std::size_t k = 0; k < s.t.size(); ++k) {
        // 1e-4 relative at each sampled time, with the floor where lambda crosses zero.
        CHECK(std::abs(s.dPs[i][k] - fd[k]) <= 1e-4 * std::max(std::abs(fd[k]), run.floor * peak));
      }
    }
    // The integrated x1 is the linear response itself.
    CHECK(s.Ps.back() == Approx(linear_steady_pressure(c.valve, ic)).epsilon(1e-6));
  }
}

TEST_CASE("steady sensitivities: dPs/dFf ~ -1/Af, dPs/dkp = b*ic/(kp*k1)", "[sensitivity]") {
  const Config c = load_config(kBaseline);
  const ValveParams& v = c.valve;
  const double ic = c.demand.current;
  const int ff = *sensitivity_param_index("Ff"), kp = *sensitivity_param_index("kp");
  // Ps_inf = u/k1 with du/dFf = -d: dPs/dFf = -d/k1 = -kq/(Af*kq + Kh*kc) (Eq. 12).
  const double dff = steady_sensitivity(v, ic, ff);
  CHECK(dff == Approx(-v.kq / (v.Af * v.kq + v.Kh * v.kc)).epsilon(1e-12));
  // Spec: "the steady value of dPs/dFf is ~ -1/Af" (= -1.43e5 Pa/N; kc shifts it by 1.2 %).
  CHECK(dff == Approx(-1.0 / v.Af).epsilon(0.02));
  // df/dkp = (0, 0, b*ic/kp) (paper Eq. 21): dPs_inf/dkp = b*ic/(kp*k1).
  const LinearCoefficients k = linear_coefficients(v);
  CHECK(steady_sensitivity(v, ic, kp) == Approx(k.b * ic / (v.kp * k.k1)).epsilon(1e-12));
  // The trajectories end at these values (slowest pole -195/s: settled by 0.15 s).
  const std::vector<int> both{kp, ff};
  const SensitivitySeries s = trajectory_sensitivity(v, ic, c.solver, both);
  CHECK(s.dPs[0].back() == Approx(steady_sensitivity(v, ic, kp)).epsilon(1e-6));
  CHECK(s.dPs[1].back() == Approx(dff).epsilon(1e-6));
  CHECK(s.dPs[0].front() == 0.0);  // lambda(0) = 0 (Eq. 22)
}

TEST_CASE("parameter names of Eq. 17", "[sensitivity]") {
  CHECK(sensitivity_param_index("Kh") == 0);
  CHECK(sensitivity_param_index("kp") == 6);   // lambda_7 of Fig. 6(a)
  CHECK(sensitivity_param_index("Ff") == 14);  // lambda_15 of Fig. 6(b)
  CHECK(sensitivity_param_index("Ph") == 16);
  CHECK_FALSE(sensitivity_param_index("Ff1").has_value());
}
