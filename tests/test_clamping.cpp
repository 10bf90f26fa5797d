// Spool clamping (paper Sec. 5.2, Eqs. 33-48; spec section 7): zones, forces, quadrature,
// filter cake, the paper's reference numbers (Fig. 21-23, Table 3), the Monte-Carlo and
// compound-Poisson views, and the [clamping] config.
//
// Reading (see the report in models/clamping.hpp's header and configs/baseline.toml):
// Fig. 21's values are the per-diameter TERMS of the class-7 sum of Eq. 47 (Δd = 1 µm),
// Fig. 22 is term(3 µm) against the class (its x values are 1.476 × N(>1 µm) of classes
// 1, 3, ..., 11), Fig. 23 and Table 3 are class totals. With the spec's geometry the shape
// term(4)/term(3) cannot be as small as Fig. 21 + Table 3 need, so σ is calibrated to Fig. 21's
// ratio term(5)/term(3) and k to Table 3's class-7 total.
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/roots.hpp>
#include <catch2/catch.hpp>

#include "distributions/cleanliness.hpp"
#include "engine/config/config.hpp"
#include "engine/util/input_error.hpp"
#include "models/clamping.hpp"
#include "models/filter_cake.hpp"
#include "models/mission.hpp"

#include "config_support.hpp"

using namespace servolife;
using servolife::test::baseline_text;
using servolife::test::error_of;
using servolife::test::replace;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kUm = 1e-6;
const std::string& kBaseline = servolife::test::kBaselineConfig;

const Config& baseline() {
  static const Config c = load_config(kBaseline);
  return c;
}

const ClampingParams& params() {
  return baseline().clamping.params;
}
const ModifiedLognormal& particles() {
  return baseline().clamping.particles;
}
double static_time() {
  return longest_static_phase(baseline().mission);
}

// GJB420B particles larger than 1 µm per m³ (Table 2 per 100 mL × 1e4).
double per_m3(int gjb_class) {
  return gjb420b_counts_per_100mL(GjbClass{gjb_class})[0] * 1e4;
}

double friction(int gjb_class, const ClampingParams& p = params()) {
  return clamping_friction(p, clamping_force(p, particles(), per_m3(gjb_class), static_time()));
}

// k·(term of Eq. 47) for diameter d [µm] at a class.
double term_friction(double d_um, int gjb_class = 7, const ClampingParams& p = params()) {
  const double N = per_m3(gjb_class);
  const double Qt = class_leaked_volume(p, particles(), N, static_time());
  return clamping_friction(p, diameter_term(p, particles(), d_um * kUm, N, Qt));
}

}  // namespace

TEST_CASE("static time is the mission's 100 min flight", "[clamping]") {
  CHECK(static_time() == Approx(6000.0));  // paper Fig. 24 / spec 8
}

TEST_CASE("zone angles follow Eqs. 35-36 with clamped arccos", "[clamping]") {
  const ClampingParams& p = params();
  const double s = crushing_strain(p);  // σ(HB1 + HB2)/(2 HB1 HB2)
  CHECK(s == Approx(1.206 * (5.5 + 6.5) / (2 * 5.5 * 6.5)).epsilon(1e-12));
  CHECK(sensitive_diameter_min(p) == Approx(2.4e-6));  // h - e1 (spec 7)
  CHECK(sensitive_diameter_max(p) == Approx(5.4e-6));  // K(h + e1)

  // d = 3 µm: (h - d/K)/e1 = 1/0.6 > 1 -> θ1 = 0; (h - d)/e1 = 0 -> θ3 = π/2;
  // (h - d + s d)/e1 = 5s > 1 -> θ2 = 0.
  ZoneAngles z = clamping_zone_angles(p, 3 * kUm);
  CHECK(z.theta1 == 0.0);
  CHECK(z.theta2 == 0.0);
  CHECK(z.theta3 == Approx(kPi / 2).epsilon(1e-12));
  // d = 4 µm: θ1 = acos((3 - 8/3)/0.6), θ2 = acos((3 - 4(1 - s))/0.6), θ3 = π (clamped).
  z = clamping_zone_angles(p, 4 * kUm);
  CHECK(z.theta1 == Approx(std::acos((3.0 - 8.0 / 3.0) / 0.6)).epsilon(1e-12));
  CHECK(z.theta2 == Approx(std::acos((3.0 - 4.0 * (1 - s)) / 0.6)).epsilon(1e-12));
  CHECK(z.theta3 == Approx(kPi).epsilon(1e-15));
  // d = 5 µm: θ1 = acos((3 - 10/3)/0.6); θ2 = θ3 = π (whole zone crushes).
  z = clamping_zone_angles(p, 5 * kUm);
  CHECK(z.theta1 == Approx(std::acos((3.0 - 10.0 / 3.0) / 0.6)).epsilon(1e-12));
  CHECK(z.theta2 == Approx(kPi));
  // Outside the window the zone is empty: 2 µm passes everywhere, 6 µm never enters.
  z = clamping_zone_angles(p, 2 * kUm);
  CHECK(z.theta1 == 0.0);
  CHECK(z.theta3 == 0.0);
  z = clamping_zone_angles(p, 6 * kUm);
  CHECK(z.theta1 == Approx(kPi));
  CHECK(z.theta3 == Approx(kPi));
}

