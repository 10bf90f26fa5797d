// Reduced-order boss erosion (models/erosion.hpp) against the paper's CFD results (Figs. 13-17),
// closed forms against numerical integration, the sampled path against the quadrature, and
// the [erosion] / [pilot_gain] config tables against bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <vector>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/numeric/odeint.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_01.hpp>
#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/util/input_error.hpp"
#include "models/erosion.hpp"

#include "config_support.hpp"

using namespace servolife;
using servolife::test::baseline_text;
using servolife::test::error_of;
using servolife::test::replace;

namespace {
const std::string& kBaseline = servolife::test::kBaselineConfig;
constexpr double kPi = 3.14159265358979323846;
constexpr double kMm = 1e-3;
constexpr double kUm = 1e-6;

const ErosionParams& baseline() {
  static const ErosionParams p = load_config(kBaseline).erosion;
  return p;
}

double class_rate(const ErosionParams& p, int code, double offset) {
  return erosion_rate_quadrature(make_erosion_kernel(p, offset), p.size,
                                 particle_mass_flow(p, GjbClass{code}));
}

std::vector<double> rr_sample(const RosinRammler& rr, std::size_t n, boost::random::mt19937_64& g) {
  boost::random::uniform_01<double> u01;
  std::vector<double> d(n);
  for (auto& v : d) v = mass_quantile(rr, u01(g));
  return d;
}

// Y'' = -(Y' + Y)/St and X'' = (X - X')/St (state Y, Y', X, X'), RK4 with a small fixed step
// until Y crosses 0; the crossing is located by linear interpolation of the last step.
struct OdeImpact {
  double time, normal_speed, spread, lateral_speed;
};
OdeImpact integrate_impact(double St, double y0, double vy0) {
  using State = std::array<double, 4>;
  auto rhs = [St](const State& s, State& ds, double) {
    ds[0] = s[1];
    ds[1] = -(s[1] + s[0]) / St;
    ds[2] = s[3];
    ds[3] = (s[2] - s[3]) / St;
  };
  boost::numeric::odeint::runge_kutta4<State> rk;
  State s{y0, vy0, 1.0, 0.0};
  const double dt = 1e-5 * std::min(1.0, St);
  double t = 0.0;
  while (t < 1e3) {
    State prev = s;
    rk.do_step(rhs, s, t, dt);
    t += dt;
    if (s[0] <= 0.0) {
      const double w = prev[0] / (prev[0] - s[0]);
      auto lerp = [w](double a, double b) { return a + w * (b - a); };
      return {t - dt + w * dt, -lerp(prev[1], s[1]), lerp(prev[2], s[2]), lerp(prev[3], s[3])};
    }
  }
  FAIL("no wall crossing before t = 1e3");
  return {};
}
}  // namespace

TEST_CASE("jet velocity: Bernoulli 195.7 m/s, times Cvel = 188 m/s", "[erosion]") {
  const ErosionParams& p = baseline();
  // sqrt(2 * 20.5e6 / 1070) = 195.74 m/s (spec 6, hand calc).
  CHECK(bernoulli_velocity(p) == Approx(195.74).epsilon(1e-4));
  // Paper Sec. 5.1.2 / Figs. 14-17: the jet runs at about 188 m/s.
  CHECK(jet_velocity(p) == Approx(188.0).epsilon(0.01));
}

TEST_CASE("Table 1 interpolation and Grant-Tabakoff restitution", "[erosion]") {
  const ImpactAngleFunction f = paper_impact_angle_function();
  const double deg = kPi / 180.0;
  // Table 1 nodes, and linear midpoints: 25 deg -> 0.9, 60 deg -> 0.5 - 0.1/3 (hand calc).
  CHECK(impact_angle_function(f, 0.0) == 0.0);
  CHECK(impact_angle_function(f, 20 * deg) == Approx(0.8).epsilon(1e-12));
  CHECK(impact_angle_function(f, 30 * deg) == Approx(1.0).epsilon(1e-12));
  CHECK(impact_angle_function(f, 90 * deg) == Approx(0.4).epsilon(1e-12));
  CHECK(impact_angle_function(f, 25 * deg) == Approx(0.9).epsilon(1e-12));
  CHECK(impact_angle_function(f, 60 * deg) == Approx(0.5 - 0.1 / 3.0).epsilon(1e-12));
  // Eq. 26 at theta = 0 and pi/2 (hand-evaluated cubics): en 0.993 / 0.17841, et 0.988 / 0.98992.
  CHECK(normal_restitution(0.0) == Approx(0.993));
  CHECK(tangential_restitution(0.0) == Approx(0.988));
  CHECK(normal_restitution(kPi / 2) == Approx(0.17841).epsilon(1e-4));
  CHECK(tangential_restitution(kPi / 2) == Approx(0.98992).epsilon(1e-4));
}

