// The service-life walk along a contamination trajectory (models/life.hpp, models/trajectory.hpp)
// and the first sticking flight (models/sticking.hpp).
// Expected values are worked by hand from Eq. 50 and the spec's reading of Eqs. 50-54.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

#include "models/failure_mode.hpp"
#include "models/life.hpp"
#include "models/sticking.hpp"
#include "models/trajectory.hpp"

using namespace servolife;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Paper Table 3 / spec section 8: Le,crit [m] and erosion per flight T0*E/rho [m] by class.
constexpr double kT0 = 1200.0, kRho = 1070.0;
double per_flight(double rate) {
  return kT0 * rate / kRho;
}
// class_at(t, j) at each interval j.
std::vector<int> classes_at(const TrajectoryParams& t, std::initializer_list<std::uint64_t> js) {
  std::vector<int> classes;
  for (std::uint64_t j : js) classes.push_back(class_at(t, j));
  return classes;
}
// A Markov trajectory between min_class and max_class.
TrajectoryParams markov(double p_up, double p_down, int min_class, int max_class) {
  TrajectoryParams t;
  t.kind = TrajectoryKind::markov;
  t.p_up = p_up;
  t.p_down = p_down;
  t.min_class = min_class;
  t.max_class = max_class;
  return t;
}
}  // namespace

TEST_CASE("single-class erosion life is Eq. 50", "[life]") {
  // Table 3, class 7: Le = 0.0515 mm, E = 4.6e-9 kg/(m²·s) -> 9982 flights (paper), 9982.7 exact.
  CHECK(single_class_erosion_life(0.0515e-3, per_flight(4.6e-9)) == Approx(9982.7).epsilon(1e-4));
  CHECK(single_class_erosion_life(0.0, 1e-9) == 0.0);
  CHECK(std::isinf(single_class_erosion_life(1e-5, 0.0)));
}

TEST_CASE("constant class walk equals the single-class life", "[life]") {
  const double epf = per_flight(4.6e-9);
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t) {
    return IntervalConditions{7, epf, 0.0515e-3, kInf};
  });
  CHECK(life.mode == FailureMode::erosion);
  CHECK_FALSE(life.censored);
  CHECK(life.flights == Approx(0.0515e-3 / epf).epsilon(1e-12));
  CHECK(life.erosion_length == Approx(0.0515e-3).epsilon(1e-12));
}

TEST_CASE("horizon censors a long life", "[life]") {
  const auto life = walk_service_life(1000.0, 5000.0, [&](std::uint64_t) {
    return IntervalConditions{3, 1e-12, 1e-3, kInf};
  });
  CHECK(life.censored);
  CHECK(life.mode == FailureMode::none);
  CHECK(life.flights == 5000.0);
  CHECK(life.erosion_length == Approx(5e-9));
}

TEST_CASE("sticking in an interval ends the life at that flight", "[life]") {
  // Interval 0 clean; in interval 1 the spool sticks in its 1st flight -> 1000 flights survived.
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t j) {
    return IntervalConditions{static_cast<int>(j), 1e-12, 1e-3, j == 0 ? kInf : 1.0};
  });
  CHECK(life.mode == FailureMode::clamping);
  CHECK(life.flights == 1000.0);
  CHECK(life.failure_class == 1);
}

TEST_CASE("a dirtier class can fail a worn valve at the class change", "[life]") {
  // 1000 flights at 1e-8 m/flight = 1e-5 m of wear; the next class's critical length is 5e-6 m.
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t j) {
    return IntervalConditions{static_cast<int>(j), 1e-8, j == 0 ? 1e-4 : 5e-6, kInf};
  });
  CHECK(life.flights == 1000.0);
  CHECK(life.mode == FailureMode::erosion);
  CHECK(life.failure_class == 1);
}

TEST_CASE("progressive trajectory with cap and reset", "[trajectory]") {
  TrajectoryParams t;
  t.kind = TrajectoryKind::progressive;
  t.start_class = 2;
  t.max_class = 8;
  CHECK(classes_at(t, {0, 5, 6, 60}) == std::vector<int>{2, 7, 8, 8});
  t.reset_every = 3;
  t.reset_class = 4;
  // intervals 0,1,2 -> 2,3,4; then maintenance: 4,5,6; 4,5,6 ...
  CHECK(classes_at(t, {2, 3, 5, 6}) == std::vector<int>{4, 4, 6, 4});
}

