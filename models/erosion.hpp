#pragma once
// Reduced-order erosion of the pilot-stage boss (paper Sec. 5.1, spec section 6).
// The paper's FLUENT computation (k-epsilon flow, discrete particles, Eq. 29) is replaced by a
// per-particle impact model cheap enough for every Monte-Carlo sample: a plane jet with two
// mixing layers, particles with linear drag in the plane stagnation flow (closed-form impact
// speed, angle and lateral dilution), Grant-Tabakoff rebounds (Eq. 26), Eq. 29 per unit wall
// area, the PEAK local rate on the boss (Figs. 13-14). Only C is calibrated (class 7 at zero
// offset: 4.6e-9 kg/(m^2 s), Fig. 13). make_erosion_kernel() precomputes everything that
// depends only on the parameters and the offset, including w(d) on a fine diameter grid.
// docs/methods.md "Erosion of the pilot stage (Eqs. 26-29)" gives the equations.
#include <cstddef>
#include <span>
#include <vector>

#include "distributions/cleanliness.hpp"
#include "distributions/rosin_rammler.hpp"

namespace servolife {

// Table 1: the impact-angle function f(alpha) of Eq. 29, linearly interpolated.
struct ImpactAngleFunction {
  std::vector<double> angle;  // alpha [rad], strictly increasing, from 0 to pi/2
  std::vector<double> value;  // f(alpha) [-], >= 0
};

// The paper's Table 1: 0 deg: 0, 20 deg: 0.8, 30 deg: 1, 45 deg: 0.5, 90 deg: 0.4.
ImpactAngleFunction paper_impact_angle_function();

// f(alpha) by linear interpolation in Table 1 (alpha in [0, pi/2] rad).
double impact_angle_function(const ImpactAngleFunction& f, double alpha);

// Grant-Tabakoff restitution ratios (Eq. 26), impact angle theta in rad (spec: et constant
// 0.988, the paper prints 0.998).
double normal_restitution(double theta);      // en = vn2/vn1
double tangential_restitution(double theta);  // et = vt2/vt1

struct ErosionParams {
  // Jet (FLUENT boundary conditions of Sec. 5.1.2)
  double inlet_pressure;        // pi: nozzle inlet pressure [Pa] (21 MPa)
  double outlet_pressure;       // pout: outlet pressure [Pa] (0.5 MPa)
  double oil_density;           // rho [kg/m^3] (1070)
  double oil_viscosity;         // mu [Pa s] (0.0123)
  double velocity_coefficient;  // Cvel: jet speed / Bernoulli speed [-] (~0.96)

  // Geometry of the pilot stage (Fig. 4a)
  double nozzle_width;             // w: nozzle width in the plane of Fig. 9 [m] (0.15 mm)
  double nozzle_depth;             // H: nozzle (slot) extent normal to that plane [m]
  double contraction_coefficient;  // Cc: vena-contracta jet width / nozzle width [-]
  double boss_width;               // width of the boss top between the receivers [m] (0.14 mm)
  double standoff;                 // nozzle-to-boss distance [m]
  double mixing_layer_spread;      // sigma of the Goertler profile 1/2(1 + erf(sigma y/x)) [-]

  // Erosion law (Eq. 29) and restitution (Eq. 26)
  double C;                  // C(dp): erosion coefficient [(kg/kg)/(m/s)^b], calibrated
  double velocity_exponent;  // b(v) [-]
  ImpactAngleFunction f_alpha;
  int max_rebounds;  // Grant-Tabakoff rebounds followed after the first impact (0 = none)

  // Particles (Eqs. 27-28; GJB420B Table 2)
  double particle_density;      // rho_p: particle material density [kg/m^3]
  RosinRammler size;            // mass-weighted size distribution (dbar, n)
  double count_reference_size;  // d_ref: the GJB420B size whose count sets the class's
                                // concentration [m] (one of kGjbSizes)

  double operating_offset;  // deflector offset at which the life model evaluates erosion [m]
};

// Closed-form particle impact in the plane stagnation flow (lengths in L, time in L/u0).
struct StagnationImpact {
  bool hits;             // false when St <= 1/4: the particle never reaches the wall
  double time;           // t*: impact time [-]
  double normal_speed;   // |Y'(t*)| = exp(-t*/(2 St)): normal impact speed / u0 [-]
  double spread;         // Gamma = X(t*)/X(0): lateral spreading factor [-]
  double lateral_speed;  // Lambda = X'(t*)/X(0): tangential impact speed / (u0 X(0)) [-]
  double return_factor;  // exp(-pi/sqrt(4 St - 1)): normal speed kept by one rebound arc [-]
};
StagnationImpact stagnation_impact(double stokes);

// Everything precomputed for one boss point; cheap to evaluate per particle.
struct ErosionKernel {
  // Copied physics (per-particle evaluation)
  double oil_density, oil_viscosity, particle_density;
  double velocity_exponent;
  int max_rebounds;
  ImpactAngleFunction f_alpha;