TEST_CASE("closed-form stagnation impact matches numerical integration", "[erosion]") {
  // Independent method: RK4 integration of the same linear ODEs (step 1e-5 St).
  for (const double St : {0.3, 1.0, 5.0, 50.0}) {
    const StagnationImpact c = stagnation_impact(St);
    const OdeImpact n = integrate_impact(St, 1.0, -1.0);
    REQUIRE(c.hits);
    CHECK(c.time == Approx(n.time).epsilon(1e-5));
    CHECK(c.normal_speed == Approx(n.normal_speed).epsilon(1e-5));
    CHECK(c.spread == Approx(n.spread).epsilon(1e-5));
    CHECK(c.lateral_speed == Approx(n.lateral_speed).epsilon(1e-4));
    // A rebound arc from Y = 0 with unit upward speed returns with return_factor.
    const OdeImpact arc = integrate_impact(St, 1e-12, 1.0);
    CHECK(c.return_factor == Approx(arc.normal_speed).epsilon(1e-4));
  }
  // St <= 1/4: overdamped, the particle never reaches the wall.
  CHECK_FALSE(stagnation_impact(0.25).hits);
  CHECK_FALSE(stagnation_impact(0.1).hits);
  // Ballistic limit St -> inf: hits at full speed after t* -> 1 without spreading.
  const StagnationImpact heavy = stagnation_impact(1e6);
  CHECK(heavy.normal_speed == Approx(1.0).epsilon(1e-5));
  CHECK(heavy.spread == Approx(1.0).epsilon(1e-5));
}

TEST_CASE("impaction cut-off: St = 1/4 near 4.4 µm, smaller particles do not erode", "[erosion]") {
  const ErosionKernel k = make_erosion_kernel(baseline(), 0.0);
  CHECK(stokes_number(k, k.cutoff_diameter) == Approx(0.25).epsilon(1e-9));
  // Hand calc at 5 µm: Re = 1070*187.3*5e-6/0.0123 = 81.5, drag factor 1 + 0.15*81.5^0.687 =
  // 4.08, tau = 2650*25e-12/(18*0.0123*4.08) = 7.33e-8 s, St = tau*u0/L = 0.30 (L = 45.8 µm).
  CHECK(stokes_number(k, 5e-6) == Approx(0.30).epsilon(0.01));
  CHECK(k.cutoff_diameter == Approx(4.43e-6).epsilon(0.01));
  CHECK(erosion_weight(k, 0.9 * k.cutoff_diameter) == 0.0);
  CHECK(erosion_weight_direct(k, 0.9 * k.cutoff_diameter) == 0.0);
}

TEST_CASE("Fig. 13: class 7 at zero offset gives 4.6e-9 kg/(m2 s)", "[erosion][paper]") {
  const ErosionParams& p = baseline();
  // Calibration target (Fig. 13 maximum, class 7 per spec 8), +-2 %.
  CHECK(class_rate(p, 7, 0.0) == Approx(4.6e-9).epsilon(0.02));
  // The baseline's C is the calibrated one (re-derived here) to 0.1 %.
  CHECK(calibrate_erosion_coefficient(p, GjbClass{7}, 0.0, 4.6e-9) == Approx(p.C).epsilon(1e-3));
  // Table 3 (spec 8) class 6 / 8: 2.30e-9 / 9.23e-9, within the table's rounding (+-1 %).
  CHECK(class_rate(p, 6, 0.0) == Approx(2.30e-9).epsilon(0.01));
  CHECK(class_rate(p, 8, 0.0) == Approx(9.23e-9).epsilon(0.01));
}

