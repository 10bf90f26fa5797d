#pragma once
// Accumulation of sample results, deterministic and mergeable. A run accumulates batches in
// sample-index order in the pipeline's serial_in_order stage: the parallel stage calls the
// const summarize() on its batch (censoring, validation, batch moments, sketch bins), the
// serial stage calls merge_batch(). No atomics, no floating-point reduction whose order
// depends on threads: the result depends on (seed, plan, batch size), never on thread count.
//
// Censoring is Type I at a fixed horizon H (flights): a sample whose life is >= H, or that
// the evaluator reports as censored (it must then report life >= H), is recorded as
// censored at H. Moments are of min(life, H) (the restricted mean when anything is
// censored). Failure lives (uncensored) are stored exactly, in index order, up to a cap
// (default 2·10^6 = 16 MB + 2 MB of modes: with the sorted copy, the grouped lives and the
// streamed Kaplan–Meier of the fits, a run peaks at ~37 bytes a stored life, 74 MiB at the
// cap, tests/test_resource_bounds.cpp); past it exact storage is dropped and quantiles come from
// the sketch (bounded memory for any number of samples).
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <vector>

#include "engine/stats/quantile_sketch.hpp"
#include "models/failure_mode.hpp"

namespace servolife {

class ByteWriter;
class ByteReader;

struct SampleResult {
  double life;       // flights
  FailureMode mode;  // none iff censored
  bool censored;     // survived past the horizon
  std::int32_t
      failure_class;  // contamination class at failure (evaluator-defined), any if censored
};

// Count, mean and M2 (sum of squared deviations): Welford per value, Chan et al. to merge.
struct Moments {
  std::uint64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;

  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
  }
  void merge(const Moments& other);  // other's values come after this one's
  double variance() const;           // sample variance (n - 1), NaN if n < 2
  double standard_error() const;     // sd / sqrt(n), NaN if n < 2
  bool operator==(const Moments&) const = default;
};

// Failure lives kept exactly by default (monte_carlo.exact_storage_cap): the one place of
// the default, which the run settings and the config reader use.
inline constexpr std::uint64_t kDefaultExactStorageCap = 2'000'000;

struct AccumulatorSettings {
  double horizon = std::numeric_limits<double>::infinity();   // flights; censor cap H
  std::uint64_t exact_storage_cap = kDefaultExactStorageCap;  // failure lives kept exactly
  SketchSettings sketch{};
  bool operator==(const AccumulatorSettings&) const = default;
};

// What the parallel stage computes for one batch, so that the serial stage only adds counts
// and copies arrays (reused per token: no steady-state allocation).
struct BatchSummary {
  struct ClassCount {
    std::int32_t failure_class;
    std::array<std::uint64_t, 2> counts;  // erosion, clamping
  };
  Moments moments;
  std::array<std::uint64_t, 3> modes{};  // indexed by FailureMode
  std::vector<double> lives;             // failure lives, in index order
  std::vector<FailureMode> failure_modes;
  std::vector<std::uint32_t> bins;  // sketch bin of each failure
  std::vector<ClassCount> classes;  // in order of first appearance
  void clear();
  // Exact binary form (MPI messages); deserialize_into() reuses out's capacity and throws
  // DecodeError for malformed bytes.
  void serialize(ByteWriter& w) const;
  static void deserialize_into(ByteReader& r, BatchSummary& out);
};

class Accumulator {
 public:
  explicit Accumulator(AccumulatorSettings settings = {});

  // Parallel half, const and thread-safe: validates `results` (throws std::logic_error on an
  // evaluator contract violation: NaN or negative life, censored below the horizon, mode
  // inconsistent with censored), applies the horizon in place, summarizes into `out`.
  void summarize(std::span<SampleResult> results, BatchSummary& out) const;
  // Serial half: append a summarized batch.
  void merge_batch(const BatchSummary& summary);
  // One sample (summarize + merge), for tests and tools.
  void add(SampleResult result);
  // Append another accumulator's samples after this one's (MPI ranks, in rank order).
  // Throws std::invalid_argument if the settings differ.
  void merge(const Accumulator& other);

  const AccumulatorSettings& settings() const { return settings_; }
  double horizon() const { return settings_.horizon; }
  std::uint64_t count() const { return moments_.n; }
  std::uint64_t failures() const { return modes_[0] + modes_[1]; }
  std::uint64_t censored() const { return modes_[2]; }
  std::uint64_t mode_count(FailureMode m) const { return modes_[static_cast<std::size_t>(m)]; }
  const Moments& moments() const { return moments_; }
  // Failures per (evaluator-defined) class: {erosion, clamping} counts.
  const std::map<std::int32_t, std::array<std::uint64_t, 2>>& class_counts() const {
    return class_counts_;
  }

  // True while every failure life is stored exactly (failures() <= exact_storage_cap).
  bool exact() const { return exact_; }
  std::span<const double> failure_lives() const { return lives_; }  // index order
  std::span<const FailureMode> failure_modes() const { return lives_mode_; }
  const QuantileSketch& sketch() const { return sketch_; }  // all failure lives

  bool operator==(const Accumulator&) const = default;

  // Exact binary form (engine/util/byte_io.hpp), for checkpoints and MPI: every field, every
  // double bit for bit. deserialize() throws DecodeError for malformed or inconsistent bytes.
  void serialize(ByteWriter& w) const;
  static Accumulator deserialize(ByteReader& r);

 private:
  void drop_exact();

  AccumulatorSettings settings_;
  Moments moments_;
  std::array<std::uint64_t, 3> modes_{};
  std::map<std::int32_t, std::array<std::uint64_t, 2>> class_counts_;
  bool exact_ = true;
  std::vector<double> lives_;
  std::vector<FailureMode> lives_mode_;
  QuantileSketch sketch_;
};

}  // namespace servolife
