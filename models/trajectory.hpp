#pragma once
// The contamination trajectory: which cleanliness class the oil is at in each maintenance
// interval of M flights (spec reading of Eqs. 50-52). Deterministic sequences are a pure
// function of the interval index; the Markov chain takes the caller's uniform draw.
#include <cstdint>
#include <vector>

namespace servolife {

enum class TrajectoryKind {
  progressive,  // class_j = min(start + j*step, max_class), reset to reset_class by maintenance
  list,         // explicit class per interval; the last one holds afterwards
  markov,       // per interval: up one class w.p. p_up, down one w.p. p_down, bounded
};

struct TrajectoryParams {
  TrajectoryKind kind = TrajectoryKind::progressive;
  double flights_per_interval = 1000.0;  // M [flights]
  double horizon = 1.0e6;                // flights simulated before a life is censored
  int start_class = 7;
  // progressive
  int step = 1;         // classes gained per interval
  int max_class = 12;   // the class never exceeds this
  int reset_every = 0;  // maintenance restores the oil every this many intervals (0: never)
  int reset_class = 7;  // class after a maintenance reset
  // list
  std::vector<int> classes;
  // markov
  double p_up = 0.0;
  double p_down = 0.0;
  int min_class = -2;
};

// Class of interval j for the deterministic kinds (progressive, list).
int class_at(const TrajectoryParams& t, std::uint64_t j);

// One Markov step from `current` given a uniform u in [0, 1) (markov kind; also honours
// reset_every through `j`, the index of the interval being entered).
int markov_next_class(const TrajectoryParams& t, int current, std::uint64_t j, double u);

// One step of the trajectory: the class of interval j given `previous`, the class of interval
// j - 1 (start_class for j = 0). A Markov move (j >= 1) takes one uniform in (0, 1) from
// `uniform()`, called only then; the deterministic kinds draw nothing.
template <class Uniform>
int trajectory_class(const TrajectoryParams& t, int previous, std::uint64_t j, Uniform&& uniform) {
  if (t.kind != TrajectoryKind::markov) return class_at(t, j);
  return j == 0 ? t.start_class : markov_next_class(t, previous, j, uniform());
}

}  // namespace servolife