TEST_CASE("F1 = F2 at theta2, both sigma*pi*d^2/4 (Eqs. 37-39)", "[clamping]") {
  ClampingParams p = params();
  for (const double sigma : {0.8e9, 1.206e9, 2.0e9}) {
    for (const double hb2 : {4.0e9, 6.5e9, 9.0e9}) {
      p.crushing_stress = sigma;
      p.hardness_spool = hb2;
      for (const double d_um : {3.5, 4.0, 4.5}) {
        const double d = d_um * kUm;
        const ZoneAngles z = clamping_zone_angles(p, d);
        if (!(z.theta2 > z.theta1 && z.theta2 < z.theta3)) continue;  // θ2 interior only
        const double expected = sigma * kPi * d * d / 4;  // ddx = d at θ2 (Sec. 5.2.1 (2))
        CHECK(crushing_force(p, z.theta2) == Approx(expected).epsilon(1e-12));
        CHECK(deformation_force(p, d, z.theta2) == Approx(expected).epsilon(1e-12));
      }
    }
  }
  // F2 vanishes where the gap equals the diameter (θ3 of a 3 µm particle).
  CHECK(deformation_force(params(), 3 * kUm, kPi / 2) == Approx(0.0).margin(1e-18));
}

TEST_CASE("F2 equals two Hertz contacts in series from Eqs. 33-34", "[clamping]") {
  // Independent derivation: each surface i carries F = (4/3)·Ei'·(d/2)^½·δi^{3/2} with
  // Ei' = 3π·HBi^{3/2}/(4σ^½) (Eqs. 33-34); the same F on both, δ1 + δ2 = d - h_θ.
  const ClampingParams& p = params();
  const double d = 4 * kUm;
  for (const double theta : {2.0, 2.5, 3.0}) {
    const double squeeze = d - local_gap(p, theta);
    auto delta = [&](double F, double hb) {
      const double E = 3 * kPi * std::pow(hb, 1.5) / (4 * std::sqrt(p.crushing_stress));
      return std::pow(F / (4.0 / 3.0 * E * std::sqrt(d / 2)), 2.0 / 3.0);
    };
    auto g = [&](double F) {
      return delta(F, p.hardness_sleeve) + delta(F, p.hardness_spool) - squeeze;
    };
    std::uintmax_t it = 200;
    const auto r = boost::math::tools::toms748_solve(
        g, 1e-12, 1.0, boost::math::tools::eps_tolerance<double>(50), it);
    CHECK(deformation_force(p, d, theta) == Approx(0.5 * (r.first + r.second)).epsilon(1e-10));
  }
}

