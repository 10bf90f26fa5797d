// The service-life walk along a contamination trajectory (models/life.hpp, models/trajectory.hpp).
// Expected values are worked by hand from Eq. 50 and the spec's reading of Eqs. 50-54.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <vector>

#include "models/life.hpp"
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
  CHECK(life.mode == LimitingMode::erosion);
  CHECK_FALSE(life.censored);
  CHECK(life.flights == Approx(0.0515e-3 / epf).epsilon(1e-12));
  CHECK(life.erosion_length == Approx(0.0515e-3).epsilon(1e-12));
}

TEST_CASE("horizon censors a long life", "[life]") {
  const auto life = walk_service_life(1000.0, 5000.0, [&](std::uint64_t) {
    return IntervalConditions{3, 1e-12, 1e-3, kInf};
  });
  CHECK(life.censored);
  CHECK(life.mode == LimitingMode::none);
  CHECK(life.flights == 5000.0);
  CHECK(life.erosion_length == Approx(5e-9));
}

TEST_CASE("sticking in an interval ends the life at that flight", "[life]") {
  // Interval 0 clean; in interval 1 the spool sticks in its 1st flight -> 1000 flights survived.
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t j) {
    return IntervalConditions{static_cast<int>(j), 1e-12, 1e-3, j == 0 ? kInf : 1.0};
  });
  CHECK(life.mode == LimitingMode::clamping);
  CHECK(life.flights == 1000.0);
  CHECK(life.failure_class == 1);
}

TEST_CASE("a dirtier class can fail a worn valve at the class change", "[life]") {
  // 1000 flights at 1e-8 m/flight = 1e-5 m of wear; the next class's critical length is 5e-6 m.
  const auto life = walk_service_life(1000.0, 1e6, [&](std::uint64_t j) {
    return IntervalConditions{static_cast<int>(j), 1e-8, j == 0 ? 1e-4 : 5e-6, kInf};
  });
  CHECK(life.flights == 1000.0);
  CHECK(life.mode == LimitingMode::erosion);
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
  TrajectoryParams t;
  t.kind = TrajectoryKind::markov;
  t.p_up = 0.3;
  t.p_down = 0.1;
  t.min_class = 5;
  t.max_class = 8;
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
  CHECK(life.mode == LimitingMode::clamping);
}
