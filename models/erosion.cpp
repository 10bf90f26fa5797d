#include "models/erosion.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/roots.hpp>

namespace servolife {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// Grid of the per-kernel w(d) table, uniform in ln d: from the cut-off d_c to kTableEnd.
// Larger particles (P < 1e-10 for the paper's RR) fall back to the direct evaluation. In ln d
// so that a sampled size needs no exp (stratified_mass_log_quantiles), and the steep rise of w just
// above d_c gets the finest steps (0.9 % of d everywhere for d_c = 5 µm).
constexpr double kTableEnd = 400e-6;
constexpr std::size_t kTablePoints = 512;

// Below this normal impact speed ratio an impact is treated as none: (1e-12)^b is far below
// anything that matters and it keeps exp(r+ t*) finite as St -> 1/4.
constexpr double kNegligibleSpeed = 1e-12;

// Particle Reynolds number above which the drag coefficient is Newton's 0.44.
constexpr double kNewtonReynolds = 1000.0;

}  // namespace

ImpactAngleFunction paper_impact_angle_function() {
  // Table 1 [22]: alpha (deg) -> f(alpha).
  return ImpactAngleFunction{{0.0, 20.0 * kDegree, 30.0 * kDegree, 45.0 * kDegree, 90.0 * kDegree},
                             {0.0, 0.8, 1.0, 0.5, 0.4}};
}

double impact_angle_function(const ImpactAngleFunction& f, double alpha) {
  assert(f.angle.size() >= 2 && f.angle.size() == f.value.size());
  // Table 1, linear interpolation between the tabulated angles (clamped at the ends).
  if (alpha <= f.angle.front()) return f.value.front();
  if (alpha >= f.angle.back()) return f.value.back();
  std::size_t i = 1;
  while (f.angle[i] < alpha) ++i;
  const double t = (alpha - f.angle[i - 1]) / (f.angle[i] - f.angle[i - 1]);
  return f.value[i - 1] + t * (f.value[i] - f.value[i - 1]);
}

double normal_restitution(double theta) {
  // Eq. 26: en = 0.993 - 1.76 theta + 1.56 theta^2 - 0.49 theta^3.
  return 0.993 + theta * (-1.76 + theta * (1.56 - 0.49 * theta));
}

double tangential_restitution(double theta) {
  // Eq. 26 (spec reading, constant 0.988): et = 0.988 - 1.66 theta + 2.11 theta^2 - 0.67 theta^3.
  return 0.988 + theta * (-1.66 + theta * (2.11 - 0.67 * theta));
}

StagnationImpact stagnation_impact(double St) {
  StagnationImpact r{false, 0.0, 0.0, 0.0, 0.0, 0.0};
  // Normal motion St Y'' + Y' + Y = 0, Y(0) = 1, Y'(0) = -1: oscillatory (reaches Y = 0) only
  // for St > 1/4. Y = e^{-a t}(cos wt + B sin wt) with a = 1/(2St), w = sqrt(4St-1)/(2St),
  // B = (a-1)/w; Y(t*) = 0 at w t* = atan2(w, 1-a); there |Y'(t*)| = e^{-a t*} exactly
  // (since (1-a)^2 + w^2 = 1).
  if (!(St > 0.25)) return r;
  const double a = 0.5 / St;
  const double s4 = std::sqrt(4.0 * St - 1.0);
  const double w = s4 * a;
  const double t = std::atan2(w, 1.0 - a) / w;
  const double vn = std::exp(-a * t);
  if (vn < kNegligibleSpeed) return r;
  // Lateral motion St X'' + X' - X = 0, X(0) = X0, X'(0) = 0 (the particle enters the
  // stagnation layer with the jet, no lateral slip): roots r+- = (-1 +- q)/(2St),
  // q = sqrt(1 + 4St); X/X0 = (-r- e^{r+ t} + r+ e^{r- t})/(r+ - r-),
  // X'/X0 = (e^{r+ t} - e^{r- t})/(St (r+ - r-)), with r+ - r- = q/St.
  const double q = std::sqrt(1.0 + 4.0 * St);
  const double rp = (q - 1.0) * a;
  const double rm = -(q + 1.0) * a;
  const double ep = std::exp(rp * t);
  const double em = std::exp(rm * t);
  r.hits = true;
  r.time = t;
  r.normal_speed = vn;
  r.spread = (-rm * ep + rp * em) * St / q;
  r.lateral_speed = (ep - em) / q;
  // A rebound leaving the wall with normal speed w0 follows Y = (w0/w) e^{-a t} sin wt and
  // returns at t = pi/w with speed w0 e^{-a pi/w} = w0 exp(-pi/sqrt(4St - 1)).
  r.return_factor = std::exp(-kPi / s4);
  return r;
}

