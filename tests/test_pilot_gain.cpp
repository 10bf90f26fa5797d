// Pilot gain vs geometry (models/pilot_gain.hpp): Eq. 32 in both printed forms, Fig. 10,
// Eq. 30, the Table 3 curve and its inverse, and why Eq. 32 cannot give Table 3's lengths.
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <boost/math/tools/roots.hpp>
#include <catch2/catch.hpp>

#include "models/pilot_gain.hpp"

using namespace servolife;

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kMm = 1e-3;

// Fig. 10 / spec 6: p1 = 21 MPa, B = 0.293 mm, c = 0.324 mm; e0 = the 0.14 mm boss (Fig. 4a).
const Eq32Params kGeom{21e6, 0.293 * kMm, 0.324 * kMm, 0.14 * kMm, kPi / 4};

// Table 3: critical erosion length [mm] and critical pressure gain [Pa/m] for classes 8, 7, 6;
// with the healthy valve's kp0 = 6.0e10 at Le = 0 (spec 4).
const std::vector<double> kTable3Le = {0.0, 0.0395 * kMm, 0.0515 * kMm, 0.0624 * kMm};
const std::vector<double> kTable3Kp = {6.0e10, 5.25e10, 4.71e10, 4.45e10};
}  // namespace

TEST_CASE("Eq. 32: the reduced form equals the printed form", "[pilot_gain]") {
  for (double e = 0.01; e < 0.29; e += 0.01) {
    INFO("e = " << e << " mm");
    CHECK(pressure_gain_eq32(kGeom, e * kMm) ==
          Approx(pressure_gain_eq32_printed(kGeom, e * kMm)).epsilon(1e-12));
  }
}

TEST_CASE("Fig. 10: kp = 6.5e10 at e = 0.1 mm falling to 4.0e10 at 0.2 mm", "[pilot_gain][paper]") {
  // Fig. 10 read-off values, +-5 % (spec 6: Eq. 32 fits both ends within 0.5 %).
  CHECK(pressure_gain_eq32(kGeom, 0.1 * kMm) == Approx(6.5e10).epsilon(0.05));
  CHECK(pressure_gain_eq32(kGeom, 0.2 * kMm) == Approx(4.0e10).epsilon(0.05));
  CHECK(pressure_gain_eq32(kGeom, 0.1 * kMm) == Approx(6.5e10).epsilon(0.005));
  CHECK(pressure_gain_eq32(kGeom, 0.2 * kMm) == Approx(4.0e10).epsilon(0.005));
  // Fig. 10 starts at the maximum of Eq. 32 (0.103 mm here, within 0.5 % of kp(0.1 mm)) and
  // falls monotonically from there.
  const double peak = gain_peak_spacing(kGeom);
  CHECK(peak == Approx(0.1 * kMm).epsilon(0.05));
  CHECK(pressure_gain_eq32(kGeom, peak) ==
        Approx(pressure_gain_eq32(kGeom, 0.1 * kMm)).epsilon(0.005));
  double last = pressure_gain_eq32(kGeom, peak);
  bool decreasing = true;
  for (double e = peak + 0.001 * kMm; e < 0.29 * kMm; e += 0.001 * kMm) {
    const double kp = pressure_gain_eq32(kGeom, e);
    decreasing = decreasing && kp < last;
    last = kp;
  }
  CHECK(decreasing);
}

TEST_CASE("Eqs. 30-31: spacing from wear depth, receiver pressure", "[pilot_gain]") {
  // Eq. 30 reading at 45 deg: e = e0 + 2 Le (tan 45 = 1); at 30 deg: e0 + 2 Le / tan 30.
  CHECK(receiver_spacing(kGeom, 0.0395 * kMm) == Approx(0.219 * kMm).epsilon(1e-12));
  Eq32Params g30 = kGeom;
  g30.flank_angle = kPi / 6;
  CHECK(receiver_spacing(g30, 0.01 * kMm) == Approx((0.14 + 0.02 * std::sqrt(3.0)) * kMm));
  CHECK(erosion_length_at_spacing(g30, receiver_spacing(g30, 0.01 * kMm)) ==
        Approx(0.01 * kMm).epsilon(1e-12));
  // Eq. 31 at e0 = 0.14 mm: K = 0.648/0.153 = 4.2353, p3 = 21/(1 + 3.2353^2) = 1.8313 MPa.
  CHECK(position_ratio(kGeom, kGeom.e0) == Approx(4.2353).epsilon(1e-4));
  CHECK(receiver_pressure(kGeom, kGeom.e0) == Approx(1.8313e6).epsilon(1e-4));
}