TEST_CASE("Fig. 17: the rate doubles per class", "[erosion][paper]") {
  const ErosionParams& p = baseline();
  for (int c = 1; c < 10; ++c) {
    INFO("class " << c << " -> " << c + 1);
    // Paper Fig. 17 / GJB420B: x2 per class; +-1 % (the table's counts are rounded).
    CHECK(class_rate(p, c + 1, 0.0) / class_rate(p, c, 0.0) == Approx(2.0).epsilon(0.01));
  }
  // Fig. 17's top: class 10 = 8 x class 7 = 3.7e-8 (axis up to 5e-8), +-2 %.
  CHECK(class_rate(p, 10, 0.0) == Approx(8 * 4.6e-9).epsilon(0.02));
}

TEST_CASE("Fig. 14: flat over offsets 0-0.07 mm, falling beyond", "[erosion][paper]") {
  const ErosionParams& p = baseline();
  std::vector<double> plateau;
  for (int i = 0; i <= 7; ++i) plateau.push_back(class_rate(p, 7, i * 0.01 * kMm));
  const double mean =
      std::accumulate(plateau.begin(), plateau.end(), 0.0) / static_cast<double>(plateau.size());
  for (std::size_t i = 0; i < plateau.size(); ++i) {
    INFO("offset " << static_cast<double>(i) * 0.01 << " mm");
    CHECK(plateau[i] == Approx(mean).epsilon(0.10));  // Fig. 14: "fluctuates at 4.5e-9"
  }
  // Beyond the boss edge (0.07 mm) the rate falls (Fig. 14: "decreases rapidly").
  double last = class_rate(p, 7, 0.08 * kMm);
  for (const double s : {0.09, 0.10, 0.11, 0.12}) {
    const double r = class_rate(p, 7, s * kMm);
    CHECK(r < last);
    last = r;
  }
  CHECK(class_rate(p, 7, 0.10 * kMm) < 0.8 * mean);  // clearly below at 0.1 mm (model: 0.60)
  // Symmetric in the offset direction.
  CHECK(class_rate(p, 7, -0.09 * kMm) == Approx(class_rate(p, 7, 0.09 * kMm)).epsilon(1e-12));
}

TEST_CASE("the peak is at the boss point nearest the jet axis", "[erosion]") {
  // make_erosion_kernel assumes the local rate is largest at the jet axis: the jet's speed
  // profile outweighs the rise of f(alpha) at the oblique impacts off the axis. Check over
  // the boss at zero offset: no point exceeds the axis by more than 1 %.
  const ErosionParams& p = baseline();
  const double mdot = particle_mass_flow(p, GjbClass{7});
  const double axis = erosion_rate_quadrature(make_local_erosion_kernel(p, 0.0, 0.0), p.size, mdot);
  double peak = 0.0;
  for (double xi = 0.0; xi <= 0.07 * kMm; xi += 0.0025 * kMm) {
    peak = std::max(peak,
                    erosion_rate_quadrature(make_local_erosion_kernel(p, 0.0, xi), p.size, mdot));
  }
  CHECK(peak >= axis);
  CHECK(peak <= 1.01 * axis);
}

TEST_CASE("Fig. 16: linear in the particle mass flow at 50 µm", "[erosion][paper]") {
  const ErosionKernel k = make_erosion_kernel(baseline(), 0.0);
  // The paper's series 0.63e-14, 1.25e-14, ..., 32e-13 kg/s (Sec. 5.1.2 (4)).
  const std::vector<double> mdot = {0.63e-14, 1.25e-14, 2.5e-14, 5e-14,  1e-13,
                                    2e-13,    4e-13,    8e-13,   16e-13, 32e-13};
  const double d = 50 * kUm;
  std::vector<double> rate;
  for (const double m : mdot) rate.push_back(erosion_rate(k, std::span<const double>(&d, 1), m));
  // Least-squares line and R^2 (Fig. 16: "almost linear"); target R^2 > 0.999.
  const double n = static_cast<double>(mdot.size());
  const double mx = std::accumulate(mdot.begin(), mdot.end(), 0.0) / n;
  const double my = std::accumulate(rate.begin(), rate.end(), 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < mdot.size(); ++i) {
    sxy += (mdot[i] - mx) * (rate[i] - my);
    sxx += (mdot[i] - mx) * (mdot[i] - mx);
    syy += (rate[i] - my) * (rate[i] - my);
  }
  CHECK(sxy * sxy / (sxx * syy) > 0.999);
  CHECK(rate.back() > 0.0);
  // Through the origin: the intercept is below 1e-9 of the top value.
  CHECK(std::abs(my - sxy / sxx * mx) < 1e-9 * rate.back());
}

