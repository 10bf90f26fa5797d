#pragma once
// Stratified Rosin-Rammler mass quantiles in ln d, the erosion sizes of a sample (Eq. 27).
// ln d = ln dbar + r(u)/n with the reduced log quantile r(u) = ln(-ln(1 - u)), which does not
// depend on the distribution's parameters. For the stratified fractions u = (k + xi)/N of N
// strata, r is tabulated once per N as a function of the jitter xi in each stratum, so that a
// sampled size costs a short polynomial instead of two logarithms.
#include <cstdint>
#include <span>
#include <vector>

#include "distributions/rosin_rammler.hpp"

namespace servolife {

// r(u) = ln(-ln(1 - u)) for u in (0, 1), Kahan's log1p where 1 - u rounds to 1.
double reduced_log_quantile(double u);

// r((k + xi)/N) for stratum k of N and xi in (0, 1), evaluated directly: in the upper half
// from 1 - u = (N - k - xi)/N, so that the rounding of u does not enter ln(1 - u).
double stratum_reduced_log_quantile(std::uint32_t k, std::uint32_t n, double xi);

// The same, tabulated. Interior strata: piecewise Chebyshev interpolants of degree 7 in xi,
// each stratum split into 1, 2, 4, ... equal pieces until the interpolant is within
// kTolerance of stratum_reduced_log_quantile at 33 points of every piece (measured at
// construction; tests/test_particle_distributions.cpp checks 2e-13 between them). Held as
// monomials in the piece's t in [-1, 1] for Boost's unrolled evaluate_polynomial. The first
// and last strata, where r has its logarithmic singularities, are evaluated directly. For
// N = 64 the table holds 110 pieces (7 kB).
class StratifiedReducedLogQuantile {
 public:
  static constexpr double kTolerance = 1e-13;  // absolute, in r (so ~kTolerance/n in ln d)
  static constexpr std::size_t kTerms = 8;     // degree 7: coefficients per piece

  explicit StratifiedReducedLogQuantile(std::uint32_t strata);

  std::uint32_t strata() const { return strata_; }
  std::size_t pieces() const { return pieces_.size(); }
  double max_error() const { return max_error_; }  // largest deviation seen at construction

  double operator()(std::uint32_t k, double xi) const;

 private:
  struct Stratum {
    std::uint32_t first_piece;
    std::uint32_t piece_count;  // a power of two
  };
  struct alignas(64) Piece {
    double a[kTerms];  // r = sum a_j t^j on the piece's t in [-1, 1]
  };
  std::uint32_t strata_;
  std::vector<Stratum> layout_;
  std::vector<Piece> pieces_;
  double max_error_ = 0.0;
};

// ln d of the stratified mass quantiles u_k = (k + jitter[k])/N, N = jitter.size() (which must
// equal table.strata()), into log_d: ln dbar + r(u_k)/n. jitter and log_d may be the same span.
void stratified_mass_log_quantiles(const RosinRammler& rr,
                                   const StratifiedReducedLogQuantile& table,
                                   std::span<const double> jitter, std::span<double> log_d);

}  // namespace servolife
