#pragma once
// Clamping of the spool by trapped particles (paper Sec. 5.2, Eqs. 33-48; spec section 7).
// Pure functions of ClampingParams; no RNG, no globals, no config. SI throughout.
//
// Angle convention: θ from the narrowest gap, h_θ = h - e1·cos θ, θ in (0, π) by symmetry.
// Eq. 43's Fd [N·rad] integrates over θ with no 1/π and Eq. 47 is used as printed (k, Eq. 48,
// is calibrated against it), so a trapped particle's share of Ff1 = k·F is 2π·k·F(θ) and the
// compound-Poisson mean equals k·F exactly (docs/methods.md "Clamping of the spool"). Why the
// paper's Figs. 21-23 and Table 3 cannot all be matched, and what the baseline keeps:
// docs/methods.md "Reconciling the clamping figures".
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "distributions/modified_lognormal.hpp"
#include "models/clamping_params.hpp"

namespace servolife {

// Zone boundaries of a particle of diameter d [rad], 0 <= θ1 <= θ2 <= θ3 <= π (Eqs. 35-36).
// No action on (0, θ1) and (θ3, π); crushing on (θ1, θ2); deformation on (θ2, θ3).
struct ZoneAngles {
  double theta1;
  double theta2;
  double theta3;
};

// h_θ = h - e1·cos θ: local radial gap [m].
double local_gap(const ClampingParams& p, double theta);

// s = σ(HB1 + HB2)/(2·HB1·HB2) = (δ1max + δ2max)/ddx: total crushing strain (Eqs. 34, 36) [-].
double crushing_strain(const ClampingParams& p);

// Sensitive window h - e1 < d < K(h + e1) [m]: outside it Fd = 0 exactly.
double sensitive_diameter_min(const ClampingParams& p);
double sensitive_diameter_max(const ClampingParams& p);

// Eqs. 35-36, arccos arguments clamped to [-1, 1]; θ2 clamped into [θ1, θ3].
ZoneAngles clamping_zone_angles(const ClampingParams& p, double d);

// F1 (Eqs. 37-38): crushing-zone force, σ·π·ddx²/4 with ddx = h_θ/(1 - s) [N].
double crushing_force(const ClampingParams& p, double theta);

// F2 (Eq. 39, spec reading): deformation-zone force [N],
// π·d^½·(d - h_θ)^{3/2}·(HB1·HB2)^{3/2} / ((2σ)^½·(HB1 + HB2)^{3/2}); 0 where h_θ >= d.
double deformation_force(const ClampingParams& p, double d, double theta);

// Force of a particle of diameter d at θ: F1 on [θ1, θ2), F2 on [θ2, θ3], 0 elsewhere [N].
double particle_force(const ClampingParams& p, double d, double theta);

// Pd (Eq. 40): (h_θ - d/K)/(d - d/K) on [θ1, θ3], 0 elsewhere [-].
double interception_probability(const ClampingParams& p, double d, double theta);

// P = ε·Pd (Eq. 41) [-].
double actual_interception_probability(const ClampingParams& p, double d, double theta);

// Fd (Eq. 43) = ∫θ1..θ2 F1·P dθ + ∫θ2..θ3 F2·P dθ [N·rad], Gauss-Kronrod in θ.
double per_particle_force(const ClampingParams& p, double d);

// {∫P, ∫F·P, ∫F²·P, ∫F³·P} dθ over (θ1, θ3) [N^k·rad] by a fixed 10-point Gauss-Legendre rule
// on each zone: the angular moments of one sampled particle diameter, whose
// first two agree with trapping_integral and per_particle_force to ~1e-6.
std::array<double, 4> angular_moments(const ClampingParams& p, double d);

// Eq. 47's sum over the counting grid, Σ_bins (number of particles in the bin) × (the bin's
// angular moments), accumulated run by run over particles in stratum order: consecutive
// particles of one bin are counted and the run's count times the bin's moments is added when
// the bin changes (moments(bin) is called once per run). The engine and the serial reference
// both sum this way, so their sums are the same bits however the engine finds the counts.
class GridMomentRuns {
 public:
  template <class Moments>
  void add(std::size_t bin, double count, Moments&& moments) {
    if (bin != bin_) {
      flush(moments);
      bin_ = bin;
    }
    count_ += count;
  }
  template <class Moments>
  std::array<double, 4> finish(Moments&& moments) {
    flush(moments);
    return sum_;
  }

