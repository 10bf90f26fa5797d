#include "models/valve_linear.hpp"

#include <cassert>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <unsupported/Eigen/MatrixFunctions>

namespace servolife {

namespace {

constexpr double kP = 1e7;  // pressure scale of the integrated state [Pa]

// Time scale that balances the companion matrix: z = D x with D = diag(1, tau, tau^2).
double balancing_time(const LinearCoefficients& k) {
  if (k.k2 > 0.0) return 1.0 / std::sqrt(k.k2);
  if (k.k3 != 0.0) return 1.0 / std::abs(k.k3);
  return 1e-3;
}

std::vector<double> output_times(const SolverSettings& s) {
  const std::size_t n = series_samples(s.horizon, s.output_step);
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * s.output_step;
  return t;
}

}  // namespace

LinearParams<double> linear_params(const ValveParams& v) {
  return {v.Kh, v.kc, v.E, v.mv, v.Vt, v.Af,   v.kp, v.kq, v.Bv,
          v.Kt, v.Av, v.r, v.Ka, v.Km, v.Ff(), v.Pr, v.Ph};
}

LinearCoefficients linear_coefficients(const ValveParams& v) {
  return linear_coefficients(linear_params(v), v.kc_sign);
}

double linear_forcing(const LinearCoefficients& k, double ic, double Ff, double Pr, double Ph) {
  return k.b * ic - k.d * Ff + k.c * Pr + k.g * Ph;  // Eq. 11, last row
}

Eigen::Matrix3d state_matrix(const LinearCoefficients& k) {
  Eigen::Matrix3d A;  // Eq. 11: x1' = x2, x2' = x3, x3' = -k1 x1 - k2 x2 - k3 x3 + u
  A << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -k.k1, -k.k2, -k.k3;
  return A;
}

std::array<std::complex<double>, 3> linear_poles(const LinearCoefficients& k) {
  const Eigen::EigenSolver<Eigen::Matrix3d> es(state_matrix(k), false);
  const auto& ev = es.eigenvalues();
  return {ev[0], ev[1], ev[2]};
}

bool routh_stable(const LinearCoefficients& k) {
  return k.k1 > 0.0 && k.k2 > 0.0 && k.k3 > 0.0 && k.k3 * k.k2 > k.k1;
}

std::string routh_violation(const LinearCoefficients& k) {
  if (routh_stable(k)) return {};
  std::string why;
  auto add = [&why](const std::string& s) { why += (why.empty() ? "" : "; ") + s; };
  if (!(k.k1 > 0.0)) add(fmt::format("k1 = {:.6g} <= 0", k.k1));
  if (!(k.k2 > 0.0)) add(fmt::format("k2 = {:.6g} <= 0", k.k2));
  if (!(k.k3 > 0.0)) add(fmt::format("k3 = {:.6g} <= 0", k.k3));
  if (!(k.k3 * k.k2 > k.k1)) {
    add(fmt::format("k3*k2 = {:.6g} <= k1 = {:.6g}", k.k3 * k.k2, k.k1));
  }
  return why;
}

double linear_steady_pressure(const ValveParams& v, double ic) {
  const LinearCoefficients k = linear_coefficients(v);
  return linear_forcing(k, ic, v.Ff(), v.Pr, v.Ph) / k.k1;  // Eq. 11 at rest: k1*Ps = u
}

Eigen::Vector3d linear_state(const LinearCoefficients& k, double u, double t) {
  const double tau = balancing_time(k);
  const Eigen::Vector3d D(1.0, tau, tau * tau);
  const Eigen::Matrix3d A = state_matrix(k);
  const Eigen::Matrix3d A_scaled = D.asDiagonal() * A * D.cwiseInverse().asDiagonal();
  const Eigen::Vector3d x_inf(u / k.k1, 0.0, 0.0);
  const Eigen::Matrix3d Phi = (A_scaled * t).exp();
  const Eigen::Vector3d z = Phi * (D.asDiagonal() * (-x_inf));
  return x_inf + D.cwiseInverse().asDiagonal() * z;
}

PressureSeries linear_step_response(const ValveParams& v, double ic, const SolverSettings& s) {
  const LinearCoefficients k = linear_coefficients(v);
  const double u = linear_forcing(k, ic, v.Ff(), v.Pr, v.Ph);
  PressureSeries out;
  out.t = output_times(s);
  out.Ps.reserve(out.t.size());
  // On the uniform grid x(t + dt) - x_inf = exp(A dt)(x(t) - x_inf): one matrix exponential,
  // then exact propagation (round-off grows ~1e-16 per sample).
  const double tau = balancing_time(k);
  const Eigen::Vector3d D(1.0, tau, tau * tau);
  const Eigen::Matrix3d A_scaled = D.asDiagonal() * state_matrix(k) * D.cwiseInverse().asDiagonal();
  const Eigen::Matrix3d Phi = (A_scaled * s.output_step).exp();
  const double p_inf = u / k.k1;
  Eigen::Vector3d z(-p_inf, 0.0, 0.0);  // D (x(0) - x_inf), x(0) = 0
  for (std::size_t i = 0; i < out.t.size(); ++i) {
    out.Ps.push_back(p_inf + z[0]);
    z = Phi * z;
  }
  return out;
}

PressureSeries linear_step_response_ode(const ValveParams& v, double ic, const SolverSettings& s) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 3>;
  const LinearCoefficients k = linear_coefficients(v);
  const double u = linear_forcing(k, ic, v.Ff(), v.Pr, v.Ph);
  const double tau = balancing_time(k);
  // Scaled state z = (Ps, tau*Ps', tau^2*Ps'')/kP.
  const auto rhs = [&](const State& z, State& dz, double /*t*/) {
    dz[0] = z[1] / tau;
    dz[1] = z[2] / tau;
    dz[2] = tau * tau * (-k.k1 * z[0] - k.k2 * z[1] / tau - k.k3 * z[2] / (tau * tau) + u / kP);
  };
  PressureSeries out;
  out.t = output_times(s);
  out.Ps.reserve(out.t.size());
  State z{0.0, 0.0, 0.0};
  auto stepper =
      odeint::make_dense_output(s.abs_tol, s.rel_tol, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_times(stepper, rhs, z, out.t.begin(), out.t.end(),
                          std::min(1e-6, s.output_step),
                          [&](const State& x, double) { out.Ps.push_back(x[0] * kP); });
  assert(out.Ps.size() == out.t.size());
  return out;
}

}  // namespace servolife