TEST_CASE("Fd by Gauss-Kronrod agrees with tanh-sinh, trapping integral closed form",
          "[clamping]") {
  const ClampingParams& p = params();
  boost::math::quadrature::tanh_sinh<double> ts;
  for (const double d_um : {2.6, 3.0, 3.3, 4.0, 4.7, 5.0, 5.3}) {
    const double d = d_um * kUm;
    const ZoneAngles z = clamping_zone_angles(p, d);
    auto fp = [&](double th) {
      return particle_force(p, d, th) * actual_interception_probability(p, d, th);
    };
    double ref = 0.0;
    if (z.theta2 > z.theta1) ref += ts.integrate(fp, z.theta1, z.theta2, 1e-12);
    if (z.theta3 > z.theta2) ref += ts.integrate(fp, z.theta2, z.theta3, 1e-12);
    CHECK(per_particle_force(p, d) == Approx(ref).epsilon(1e-8));
    auto P = [&](double th) { return actual_interception_probability(p, d, th); };
    CHECK(trapping_integral(p, d) ==
          Approx(ts.integrate(P, z.theta1, z.theta3, 1e-12)).epsilon(1e-9));
  }
}

TEST_CASE("concentric spool: uniform gap gives Fd = eps*pi*F*Pd", "[clamping]") {
  ClampingParams p = params();
  p.eccentricity = 0.0;
  const double d = 4 * kUm;  // d/K = 2.67 µm < h = 3 µm < d: trapped all round, Pd = 0.25
  const double s = crushing_strain(p);
  const double F1 = p.crushing_stress * kPi * std::pow(p.clearance / (1 - s), 2) / 4;  // θ2 = π
  CHECK(per_particle_force(p, d) ==
        Approx(interception_efficiency(p) * kPi * F1 * 0.25).epsilon(1e-9));
}

TEST_CASE("clearance leakage, epsilon and the filter cake (Eqs. 42, 45, 46)", "[clamping]") {
  const ClampingParams& p = params();
  // Eccentric-annulus Poiseuille flow, baseline numbers in SI.
  const double q0 = kPi * 7.57e-3 * 27e-18 * 20.5e6 * (1 + 1.5 * 0.04) / (12 * 0.0123 * 3e-3);
  CHECK(initial_leakage(p) == Approx(q0).epsilon(1e-12));
  CHECK(interception_efficiency(p) == Approx(q0 / (2 * 1e-3 / 60)).epsilon(1e-12));  // Qsys 1 L/min
  // Cake solids: annulus ((Dv + 2h)² - Dv²)·π/4 over L, solid fraction 0.6.
  const double vol = kPi / 4 * (std::pow(7.57e-3 + 6e-6, 2) - std::pow(7.57e-3, 2)) * 3e-3 * 0.6;
  CHECK(cake_solids_volume(p) == Approx(vol).epsilon(1e-9));
  // τ is cake solids over deposition rate: ∝ 1/Ni exactly; infinite for clean oil.
  const double tau7 = filter_cake_time_constant(p, particles(), per_m3(7));
  CHECK(filter_cake_time_constant(p, particles(), per_m3(8)) == Approx(tau7 / 2).epsilon(1e-12));
  CHECK(std::isinf(filter_cake_time_constant(p, particles(), 0.0)));
  // The Table-3 classes are in the linear regime (t << τ): Table 3 doubles per class.
  CHECK(static_time() / tau7 < 0.01);
  // Eq. 45 limits: q0·t·(1 - x/2 + x²/6), x = t/τ << 1, τ·q0 for t >> τ.
  const double t = 60.0;
  const double x = t / tau7;
  CHECK(leaked_volume(p, tau7, t) == Approx(q0 * t * (1 - x / 2 + x * x / 6)).epsilon(1e-12));
  CHECK(leaked_volume(p, tau7, 100 * tau7) == Approx(tau7 * q0).epsilon(1e-12));
}

TEST_CASE("Fig. 21: exactly zero outside the sensitive window", "[clamping][paper]") {
  for (const double d : {1.0, 2.0, 6.0, 7.0, 8.0, 9.0, 10.0}) {
    CHECK(term_friction(d) == 0.0);  // paper: "not within the range ... so 0 N"
  }
  for (const double d : {3.0, 4.0, 5.0}) CHECK(term_friction(d) > 0.0);
  // The class total is the sum of the three in-window terms (Eq. 47 with Δd = 1 µm).
  CHECK(friction(7) ==
        Approx(term_friction(3) + term_friction(4) + term_friction(5)).epsilon(1e-12));
}