 private:
  template <class Moments>
  void flush(Moments& moments) {
    if (count_ > 0.0) {
      const std::array<double, 4>& m = moments(bin_);
      for (int i = 0; i < 4; ++i) sum_[i] += count_ * m[i];
    }
    count_ = 0.0;
  }
  std::size_t bin_ = 0;
  double count_ = 0.0;
  std::array<double, 4> sum_{};
};

// Eqs. 40-43 summed over n clamping particles stratified in the modified lognormal: particle k
// at d = quantile(dist, (k + jitter(k))/n), jitter(k) in (0, 1) called once per k, in order. On
// the counting grid (Eq. 47) a particle counts in its bin unless the bin's diameter is >= d_max
// (GridMomentRuns, bin_moments(bin) the bin's angular moments); in the continuous sum a
// particle below d_max adds its angular_moments (larger ones never enter the clearance). The
// sum, not yet divided by n·π.
template <class Jitter, class BinMoments>
std::array<double, 4> stratified_moment_sum(const ClampingParams& p, const ModifiedLognormal& dist,
                                            std::uint32_t n, Jitter&& jitter,
                                            BinMoments&& bin_moments) {
  const bool grid = p.diameter_sum == DiameterSum::grid;
  const double d_max = sensitive_diameter_max(p);
  GridMomentRuns runs;
  std::array<double, 4> s{};
  for (std::uint32_t k = 0; k < n; ++k) {
    const double d = quantile(dist, (k + jitter(k)) / n);
    if (grid) {
      const auto bin = static_cast<std::size_t>(std::floor((d - dist.d_ref) / p.diameter_step));
      if (dist.d_ref + static_cast<double>(bin) * p.diameter_step >= d_max) continue;
      runs.add(bin, 1.0, bin_moments);
    } else if (d < d_max) {
      const std::array<double, 4> m = angular_moments(p, d);
      for (int i = 0; i < 4; ++i) s[i] += m[i];
    }
  }
  return grid ? runs.finish(bin_moments) : s;
}
// ∫θ1..θ3 P dθ [rad] (closed form of Eq. 41's integral): the trapping probability of an entering
// particle of diameter d is this over π.
double trapping_integral(const ClampingParams& p, double d);

// θ with ∫θ1..θ P dφ = u·∫θ1..θ3 P dφ, u in [0, 1]: the angle of a trapped particle (density
// ∝ Pd on [θ1, θ3]) from a uniform u. Requires trapping_integral(p, d) > 0.
double trapped_angle_quantile(const ClampingParams& p, double d, double u);

// Per-geometry precomputation: the diameters of the sum and their θ integrals. Build once per
// (geometry, materials, flow) and reuse it for every class and static time.
struct ClampingTable {
  DiameterSum kind = DiameterSum::grid;
  double step = 0.0;                // Δd of the grid [m]
  std::vector<double> diameter;     // d_j [m]
  std::vector<double> node_weight;  // continuous: quadrature weight in d [m]; grid: empty
  std::vector<double> Fd;           // Eq. 43 at d_j [N·rad]
  std::vector<double> Fd_square;    // ∫ F²·P dθ at d_j [N²·rad]
  std::vector<double> trap;         // ∫ P dθ at d_j [rad]
};

// Grid: d_j = d_ref + j·Δd strictly inside the sensitive window (d_ref = 1 µm, the reference
// size of the modified lognormal). Continuous: 10-point Gauss-Legendre nodes on each piece of
// the window between the diameters where a zone angle reaches 0 or π.
ClampingTable make_clamping_table(const ClampingParams& p, double d_ref = 1e-6);

// Number fraction of the class in each entry [-]: grid F(d_j + Δd) - F(d_j) (Eq. 47);
// continuous pdf(d_j)·node_weight_j.
std::vector<double> diameter_fractions(const ClampingTable& table, const ModifiedLognormal& m);

// One term of Eq. 47: 2·Fd(d)·Nn·Qt·[F(d + Δd) - F(d)] [N].
double diameter_term(const ClampingParams& p, const ModifiedLognormal& m, double d,
                     double particles_per_m3, double leaked_volume);

// Qt of the class over a static time (Eqs. 45-46) [m³].
double class_leaked_volume(const ClampingParams& p, const ModifiedLognormal& m,
                           double particles_per_m3, double static_time);

// F (Eq. 47) = Σ 2·Fd·Nn·Qt·ΔF [N] for a class with particles_per_m3 (Nn = Ni, particles larger
// than d_ref per m³) and a static time [s]. Friction Ff1 = clamping_friction(p, F).
double clamping_force(const ClampingParams& p, const ClampingTable& table,
                      const ModifiedLognormal& m, double particles_per_m3, double static_time);
// Same, building the table (p.diameter_sum) on the fly.
double clamping_force(const ClampingParams& p, const ModifiedLognormal& m, double particles_per_m3,
                      double static_time);

// Continuous Eq. 47 by nested adaptive Gauss-Kronrod (d outside, θ inside): a slow reference
// for the tabulated continuous sum and for Monte-Carlo estimates [N].
double clamping_force_continuous_reference(const ClampingParams& p, const ModifiedLognormal& m,
                                           double particles_per_m3, double static_time);

// Ff1 = k·F (Eq. 48) [N].
double clamping_friction(const ClampingParams& p, double clamping_force);

// Static-phase clamping as a compound-Poisson sum: the number of trapped particles is
// Poisson(expected_trapped); a trapped particle has diameter d_j with `probability`[j] and
// angle θ from trapped_angle_quantile; its friction is trapped_particle_friction(p, d, θ).
struct ClampingPhaseModel {
  double expected_trapped = 0.0;      // Λ = Nn·Qt·Σ ΔF_j·trap_j/π [-]
  double friction_per_newton = 0.0;   // 2π·k: friction per newton of a trapped particle's F [-]
  std::vector<double> diameter;       // d_j [m]
  std::vector<double> probability;    // share of trapped particles with d_j [-] (sums to 1)
  std::vector<double> mean_friction;  // E[f | d_j] = 2πk·Fd_j/trap_j [N]
  std::vector<double> mean_square_friction;  // E[f² | d_j] [N²]

  double mean() const;      // Λ·Σ p_j·E[f|d_j] = k·F (Eqs. 47-48) [N]
  double variance() const;  // Λ·Σ p_j·E[f²|d_j] [N²]
};

ClampingPhaseModel clamping_phase_model(const ClampingParams& p, const ClampingTable& table,
                                        const ModifiedLognormal& m, double particles_per_m3,
                                        double static_time);

// Friction of one trapped particle of diameter d at angle θ: 2π·k·F(θ) [N].
double trapped_particle_friction(const ClampingParams& p, double d, double theta);

}  // namespace servolife
