#pragma once
// Progress reporting of a run. The pipeline's serial stage asks the sink whether an update is
// due (cheap) and only then computes the estimates; a sink never influences the result.
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

namespace servolife {

struct ProgressUpdate {
  std::uint64_t samples = 0;
  std::uint64_t start_samples = 0;  // restored from a checkpoint: not part of the rate
  std::uint64_t max_samples = 0;    // the fixed count or the stopping rule's maximum
  bool fixed = true;                // false: the run may stop earlier (ETA is an upper bound)
  double elapsed_s = 0.0;
  double mean = 0.0;
  std::optional<double> b10;
  std::optional<double> b10_lower;
  std::optional<double> b10_upper;
  bool b10_censored = false;        // B10 beyond the horizon
  bool b10_upper_censored = false;  // its upper bound beyond the horizon
  bool b10_from_sketch = false;     // past the exact-storage cap (life_quantile's sketch path)
  double precision = 0.0;           // the stopping rule's achieved precision (NaN for fixed runs)
};

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  // Whether an update at this time would be shown (throttling); called at every batch.
  virtual bool due(double elapsed_s) = 0;
  virtual void update(const ProgressUpdate& u) = 0;
  virtual void finish(const ProgressUpdate& u) = 0;  // the run is over (clear the line)
};

// One status line on a terminal (stderr by default), rewritten in place at most `max_hz`
// times a second: samples, rate, ETA, mean and B10 with its interval. Silent unless the
// stream is a terminal (isatty) or `force` is set. finish() clears the line.
class TerminalProgress final : public ProgressSink {
 public:
  explicit TerminalProgress(std::FILE* out = stderr, bool force = false, double max_hz = 4.0);
  bool active() const { return active_; }
  bool due(double elapsed_s) override;
  void update(const ProgressUpdate& u) override;
  void finish(const ProgressUpdate& u) override;

 private:
  std::FILE* out_;
  bool active_;
  double min_interval_s_;
  double last_s_ = -1e300;
  bool shown_ = false;
};

// The status line text (no control characters), for TerminalProgress and tests.
std::string format_progress(const ProgressUpdate& u);

}  // namespace servolife
