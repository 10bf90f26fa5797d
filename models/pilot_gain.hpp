#pragma once
// Pilot-stage geometry -> pressure gain (paper Eqs. 30-32, Fig. 10; spec section 6).
//
// Erosion removes material from the top of the boss between the receivers: the wear depth
// Le widens the receiver spacing e along the boss flanks (angle alpha, 45 deg in Fig. 4a).
// Eq. 30 is garbled in print; reading (spec 6): Le = (e - e0) tan(alpha)/2, i.e.
// e = e0 + 2 Le / tan(alpha). Eq. 32 then gives the pressure gain kp(e) of the jet amplifier.
//
// Two pluggable gain models kp(Le):
//  - eq32:  the physical chain Eq. 30 + Eq. 32;
//  - curve: a monotone (PCHIP, Boost) curve through given (Le, kp) points, e.g. Table 3's.
// Eq. 32 cannot reproduce Table 3's critical erosion lengths with physical parameters (it
// falls much faster in Le than Table 3 implies; tests/test_pilot_gain.cpp shows by how much),
// so the paper-reproduction configuration uses the curve.
#include <memory>
#include <vector>

namespace servolife {

// Receiver-side geometry of the amplifier (Fig. 9) and the nozzle pressure.
struct Eq32Params {
  double p1;           // pressure at the deflector nozzle [Pa] (21 MPa)
  double B;            // B of Fig. 9 / Eq. 31: K = 2c/(B - e) [m] (spec: ~0.293 mm)
  double c;            // c of Fig. 9 / Eq. 31 [m] (spec: ~0.324 mm)
  double e0;           // receiver spacing of the new (uneroded) valve [m]
  double flank_angle;  // boss flank angle alpha of Eq. 30 [rad] (45 deg, Fig. 4a)
};

// Eq. 30 (reading): receiver spacing after a wear depth Le, e = e0 + 2 Le / tan(alpha) [m].
double receiver_spacing(const Eq32Params& g, double erosion_length);
// Inverse of Eq. 30: Le = (e - e0) tan(alpha) / 2 [m].
double erosion_length_at_spacing(const Eq32Params& g, double spacing);

// Eq. 31: K = 2c/(B - e) [-] and the receiver pressure p3 = p4 = p1/(1 + (K-1)^2) [Pa].
double position_ratio(const Eq32Params& g, double spacing);
double receiver_pressure(const Eq32Params& g, double spacing);

// Eq. 32 reduced: kp = 8(K-1)(K-2) p1 / ((B - e)[1 + (K-1)^2]^2) [Pa/m].
double pressure_gain_eq32(const Eq32Params& g, double spacing);
// Eq. 32 as printed: 4(K-1)(K-2) p1 / {[(K-1)c + (1 - K/2)(B - e)][1 + (K-1)^2]} (the same).
double pressure_gain_eq32_printed(const Eq32Params& g, double spacing);

// Spacing at which Eq. 32 is largest on (max(0, B - c), B), where K > 2 and kp > 0 (Brent):
// kp falls monotonically beyond it (Fig. 10), so e0 must not be smaller.
double gain_peak_spacing(const Eq32Params& g);

enum class PilotGainKind { eq32, curve };

struct GainCurveInterpolant;  // the PCHIP interpolant (opaque; Boost in the .cpp)

// A gain model kp(Le). Build with make_eq32_gain / make_curve_gain.
struct PilotGainModel {
  PilotGainKind kind = PilotGainKind::curve;
  Eq32Params eq32{};                   // kind == eq32
  std::vector<double> erosion_length;  // kind == curve: Le points [m], Le[0] = 0, increasing
  std::vector<double> kp;              // kind == curve: kp points [Pa/m], strictly decreasing
  std::shared_ptr<const GainCurveInterpolant> interpolant;  // >= 4 points: PCHIP
};

// Throws std::invalid_argument unless max(0, B - c) < e0 < B (K = 2c/(B - e0) > 2: Eq. 32's
// kp is <= 0 for 1 <= K <= 2), e0 >= gain_peak_spacing (kp decreasing in e), p1 > 0,
// B > 0, c > 0 and 0 < alpha < 90 deg.
PilotGainModel make_eq32_gain(const Eq32Params& g);

// Monotone curve through (Le_i, kp_i): PCHIP (Fritsch-Butland, Boost) for >= 4 points,
// piecewise linear for 2-3; beyond the last point the last secant is extended (clamped at
// kp = 0). Throws std::invalid_argument unless sizes match, n >= 2, Le_0 = 0, Le strictly
// increasing, kp > 0 and strictly decreasing.
PilotGainModel make_curve_gain(std::vector<double> erosion_length, std::vector<double> kp);

// kp(Le) [Pa/m] for Le >= 0 [m].
double pilot_gain(const PilotGainModel& m, double erosion_length);

// Largest erosion length of the model's domain [m] (eq32: where e reaches B and kp -> 0;
// curve: where the extrapolated kp reaches 0).
double max_erosion_length(const PilotGainModel& m);

// Inverse: the erosion length at which kp falls to kp_crit [m] (critical erosion length for a
// critical pressure gain; TOMS 748). 0 when kp_crit >= kp(0) (failed from the start); +inf
// when kp_crit <= 0 (no loss of gain can fail the valve).
double critical_erosion_length(const PilotGainModel& m, double kp_crit);

// The gain model is read as the shape of the pilot gain, scaled to the valve: a valve whose
// healthy gain is kp0 (Eq. 4's kp, valve.jet_amplifier.kp) has kp0*kp(Le)/kp(0) at wear Le,
// so an uncertain kp0 moves Le,crit. It reaches kp_crit (Eq. 49) where the model's kp(Le)
// equals kp_crit*kp(0)/kp0: this target [Pa/m] (kp_crit, to rounding, when kp0 = kp(0)).
double scaled_gain_target(double kp_crit, double gain_at_zero, double kp0);

// Le,crit of a valve with healthy gain kp0 for the critical gain kp_crit [m]: the inverse
// above at scaled_gain_target(kp_crit, kp(0), kp0). `life` and `run` both use this rule.
double valve_critical_erosion_length(const PilotGainModel& m, double kp_crit, double kp0);

}  // namespace servolife
