#include "engine/mc/run_sink.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace servolife {

namespace {

PipelineState initial_state(const RunSettings& s) {
  const AccumulatorSettings acc = accumulator_settings(s);
  if (s.resume) {
    if (!(s.resume->accumulator.settings() == acc)) {
      throw std::invalid_argument("run_samples: the resume state has other accumulator settings");
    }
    return *s.resume;
  }
  PipelineState state;
  state.accumulator = Accumulator(acc);
  state.next_trace = s.batch_size;
  return state;
}

}  // namespace

RunSink::RunSink(const RunSettings& settings, ProgressSink* progress, Clock::time_point t0)
    : s_(settings),
      progress_(progress),
      t0_(t0),
      state_(initial_state(settings)),
      monitor_(settings.stopping, state_.next_check) {
  if (s_.checkpoint_every > 0) next_checkpoint_ = checkpoint_after(state_.accumulator.count());
}

std::uint64_t RunSink::checkpoint_after(std::uint64_t n) const {
  // A checkpoint writes the whole state, which grows with n (the exact failure lives): at
  // least n / kCheckpointSpacing samples apart, the checkpoints of a run cost at most
  // kCheckpointSpacing + 1 times its last one in all, whatever checkpoint_every asks.
  return n + std::max(s_.checkpoint_every, n / kCheckpointSpacing);
}

double RunSink::seconds() const {
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

void RunSink::consume(std::uint64_t first, std::span<const SampleResult> results,
                      const BatchSummary& summary) {
  if (stopped_) {
    ++discarded_;
    return;
  }
  if (s_.stop_flag && s_.stop_flag->load(std::memory_order_relaxed)) {
    ++discarded_;
    stop(StopReason::interrupted);
    return;
  }
  Accumulator& acc = state_.accumulator;
  acc.merge_batch(summary);
  ++state_.batches;
  if (s_.on_sample) {
    for (std::size_t k = 0; k < results.size(); ++k) s_.on_sample(first + k, results[k]);
  }
  std::optional<StopReason> reason = monitor_.after_batch(acc);
  state_.next_check = monitor_.next_check();
  const double elapsed = seconds();
  if (!reason && s_.wall_time_limit_s && elapsed >= *s_.wall_time_limit_s) {
    reason = StopReason::wall_time;
  }
  if (acc.count() >= state_.next_trace || reason) record_trace();
  if (progress_ && progress_->due(elapsed)) progress_->update(update(elapsed));
  if (reason) {
    stop(*reason);
  } else {
    maybe_checkpoint();
  }
}

void RunSink::check_stop_flag() {
  if (!stopped_ && s_.stop_flag && s_.stop_flag->load(std::memory_order_relaxed)) {
    stop(StopReason::interrupted);
  }
}

void RunSink::maybe_checkpoint() {
  if (s_.checkpoint_every == 0 || !s_.on_checkpoint) return;
  if (state_.accumulator.count() < next_checkpoint_) return;
  s_.on_checkpoint(state_);
  next_checkpoint_ = checkpoint_after(state_.accumulator.count());
}

void RunSink::finish() {
  if (!stopped_) stop(StopReason::interrupted);  // the source saw the stop flag first
  const Accumulator& acc = state_.accumulator;
  if (state_.trace.empty() || state_.trace.back().samples != acc.count()) {
    if (acc.count() > 0) record_trace();
  }
  if (progress_) progress_->finish(update(seconds()));
}

RunResult RunSink::take_result() {
  RunResult r;
  r.accumulator = std::move(state_.accumulator);
  r.trace = std::move(state_.trace);
  r.batches = state_.batches;
  r.stop_reason = stop_reason_;
  r.reproducible = reproducible(stop_reason_);
  r.discarded_batches = discarded_;
  return r;
}

void RunSink::stop(StopReason reason) {
  stopped_ = true;
  stop_reason_ = reason;
  halt_.store(true, std::memory_order_release);
  // The state at the cut, before finish() adds its trace point: a resumed run continues here.
  if (reason == StopReason::interrupted && s_.on_checkpoint) s_.on_checkpoint(state_);
}

void RunSink::record_trace() {
  const std::uint64_t n = state_.accumulator.count();
  state_.trace.push_back(trace_point(state_.accumulator, s_.trace_confidence));
  const auto grown =
      static_cast<std::uint64_t>(std::ceil(static_cast<double>(n) * s_.trace_growth));
  state_.next_trace = std::max(grown, n + 1);
}

ProgressUpdate RunSink::update(double elapsed) const {
  const Accumulator& acc = state_.accumulator;
  ProgressUpdate u;
  u.samples = acc.count();
  u.start_samples = s_.resume ? s_.resume->accumulator.count() : 0;
  u.max_samples = s_.stopping.samples;
  u.fixed = s_.stopping.criterion == StopCriterion::fixed_samples;
  u.elapsed_s = elapsed;
  u.mean = acc.moments().mean;
  const LifeQuantile b10 = life_quantile(acc, 0.10, s_.trace_confidence);
  u.b10 = b10.value;
  u.b10_lower = b10.lower;
  u.b10_upper = b10.upper;
  u.b10_censored = b10.censored;
  u.b10_upper_censored = b10.upper_censored;
  u.b10_from_sketch = b10.from_sketch;
  u.precision = achieved_precision(s_.stopping, acc);
  return u;
}

}  // namespace servolife