TEST_CASE("Table 3: class totals 7.29 / 14.57 / 29.17 N", "[clamping][paper]") {
  // Paper Table 3, sticking force at the 100 min static phase; class 7 is the calibration of
  // k, classes 6 and 8 are predictions (doubling of Ni, cake saturation t/τ < 1 %).
  CHECK(friction(6) == Approx(7.29).epsilon(0.02));
  CHECK(friction(7) == Approx(14.57).epsilon(0.02));
  CHECK(friction(8) == Approx(29.17).epsilon(0.02));
}

TEST_CASE("Fig. 21 shape: term(5)/term(3) = 2.05/7.66", "[clamping][paper]") {
  // Calibration target of σ (paper Fig. 21 text: 7.66 N at 3 µm, 2.05 N at 5 µm).
  CHECK(term_friction(5) / term_friction(3) == Approx(2.05 / 7.66).epsilon(0.01));
}

TEST_CASE("calibration of sigma and k is reproducible", "[clamping][calibration]") {
  // σ: root of term(5)/term(3) - 2.05/7.66 with the hardnesses fixed (1.0-1.5 GPa bracket,
  // where the ratio is monotone); k: class-7 total = 14.57 N (Table 3).
  ClampingParams p = params();
  auto ratio_error = [&](double sigma) {
    p.crushing_stress = sigma;
    return term_friction(5, 7, p) / term_friction(3, 7, p) - 2.05 / 7.66;
  };
  std::uintmax_t it = 100;
  const auto r = boost::math::tools::toms748_solve(
      ratio_error, 1.0e9, 1.5e9, boost::math::tools::eps_tolerance<double>(40), it);
  const double sigma = 0.5 * (r.first + r.second);
  CHECK(sigma == Approx(params().crushing_stress).epsilon(0.002));
  p = params();
  p.clamping_coefficient = 1.0;
  const double k = 14.57 / friction(7, p);
  CHECK(k == Approx(params().clamping_coefficient).epsilon(0.002));
}

TEST_CASE("Fig. 21 and Table 3 are jointly unreachable with the spec geometry",
          "[clamping][paper]") {
  // Fig. 21 + Table 3 need (term3 + term4 + term5)/term3 = 14.57/7.66 = 1.902, i.e.
  // Fd(4)/Fd(3) = 0.89. With h = 3, e1 = 0.6 µm, K = 1.5 the shape depends on the materials
  // only through s; over the whole range 0 < s < 1 the ratio stays above 2.1.
  ClampingParams p = params();
  double min_total_over_term3 = 1e9;
  double min_fd_ratio = 1e9;
  for (double s = 0.005; s < 1.0; s += 0.005) {
    p.crushing_stress =
        2 * s * p.hardness_sleeve * p.hardness_spool / (p.hardness_sleeve + p.hardness_spool);
    const double t3 = term_friction(3, 7, p);
    min_total_over_term3 =
        std::min(min_total_over_term3, (t3 + term_friction(4, 7, p) + term_friction(5, 7, p)) / t3);
    min_fd_ratio =
        std::min(min_fd_ratio, per_particle_force(p, 4 * kUm) / per_particle_force(p, 3 * kUm));
  }
  CHECK(min_total_over_term3 > 2.1);
  CHECK(min_fd_ratio > 1.5);
  // The documented deviation of the calibrated baseline: Fig. 21's terms at 0.66 of the paper.
  CHECK(term_friction(3) / 7.66 == Approx(0.663).epsilon(0.01));
  CHECK(term_friction(5) / 2.05 == Approx(0.663).epsilon(0.02));
}

TEST_CASE("Fig. 22: term(3 um) is linear in concentration", "[clamping][paper]") {
  // Fig. 22's concentrations 2307 ... 2362494 per 100 mL are 1.476 × N(>1 µm) of classes
  // 1, 3, 5, 7, 9, 11 (≈ the Table-2 row sums): Fig. 22 is term(3) against the class.
  const std::vector<double> fig22 = {2307, 9225, 36905, 147596, 590824, 2362494};
  std::vector<double> x;
  std::vector<double> y;
  for (int i = 0; i < 6; ++i) {
    const int c = 1 + 2 * i;
    CHECK(fig22[i] / gjb420b_counts_per_100mL(GjbClass{c})[0] == Approx(1.4763).epsilon(0.002));
    x.push_back(per_m3(c));
    y.push_back(term_friction(3, c));
  }
  double mx = 0, my = 0;
  for (int i = 0; i < 6; ++i) mx += x[i] / 6, my += y[i] / 6;
  double sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < 6; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  CHECK(sxy * sxy / (sxx * syy) > 0.999);  // R² of the least-squares line (paper: "almost linear")
  // Class 11 is 16 × class 7 in Ni; cake saturation (t/τ = 0.12 there) costs a few per cent.
  CHECK(term_friction(3, 11) / term_friction(3, 7) == Approx(16.0).epsilon(0.07));
}