TEST_CASE("Eq. 32 at e0 = 0.14 mm is the healthy gain kp0", "[pilot_gain][paper]") {
  // kp0 = 6.0e10 Pa/m (spec 4, Table 3's starting point); Eq. 32 gives 6.04e10 (+0.6 %).
  const PilotGainModel m = make_eq32_gain(kGeom);
  CHECK(pilot_gain(m, 0.0) == Approx(6.0e10).epsilon(0.01));
  CHECK(pilot_gain(m, 0.0) == Approx(6.0389e10).epsilon(1e-4));
}

TEST_CASE("Eq. 32 cannot reproduce Table 3's critical erosion lengths", "[pilot_gain][paper]") {
  // Spec 6: Eq. 32 (with Eq. 30) falls too fast in Le. The lengths it gives for Table 3's
  // critical gains are 2.4-2.9 times shorter than Table 3's 0.0395 / 0.0515 / 0.0624 mm.
  const PilotGainModel m = make_eq32_gain(kGeom);
  // Model values (mm), checked by the forward evaluation below: 0.01368, 0.02111, 0.02443.
  const std::array<double, 3> eq32_le = {0.01368, 0.02111, 0.02443};
  for (std::size_t i = 1; i < 4; ++i) {
    const double le = critical_erosion_length(m, kTable3Kp[i]);
    INFO("kp = " << kTable3Kp[i] << ": Eq. 32 Le = " << le / kMm << " mm, Table 3 "
                 << kTable3Le[i] / kMm << " mm");
    CHECK(pilot_gain(m, le) == Approx(kTable3Kp[i]).epsilon(1e-10));  // independent: forward
    CHECK(le / kMm == Approx(eq32_le[i - 1]).epsilon(1e-3));
    CHECK(le < 0.45 * kTable3Le[i]);
  }
  // Over Table 3's first step (0 -> 0.0395 mm) Table 3's gain falls by 0.75e10 Pa/m, i.e.
  // 1.9e11 (Pa/m)/mm; Eq. 32 falls to 3.18e10 there (e = 0.219 mm), 7.2e11 (Pa/m)/mm.
  const double eq32_slope = (pilot_gain(m, 0.0) - pilot_gain(m, 0.0395 * kMm)) / 0.0395;
  CHECK(eq32_slope == Approx(7.237e11).epsilon(1e-3));
  CHECK(eq32_slope > 3.5 * (6.0e10 - 5.25e10) / 0.0395);
}

TEST_CASE("Table 3 curve: through the points, monotone, inverse gives the lengths",
          "[pilot_gain]") {
  const PilotGainModel m = make_curve_gain(kTable3Le, kTable3Kp);
  REQUIRE(m.interpolant);  // 4 points: PCHIP
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(pilot_gain(m, kTable3Le[i]) == Approx(kTable3Kp[i]).epsilon(1e-12));
    if (i > 0)
      CHECK(critical_erosion_length(m, kTable3Kp[i]) == Approx(kTable3Le[i]).epsilon(1e-9));
  }
  // Monotone decreasing on a dense grid, including past the last point.
  double last = pilot_gain(m, 0.0);
  bool decreasing = true;
  for (double le = 1e-7; le < 0.1 * kMm; le += 1e-7) {
    const double kp = pilot_gain(m, le);
    decreasing = decreasing && kp < last;
    last = kp;
  }
  CHECK(decreasing);
  // Beyond 0.0624 mm: the last secant (4.71 - 4.45)e10 / 0.0109 mm = 2.385e13 Pa/m per m.
  const double slope = (4.45e10 - 4.71e10) / (0.0109 * kMm);
  CHECK(pilot_gain(m, 0.07 * kMm) == Approx(4.45e10 + slope * 0.0076 * kMm).epsilon(1e-12));
  CHECK(critical_erosion_length(m, 4.0e10) == Approx(0.0624 * kMm + (4.0e10 - 4.45e10) / slope));
  // A critical gain <= 0 (a demand so small that no wear fails it): never reached.
  CHECK(std::isinf(critical_erosion_length(m, 0.0)));
  CHECK(std::isinf(critical_erosion_length(m, -1.0)));
  // Round trip inside.
  for (const double kp : {5.9e10, 5.5e10, 5.0e10, 4.6e10}) {
    CHECK(pilot_gain(m, critical_erosion_length(m, kp)) == Approx(kp).epsilon(1e-10));
  }
  // At or above kp0 the valve starts failed: zero length.
  CHECK(critical_erosion_length(m, 6.5e10) == 0.0);
}

