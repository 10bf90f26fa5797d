#pragma once
// The parallel half of a run, shared by run_samples and the MPI ranks: a oneTBB
// parallel_pipeline (the parallel_pipeline/square pattern)
//   serial_in_order source: the next batch from a BatchFeed
//   parallel:               plan points u, evaluator, censoring and batch summary
//   serial_in_order sink:   a consumer, called in feed order
// with 4 x threads tokens. Each token owns a Slot (buffers, BatchScratch, PlanCursor) from a
// ring of as many slots as tokens: at most `tokens` batches are in flight and the sink
// finishes them in order, so batch k may reuse the slot of batch k - tokens. After the first
// round no buffer grows (BatchScratch counts growths for tests).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "engine/mc/pipeline.hpp"

namespace servolife {

struct BatchJob {
  std::uint64_t index = 0;  // batch number
  std::uint64_t first = 0;  // first sample index
  std::size_t count = 0;
};

// Where batches come from; next() is called from the serial source stage only (it may
// block). nullopt ends the pipeline.
class BatchFeed {
 public:
  virtual ~BatchFeed() = default;
  virtual std::optional<BatchJob> next() = 0;
};

// Everything one token needs; reused by every batch that token carries.
struct Slot {
  explicit Slot(const SamplingPlan& plan) : cursor(plan) {}
  BatchJob job;
  bool skipped = false;  // not evaluated: the run had already stopped
  std::vector<double> u;
  std::vector<SampleResult> results;
  BatchSummary summary;
  BatchScratch scratch;
  PlanCursor cursor;
  std::atomic<bool> busy{false};
};

// oneTBB's parallelism limited to `threads` (0: all cores) while this lives.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;
  int threads() const { return threads_; }  // effective

 private:
  struct Control;
  std::unique_ptr<Control> control_;
  int threads_ = 0;
};

struct BatchPipelineStats {
  std::size_t tokens = 0;
  std::uint64_t scratch_growths = 0;
};

// Evaluate the feed's batches on `threads` (effective) threads; consume(slot) runs serially,
// in feed order. Once `halt` is set, batches still in flight are not evaluated (skipped).
BatchPipelineStats evaluate_batches(std::uint64_t seed, int threads,
                                    const BatchEvaluator& evaluator, const SamplingPlan& plan,
                                    const AccumulatorSettings& acc_settings, BatchFeed& feed,
                                    const std::atomic<bool>& halt,
                                    const std::function<void(Slot&)>& consume);

// Check settings (as run_samples documents); throws std::invalid_argument.
void check_run_settings(const RunSettings& s, const BatchEvaluator& evaluator,
                        const SamplingPlan& plan);

}  // namespace servolife