TEST_CASE("Fig. 23: the total doubles per class", "[clamping][paper]") {
  for (int c = 1; c < 11; ++c) {
    const double r = friction(c + 1) / friction(c);
    const double n_ratio = per_m3(c + 1) / per_m3(c);  // 2 up to Table 2's rounding
    CHECK(r > 0.95 * n_ratio);
    CHECK(r <= n_ratio);  // the cake can only make the growth sub-linear
  }
  // Paper Fig. 23: ≈ 233 N at class 11 (= 16 × 14.57); the cake saturates slightly there.
  CHECK(friction(11) == Approx(233.0).epsilon(0.07));
}

TEST_CASE("continuous diameter integral: Gauss-Legendre table vs nested Gauss-Kronrod",
          "[clamping]") {
  ClampingParams pc = params();
  pc.diameter_sum = DiameterSum::continuous;
  const double N = per_m3(7);
  const double table = clamping_force(pc, particles(), N, static_time());
  const double ref = clamping_force_continuous_reference(params(), particles(), N, static_time());
  CHECK(table == Approx(ref).epsilon(1e-6));
  // The paper's grid takes Fd at each bin's left end: it misses the 2.4-3 µm part of the
  // window and keeps Fd(5) for the whole 5-6 µm bin. Net: the continuous sum is larger.
  const double grid = clamping_force(params(), particles(), N, static_time());
  CHECK(ref / grid > 1.0);
  CHECK(ref / grid < 1.2);
}

TEST_CASE("Monte Carlo over diameters and angles converges at 1/sqrt(N)", "[clamping][mc]") {
  // Estimator of (1/π)∫ pdf(d) ∫0..π F(θ, d)·P(θ, d) dθ dd = the continuous Eq. 47 divided by
  // 2π·Nn·Qt: d from the modified lognormal by inversion, θ uniform on (0, π).
  const ClampingParams& p = params();
  const ModifiedLognormal& m = particles();
  ClampingParams pc = p;
  pc.diameter_sum = DiameterSum::continuous;
  const double N7 = per_m3(7);
  const double Qt = class_leaked_volume(pc, m, N7, static_time());
  const double ref =
      clamping_force_continuous_reference(p, m, N7, static_time()) / (2 * kPi * N7 * Qt);
  std::mt19937_64 rng(20210605);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto sample = [&] {
    const double d = quantile(m, U(rng));
    const double th = kPi * U(rng);
    return particle_force(p, d, th) * actual_interception_probability(p, d, th);
  };
  const int replicates = 40;
  std::vector<double> logn, logrms;
  double last_mean_err = 0.0, last_se = 0.0;
  for (int n = 1000; n <= 64000; n *= 4) {
    double sq = 0.0;
    double mean_err = 0.0, var = 0.0;
    for (int r = 0; r < replicates; ++r) {
      double s = 0.0, s2 = 0.0;
      for (int i = 0; i < n; ++i) {
        const double v = sample();
        s += v;
        s2 += v * v;
      }
      const double est = s / n;
      sq += (est - ref) * (est - ref);
      mean_err += (est - ref) / replicates;
      var += (s2 / n - est * est) / replicates;
    }
    logn.push_back(std::log(n));
    logrms.push_back(std::log(std::sqrt(sq / replicates)));
    last_mean_err = mean_err;
    last_se = std::sqrt(var / n / replicates);
  }
  // Slope of log RMS error against log N: -1/2 for an unbiased estimator.
  double mx = 0, my = 0;
  const double k = static_cast<double>(logn.size());
  for (std::size_t i = 0; i < logn.size(); ++i) mx += logn[i] / k, my += logrms[i] / k;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < logn.size(); ++i) {
    sxy += (logn[i] - mx) * (logrms[i] - my);
    sxx += (logn[i] - mx) * (logn[i] - mx);
  }
  CHECK(sxy / sxx == Approx(-0.5).margin(0.1));
  // And no bias: the pooled 40 × 64000-sample mean is within 4 standard errors.
  CHECK(std::abs(last_mean_err) < 4 * last_se);
}

