#include "engine/mc/pipeline.hpp"

#include "engine/mc/batch_pipeline.hpp"
#include "engine/mc/run_sink.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <string>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>

namespace servolife {

std::span<double> BatchScratch::doubles(std::size_t slot, std::size_t n) {
  if (doubles_.size() <= slot) doubles_.resize(slot + 1);
  auto& v = doubles_[slot];
  if (v.size() < n) {
    v.resize(n);
    ++growths_;
  }
  return {v.data(), n};
}

std::span<std::int64_t> BatchScratch::integers(std::size_t slot, std::size_t n) {
  if (integers_.size() <= slot) integers_.resize(slot + 1);
  auto& v = integers_[slot];
  if (v.size() < n) {
    v.resize(n);
    ++growths_;
  }
  return {v.data(), n};
}

struct ThreadLimit::Control {
  explicit Control(std::size_t n) : limit(tbb::global_control::max_allowed_parallelism, n) {}
  tbb::global_control limit;
};

ThreadLimit::ThreadLimit(int threads) {
  if (threads > 0) control_ = std::make_unique<Control>(static_cast<std::size_t>(threads));
  const auto allowed =
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  threads_ = static_cast<int>(
      std::min<std::size_t>(allowed, static_cast<std::size_t>(tbb::info::default_concurrency())));
}

ThreadLimit::~ThreadLimit() = default;

void check_run_settings(const RunSettings& s, const BatchEvaluator& evaluator,
                        const SamplingPlan& plan) {
  if (s.batch_size == 0) throw std::invalid_argument("run_samples: batch_size must be >= 1");
  if (s.threads < 0) throw std::invalid_argument("run_samples: threads must be >= 0");
  if (evaluator.dimensions() != plan.dimensions()) {
    throw std::invalid_argument("run_samples: the plan has " + std::to_string(plan.dimensions()) +
                                " dimensions, the evaluator " +
                                std::to_string(evaluator.dimensions()));
  }
  if (!(s.trace_growth > 1.0)) throw std::invalid_argument("run_samples: trace_growth must be > 1");
  check_rule(s.stopping);
  if (s.resume) {
    const std::uint64_t done = std::min(s.resume->batches * s.batch_size, s.stopping.samples);
    if (s.resume->accumulator.count() != done) {
      throw std::invalid_argument("run_samples: the resume state's sample count (" +
                                  std::to_string(s.resume->accumulator.count()) +
                                  ") is not that of its " + std::to_string(s.resume->batches) +
                                  " batches");
    }
  }
}

BatchPipelineStats evaluate_batches(std::uint64_t seed, int threads,
                                    const BatchEvaluator& evaluator, const SamplingPlan& plan,
                                    const AccumulatorSettings& acc_settings, BatchFeed& feed,
                                    const std::atomic<bool>& halt,
                                    const std::function<void(Slot&)>& consume) {
  BatchPipelineStats stats;
  stats.tokens = 4 * static_cast<std::size_t>(std::max(threads, 1));
  const Accumulator binner(acc_settings);  // const, for the parallel summarize()
  std::vector<std::unique_ptr<Slot>> slots;
  for (std::size_t k = 0; k < stats.tokens; ++k) slots.push_back(std::make_unique<Slot>(plan));
  const std::size_t D = plan.dimensions();
  std::uint64_t issued = 0;

  auto source = [&](tbb::flow_control& fc) -> Slot* {
    const std::optional<BatchJob> job =
        halt.load(std::memory_order_acquire) ? std::nullopt : feed.next();
    if (!job) {
      fc.stop();
      return nullptr;
    }
    Slot* slot = slots[issued++ % slots.size()].get();
    if (slot->busy.exchange(true, std::memory_order_acq_rel)) {
      throw std::logic_error("run_samples: slot reused while in flight");
    }
    slot->job = *job;
    return slot;
  };

  auto evaluate = [&](Slot* slot) -> Slot* {
    slot->skipped = halt.load(std::memory_order_acquire);  // batch past the stop point
    if (slot->skipped) return slot;
    slot->u.resize(slot->job.count * D);
    slot->results.resize(slot->job.count);
    slot->cursor.fill(seed, slot->job.first, slot->u);
    evaluator.evaluate(seed, slot->job.first, slot->u, slot->results, slot->scratch);
    binner.summarize(slot->results, slot->summary);
    return slot;
  };

  auto accumulate = [&](Slot* slot) {
    consume(*slot);
    slot->busy.store(false, std::memory_order_release);
  };

  tbb::parallel_pipeline(
      stats.tokens,
      tbb::make_filter<void, Slot*>(tbb::filter_mode::serial_in_order, source) &
          tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel, evaluate) &
          tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order, accumulate));
  for (const auto& slot : slots) stats.scratch_growths += slot->scratch.growths();
  return stats;
}

namespace {

// Batches in index order from the resume point up to the stopping rule's sample count.
class SequentialFeed final : public BatchFeed {
 public:
  SequentialFeed(const RunSettings& s, std::uint64_t first_batch)
      : s_(s), next_(first_batch), limit_(s.stopping.samples) {}
  std::optional<BatchJob> next() override {
    if (s_.stop_flag && s_.stop_flag->load(std::memory_order_relaxed)) return std::nullopt;
    const std::uint64_t first = next_ * s_.batch_size;
    if (first >= limit_) return std::nullopt;
    const auto count =
        static_cast<std::size_t>(std::min<std::uint64_t>(s_.batch_size, limit_ - first));
    return BatchJob{next_++, first, count};
  }

 private:
  const RunSettings& s_;
  std::uint64_t next_;
  std::uint64_t limit_;
};

}  // namespace

RunResult run_samples(const RunSettings& settings, const BatchEvaluator& evaluator,
                      const SamplingPlan& plan, ProgressSink* progress) {
  check_run_settings(settings, evaluator, plan);
  const auto t0 = RunSink::Clock::now();
  const ThreadLimit limit(settings.threads);
  RunSink sink(settings, progress, t0);
  SequentialFeed feed(settings, sink.batches());
  const AccumulatorSettings acc = accumulator_settings(settings);
  const BatchPipelineStats stats = evaluate_batches(
      settings.seed, limit.threads(), evaluator, plan, acc, feed, sink.halt(), [&sink](Slot& slot) {
        if (slot.skipped) {
          sink.discard();
        } else {
          sink.consume(slot.job.first, slot.results, slot.summary);
        }
      });
  sink.finish();
  RunResult result = sink.take_result();
  result.threads = limit.threads();
  result.tokens = stats.tokens;
  result.scratch_growths = stats.scratch_growths;
  result.elapsed_s = std::chrono::duration<double>(RunSink::Clock::now() - t0).count();
  return result;
}

}  // namespace servolife
