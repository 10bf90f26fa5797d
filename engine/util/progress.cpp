#include "engine/util/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

namespace servolife {

namespace {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  const auto total = static_cast<long long>(std::llround(s));
  if (total >= 3600) return fmt::format("{}h{:02}m", total / 3600, (total / 60) % 60);
  if (total >= 60) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}s", total);
}

std::string format_optional(const std::optional<double>& v) {
  return v ? fmt::format("{:.4g}", *v) : std::string("?");
}

}  // namespace

std::string format_progress_counts(const ProgressUpdate& u) {
  const double done = static_cast<double>(u.samples - std::min(u.start_samples, u.samples));
  const double rate = u.elapsed_s > 0.0 ? done / u.elapsed_s : 0.0;
  std::string line = fmt::format("{} / {} samples", u.samples, u.max_samples);
  line += fmt::format("  {:.3g}/s", rate);
  if (rate > 0.0 && u.max_samples > u.samples) {
    const double eta = static_cast<double>(u.max_samples - u.samples) / rate;
    line += fmt::format("  ETA {}{}", u.fixed ? "" : "<=", format_duration(eta));
  }
  return line;
}

std::string format_progress(const ProgressUpdate& u) {
  std::string line = format_progress_counts(u);
  line += fmt::format("  mean {:.4g}", u.mean);
  if (u.b10_censored) {
    line += "  B10 > horizon";
  } else {
    line +=
        fmt::format("  B10 {} [{}, {}]", format_optional(u.b10),
                    u.b10_lower ? format_optional(u.b10_lower) : std::string("0"),
                    u.b10_upper_censored ? std::string("> horizon") : format_optional(u.b10_upper));
    if (u.b10_from_sketch) line += " (sketch)";
  }
  if (!u.fixed && std::isfinite(u.precision)) line += fmt::format("  prec {:.3g}", u.precision);
  return line;
}

TerminalProgress::TerminalProgress(std::FILE* out, bool force, double max_hz)
    : out_(out),
      active_(out != nullptr && (force || ::isatty(::fileno(out)) == 1)),
      min_interval_s_(max_hz > 0.0 ? 1.0 / max_hz : 0.0) {}

bool TerminalProgress::due(double elapsed_s) {
  return active_ && elapsed_s - last_s_ >= min_interval_s_;
}

void TerminalProgress::update(const ProgressUpdate& u) {
  write(format_progress(u), u.elapsed_s);
}

void TerminalProgress::write(const std::string& line, double elapsed_s) {
  if (!active_) return;
  last_s_ = elapsed_s;
  // \r + erase-to-end-of-line, then the new text: the line is rewritten in place.
  std::fputs(("\r\x1b[K" + line).c_str(), out_);
  std::fflush(out_);
  shown_ = true;
}

void TerminalProgress::finish(const ProgressUpdate&) {
  if (!active_ || !shown_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  shown_ = false;
}

std::string format_study_progress(const std::string& command, std::uint64_t run, std::uint64_t runs,
                                  bool exact, const ProgressUpdate& study, bool statistics) {
  const std::string head =
      runs > 1 || !exact ? fmt::format("{} run {}/{}{}  ", command, run, exact ? "" : "<=", runs)
                         : command + "  ";
  return head + (statistics ? format_progress(study) : format_progress_counts(study));
}

StudyProgress::StudyProgress(std::string command, std::FILE* out, bool force, double max_hz)
    : command_(std::move(command)),
      line_(out, force, max_hz),
      t0_(std::chrono::steady_clock::now()) {}

StudyProgress::~StudyProgress() {
  done();
}

double StudyProgress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void StudyProgress::set_runs(std::uint64_t runs, bool exact) {
  runs_ = std::max<std::uint64_t>(runs, 1);
  exact_ = exact;
}

void StudyProgress::begin_run() {
  ++run_;
}

bool StudyProgress::due(double) {
  return line_.due(seconds());
}

void StudyProgress::update(const ProgressUpdate& u) {
  // Every run of a study has the same N: the study's total is K N.
  const std::uint64_t runs = std::max(runs_, run_);
  ProgressUpdate s = u;
  s.start_samples = 0;
  s.samples = done_samples_ + u.samples;
  s.max_samples = runs * u.max_samples;
  s.fixed = u.fixed && exact_;
  s.elapsed_s = seconds();
  if (!line_.active()) return;
  // TerminalProgress writes format_progress(s): give it the study's line instead.
  line_.write(format_study_progress(command_, run_, runs, exact_, s, statistics_), s.elapsed_s);
}

void StudyProgress::finish(const ProgressUpdate& u) {
  done_samples_ += u.samples;
}

void StudyProgress::done() {
  line_.finish(ProgressUpdate{});
}

}  // namespace servolife
