#pragma once
// Deterministic life of the valve per contamination class and along a trajectory (paper
// Sec. 5.3, Table 3; spec section 8). Composes the models: clamping force (Eqs. 33-48) ->
// critical pressure gain (Eq. 49, static path) -> critical erosion length (gain model,
// Eqs. 30-32 or the calibrated curve, scaled to kp0) -> erosion life (Eq. 50) and the
// sticking check (Eqs. 53-54). A pure function of plain parameters.
#include <vector>

#include "distributions/modified_lognormal.hpp"
#include "models/clamping.hpp"
#include "models/clamping_params.hpp"
#include "models/erosion.hpp"
#include "models/life.hpp"
#include "models/pilot_gain.hpp"
#include "models/trajectory.hpp"
#include "models/valve_params.hpp"

namespace servolife {

struct DegradationModel {
  ValveParams valve;  // healthy valve (valve.Ff1 is the clean-oil clamping friction)
  Demand demand;
  FailureCriteria criteria;
  ClampingParams clamping;
  ModifiedLognormal clamping_particles;
  ErosionParams erosion;
  PilotGainModel gain;
  double erosion_time_per_flight;  // T0: commanded time per flight [s] (Fig. 24: 20 min)
  double static_time;              // longest static phase [s] (Fig. 24: 100 min)
  double max_friction;             // Fmax of Eq. 54 [N]
  double wear_density;             // rho of Eq. 50 [kg/m³]
};

// Table 3's row for one class.
struct ClassLevel {
  int class_code;
  double particles_per_m3;         // N(>1 µm) of the class (Table 2) [1/m³]
  double sticking_force;           // Ff1 = k*F (Eqs. 47-48) [N]
  double critical_pressure_gain;   // kp_crit(Ff1) (Eq. 49) [Pa/m]
  double critical_erosion_length;  // Le,crit: gain model scaled to kp0 at kp_crit [m] (0: failed
                                   // when new; valve_critical_erosion_length)
  double erosion_rate;             // E_i: peak boss erosion rate (Eq. 29) [kg/(m²·s)]
  double erosion_per_flight;       // T0*E_i/rho [m]
  double erosion_life;             // Eq. 50 at this class alone [flights]
  bool sticks;                     // Ff1 > Fmax (Eq. 54)
  double life;                     // 0 if it sticks, else the erosion life [flights]
  FailureMode limiting_mode;
};

ClassLevel evaluate_class_level(const DegradationModel& m, int class_code);

// Wear depth per flight T0*E/rho of Eq. 50 at a peak erosion rate E [kg/(m²·s)] -> [m].
double wear_per_flight(const DegradationModel& m, double erosion_rate);

// Service life along a deterministic trajectory (progressive or list): the walk of
// models/life.hpp with each interval's class level.
ServiceLife deterministic_service_life(const DegradationModel& m, const TrajectoryParams& t);

// Particles per m³ larger than 1 µm for a GJB420B class (Table 2, per 100 mL * 1e4).
double class_particles_per_m3(int class_code);

}  // namespace servolife
