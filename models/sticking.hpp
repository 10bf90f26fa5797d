#pragma once
// Sticking of the spool (paper Eqs. 53-54; docs/methods.md "The static-phase friction as a
// compound-Poisson sum"): the per-flight probability that a static phase's friction exceeds
// Fmax, and the first flight of an interval in which the spool sticks. Pure functions; the
// random input is a uniform passed in.
#include <cmath>
#include <limits>

namespace servolife {

// Tail P(S > x) of a compound-Poisson sum S with mean, variance and third cumulant, by the
// translated gamma matched to them (normal when the skewness vanishes, a step at the mean
// without variance): p_stick = compound_poisson_tail(κ1, κ2, κ3, Fmax).
double compound_poisson_tail(double mean, double variance, double third_cumulant, double x);

// An upper bound of compound_poisson_tail from elementary functions on the same translated
// gamma (Chernoff for the gamma, exp(-w²) for erfc); 1 where neither applies.
double compound_poisson_tail_bound(double mean, double variance, double third_cumulant, double x);

// First flight (1-based) of an interval in which a spool with per-flight sticking probability
// p sticks: geometric, by inversion of one uniform u in (0, 1): 1 + floor(ln u / ln(1 - p)),
// with log1m_p = log1p(-p); 1 if p >= 1, +inf if p <= 0 (never).
inline double first_sticking_flight(double p, double log1m_p, double u) {
  if (!(p > 0.0)) return std::numeric_limits<double>::infinity();
  if (p >= 1.0) return 1.0;
  return 1.0 + std::floor(std::log(u) / log1m_p);
}

inline double first_sticking_flight(double p, double u) {
  return first_sticking_flight(p, std::log1p(-p), u);
}

}  // namespace servolife