TEST_CASE("compound Poisson phase model has the mean of Eqs. 47-48", "[clamping][mc]") {
  const ClampingParams& p = params();
  const ClampingTable table = make_clamping_table(p);
  const double N7 = per_m3(7);
  const ClampingPhaseModel pm = clamping_phase_model(p, table, particles(), N7, static_time());
  const double kF = friction(7);
  CHECK(pm.mean() == Approx(kF).epsilon(1e-12));  // analytic identity Λ·E[f] = k·F
  double total_p = 0.0;
  for (double q : pm.probability) total_p += q;
  CHECK(total_p == Approx(1.0).epsilon(1e-12));
  CHECK(pm.expected_trapped > 1.0);  // a handful of particles per flight at class 7

  // Simulation: N ~ Poisson(Λ), d_j by probability, θ ∝ Pd on [θ1, θ3] by inversion.
  std::mt19937_64 rng(8812);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::poisson_distribution<int> count(pm.expected_trapped);
  std::discrete_distribution<std::size_t> which(pm.probability.begin(), pm.probability.end());
  const int flights = 40000;
  double s = 0.0, s2 = 0.0;
  for (int f = 0; f < flights; ++f) {
    double force = 0.0;
    const int n = count(rng);
    for (int i = 0; i < n; ++i) {
      const double d = pm.diameter[which(rng)];
      force += trapped_particle_friction(p, d, trapped_angle_quantile(p, d, U(rng)));
    }
    s += force;
    s2 += force * force;
  }
  const double mean = s / flights;
  const double var = s2 / flights - mean * mean;
  CHECK(std::abs(mean - kF) < 4 * std::sqrt(var / flights));
  CHECK(var == Approx(pm.variance()).epsilon(0.05));  // Var = Λ·E[f²]; 5 % ≈ 7 SE of a variance
}

TEST_CASE("trapped-angle quantile inverts the Pd-weighted CDF", "[clamping]") {
  const ClampingParams& p = params();
  const double d = 4 * kUm;
  const ZoneAngles z = clamping_zone_angles(p, d);
  CHECK(trapped_angle_quantile(p, d, 0.0) == z.theta1);
  CHECK(trapped_angle_quantile(p, d, 1.0) == z.theta3);
  boost::math::quadrature::tanh_sinh<double> ts;
  auto P = [&](double th) { return interception_probability(p, d, th); };
  const double total = ts.integrate(P, z.theta1, z.theta3, 1e-12);
  for (const double u : {0.1, 0.5, 0.9}) {
    const double th = trapped_angle_quantile(p, d, u);
    CHECK(ts.integrate(P, z.theta1, th, 1e-12) / total == Approx(u).epsilon(1e-9));
  }
}

TEST_CASE("[clamping] config: baseline values in SI", "[clamping][config]") {
  const ClampingConfig& c = baseline().clamping;
  CHECK(c.params.clearance == Approx(3e-6));
  CHECK(c.params.eccentricity == Approx(0.6e-6));
  CHECK(c.params.spool_diameter == Approx(7.57e-3));
  CHECK(c.params.crushing_stress == Approx(1.206e9));
  CHECK(c.params.pressure_drop == Approx(20.5e6));
  CHECK(c.params.system_flow == Approx(1e-3 / 60));
  CHECK(c.params.diameter_step == Approx(1e-6));
  CHECK(c.params.diameter_sum == DiameterSum::grid);
  CHECK(c.particles.B == 0.39);
  CHECK_FALSE(c.B_fitted);
}