double bernoulli_velocity(const ErosionParams& p) {
  assert(p.inlet_pressure > p.outlet_pressure && p.oil_density > 0.0);
  return std::sqrt(2.0 * (p.inlet_pressure - p.outlet_pressure) / p.oil_density);
}

double jet_velocity(const ErosionParams& p) {
  // Sec. 5.1 (spec 6): v = Cvel sqrt(2(pi - pout)/rho).
  return p.velocity_coefficient * bernoulli_velocity(p);
}

double jet_area(const ErosionParams& p) {
  // Vena-contracta cross-section of the slot jet: A_jet = Cc w H.
  return p.contraction_coefficient * p.nozzle_width * p.nozzle_depth;
}

double jet_volume_flow(const ErosionParams& p) {
  return jet_area(p) * jet_velocity(p);
}

double jet_profile(const ErosionParams& p, double xi) {
  // Two Goertler mixing layers (u/U = (1 + erf(sigma y/x))/2) growing from the jet edges
  // at +-b over the standoff l: psi = [erf(sigma(b - xi)/l) + erf(sigma(b + xi)/l)]/2.
  const double b = 0.5 * p.contraction_coefficient * p.nozzle_width;
  const double k = p.mixing_layer_spread / p.standoff;
  return 0.5 * (std::erf(k * (b - xi)) + std::erf(k * (b + xi)));
}

double stokes_number(const ErosionKernel& k, double d) {
  // Particle response time with Schiller-Naumann drag, Cd = 24/Re (1 + 0.15 Re^0.687) for
  // Re < 1000 and 0.44 above, at the slip Reynolds number Re = rho u0 d / mu (a particle
  // entering the stagnation layer at jet speed): tau_p = rho_p d^2 / (18 mu Cd Re/24).
  const double re = k.oil_density * k.local_velocity * d / k.oil_viscosity;
  const double drag = re < kNewtonReynolds ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0;
  const double tau = k.particle_density * d * d / (18.0 * k.oil_viscosity * drag);
  return tau * k.local_velocity / k.stagnation_length;
}

double erosion_weight_direct(const ErosionKernel& k, double d) {
  const StagnationImpact imp = stagnation_impact(stokes_number(k, d));
  if (!imp.hits) return 0.0;
  // The particle landing at X1 = xi/L started at X0 = X1/Gamma; impact velocity components.
  const double x0 = k.landing_point / imp.spread;
  double vn = k.local_velocity * imp.normal_speed;
  double vt = k.local_velocity * imp.lateral_speed * x0;
  double sum = 0.0;
  for (int i = 0;; ++i) {
    // Eq. 29 per impact: f(alpha) v^b; alpha is the angle between trajectory and wall.
    const double alpha = std::atan2(vn, vt);
    const double term =
        impact_angle_function(k.f_alpha, alpha) * std::pow(std::hypot(vn, vt), k.velocity_exponent);
    sum += term;
    if (i >= k.max_rebounds) break;
    // Eq. 26 (Grant-Tabakoff): rebound, then the stagnation flow brings it back.
    vn *= normal_restitution(alpha) * imp.return_factor;
    vt *= tangential_restitution(alpha);
  }
  // The flux per unit wall area is the jet's flux diluted by the spreading (dX0/dX1 = 1/Gamma).
  return sum / imp.spread;
}

