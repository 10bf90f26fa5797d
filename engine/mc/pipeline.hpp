#pragma once
// The sampling pipeline: batches of sample indices evaluated in parallel by a oneTBB
// parallel_pipeline (engine/mc/batch_pipeline.hpp) and accumulated in index order by the serial
// stage (engine/mc/run_sink.hpp: accumulation, per-sample callback, stopping decision,
// convergence trace, checkpoints, progress). run_samples_distributed (engine/mc/mpi_run.hpp)
// spreads the same batches over MPI ranks with the same result.
//
// Determinism: sample i's inputs depend only on (seed, i) (plan point, random streams), the
// sink accumulates batches in index order and decides to stop from that prefix only; batches
// evaluated past the stop point are discarded. Results are bitwise identical for any thread
// count (they do depend on batch_size, through the order of floating-point merges).
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <vector>

#include "engine/mc/sampling_plan.hpp"
#include "engine/mc/stopping.hpp"
#include "engine/stats/accumulator.hpp"
#include "engine/stats/life_statistics.hpp"
#include "engine/util/progress.hpp"

namespace servolife {

// Per-token reusable memory for an evaluator. Used by one batch at a time (never
// concurrently). Buffers keep their capacity between batches: in steady state nothing is
// allocated. Contents are not cleared between batches.
class BatchScratch {
 public:
  // n doubles / integers in numbered buffer `slot` (independent buffers per slot).
  std::span<double> doubles(std::size_t slot, std::size_t n);
  std::span<std::int64_t> integers(std::size_t slot, std::size_t n);
  // An evaluator-defined object (caches, Eigen workspaces), default-constructed on first use
  // and kept for the whole run; one type per scratch (throws std::logic_error otherwise).
  template <class T>
  T& workspace();
  // How many times a buffer was created or grown (tests check the steady state).
  std::uint64_t growths() const { return growths_; }

 private:
  std::vector<std::vector<double>> doubles_;
  std::vector<std::vector<std::int64_t>> integers_;
  std::shared_ptr<void> workspace_;
  const std::type_info* workspace_type_ = nullptr;
  std::uint64_t growths_ = 0;
};

// The per-sample model. Stateless with respect to threads: evaluate() is const and must be
// thread-safe; all mutable state goes in `scratch`.
class BatchEvaluator {
 public:
  virtual ~BatchEvaluator() = default;
  virtual std::size_t dimensions() const = 0;  // uncertain-parameter dimensions of the plan
  // Evaluate samples [first, first + out.size()); u holds out.size() x dimensions() plan points
  // (row-major). Randomness beyond u: make_rng(seed, first + r, Stream::...). A censored result
  // must have life >= the run's horizon and mode none.
  virtual void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                        std::span<SampleResult> out, BatchScratch& scratch) const = 0;
};

// Where a run stands after a number of whole batches: everything the serial stage carries
// from one batch to the next. A run resumed from it (RunSettings::resume) continues at batch
// `batches` and ends bit for bit as the uninterrupted run (engine/mc/checkpoint.hpp stores it).
struct PipelineState {
  std::uint64_t batches = 0;  // accumulated; batch k holds samples [k B, (k + 1) B)
  Accumulator accumulator;
  std::vector<TracePoint> trace;
  std::uint64_t next_trace = 0;  // sample count at which the next trace point is due
  std::uint64_t next_check = 0;  // the stopping monitor's schedule (StoppingMonitor)
  bool operator==(const PipelineState&) const = default;
};

// Periodic checkpoints are at least n / kCheckpointSpacing samples apart (n the samples done):
// a checkpoint rewrites the whole state, which grows with n, so all of a run's checkpoints
// together cost at most kCheckpointSpacing + 1 times its last one; a kill loses at most
// 1 / (kCheckpointSpacing + 1) of the samples done.
inline constexpr std::uint64_t kCheckpointSpacing = 8;

struct RunSettings {
  std::uint64_t seed = 1;
  std::size_t batch_size = 1024;  // samples per batch (>= 1)
  int threads = 0;                // 0: oneTBB's default (all cores); else max parallelism
  StoppingRule stopping{};
  double horizon = std::numeric_limits<double>::infinity();   // flights (censor cap)
  std::uint64_t exact_storage_cap = kDefaultExactStorageCap;  // failure lives kept exactly
  SketchSettings sketch{};
  std::optional<double> wall_time_limit_s;       // stop after this (result not reproducible)
  const std::atomic<bool>* stop_flag = nullptr;  // checked at batch boundaries (SIGINT)
  // Called from the serial stage for every accumulated sample, in index order (samples.csv).
  std::function<void(std::uint64_t index, const SampleResult& result)> on_sample;
  double trace_confidence = 0.90;  // level of the trace's intervals
  double trace_growth = 1.25;      // trace points at sample counts growing by this factor
  // SHA-256 (hex) of the config text the samples come from: the ranks of an MPI job must
  // agree on it (run_samples_distributed); empty: not checked. Not used otherwise.
  std::string config_sha256;
  // Resume: start after resume->batches batches with its state (same seed, plan, batch size,
  // stopping rule and accumulator settings as the run that saved it; the caller checks).
  const PipelineState* resume = nullptr;
  // Called from the serial stage with the state at a batch boundary: after every
  // max(checkpoint_every, n / kCheckpointSpacing) samples, n the samples done (0: never;
  // rounded up to the next batch boundary), and when the stop flag cuts the run (the state
  // before the cut, without the final trace point).
  std::uint64_t checkpoint_every = 0;
  std::function<void(const PipelineState& state)> on_checkpoint;
};

// The accumulator a run of these settings fills (horizon, exact-storage cap, sketch).
inline AccumulatorSettings accumulator_settings(const RunSettings& s) {
  return {s.horizon, s.exact_storage_cap, s.sketch};
}

struct RunResult {
  Accumulator accumulator;
  StopReason stop_reason = StopReason::samples_reached;
  bool reproducible = true;  // false if the wall-time limit or the stop flag cut the run
  // At batch boundaries on a geometric schedule (trace_growth), plus the last. B10 comes from
  // the sketch (relative error < 1e-3 against compute_statistics' exact order statistics).
  std::vector<TracePoint> trace;
  std::uint64_t batches = 0;  // accumulated
  // Informational, timing-dependent (not part of the result):
  std::uint64_t discarded_batches = 0;  // evaluated past the stop point
  double elapsed_s = 0.0;
  int threads = 0;
  std::size_t tokens = 0;
  std::uint64_t scratch_growths = 0;  // sum over slots of BatchScratch::growths()
};

// Run the samples. Throws std::invalid_argument for inconsistent settings (plan and
// evaluator dimensions differ, batch_size 0, bad stopping rule); evaluator exceptions and
// contract violations (std::logic_error) propagate.
RunResult run_samples(const RunSettings& settings, const BatchEvaluator& evaluator,
                      const SamplingPlan& plan, ProgressSink* progress = nullptr);

template <class T>
T& BatchScratch::workspace() {
  if (!workspace_) {
    workspace_ = std::make_shared<T>();
    workspace_type_ = &typeid(T);
    ++growths_;
  } else if (*workspace_type_ != typeid(T)) {
    throw std::logic_error("BatchScratch::workspace: one workspace type per scratch");
  }
  return *static_cast<T*>(workspace_.get());
}

}  // namespace servolife