TEST_CASE("the mass flow is exactly linear in the concentration", "[erosion]") {
  const ErosionParams& p = baseline();
  const double n = 3.89e8;  // class 7, > 5 µm: 38900 per 100 mL (Table 2)
  CHECK(particle_mass_flow(p, 2.0 * n) == 2.0 * particle_mass_flow(p, n));  // exact
  CHECK(particle_mass_flow(p, GjbClass{7}) == Approx(particle_mass_flow(p, n)).epsilon(1e-12));
  // Independent: mdot = rho_p Q N(>d_ref) / int_{d_ref}^inf f_m(d)/(pi d^3/6) dd (the mass
  // density over the particle volume is the number density per unit mass, Eq. 27).
  auto number_per_mass = [&](double d) { return mass_density(p.size, d) / (kPi * d * d * d / 6); };
  const double inv_mean_volume = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
      number_per_mass, 5e-6, 2e-3, 20, 1e-12);
  CHECK(particle_mass_flow(p, n) ==
        Approx(p.particle_density * jet_volume_flow(p) * n / inv_mean_volume).epsilon(1e-6));
}

TEST_CASE("Fig. 15: erosion rises with particle size overall", "[erosion][paper]") {
  const ErosionKernel k = make_erosion_kernel(baseline(), 0.0);
  auto single = [&](double d_um) {
    const double d = d_um * kUm;
    return erosion_rate(k, std::span<const double>(&d, 1), 1e-9);
  };
  // Weak test (the CFD's local minimum near 7 µm is not reproduced): 100 µm > 5 µm, and the
  // model rises monotonically over the paper's sizes above the cut-off.
  CHECK(single(100) > single(5));
  CHECK(single(1) == 0.0);  // below the impaction cut-off
  double last = 0.0;
  for (const double d :
       {5.0, 7.0, 8.0, 10.0, 15.0, 20.0, 25.0, 50.0, 60.0, 70.0, 80.0, 90.0, 100.0}) {
    INFO(d << " µm");
    CHECK(single(d) > last);
    last = single(d);
  }
}

TEST_CASE("sampled particles converge to the quadrature as 1/sqrt(N)", "[erosion]") {
  const ErosionParams& p = baseline();
  const ErosionKernel k = make_erosion_kernel(p, 0.0);
  const double mdot = particle_mass_flow(p, GjbClass{7});
  const double exact = erosion_rate_quadrature(k, p.size, mdot);
  boost::random::mt19937_64 gen(20210227);
  // Per-particle spread of the estimator: sd of rate-per-particle over a large sample.
  const std::vector<double> big = rr_sample(p.size, 200000, gen);
  double s1 = 0, s2 = 0;
  for (const double d : big) {
    const double r = erosion_rate(k, std::span<const double>(&d, 1), mdot);
    s1 += r;
    s2 += r * r;
  }
  const double nb = static_cast<double>(big.size());
  const double sd = std::sqrt(s2 / nb - (s1 / nb) * (s1 / nb));
  // Unbiased: the 2e5-particle mean is within 4 standard errors of the quadrature.
  CHECK(std::abs(s1 / nb - exact) < 4.0 * sd / std::sqrt(nb));
  // RMS error over 60 replicates at N = 64 and N = 1024 vs sd/sqrt(N) (a 60-replicate RMS has
  // ~9 % relative scatter: bounds [0.7, 1.3]); the ratio is sqrt(16) = 4.
  std::array<double, 2> rms{};
  const std::array<std::size_t, 2> sizes{64, 1024};
  for (std::size_t j = 0; j < 2; ++j) {
    double sum = 0.0;
    for (int rep = 0; rep < 60; ++rep) {
      const std::vector<double> d = rr_sample(p.size, sizes[j], gen);
      const double e = erosion_rate(k, d, mdot) - exact;
      sum += e * e;
    }
    rms[j] = std::sqrt(sum / 60.0);
    const double expected = sd / std::sqrt(static_cast<double>(sizes[j]));
    INFO("N = " << sizes[j] << ": rms " << rms[j] << " vs sd/sqrt(N) " << expected);
    CHECK(rms[j] > 0.7 * expected);
    CHECK(rms[j] < 1.3 * expected);
  }
  CHECK(rms[0] / rms[1] == Approx(4.0).epsilon(0.35));
}