  double offset;              // deflector offset s [m]
  double distance_from_axis;  // xi: boss point (the peak) to jet axis [m]
  double jet_velocity;        // v: jet core speed [m/s]
  double profile;             // psi(xi): local / core jet speed [-]
  double local_velocity;      // u0 = v*psi(xi) [m/s]
  double stagnation_length;   // L: jet half-width at the vena contracta [m]
  double landing_point;       // X1 = xi/L [-]
  double rate_per_mass_flow;  // C*psi/A_jet: Re = this * mdot * mean w(d) [1/m^2 (kg/kg)/(m/s)^b]
  double cutoff_diameter;     // d_c: St(d_c) = 1/4; smaller particles do not hit [m]

  // w(d) on ln(d / 1 m) = table_start + k*table_step, k = 0..size-1
  double table_start, table_step, table_inv_step;
  std::vector<double> table;
};

// Kernel for the peak local rate at deflector offset s (the boss point nearest the jet axis).
ErosionKernel make_erosion_kernel(const ErosionParams& p, double offset);

// Kernel for a boss point at lateral distance xi >= 0 from the jet axis (for studying the
// local rate distribution; make_erosion_kernel uses xi = max(0, |s| - boss_width/2)).
ErosionKernel make_local_erosion_kernel(const ErosionParams& p, double offset,
                                        double distance_from_axis);

// Jet quantities.
double bernoulli_velocity(const ErosionParams& p);  // sqrt(2(pi - pout)/rho) [m/s]
double jet_velocity(const ErosionParams& p);        // v = Cvel*sqrt(2(pi - pout)/rho) [m/s]
double jet_area(const ErosionParams& p);            // A_jet = Cc*w*H [m^2]
double jet_volume_flow(const ErosionParams& p);     // Q = A_jet*v [m^3/s]
// Goertler profile: psi(xi) = [erf(sigma(b - xi)/l) + erf(sigma(b + xi)/l)]/2, b = Cc*w/2.
double jet_profile(const ErosionParams& p, double distance_from_axis);

// Particle Stokes number St = tau_p*u0/L at the kernel's point (Schiller-Naumann drag at the
// slip Reynolds number rho*u0*d/mu, Newton regime Cd = 0.44 above Re = 1000).
double stokes_number(const ErosionKernel& k, double diameter);

// w(d): erosion per unit particle mass flux at the peak point, sum over the first impact and
// the rebounds of f(alpha)*|v|^b, divided by the spreading Gamma [(m/s)^b].
double erosion_weight_direct(const ErosionKernel& k, double diameter);      // exact
double erosion_weight(const ErosionKernel& k, double diameter);             // table (direct above)
double erosion_weight_at_log(const ErosionKernel& k, double log_diameter);  // the same of ln d

// Peak erosion rate [kg/(m^2 s)] from sampled particle diameters [m], each carrying an equal
// share of the particle mass flow `mass_flow` [kg/s] through the jet (Eq. 29).
double erosion_rate(const ErosionKernel& k, std::span<const double> diameters, double mass_flow);
// The same from the diameters' natural logarithms ln(d / 1 m) (stratified_mass_log_quantiles).
double erosion_rate_at_log_sizes(const ErosionKernel& k, std::span<const double> log_diameters,
                                 double mass_flow);

// The same for the whole Rosin-Rammler mass distribution: adaptive Gauss-Kronrod of
// w(d) * mass density over d from the cut-off (the exact weight, not the table).
double erosion_rate_quadrature(const ErosionKernel& k, const RosinRammler& rr, double mass_flow);

// Particle mass flow through the jet [kg/s] for a number concentration `count_per_m3` of
// particles larger than p.count_reference_size: the Rosin-Rammler shape gives their mean
// volume (number weighting above d_ref) and the mass share above d_ref, so
//   mdot = rho_p * Q * N(>d_ref) * E_number[pi d^3/6 | d > d_ref] / Y(d_ref).
// Exactly linear in the concentration.
double particle_mass_flow(const ErosionParams& p, double count_per_m3);

// The same for a GJB420B class (Table 2 count above d_ref; doubling per class as the table).
double particle_mass_flow(const ErosionParams& p, GjbClass c);

// The factors of particle_mass_flow that do not depend on the concentration (one incomplete
// gamma function; compute once per parameter set and scale per class):
//   mdot = density_flow * count * mean_volume / mass_share (same bits as particle_mass_flow).
struct ParticleMassFlowFactors {
  double density_flow;       // rho_p * Q [kg/m³ · m³/s]
  double mean_volume;        // E_number[pi d^3/6 | d > d_ref] [m^3]
  double mass_share;         // Y(d_ref) [-]
  std::size_t count_column;  // index of d_ref in kGjbSizes
};
ParticleMassFlowFactors particle_mass_flow_factors(const ErosionParams& p);
double particle_mass_flow(const ParticleMassFlowFactors& f, double count_per_m3);
double particle_mass_flow(const ParticleMassFlowFactors& f, GjbClass c);

// C that makes class c at `offset` give `target_rate` [kg/(m^2 s)] (quadrature path). The rate
// is proportional to C, so this is one evaluation.
double calibrate_erosion_coefficient(const ErosionParams& p, GjbClass c, double offset,
                                     double target_rate);

}  // namespace servolife
