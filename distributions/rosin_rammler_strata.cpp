#include "distributions/rosin_rammler_strata.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <numbers>

#include <boost/math/tools/rational.hpp>

namespace servolife {

double reduced_log_quantile(double u) {
  assert(u > 0.0 && u < 1.0);
  // ln(1 - u) by Kahan's log1p: with w = 1 - u rounded, ln(1 - u) = ln(w) (-u) / (w - 1), and
  // -u to double precision where w rounds to 1 (u < 2^-54: a stratified u = (k + U)/n of the
  // first stratum goes down to 2^-33/n).
  const double w = 1.0 - u;
  const double minus_log1m = w == 1.0 ? u : -std::log(w) * u / (1.0 - w);
  return std::log(minus_log1m);
}

double stratum_reduced_log_quantile(std::uint32_t k, std::uint32_t n, double xi) {
  assert(k < n && xi > 0.0 && xi < 1.0);
  // In the upper half from 1 - u = (n - k - xi)/n, which is exact to rounding there, where
  // 1 - (k + xi)/n would carry the rounding of u (relative 2^-53/(1 - u)).
  if (2 * k < n) return reduced_log_quantile((k + xi) / n);
  return std::log(-std::log(((n - k) - xi) / n));
}

namespace {

constexpr std::uint32_t kMaxPieces = 1u << 10;  // per stratum; N = 3 needs 64
constexpr int kCheckPoints = 33;                // per piece, equispaced in t, ends included

// The jitter of piece p of P at t in [-1, 1]: p/P + (t + 1)/(2P).
double piece_jitter(std::uint32_t p, std::uint32_t pieces, double t) {
  return (p + 0.5 * (t + 1.0)) / pieces;
}

// Interpolant of r on piece p of P of stratum k at the M first-kind Chebyshev points
// x_i = cos(pi (i + 1/2)/M): c_j = (2/M) sum_i r(x_i) cos(pi j (i + 1/2)/M), so that
// r = c_0/2 + sum_j c_j T_j(t), returned as monomial coefficients in t (T_0 = 1, T_1 = t,
// T_j+1 = 2t T_j - T_j-1; |c_j| falls to ~1e-13 by j = 7, so the conversion loses nothing).
template <std::size_t M>
std::array<double, M> interpolate_piece(std::uint32_t k, std::uint32_t n, std::uint32_t p,
                                        std::uint32_t pieces) {
  constexpr int kM = static_cast<int>(M);
  const auto angle = [](int j, int i) { return std::numbers::pi * j * (i + 0.5) / kM; };
  std::array<double, M> value{};
  for (int i = 0; i < kM; ++i) {
    value[i] = stratum_reduced_log_quantile(k, n, piece_jitter(p, pieces, std::cos(angle(1, i))));
  }
  std::array<double, M> monomial{};
  std::array<double, M> t_prev{}, t_cur{};  // monomial coefficients of T_j-1 and T_j
  t_cur[0] = 1.0;
  for (int j = 0; j < kM; ++j) {
    double c = 0.0;
    for (int i = 0; i < kM; ++i) c += value[i] * std::cos(angle(j, i));
    c *= (j == 0 ? 1.0 : 2.0) / kM;
    for (std::size_t m = 0; m < M; ++m) monomial[m] += c * t_cur[m];
    std::array<double, M> t_next{};  // T_j+1 = 2t T_j - T_j-1 (T_1 = t)
    for (std::size_t m = 0; m + 1 < M; ++m) t_next[m + 1] = (j == 0 ? 1.0 : 2.0) * t_cur[m];
    for (std::size_t m = 0; m < M; ++m) t_next[m] -= j == 0 ? 0.0 : t_prev[m];
    t_prev = t_cur;
    t_cur = t_next;
  }
  return monomial;
}

template <std::size_t M>
double evaluate_piece(const double (&a)[M], double t) {
  return boost::math::tools::evaluate_polynomial(a, t);
}

template <std::size_t M>
double piece_error(const double (&a)[M], std::uint32_t k, std::uint32_t n, std::uint32_t p,
                   std::uint32_t pieces) {
  double worst = 0.0;
  for (int m = 0; m < kCheckPoints; ++m) {
    const double t = -1.0 + 2.0 * m / (kCheckPoints - 1);
    const double xi = piece_jitter(p, pieces, t);
    if (!(xi > 0.0 && xi < 1.0)) continue;
    worst =
        std::max(worst, std::abs(evaluate_piece(a, t) - stratum_reduced_log_quantile(k, n, xi)));
  }
  return worst;
}

}  // namespace

StratifiedReducedLogQuantile::StratifiedReducedLogQuantile(std::uint32_t strata)
    : strata_(strata), layout_(strata, Stratum{0, 0}) {
  assert(strata >= 1);
  for (std::uint32_t k = 1; k + 1 < strata; ++k) {
    for (std::uint32_t count = 1;; count *= 2) {
      assert(count <= kMaxPieces);
      std::vector<Piece> fit(count);
      double worst = 0.0;
      for (std::uint32_t p = 0; p < count; ++p) {
        const auto a = interpolate_piece<kTerms>(k, strata, p, count);
        std::copy(a.begin(), a.end(), fit[p].a);
        worst = std::max(worst, piece_error(fit[p].a, k, strata, p, count));
      }
      if (worst <= kTolerance || count == kMaxPieces) {
        layout_[k] = Stratum{static_cast<std::uint32_t>(pieces_.size()), count};
        pieces_.insert(pieces_.end(), fit.begin(), fit.end());
        max_error_ = std::max(max_error_, worst);
        break;
      }
    }
  }
}

double StratifiedReducedLogQuantile::operator()(std::uint32_t k, double xi) const {
  assert(k < strata_ && xi > 0.0 && xi < 1.0);
  const Stratum s = layout_[k];
  if (s.piece_count == 0) return stratum_reduced_log_quantile(k, strata_, xi);
  const double x = xi * s.piece_count;
  const auto p = std::min(static_cast<std::uint32_t>(x), s.piece_count - 1);
  const double t = 2.0 * (x - p) - 1.0;
  return evaluate_piece(pieces_[s.first_piece + p].a, t);
}

void stratified_mass_log_quantiles(const RosinRammler& rr,
                                   const StratifiedReducedLogQuantile& table,
                                   std::span<const double> jitter, std::span<double> log_d) {
  assert(jitter.size() == log_d.size() && jitter.size() == table.strata());
  assert(rr.characteristic_diameter > 0.0 && rr.spread > 0.0);
  const double log_mean = std::log(rr.characteristic_diameter);
  const double inv_spread = 1.0 / rr.spread;
  const auto n = static_cast<std::uint32_t>(jitter.size());
  for (std::uint32_t k = 0; k < n; ++k) log_d[k] = log_mean + table(k, jitter[k]) * inv_spread;
}

}  // namespace servolife