TEST_CASE("the w(d) table matches the direct evaluation", "[erosion]") {
  const ErosionParams& p = baseline();
  const ErosionKernel k = make_erosion_kernel(p, 0.0);
  // On a deterministic mass-quantile grid (independent of the quadrature): table vs exact.
  double table = 0.0;
  double direct = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double d = mass_quantile(p.size, (i + 0.5) / 20000.0);
    table += erosion_weight(k, d);
    direct += erosion_weight_direct(k, d);
  }
  CHECK(table == Approx(direct).epsilon(1e-5));
  // Pointwise where w matters (> 10 % of its plateau): 0.25 % (largest, ~0.12 %, on the steep
  // rise just above the cut-off, 8-12 µm; 512 grid points).
  const double plateau = erosion_weight_direct(k, 300e-6);
  for (double d = 5e-6; d < 500e-6; d *= 1.01) {
    const double w = erosion_weight_direct(k, d);
    if (w > 0.1 * plateau) CHECK(erosion_weight(k, d) == Approx(w).epsilon(2.5e-3));
    // The table is read in ln d; erosion_weight is that lookup at ln d.
    CHECK(erosion_weight_at_log(k, std::log(d)) == erosion_weight(k, d));
  }
  CHECK(erosion_weight(k, 0.0) == 0.0);
  // The rate from ln-sizes is the rate from the sizes.
  const std::vector<double> sizes{3e-6, 12e-6, 44e-6, 150e-6, 450e-6};
  std::vector<double> logs;
  for (double d : sizes) logs.push_back(std::log(d));
  CHECK(erosion_rate_at_log_sizes(k, logs, 2e-9) == erosion_rate(k, sizes, 2e-9));
}

TEST_CASE("Grant-Tabakoff rebounds add little at the near-normal peak", "[erosion]") {
  ErosionParams p = baseline();
  const double with = class_rate(p, 7, 0.0);
  p.max_rebounds = 0;
  const double without = class_rate(p, 7, 0.0);
  // en(90 deg) = 0.18 and the return arc loses more: second impacts carry (<0.18 v)^2.6.
  CHECK(with > without);
  CHECK(with < 1.01 * without);
}

TEST_CASE("baseline [erosion] and [pilot_gain] load in SI", "[erosion][config]") {
  const Config c = load_config(kBaseline);
  CHECK(c.erosion.boss_width == Approx(0.14e-3));
  CHECK(c.erosion.nozzle_width == Approx(0.15e-3));
  CHECK(c.erosion.size.characteristic_diameter == Approx(44e-6));
  CHECK(c.erosion.size.spread == Approx(1.52));
  CHECK(c.erosion.inlet_pressure == Approx(21e6));
  CHECK(c.erosion.count_reference_size == Approx(5e-6));
  CHECK(c.erosion.f_alpha.angle.back() == Approx(kPi / 2));
  CHECK(c.gain.kind == PilotGainKind::curve);
  CHECK(c.gain.erosion_length.back() == Approx(0.0624e-3));
  const Config e = load_config_string(
      replace(baseline_text(), "model = \"curve\"", "model = \"eq32\""), "eq32.toml");
  CHECK(e.gain.kind == PilotGainKind::eq32);
  CHECK(e.gain.eq32.e0 == Approx(0.14e-3));
}