TEST_CASE("list trajectory holds its last class", "[trajectory]") {
  TrajectoryParams t;
  t.kind = TrajectoryKind::list;
  t.classes = {6, 7, 8};
  CHECK(classes_at(t, {0, 2, 99}) == std::vector<int>{6, 8, 8});
}

TEST_CASE("Markov step respects probabilities, bounds and resets", "[trajectory]") {
  TrajectoryParams t = markov(0.3, 0.1, 5, 8);
  CHECK(markov_next_class(t, 6, 1, 0.29) == 7);
  CHECK(markov_next_class(t, 6, 1, 0.35) == 5);
  CHECK(markov_next_class(t, 6, 1, 0.5) == 6);
  CHECK(markov_next_class(t, 8, 1, 0.0) == 8);
  CHECK(markov_next_class(t, 5, 1, 0.35) == 5);
  t.reset_every = 4;
  t.reset_class = 5;
  CHECK(markov_next_class(t, 8, 4, 0.0) == 5);
}

TEST_CASE("a class whose friction alone fails the valve is a clamping failure", "[life]") {
  // Le,crit = 0 at the second class: the valve fails on entering it, by friction (Eq. 49).
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t j) {
    return IntervalConditions{static_cast<int>(j), 1e-9, j == 0 ? 1e-3 : 0.0, kInf};
  });
  CHECK(life.flights == 1000.0);
  CHECK(life.mode == FailureMode::clamping);
}

TEST_CASE("the first sticking flight is geometric in p", "[life][sticking]") {
  // p <= 0: never; p >= 1: the first flight of the interval.
  CHECK(std::isinf(first_sticking_flight(0.0, 0.5)));
  CHECK(std::isinf(first_sticking_flight(-0.1, 0.5)));
  CHECK(first_sticking_flight(1.0, 0.5) == 1.0);
  CHECK(first_sticking_flight(1.5, 1e-300) == 1.0);
  // p = 1/4: u in (3/4, 1) sticks in flight 1 (probability p), u = 0.7 in flight 2
  // (ln 0.7 / ln 0.75 = 1.24), u = 0.5 in flight 3 (2.41).
  CHECK(first_sticking_flight(0.25, 0.9) == 1.0);
  CHECK(first_sticking_flight(0.25, 0.7) == 2.0);
  CHECK(first_sticking_flight(0.25, 0.5) == 3.0);
  // The precomputed-log form is the same function.
  CHECK(first_sticking_flight(0.01, std::log1p(-0.01), 0.3) == first_sticking_flight(0.01, 0.3));
  // Over uniforms on a midpoint grid the mean is the geometric mean 1/p and
  // P(first > n) = (1 - p)^n.
  for (const double p : {0.5, 0.05, 0.002}) {
    constexpr int kN = 200000;
    double sum = 0.0;
    int beyond = 0;
    const int n = static_cast<int>(std::ceil(0.7 / p));
    for (int k = 0; k < kN; ++k) {
      const double f = first_sticking_flight(p, (k + 0.5) / kN);
      sum += f;
      beyond += f > n;
    }
    INFO("p = " << p);
    CHECK(sum / kN == Approx(1.0 / p).epsilon(2e-3));
    CHECK(static_cast<double>(beyond) / kN == Approx(std::pow(1.0 - p, n)).epsilon(1e-3));
  }
}