double erosion_weight_at_log(const ErosionKernel& k, double log_d) {
  const double x = (log_d - k.table_start) * k.table_inv_step;
  if (!(x > 0.0)) return 0.0;  // below the cut-off (St <= 1/4): no impact
  // Beyond the table: the direct formula. Tested on the double, before the cast (a huge x,
  // e.g. from a tiny Rosin-Rammler spread, would make the conversion undefined: UBSan).
  // Signed 64-bit conversions (one instruction each on x86-64; the unsigned ones are several):
  // the table has 512 points, so every value here is exact either way.
  if (x >= static_cast<double>(static_cast<std::int64_t>(k.table.size()) - 1))
    return erosion_weight_direct(k, std::exp(log_d));
  const auto i = static_cast<std::int64_t>(x);
  const double t = x - static_cast<double>(i);
  const double* w = k.table.data() + i;
  return w[0] + t * (w[1] - w[0]);
}

double erosion_weight(const ErosionKernel& k, double d) {
  return d > 0.0 ? erosion_weight_at_log(k, std::log(d)) : 0.0;
}

ErosionKernel make_local_erosion_kernel(const ErosionParams& p, double offset, double xi) {
  assert(xi >= 0.0 && p.standoff > 0.0 && p.nozzle_width > 0.0 && p.nozzle_depth > 0.0);
  ErosionKernel k;
  k.oil_density = p.oil_density;
  k.oil_viscosity = p.oil_viscosity;
  k.particle_density = p.particle_density;
  k.velocity_exponent = p.velocity_exponent;
  k.max_rebounds = p.max_rebounds;
  k.f_alpha = p.f_alpha;
  k.offset = offset;
  k.distance_from_axis = xi;
  k.jet_velocity = jet_velocity(p);
  k.profile = jet_profile(p, xi);
  k.local_velocity = k.jet_velocity * k.profile;
  k.stagnation_length = 0.5 * p.contraction_coefficient * p.nozzle_width;
  k.landing_point = xi / k.stagnation_length;
  // Eq. 29 per unit wall area: local particle mass flux = concentration x local speed
  // = (mdot/Q) v psi = mdot psi / A_jet.
  k.rate_per_mass_flow = p.C * k.profile / jet_area(p);

  // Cut-off diameter: St(d_c) = 1/4 (St grows monotonically with d).
  constexpr double kLo = 1e-9;
  constexpr double kHi = kTableEnd;
  auto g = [&](double d) { return stokes_number(k, d) - 0.25; };
  k.table.clear();
  if (!(k.local_velocity > 0.0) || g(kHi) <= 0.0) {
    k.cutoff_diameter = std::numeric_limits<double>::infinity();
    k.table_start = k.cutoff_diameter;
    k.table_step = 0.0;
    k.table_inv_step = 0.0;
    return k;  // the jet does not reach this point with any particle of interest
  }
  std::uintmax_t iters = 100;
  const auto root = boost::math::tools::toms748_solve(
      g, kLo, kHi, boost::math::tools::eps_tolerance<double>(40), iters);
  k.cutoff_diameter = 0.5 * (root.first + root.second);

  k.table_start = std::log(k.cutoff_diameter);
  k.table_step = (std::log(kTableEnd) - k.table_start) / static_cast<double>(kTablePoints - 1);
  k.table_inv_step = 1.0 / k.table_step;
  k.table.resize(kTablePoints);
  for (std::size_t i = 0; i < kTablePoints; ++i) {
    k.table[i] =
        erosion_weight_direct(k, std::exp(k.table_start + static_cast<double>(i) * k.table_step));
  }
  return k;
}

ErosionKernel make_erosion_kernel(const ErosionParams& p, double offset) {
  // The peak is at the boss point nearest the jet axis: the axis itself while |s| <= half the
  // boss width, the boss edge beyond (the jet's speed profile outweighs the rise of f(alpha)
  // off the axis; checked in tests/test_erosion.cpp).
  const double xi = std::max(0.0, std::abs(offset) - 0.5 * p.boss_width);
  return make_local_erosion_kernel(p, offset, xi);
}

double erosion_rate(const ErosionKernel& k, std::span<const double> diameters, double mass_flow) {
  if (diameters.empty()) return 0.0;
  // Eq. 29: Re = sum_p mdot_p C f(alpha) v^b / A, each particle carrying mdot/N.
  double sum = 0.0;
  for (const double d : diameters) sum += erosion_weight(k, d);
  return k.rate_per_mass_flow * mass_flow * sum / static_cast<double>(diameters.size());
}