TEST_CASE("bad [erosion] values are rejected naming the key", "[erosion][config]") {
  const std::string base = baseline_text();
  CHECK_THAT(error_of(replace(base, "boss_width_mm = 0.14", "boss_width_mm = -0.14")),
             Catch::Contains("erosion.geometry.boss_width_mm") && Catch::Contains("allowed: > 0") &&
                 Catch::Contains("bad.toml:"));
  CHECK_THAT(
      error_of(replace(base, "outlet_pressure_MPa = 0.5", "outlet_pressure_MPa = 25.0")),
      Catch::Contains("erosion.jet.outlet_pressure_MPa") && Catch::Contains("must be below"));
  CHECK_THAT(error_of(replace(base, "velocity_coefficient = 0.96", "velocity_coefficient = 1.2")),
             Catch::Contains("erosion.jet.velocity_coefficient"));
  CHECK_THAT(
      error_of(replace(base, "[0.0, 20.0, 30.0, 45.0, 90.0]", "[0.0, 30.0, 20.0, 45.0, 90.0]")),
      Catch::Contains("erosion.impact_angle_deg") && Catch::Contains("strictly increasing"));
  CHECK_THAT(error_of(replace(base, "[0.0, 0.8, 1.0, 0.5, 0.4]", "[0.0, 0.8, 1.0, 0.5]")),
             Catch::Contains("erosion.f_alpha"));
  CHECK_THAT(
      error_of(replace(base, "count_reference_size_um = 5.0", "count_reference_size_um = 7.0")),
      Catch::Contains("erosion.particles.count_reference_size_um") &&
          Catch::Contains("not a size of the GJB420B table"));
  CHECK_THAT(error_of(replace(base, "max_rebounds = 3", "max_rebounds = 2.5")),
             Catch::Contains("erosion.max_rebounds") && Catch::Contains("expected an integer"));
  CHECK_THAT(error_of(replace(base, "characteristic_diameter_um = 44.0", "characteristic_diameter_um = 0.0")),
             Catch::Contains("erosion.particles.characteristic_diameter_um"));
}

TEST_CASE("bad [pilot_gain] values are rejected naming the key", "[erosion][config]") {
  const std::string base = baseline_text();
  CHECK_THAT(
      error_of(replace(base, "[6.0e10, 5.2764e10, 4.7455e10, 4.4808e10]",
                       "[6.0e10, 4.7455e10, 5.2764e10, 4.4808e10]")),
      Catch::Contains("pilot_gain.curve.kp_Pa_per_m") && Catch::Contains("strictly decreasing"));
  CHECK_THAT(
      error_of(replace(base, "[0.0, 0.0395, 0.0515, 0.0624]", "[0.01, 0.0395, 0.0515, 0.0624]")),
      Catch::Contains("pilot_gain.curve.erosion_length_mm") && Catch::Contains("start at 0"));
  CHECK_THAT(
      error_of(replace(base, "[0.0, 0.0395, 0.0515, 0.0624]", "[0.0, 0.0395, 0.0395, 0.0624]")),
      Catch::Contains("pilot_gain.curve.erosion_length_mm") &&
          Catch::Contains("strictly increasing"));
  CHECK_THAT(
      error_of(replace(base, "[6.0e10, 5.2764e10, 4.7455e10, 4.4808e10]", "[6.0e10, 5.2764e10]")),
      Catch::Contains("pilot_gain.curve.kp_Pa_per_m"));
  CHECK_THAT(error_of(replace(base, "model = \"curve\"", "model = \"spline\"")),
             Catch::Contains("pilot_gain.model") && Catch::Contains("\"eq32\", \"curve\""));
  // e0 before the maximum of Eq. 32 (at 0.103 mm): kp would rise with erosion.
  CHECK_THAT(error_of(replace(base, "e0_mm = 0.14", "e0_mm = 0.08")),
             Catch::Contains("pilot_gain.eq32.e0_mm") && Catch::Contains("maximum of Eq. 32"));
  CHECK_THAT(error_of(replace(base, "flank_angle_deg = 45.0", "flank_angle_deg = 90.0")),
             Catch::Contains("pilot_gain.eq32.flank_angle_deg"));
}
