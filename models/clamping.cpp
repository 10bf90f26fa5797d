#include "models/clamping.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>

#include "models/filter_cake.hpp"

namespace servolife {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned kMaxDepth = 15;  // adaptive Gauss-Kronrod bisection depth
constexpr double kTol = 1e-9;       // relative tolerance of the θ integrals
// Outer (diameter) integrals of θ integrals: looser than the inner tolerance, so that the inner
// quadrature's noise does not drive the outer bisection to its maximum depth.
constexpr double kOuterTol = 1e-7;

template <class F>
double integrate(F f, double a, double b, double tol = kTol) {
  if (!(b > a)) return 0.0;
  return boost::math::quadrature::gauss_kronrod<double, 15>::integrate(f, a, b, kMaxDepth, tol);
}

// arccos(num/e1) with the argument clamped to [-1, 1] (Eqs. 35-36). For e1 = 0 (concentric
// spool) the gap is h everywhere: the angle is 0 when num >= 0 and π otherwise.
double acos_clamped(double num, double e1) {
  if (!(e1 > 0.0)) return num >= 0.0 ? 0.0 : kPi;
  return std::acos(std::clamp(num / e1, -1.0, 1.0));
}

// (HB1·HB2/(HB1 + HB2))^{3/2}/(2σ)^{1/2}: material factor of F2 (Eq. 39).
double deformation_factor(const ClampingParams& p) {
  const double hb = p.hardness_sleeve * p.hardness_spool / (p.hardness_sleeve + p.hardness_spool);
  return hb * std::sqrt(hb) / std::sqrt(2.0 * p.crushing_stress);
}

// Pieces of the sensitive window between the diameters where a zone angle reaches 0 or π:
// θ1 at d = K(h ∓ e1), θ3 at d = h ∓ e1, θ2 at d = (h ∓ e1)/(1 - s). Fd(d) is smooth inside.
std::vector<double> window_breakpoints(const ClampingParams& p) {
  const double lo = sensitive_diameter_min(p);
  const double hi = sensitive_diameter_max(p);
  const double h = p.clearance;
  const double e1 = p.eccentricity;
  const double K = p.aspect_ratio;
  const double one_s = 1.0 - crushing_strain(p);
  std::vector<double> pts = {lo, hi};
  for (double d : {K * (h - e1), h + e1, (h - e1) / one_s, (h + e1) / one_s}) {
    if (d > lo && d < hi) pts.push_back(d);
  }
  std::sort(pts.begin(), pts.end());
  std::vector<double> out;
  for (double d : pts) {
    if (out.empty() || d - out.back() > 1e-9 * hi) out.push_back(d);
  }
  return out;
}

double integrate_over_window(const ClampingParams& p, const auto& f) {
  const std::vector<double> pts = window_breakpoints(p);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    sum += integrate(f, pts[i], pts[i + 1], kOuterTol);
  }
  return sum;
}

}  // namespace

double local_gap(const ClampingParams& p, double theta) {
  return p.clearance - p.eccentricity * std::cos(theta);  // h_θ = h - e1·cos θ (Fig. 19)
}

double crushing_strain(const ClampingParams& p) {
  // s = σ(HB1 + HB2)/(2·HB1·HB2) = δ1max/ddx + δ2max/ddx (Eq. 34: δi,max = σ·ddx/(2·HBi))
  return p.crushing_stress * (p.hardness_sleeve + p.hardness_spool) /
         (2.0 * p.hardness_sleeve * p.hardness_spool);
}

double sensitive_diameter_min(const ClampingParams& p) {
  return p.clearance - p.eccentricity;  // h - e1 (Sec. 5.2.1)
}

double sensitive_diameter_max(const ClampingParams& p) {
  return p.aspect_ratio * (p.clearance + p.eccentricity);  // K(h + e1) (Sec. 5.2.1)
}

ZoneAngles clamping_zone_angles(const ClampingParams& p, double d) {
  const double h = p.clearance;
  const double e1 = p.eccentricity;
  const double s = crushing_strain(p);
  ZoneAngles z{};
  z.theta1 = acos_clamped(h - d / p.aspect_ratio, e1);  // θ1 = arccos((h - d/K)/e1) (Eq. 35)
  z.theta3 = acos_clamped(h - d, e1);                   // θ3 = arccos((h - d)/e1) (Eq. 35)
  // θ2 = arccos((h - d + σ·d·(HB1 + HB2)/(2·HB1·HB2))/e1) (Eq. 36): h_θ2 = d(1 - s)
  z.theta2 = std::clamp(acos_clamped(h - d + s * d, e1), z.theta1, z.theta3);
  return z;
}

