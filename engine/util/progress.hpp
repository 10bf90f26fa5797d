#pragma once
// Progress reporting of a run. The pipeline's serial stage asks the sink whether an update is
// due (cheap) and only then computes the estimates; a sink never influences the result.
#include <chrono>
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
  void write(const std::string& line, double elapsed_s);  // show `line` (when active)

 private:
  std::FILE* out_;
  bool active_;
  double min_interval_s_;
  double last_s_ = -1e300;
  bool shown_ = false;
};

// The progress of a study made of runs of N samples each (sweep, elasticity, require, sobol):
// the run's line with the samples, rate and time left of the whole study, prefixed with
// "COMMAND run k/K" (K an upper bound, "<=K", when the study may stop earlier). Same
// terminal/--progress rule and throttle as TerminalProgress; the line is cleared at done().
class StudyProgress final : public ProgressSink {
 public:
  explicit StudyProgress(std::string command, std::FILE* out = stderr, bool force = false,
                         double max_hz = 4.0);
  ~StudyProgress() override;
  StudyProgress(const StudyProgress&) = delete;
  StudyProgress& operator=(const StudyProgress&) = delete;
  bool active() const { return line_.active(); }
  void set_runs(std::uint64_t runs, bool exact);
  void set_statistics(bool show) { statistics_ = show; }  // false: no mean/B10 (sobol's rows)
  void begin_run();
  bool due(double elapsed_s) override;
  void update(const ProgressUpdate& u) override;
  void finish(const ProgressUpdate& u) override;  // one run is over: the line stays
  void done();                                    // the study is over: clear the line

 private:
  double seconds() const;
  std::string command_;
  TerminalProgress line_;
  std::chrono::steady_clock::time_point t0_;
  std::uint64_t runs_ = 1;
  bool exact_ = true;
  bool statistics_ = true;
  std::uint64_t run_ = 0;           // runs begun
  std::uint64_t done_samples_ = 0;  // of the finished runs
};

// The status line text (no control characters), for TerminalProgress and tests.
std::string format_progress(const ProgressUpdate& u);
// Its first part: samples, rate and time left.
std::string format_progress_counts(const ProgressUpdate& u);
// A study's line: "COMMAND run k/K  " and the run's line over the whole study's samples.
std::string format_study_progress(const std::string& command, std::uint64_t run, std::uint64_t runs,
                                  bool exact, const ProgressUpdate& study, bool statistics);

}  // namespace servolife