TEST_CASE("[clamping] config: fit_B fits Table 2", "[clamping][config]") {
  const std::string text = replace(baseline_text(), "B = 0.39 ", "fit_B = true ");
  const Config c = load_config_string(text, "fit.toml");
  CHECK(c.clamping.B_fitted);
  CHECK(c.clamping.particles.B == Approx(0.39).margin(0.03));  // spec 5: 0.36-0.43, ≈ 0.39
  const std::string both = replace(baseline_text(), "B = 0.39 ", "B = 0.39\nfit_B = true ");
  CHECK_THAT(error_of(both),
             Catch::Contains("clamping.particles.B") && Catch::Contains("not both"));
}

TEST_CASE("[clamping] config: bad values name the key", "[clamping][config]") {
  const std::string base = baseline_text();
  CHECK_THAT(error_of(replace(base, "clearance_um = 3.0", "clearance_um = -3.0")),
             Catch::Contains("clamping.geometry.clearance_um") && Catch::Contains("> 0") &&
                 Catch::Contains("bad.toml:"));
  CHECK_THAT(error_of(replace(base, "eccentricity_um = 0.6", "eccentricity_um = 3.0")),
             Catch::Contains("clamping.geometry.eccentricity_um") &&
                 Catch::Contains("below the clearance"));
  CHECK_THAT(error_of(replace(base, "eccentricity_um = 0.6", "eccentricity_um = -0.1")),
             Catch::Contains("clamping.geometry.eccentricity_um") && Catch::Contains(">= 0"));
  CHECK_THAT(error_of(replace(base, "aspect_ratio = 1.5", "aspect_ratio = 0.9")),
             Catch::Contains("clamping.geometry.aspect_ratio") && Catch::Contains("[1, 100]"));
  // Physical bounds (issue 25: 1e308 hung `life`, 5e-324 made the size grid endless).
  CHECK_THAT(error_of(replace(base, "aspect_ratio = 1.5", "aspect_ratio = 1e308")),
             Catch::Contains("clamping.geometry.aspect_ratio") && Catch::Contains("[1, 100]"));
  CHECK_THAT(error_of(replace(base, "diameter_step_um = 1.0", "diameter_step_um = 5e-324")),
             Catch::Contains("clamping.diameter_step_um") && Catch::Contains("[0.01, 10]"));
  CHECK_THAT(error_of(replace(base, "hardness_spool_GPa = 6.5", "hardness_spool_GPa = 0")),
             Catch::Contains("clamping.materials.hardness_spool_GPa"));
  CHECK_THAT(
      error_of(replace(base, "crushing_stress_GPa = 1.206", "crushing_stress_GPa = 7.0")),
      Catch::Contains("clamping.materials.crushing_stress_GPa") && Catch::Contains("below 1"));
  CHECK_THAT(error_of(replace(base, "system_flow_L_min = 1.0", "system_flow_L_min = 1e-4")),
             Catch::Contains("clamping.flow.system_flow_L_min") && Catch::Contains("exceeds 1"));
  CHECK_THAT(error_of(replace(base, "void_fraction = 0.4", "void_fraction = 1.0")),
             Catch::Contains("clamping.filter_cake.void_fraction"));
  CHECK_THAT(
      error_of(replace(base, "specific_resistance = 1.0e13", "specific_resistance = 1e5")),
      Catch::Contains("clamping.filter_cake.specific_resistance") && Catch::Contains("deposition"));
  CHECK_THAT(error_of(replace(base, "diameter_sum = \"grid\"", "diameter_sum = \"sum\"")),
             Catch::Contains("clamping.diameter_sum") && Catch::Contains("\"continuous\""));
  CHECK_THAT(error_of(replace(base, "diameter_step_um = 1.0", "diameter_step_um = 0")),
             Catch::Contains("clamping.diameter_step_um"));
  CHECK_THAT(error_of(replace(base, "B = 0.39 ", "B = -1 ")),
             Catch::Contains("clamping.particles.B"));
  CHECK_THAT(error_of(replace(base, "land_length_mm = 3.0", "land_lenght_mm = 3.0")),
             Catch::Contains("clamping.geometry.land_length_mm"));  // missing required key
  CHECK_THAT(
      error_of(replace(base, "land_length_mm = 3.0", "land_length_mm = 3.0\nland_lengt_mm = 1")),
      Catch::Contains("did you mean 'land_length_mm'"));
}