double crushing_force(const ClampingParams& p, double theta) {
  // ddx = h_θ/(1 - σ/(2HB1) - σ/(2HB2)) (Eq. 37); F1 = σ·π·ddx²/4 (Eq. 38)
  const double ddx = local_gap(p, theta) / (1.0 - crushing_strain(p));
  return p.crushing_stress * kPi * ddx * ddx / 4.0;
}

double deformation_force(const ClampingParams& p, double d, double theta) {
  const double squeeze = std::max(0.0, d - local_gap(p, theta));  // δ1 + δ2 = d - h_θ
  // F2 = π·d^½·(d - h_θ)^{3/2}·(HB1·HB2)^{3/2}/((2σ)^½·(HB1 + HB2)^{3/2}) (Eq. 39, spec reading)
  return kPi * std::sqrt(d) * squeeze * std::sqrt(squeeze) * deformation_factor(p);
}

double particle_force(const ClampingParams& p, double d, double theta) {
  const ZoneAngles z = clamping_zone_angles(p, d);
  if (theta < z.theta1 || theta > z.theta3 || !(z.theta3 > z.theta1)) return 0.0;
  return theta < z.theta2 ? crushing_force(p, theta) : deformation_force(p, d, theta);
}

double interception_probability(const ClampingParams& p, double d, double theta) {
  const ZoneAngles z = clamping_zone_angles(p, d);
  const double dmin = d / p.aspect_ratio;  // short axis d/K
  if (theta < z.theta1 || theta > z.theta3 || !(d > dmin)) return 0.0;
  // Pd(θ) = (h_θ - d/K)/(d - d/K), θ1 <= θ <= θ3 (Eq. 40)
  return std::clamp((local_gap(p, theta) - dmin) / (d - dmin), 0.0, 1.0);
}

double actual_interception_probability(const ClampingParams& p, double d, double theta) {
  return interception_efficiency(p) * interception_probability(p, d, theta);  // P = ε·Pd (Eq. 41)
}

