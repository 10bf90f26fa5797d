#pragma once
// The serial, in-order half of a run: accumulate each batch in index order, per-sample
// callback, stopping decision, convergence trace, checkpoints, progress. One place for this
// logic, fed by the local oneTBB pipeline (run_samples) or by the batches of several MPI
// ranks in batch order (run_samples_distributed).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <span>

#include "engine/mc/pipeline.hpp"

namespace servolife {

class RunSink {
 public:
  using Clock = std::chrono::steady_clock;
  // Starts from settings.resume when set, else empty. Throws std::invalid_argument for a
  // resume state whose accumulator settings differ from the run's.
  RunSink(const RunSettings& settings, ProgressSink* progress, Clock::time_point t0);

  // Set once the run has stopped: later batches are not needed (evaluation may skip them).
  const std::atomic<bool>& halt() const { return halt_; }
  bool stopped() const { return stopped_; }
  std::uint64_t batches() const { return state_.batches; }  // the next batch to consume

  // The next batch in index order, its samples' results (censored in place by summarize) and
  // its summary. Batches that arrive after the stop are counted as discarded.
  void consume(std::uint64_t first, std::span<const SampleResult> results,
               const BatchSummary& summary);
  void discard() { ++discarded_; }
  // Stop now if the stop flag is set (between batches; the MPI coordinator calls it while it
  // waits for batches).
  void check_stop_flag();

  // End of the run (the feed ran out or the stop flag was seen at the source): final trace
  // point, progress cleared. Then the result (the state moves into it).
  void finish();
  RunResult take_result();

 private:
  double seconds() const;
  void stop(StopReason reason);
  void record_trace();
  void maybe_checkpoint();
  std::uint64_t checkpoint_after(std::uint64_t n) const;  // the next checkpoint's sample count
  ProgressUpdate update(double elapsed) const;

  const RunSettings& s_;
  ProgressSink* progress_;
  Clock::time_point t0_;
  PipelineState state_;
  StoppingMonitor monitor_;
  std::uint64_t next_checkpoint_ = 0;
  StopReason stop_reason_ = StopReason::samples_reached;
  bool stopped_ = false;
  std::uint64_t discarded_ = 0;
  std::atomic<bool> halt_{false};
};

}  // namespace servolife