double erosion_rate_at_log_sizes(const ErosionKernel& k, std::span<const double> log_diameters,
                                 double mass_flow) {
  if (log_diameters.empty()) return 0.0;
  double sum = 0.0;  // Eq. 29, as erosion_rate
  for (const double x : log_diameters) sum += erosion_weight_at_log(k, x);
  return k.rate_per_mass_flow * mass_flow * sum / static_cast<double>(log_diameters.size());
}

double erosion_rate_quadrature(const ErosionKernel& k, const RosinRammler& rr, double mass_flow) {
  if (!std::isfinite(k.cutoff_diameter)) return 0.0;
  // Mass-weighted mean of w over Rosin-Rammler (Eq. 27): int_{d_c}^{d_hi} w(d) f_m(d) dd.
  // Split where the drag law switches (Re = 1000: a kink in w); d_hi = dbar 40^(1/n) drops
  // a mass fraction Y = e^-40 (Eq. 27).
  const double d_hi = rr.characteristic_diameter * std::pow(40.0, 1.0 / rr.spread);
  if (!(d_hi > k.cutoff_diameter)) return 0.0;
  const double d_newton = kNewtonReynolds * k.oil_viscosity / (k.oil_density * k.local_velocity);
  auto f = [&](double d) { return erosion_weight_direct(k, d) * mass_density(rr, d); };
  auto integrate = [&](double a, double b) {
    return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, a, b, 12, 1e-10);
  };
  double mean_w = 0.0;
  if (d_newton > k.cutoff_diameter && d_newton < d_hi) {
    mean_w = integrate(k.cutoff_diameter, d_newton) + integrate(d_newton, d_hi);
  } else {
    mean_w = integrate(k.cutoff_diameter, d_hi);
  }
  return k.rate_per_mass_flow * mass_flow * mean_w;
}

ParticleMassFlowFactors particle_mass_flow_factors(const ErosionParams& p) {
  ParticleMassFlowFactors f{};
  f.density_flow = p.particle_density * jet_volume_flow(p);
  f.mean_volume = number_mean_volume(p.size, p.count_reference_size);
  f.mass_share = mass_fraction_larger(p.size, p.count_reference_size);
  f.count_column = kGjbSizes.size();
  for (std::size_t i = 0; i < kGjbSizes.size(); ++i) {
    if (std::abs(kGjbSizes[i] - p.count_reference_size) <= 1e-9 * kGjbSizes[i]) {
      f.count_column = i;
      break;
    }
  }
  return f;
}

double particle_mass_flow(const ParticleMassFlowFactors& f, double count_per_m3) {
  // Particles above d_ref: number concentration x mean volume (RR number weighting above
  // d_ref); divided by their mass share Y(d_ref) (Eq. 27) for all sizes; x rho_p x Q.
  return f.density_flow * count_per_m3 * f.mean_volume / f.mass_share;
}

double particle_mass_flow(const ParticleMassFlowFactors& f, GjbClass c) {
  if (f.count_column >= kGjbSizes.size()) {
    assert(false && "count_reference_size must be one of kGjbSizes");
    return std::numeric_limits<double>::quiet_NaN();
  }
  constexpr double kPer100mL = 1e4;  // 100 mL = 1e-4 m^3
  return particle_mass_flow(f, gjb420b_counts_per_100mL(c)[f.count_column] * kPer100mL);
}

double particle_mass_flow(const ErosionParams& p, double count_per_m3) {
  return particle_mass_flow(particle_mass_flow_factors(p), count_per_m3);
}

double particle_mass_flow(const ErosionParams& p, GjbClass c) {
  return particle_mass_flow(particle_mass_flow_factors(p), c);
}

double calibrate_erosion_coefficient(const ErosionParams& p, GjbClass c, double offset,
                                     double target_rate) {
  ErosionParams unit = p;
  unit.C = 1.0;
  const double rate = erosion_rate_quadrature(make_erosion_kernel(unit, offset), unit.size,
                                              particle_mass_flow(unit, c));
  assert(rate > 0.0);
  return target_rate / rate;
}

}  // namespace servolife