namespace {

// ∫ F^power·Pd dθ over the crushing and deformation zones (without ε), power 1 or 2.
double zone_integral(const ClampingParams& p, double d, int power) {
  const ZoneAngles z = clamping_zone_angles(p, d);
  if (!(z.theta3 > z.theta1) || !(p.aspect_ratio > 1.0)) return 0.0;
  const double dmin = d / p.aspect_ratio;
  auto pd = [&](double th) { return std::max(0.0, (local_gap(p, th) - dmin) / (d - dmin)); };
  auto raise = [power](double f) { return power == 1 ? f : f * f; };
  auto f1 = [&](double th) { return raise(crushing_force(p, th)) * pd(th); };
  auto f2 = [&](double th) { return raise(deformation_force(p, d, th)) * pd(th); };
  double sum = integrate(f1, z.theta1, z.theta2);
  if (z.theta3 < kPi) {
    // h_θ3 = d: F2 ∝ (θ3 - θ)^{3/2} at the end. θ = θ3 - v² makes the integrand smooth.
    auto g = [&](double v) { return 2.0 * v * f2(z.theta3 - v * v); };
    sum += integrate(g, 0.0, std::sqrt(z.theta3 - z.theta2));
  } else {
    sum += integrate(f2, z.theta2, z.theta3);  // θ3 = π: d - h_θ > 0 on the whole zone
  }
  return sum;
}

// The 10-point Gauss-Legendre rule on [a, b]: Boost stores the non-negative abscissae of the
// symmetric rule, ±x share a weight; nodes in the order mid + half·x_i, mid - half·x_i.
struct GaussNodes {
  using Rule = boost::math::quadrature::gauss<double, 10>;
  static constexpr std::size_t kCount = 10;
  std::array<double, kCount> at{}, weight{};
  void set(double a, double b) {
    const auto& x = Rule::abscissa();
    const auto& w = Rule::weights();
    assert(x.size() == kCount / 2 && x[0] != 0.0);  // an even rule: no node at the centre
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    for (std::size_t i = 0; i < x.size(); ++i) {
      at[2 * i] = mid + half * x[i];
      at[2 * i + 1] = mid - half * x[i];
      weight[2 * i] = weight[2 * i + 1] = w[i] * half;
    }
  }
};

// {∫ Pd, ∫ F·Pd, ∫ F²·Pd, ∫ F³·Pd} dθ over the zones with a fixed Gauss-Legendre rule on
// each zone (same substitution at θ3 as zone_integral): cheap enough per sampled particle.
// The per-node expressions are those of local_gap, crushing_force, deformation_force and the
// Pd of Eq. 40, with their θ-independent factors (1 - s, √d, the material factor) and the gap
// h_θ computed once per node: the same bits, half the transcendental calls.
std::array<double, 4> zone_moments_fixed(const ClampingParams& p, double d) {
  std::array<double, 4> m{};
  const ZoneAngles z = clamping_zone_angles(p, d);
  if (!(z.theta3 > z.theta1) || !(p.aspect_ratio > 1.0)) return m;
  const double dmin = d / p.aspect_ratio;
  const double one_minus_s = 1.0 - crushing_strain(p);
  const double sqrt_d = std::sqrt(d);
  const double material = deformation_factor(p);
  const auto pd = [&](double gap) { return std::max(0.0, (gap - dmin) / (d - dmin)); };
  const auto crushing_force_at = [&](double gap) {
    const double ddx = gap / one_minus_s;              // Eq. 37
    return p.crushing_stress * kPi * ddx * ddx / 4.0;  // Eq. 38
  };
  const auto deformation_force_at = [&](double gap) {
    const double squeeze = std::max(0.0, d - gap);  // Eq. 39
    return kPi * sqrt_d * squeeze * std::sqrt(squeeze) * material;
  };
  // One zone: the rule's nodes θ_j and weights (GaussNodes), the gaps h_θ at all of them (the
  // cos calls in one loop), the forces, then the sums in node order.
  GaussNodes g;
  std::array<double, GaussNodes::kCount> gap{}, force{}, weight{};
  const auto gaps = [&] {
    for (std::size_t j = 0; j < g.kCount; ++j) gap[j] = local_gap(p, g.at[j]);
  };
  const auto sum = [&] {
    for (std::size_t j = 0; j < g.kCount; ++j) weight[j] = pd(gap[j]) * g.weight[j];
    for (std::size_t j = 0; j < g.kCount; ++j) {
      m[0] += weight[j];
      m[1] += weight[j] * force[j];
      m[2] += weight[j] * force[j] * force[j];
      m[3] += weight[j] * force[j] * force[j] * force[j];
    }
  };
  if (z.theta2 > z.theta1) {  // else its weights are 0
    g.set(z.theta1, z.theta2);
    gaps();
    for (std::size_t j = 0; j < g.kCount; ++j) force[j] = crushing_force_at(gap[j]);
    sum();
  }
  if (!(z.theta3 > z.theta2)) return m;  // an empty deformation zone: weights 0
  if (z.theta3 < kPi) {
    g.set(0.0, std::sqrt(z.theta3 - z.theta2));  // nodes v, θ = θ3 - v², dθ = 2v dv
    for (std::size_t j = 0; j < g.kCount; ++j) {
      const double v = g.at[j];
      g.at[j] = z.theta3 - v * v;
      g.weight[j] = g.weight[j] * 2.0 * v;
    }
  } else {
    g.set(z.theta2, z.theta3);
  }
  gaps();
  for (std::size_t j = 0; j < g.kCount; ++j) force[j] = deformation_force_at(gap[j]);
  sum();
  return m;
}

}  // namespace

std::array<double, 4> angular_moments(const ClampingParams& p, double d) {
  std::array<double, 4> m = zone_moments_fixed(p, d);
  const double eps = interception_efficiency(p);
  for (double& v : m) v *= eps;  // P = ε·Pd (Eq. 41)
  return m;
}

double per_particle_force(const ClampingParams& p, double d) {
  // Fd = ∫θ1..θ2 F1·P dθ + ∫θ2..θ3 F2·P dθ with P = ε·Pd (Eqs. 41, 43)
  return interception_efficiency(p) * zone_integral(p, d, 1);
}