TEST_CASE("a Markov trajectory step follows its transition matrix", "[trajectory]") {
  // p_up = 0.3, p_down = 0.2 between classes 5 and 8: from 6 the row (5, 6, 7) is
  // (0.2, 0.5, 0.3); from the bounds the blocked move stays.
  TrajectoryParams t = markov(0.3, 0.2, 5, 8);
  t.start_class = 6;
  constexpr int kN = 100000;
  for (const int from : {5, 6, 8}) {
    std::array<int, 13> to{};
    for (int k = 0; k < kN; ++k) {
      const double u = (k + 0.5) / kN;
      ++to[static_cast<std::size_t>(trajectory_class(t, from, 1, [&] { return u; }))];
    }
    const auto share = [&](int c) {
      return static_cast<double>(to[static_cast<std::size_t>(c)]) / kN;
    };
    INFO("from " << from);
    if (from == 6) {
      CHECK(share(5) == Approx(0.2).margin(1e-4));
      CHECK(share(6) == Approx(0.5).margin(1e-4));
      CHECK(share(7) == Approx(0.3).margin(1e-4));
    } else if (from == 5) {
      CHECK(share(5) == Approx(0.7).margin(1e-4));  // stay 0.5 + blocked down 0.2
      CHECK(share(6) == Approx(0.3).margin(1e-4));
    } else {
      CHECK(share(8) == Approx(0.8).margin(1e-4));  // stay 0.5 + blocked up 0.3
      CHECK(share(7) == Approx(0.2).margin(1e-4));
    }
  }
}

TEST_CASE("the trajectory step draws a uniform only for a Markov move", "[trajectory]") {
  TrajectoryParams t = markov(1.0, 0.0, -2, 12);
  t.start_class = 6;
  int draws = 0;
  const auto u = [&] {
    ++draws;
    return 0.5;
  };
  CHECK(trajectory_class(t, 9, 0, u) == 6);  // interval 0: the start class, no draw
  CHECK(draws == 0);
  CHECK(trajectory_class(t, 6, 1, u) == 7);
  CHECK(draws == 1);
  t.kind = TrajectoryKind::progressive;  // 6, 7, 8, ...
  CHECK(trajectory_class(t, 0, 2, u) == 8);
  CHECK(draws == 1);
  // The walk sees interval j at class_at(t, j) and ends at the first sticking flight.
  std::vector<int> seen;
  const ServiceLife life = walk_trajectory(t, u, [&](int code) {
    seen.push_back(code);
    return IntervalConditions{code, 0.0, 1.0, code == 9 ? 10.0 : kInf};
  });
  CHECK(seen == std::vector<int>{6, 7, 8, 9});
  CHECK(life.flights == 3 * 1000.0 + 9.0);
  CHECK(life.mode == FailureMode::clamping);
  CHECK(draws == 1);
}

TEST_CASE("the translated-gamma tail bound is above the tail", "[sticking]") {
  // Gamma-shaped (skewed), symmetric (normal branch) and degenerate sums; the bound must hold
  // everywhere the engine uses it to skip p_stick.
  for (const double third : {0.0, 1e-3, 0.5, 5.0}) {
    for (double x = -5.0; x <= 30.0; x += 0.25) {
      const double tail = compound_poisson_tail(4.0, 2.0, third, x);
      INFO("k3 = " << third << " x = " << x);
      CHECK(compound_poisson_tail_bound(4.0, 2.0, third, x) >= tail);
      CHECK(tail >= 0.0);
      CHECK(tail <= 1.0);
    }
  }
  CHECK(compound_poisson_tail(3.0, 0.0, 0.0, 2.0) == 1.0);  // no variance: a step at the mean
  CHECK(compound_poisson_tail(3.0, 0.0, 0.0, 4.0) == 0.0);
  CHECK(compound_poisson_tail(3.0, 1.0, 0.0, 3.0) == Approx(0.5));  // normal: half above mean
}

TEST_CASE("the failure mode's bytes and names", "[life]") {
  // Written to checkpoints and MPI messages as these bytes, and to samples.csv, summary.json
  // and the replay JSON by these names: none may change.
  CHECK(static_cast<int>(FailureMode::erosion) == 0);
  CHECK(static_cast<int>(FailureMode::clamping) == 1);
  CHECK(static_cast<int>(FailureMode::none) == 2);
  CHECK(std::string(to_string(FailureMode::erosion)) == "erosion");
  CHECK(std::string(to_string(FailureMode::clamping)) == "clamping");
  CHECK(std::string(to_string(FailureMode::none)) == "none");
}
