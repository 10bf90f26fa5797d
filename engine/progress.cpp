#include "engine/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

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

std::string format_progress(const ProgressUpdate& u) {
  const double done = static_cast<double>(u.samples - std::min(u.start_samples, u.samples));
  const double rate = u.elapsed_s > 0.0 ? done / u.elapsed_s : 0.0;
  std::string line = fmt::format("{} / {} samples", u.samples, u.max_samples);
  line += fmt::format("  {:.3g}/s", rate);
  if (rate > 0.0 && u.max_samples > u.samples) {
    const double eta = static_cast<double>(u.max_samples - u.samples) / rate;
    line += fmt::format("  ETA {}{}", u.fixed ? "" : "<=", format_duration(eta));
  }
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
  if (!active_) return;
  last_s_ = u.elapsed_s;
  // \r + erase-to-end-of-line, then the new text: the line is rewritten in place.
  std::fputs(("\r\x1b[K" + format_progress(u)).c_str(), out_);
  std::fflush(out_);
  shown_ = true;
}

void TerminalProgress::finish(const ProgressUpdate&) {
  if (!active_ || !shown_) return;
  std::fputs("\r\x1b[K", out_);
  std::fflush(out_);
  shown_ = false;
}

}  // namespace servolife