TEST_CASE("the PCHIP inverse (bracketed Newton on the segment) agrees with TOMS 748",
          "[pilot_gain]") {
  // critical_erosion_length inverts a PCHIP segment by Boost's bracketed Newton on the
  // interpolant and its derivative; the independent method is Boost's TOMS 748 on the forward
  // pilot_gain to 2^-52 of the segment. A 5-point curve with unequal steps (so the slopes differ
  // per segment), and the Table 3 curve, at 2,000 targets each across kp(0) > kp > kp_last,
  // including the knots' own values.
  for (const auto& [le, kp] :
       {std::pair{kTable3Le, kTable3Kp},
        std::pair{std::vector<double>{0.0, 0.01 * kMm, 0.035 * kMm, 0.04 * kMm, 0.09 * kMm},
                  std::vector<double>{6.2e10, 6.0e10, 5.1e10, 4.95e10, 3.0e10}}}) {
    const PilotGainModel m = make_curve_gain(le, kp);
    REQUIRE(m.interpolant);
    std::vector<double> targets(kp.begin() + 1, kp.end() - 1);
    for (int k = 1; k < 2000; ++k) targets.push_back(kp.back() + (kp[0] - kp.back()) * k / 2000.0);
    for (const double target : targets) {
      std::size_t i = 1;
      while (kp[i] > target) ++i;
      std::uintmax_t iters = 200;
      const auto r = boost::math::tools::toms748_solve(
          [&](double x) { return pilot_gain(m, x) - target; }, le[i - 1], le[i],
          boost::math::tools::eps_tolerance<double>(52), iters);
      const double reference = 0.5 * (r.first + r.second);
      const double newton = critical_erosion_length(m, target);
      INFO("target " << target);
      CHECK(std::abs(newton - reference) <= 1e-13 * le[i]);
      CHECK(pilot_gain(m, newton) == Approx(target).epsilon(1e-14));
    }
  }
}

TEST_CASE("curves with 2-3 points are piecewise linear", "[pilot_gain]") {
  const PilotGainModel m = make_curve_gain({0.0, 0.04 * kMm, 0.06 * kMm}, {6e10, 5e10, 4.5e10});
  CHECK_FALSE(m.interpolant);
  CHECK(pilot_gain(m, 0.02 * kMm) == Approx(5.5e10).epsilon(1e-12));
  CHECK(critical_erosion_length(m, 4.75e10) == Approx(0.05 * kMm).epsilon(1e-9));
}

TEST_CASE("non-monotone or malformed gain curves are invalid input", "[pilot_gain]") {
  CHECK_THROWS_AS(make_curve_gain(kTable3Le, {6.0e10, 4.71e10, 5.25e10, 4.45e10}),
                  std::invalid_argument);
  CHECK_THROWS_AS(make_curve_gain(kTable3Le, {6.0e10, 5.25e10, 5.25e10, 4.45e10}),
                  std::invalid_argument);
  CHECK_THROWS_AS(make_curve_gain({0.0, 0.05 * kMm, 0.04 * kMm, 0.06 * kMm}, kTable3Kp),
                  std::invalid_argument);
  CHECK_THROWS_AS(make_curve_gain({0.01 * kMm, 0.04 * kMm}, {6e10, 5e10}), std::invalid_argument);
  CHECK_THROWS_AS(make_curve_gain({0.0}, {6e10}), std::invalid_argument);
  CHECK_THROWS_AS(make_curve_gain({0.0, 1e-5}, {6e10}), std::invalid_argument);
  // Eq. 32 with e0 before its maximum (kp would first rise with wear).
  Eq32Params early = kGeom;
  early.e0 = 0.08 * kMm;
  CHECK_THROWS_AS(make_eq32_gain(early), std::invalid_argument);
}

