#pragma once
// Plain parameter structs of the whole-valve model (paper Eqs. 1-12, spec sections 2-4).
// All SI. Field names are the paper's symbols; the comment gives meaning, unit and equation.

namespace servolife {

// Sign convention of the flow-pressure coefficient kc in the linearised flow (Eq. 9).
enum class KcSign {
  physical,  // QL = kq*xv + kc*(Ph - Ps): flow falls as Ps rises (spec reading; default)
  printed,   // QL = kq*xv - kc*(Ph - Ps): the sign printed in the paper
};

// How the friction force Ff = Ff1 + Ff2 acts on the spool (Eq. 5).
enum class FrictionModel {
  constant,  // a constant force opposing opening, as the paper (needed for Table 3)
  coulomb,   // Ff*sgn(xv'), stuck while |net force| < Ff
};

struct ValveParams {
  // Torque motor and armature (Eqs. 1-3)
  double Kt;  // torque coefficient [N·m/A], Eq. 1
  double Km;  // electromagnetic spring stiffness [N·m/rad], Eq. 1
  double Ka;  // spring-pipe (armature) stiffness [N·m/rad], Eq. 2; Ka > Km
  double Ja;  // armature moment of inertia [kg·m²], Eq. 2
  double Ba;  // armature viscous damping [N·m·s/rad], Eq. 2
  double r;   // deflector lever arm, xf = r*theta [m], Eq. 3

  // Jet amplifier (Eq. 4)
  double kp;  // pilot pressure gain dP = kp*xf [Pa/m], Eq. 4

  // Spool (Eqs. 5-7)
  double Av;   // spool control (drive) area [m²], Eq. 5
  double Af;   // feedback area [m²], Eq. 5
  double mv;   // spool mass [kg], Eq. 5
  double Bv;   // spool viscous damping [N·s/m], Eq. 5
  double Kh;   // return-spring stiffness [N/m], Eq. 5
  double Ff1;  // contaminant clamping friction [N], Eq. 6
  double Ff2;  // hydraulic-lock friction [N], Eqs. 6-7
  FrictionModel friction = FrictionModel::constant;
  double stroke;  // spool stroke limit |xv| <= stroke [m]

  // Orifice and load (Eqs. 8, 10)
  double Cv;   // discharge coefficient [-], Eq. 8
  double W;    // area gradient (port width) [m], Eq. 8
  double x0;   // spool overlap [m], Eq. 8
  double Vt;   // brake-cavity volume [m³], Eq. 10
  double E;    // oil bulk modulus [Pa], Eq. 10
  double rho;  // oil density [kg/m³], Eq. 8
  double Ph;   // supply pressure [Pa]
  double Pr;   // return pressure [Pa]

  // Linearised flow (Eq. 9)
  double kq;  // flow gain [m²/s]
  double kc;  // flow-pressure coefficient [m³/(s·Pa)]
  KcSign kc_sign = KcSign::physical;

  double Ff() const { return Ff1 + Ff2; }  // Eq. 6
};

// The command and what it should produce.
struct Demand {
  double current;   // step command current ic [A] (60 mA)
  double pressure;  // demanded brake pressure at that current [Pa] (21 MPa)
};

// Failure criteria of Eq. 49 and the step-metric settings.
struct FailureCriteria {
  double settling_multiple;       // alpha_s: fail when ts > alpha_s * ts0 [-]
  double overshoot_max;           // beta_sigma: fail when overshoot > this [-]
  double steady_state_error_max;  // gamma_E: fail when (Pd - Ps_inf)/Pd > this [-] (signed:
                                  // an output above the demand never fails it; spec 2)
  double settling_band;           // settling band as a fraction of the final value [-]
};

// ODE integration settings (Boost.Odeint Dormand-Prince 5(4), dense output).
struct SolverSettings {
  double abs_tol;      // absolute tolerance [state units, scaled per component]
  double rel_tol;      // relative tolerance [-]
  double horizon;      // simulated time of a step response [s]
  double output_step;  // spacing of the output series [s]
};

}  // namespace servolife