double trapping_integral(const ClampingParams& p, double d) {
  const ZoneAngles z = clamping_zone_angles(p, d);
  const double dmin = d / p.aspect_ratio;
  if (!(z.theta3 > z.theta1) || !(d > dmin)) return 0.0;
  // ∫ ε·(h - e1·cos θ - d/K)/(d - d/K) dθ = ε·[(h - d/K)·Δθ - e1·Δ(sin θ)]/(d - d/K) (Eqs. 40-41)
  const double g = (p.clearance - dmin) * (z.theta3 - z.theta1) -
                   p.eccentricity * (std::sin(z.theta3) - std::sin(z.theta1));
  return interception_efficiency(p) * std::max(0.0, g) / (d - dmin);
}

double trapped_angle_quantile(const ClampingParams& p, double d, double u) {
  assert(u >= 0.0 && u <= 1.0);
  const ZoneAngles z = clamping_zone_angles(p, d);
  const double a = p.clearance - d / p.aspect_ratio;
  // G(θ) = ∫θ1..θ (h - d/K - e1·cos φ) dφ, increasing since the integrand is Pd·(d - d/K) >= 0
  auto G = [&](double th) {
    return a * (th - z.theta1) - p.eccentricity * (std::sin(th) - std::sin(z.theta1));
  };
  const double target = u * G(z.theta3);
  if (u <= 0.0) return z.theta1;
  if (u >= 1.0) return z.theta3;
  auto f = [&](double th) { return G(th) - target; };
  std::uintmax_t iters = 100;
  const auto [lo, hi] =
      boost::math::tools::toms748_solve(f, z.theta1, z.theta3, -target, G(z.theta3) - target,
                                        boost::math::tools::eps_tolerance<double>(48), iters);
  return 0.5 * (lo + hi);
}

ClampingTable make_clamping_table(const ClampingParams& p, double d_ref) {
  ClampingTable t;
  t.kind = p.diameter_sum;
  t.step = p.diameter_step;
  const double lo = sensitive_diameter_min(p);
  const double hi = sensitive_diameter_max(p);
  if (p.diameter_sum == DiameterSum::grid) {
    // d = d_ref + i·Δd with h - e1 < d < K(h + e1) (Eq. 47's summation range)
    for (int i = 0;; ++i) {
      const double d = d_ref + i * p.diameter_step;
      if (!(d < hi)) break;
      if (d > lo) t.diameter.push_back(d);
    }
  } else {
    using GL = boost::math::quadrature::gauss<double, 10>;
    const std::vector<double> pts = window_breakpoints(p);
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const double mid = 0.5 * (pts[k] + pts[k + 1]);
      const double half = 0.5 * (pts[k + 1] - pts[k]);
      for (std::size_t i = 0; i < GL::abscissa().size(); ++i) {
        for (double sign : {-1.0, 1.0}) {
          t.diameter.push_back(mid + sign * half * GL::abscissa()[i]);
          t.node_weight.push_back(half * GL::weights()[i]);
        }
      }
    }
  }
  const double eps = interception_efficiency(p);
  for (double d : t.diameter) {
    t.Fd.push_back(eps * zone_integral(p, d, 1));         // Eq. 43
    t.Fd_square.push_back(eps * zone_integral(p, d, 2));  // ∫ F²·P dθ
    t.trap.push_back(trapping_integral(p, d));            // ∫ P dθ
  }
  return t;
}

std::vector<double> diameter_fractions(const ClampingTable& table, const ModifiedLognormal& m) {
  std::vector<double> f(table.diameter.size());
  for (std::size_t j = 0; j < f.size(); ++j) {
    const double d = table.diameter[j];
    f[j] = table.kind == DiameterSum::grid
               ? cdf(m, d + table.step) - cdf(m, d)  // F(d + Δd) - F(d) (Eq. 47)
               : pdf(m, d) * table.node_weight[j];   // pdf(d)·dd
  }
  return f;
}

double diameter_term(const ClampingParams& p, const ModifiedLognormal& m, double d,
                     double particles_per_m3, double leaked_volume) {
  const double dF = cdf(m, d + p.diameter_step) - cdf(m, d);
  // 2·Fd·Nn·Qt·[F(d + Δd) - F(d)] (Eq. 47)
  return 2.0 * per_particle_force(p, d) * particles_per_m3 * leaked_volume * dF;
}