TEST_CASE("Eq. 32 needs K > 2 at e0: max(0, B - c) < e0 < B", "[pilot_gain]") {
  // c < B: B - c = 0.093 mm > 0 > B - 2c, so K = 2c/(B - e0) = 2 at e0 = B - c and
  // 1 < K < 2 (Eq. 32's kp < 0) below it, e.g. K = 0.4/0.243 = 1.65 at e0 = 0.05 mm.
  Eq32Params g{21e6, 0.293 * kMm, 0.2 * kMm, 0.0, kPi / 4};
  for (const double e0 : {0.05 * kMm, g.B - g.c, g.B}) {
    INFO("e0 = " << e0 / kMm << " mm");
    g.e0 = e0;
    CHECK_THROWS_WITH(make_eq32_gain(g), Catch::Contains("max(0, B - c) < e0 < B (K > 2)"));
  }
  // Just above B - c K > 2 holds, and the next rule (e0 at or past Eq. 32's maximum) speaks.
  g.e0 = (g.B - g.c) * (1.0 + 1e-9);
  CHECK_THROWS_WITH(make_eq32_gain(g), Catch::Contains("before the maximum"));
  g.e0 = gain_peak_spacing(g);
  CHECK(position_ratio(g, g.e0) > 2.0);
  CHECK_NOTHROW(make_eq32_gain(g));
}

TEST_CASE("the gain model scaled to the valve's kp0: Le,crit by hand", "[pilot_gain]") {
  // Linear curve kp(Le) = 6e10 - 2e10 Le/(0.1 mm). A valve with kp0 = 6.5e10 has
  // kp0 kp(Le)/kp(0) and reaches kp_crit = 5e10 where kp(Le) = 5e10*6/6.5 = 60/13 e10, i.e.
  // Le = (6 - 60/13)/2 * 0.1 mm = 9/130 mm (unscaled: 0.05 mm).
  const PilotGainModel m = make_curve_gain({0.0, 0.1 * kMm}, {6e10, 4e10});
  CHECK(scaled_gain_target(5e10, 6e10, 6.5e10) == Approx(60.0 / 13.0 * 1e10).epsilon(1e-15));
  const double le = valve_critical_erosion_length(m, 5e10, 6.5e10);
  CHECK(le == Approx(9.0 / 130.0 * kMm).epsilon(1e-10));
  CHECK(6.5e10 * pilot_gain(m, le) / 6e10 == Approx(5e10).epsilon(1e-10));
  // kp0 = kp(0): the curve itself.
  CHECK(valve_critical_erosion_length(m, 5e10, 6e10) == Approx(0.05 * kMm).epsilon(1e-10));
  // kp0 <= kp_crit: failed unworn; kp_crit <= 0: no gain loss fails.
  CHECK(valve_critical_erosion_length(m, 5e10, 4.5e10) == 0.0);
  CHECK(std::isinf(valve_critical_erosion_length(m, -1e9, 6.5e10)));
}

TEST_CASE("Eq. 32 model: inverse round trip and domain", "[pilot_gain]") {
  const PilotGainModel m = make_eq32_gain(kGeom);
  // Domain ends where e reaches B: Le = (0.293 - 0.14)/2 mm at 45 deg.
  CHECK(max_erosion_length(m) == Approx(0.0765 * kMm).epsilon(1e-9));
  for (const double kp : {5.9e10, 5e10, 3e10, 1e10}) {
    const double le = critical_erosion_length(m, kp);
    CHECK(le > 0.0);
    CHECK(le < max_erosion_length(m));
    CHECK(pilot_gain(m, le) == Approx(kp).epsilon(1e-10));
  }
}