double class_leaked_volume(const ClampingParams& p, const ModifiedLognormal& m,
                           double particles_per_m3, double static_time) {
  const double tau = filter_cake_time_constant(p, m, particles_per_m3);  // Eq. 46
  return leaked_volume(p, tau, static_time);                             // Eq. 45
}

double clamping_force(const ClampingParams& p, const ClampingTable& table,
                      const ModifiedLognormal& m, double particles_per_m3, double static_time) {
  assert(table.kind == p.diameter_sum);
  const double Qt = class_leaked_volume(p, m, particles_per_m3, static_time);
  const std::vector<double> frac = diameter_fractions(table, m);
  double sum = 0.0;
  for (std::size_t j = 0; j < frac.size(); ++j) sum += table.Fd[j] * frac[j];
  return 2.0 * particles_per_m3 * Qt * sum;  // F = Σ 2·Fd·Nn·Qt·ΔF (Eq. 47)
}

double clamping_force(const ClampingParams& p, const ModifiedLognormal& m, double particles_per_m3,
                      double static_time) {
  return clamping_force(p, make_clamping_table(p, m.d_ref), m, particles_per_m3, static_time);
}

double clamping_force_continuous_reference(const ClampingParams& p, const ModifiedLognormal& m,
                                           double particles_per_m3, double static_time) {
  ClampingParams pc = p;
  pc.diameter_sum = DiameterSum::continuous;
  const double Qt = class_leaked_volume(pc, m, particles_per_m3, static_time);
  auto f = [&](double d) { return per_particle_force(pc, d) * pdf(m, d); };
  // F = ∫ 2·Fd(d)·Nn·Qt·pdf(d) dd over the sensitive window (continuous Eq. 47)
  return 2.0 * particles_per_m3 * Qt * integrate_over_window(pc, f);
}

double clamping_friction(const ClampingParams& p, double clamping_force) {
  return p.clamping_coefficient * clamping_force;  // Ff1 = k·F (Eq. 48)
}

double ClampingPhaseModel::mean() const {
  double s = 0.0;
  for (std::size_t j = 0; j < probability.size(); ++j) s += probability[j] * mean_friction[j];
  return expected_trapped * s;
}

double ClampingPhaseModel::variance() const {
  double s = 0.0;
  for (std::size_t j = 0; j < probability.size(); ++j) {
    s += probability[j] * mean_square_friction[j];
  }
  return expected_trapped * s;  // Var of a compound Poisson sum = Λ·E[f²]
}

ClampingPhaseModel clamping_phase_model(const ClampingParams& p, const ClampingTable& table,
                                        const ModifiedLognormal& m, double particles_per_m3,
                                        double static_time) {
  assert(table.kind == p.diameter_sum);
  ClampingPhaseModel pm;
  pm.friction_per_newton = 2.0 * kPi * p.clamping_coefficient;
  const double Qt = class_leaked_volume(p, m, particles_per_m3, static_time);
  const std::vector<double> frac = diameter_fractions(table, m);
  std::vector<double> rate(frac.size());
  for (std::size_t j = 0; j < frac.size(); ++j) {
    // entering particles Nn·Qt·ΔF_j, each trapped with probability ∫P dθ/π (θ uniform)
    rate[j] = particles_per_m3 * Qt * frac[j] * table.trap[j] / kPi;
    pm.expected_trapped += rate[j];
  }
  for (std::size_t j = 0; j < frac.size(); ++j) {
    if (!(table.trap[j] > 0.0) || !(pm.expected_trapped > 0.0)) continue;
    pm.diameter.push_back(table.diameter[j]);
    pm.probability.push_back(rate[j] / pm.expected_trapped);
    const double c = pm.friction_per_newton;
    pm.mean_friction.push_back(c * table.Fd[j] / table.trap[j]);
    pm.mean_square_friction.push_back(c * c * table.Fd_square[j] / table.trap[j]);
  }
  return pm;
}

double trapped_particle_friction(const ClampingParams& p, double d, double theta) {
  return 2.0 * kPi * p.clamping_coefficient * particle_force(p, d, theta);
}

}  // namespace servolife
