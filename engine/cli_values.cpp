#include "engine/cli_values.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "engine/input_error.hpp"

namespace servolife {

std::uint64_t parse_whole_option(std::string_view option, const std::string& text, std::uint64_t lo,
                                 std::uint64_t hi, std::string_view allowed) {
  const auto fail = [&](std::string_view what) -> std::uint64_t {
    throw InputError(fmt::format("{} {} {}; allowed: {}", option, text, what, allowed));
  };
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (text.empty()) return fail("is empty");
  if (text.front() == '-') return fail("is negative");
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) return fail("is out of range");
  if (ec != std::errc() || end != last) {
    // Not plain digits: accept scientific notation of a whole number ("1e6").
    double d = 0.0;
    const auto [dend, dec] = std::from_chars(first, last, d);
    if (dec == std::errc::result_out_of_range) return fail("is out of range");
    if (dec != std::errc() || dend != last || !std::isfinite(d)) {
      return fail("is not a whole number");
    }
    if (d != std::floor(d)) return fail("is not a whole number");
    // Compare in double first: a value at or beyond 2^64 must not be cast (double(UINT64_MAX)
    // rounds up to 2^64 itself).
    if (d < static_cast<double>(lo) || !(d < 0x1p64)) return fail("is out of range");
    value = static_cast<std::uint64_t>(d);
  }
  if (value < lo || value > hi) return fail("is out of range");
  return value;
}

void add_samples_option(CLI::App* cmd, std::optional<std::uint64_t>& samples,
                        const std::string& help) {
  cmd->add_option_function<std::string>(
      "--samples",
      [&samples](const std::string& v) {
        samples = parse_whole_option("--samples", v, 1, kMaxSamplesOption, "1 to 1e12");
      },
      help);
}

void add_seed_option(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help) {
  cmd->add_option_function<std::string>(
      "--seed",
      [&seed](const std::string& v) {
        seed = parse_whole_option("--seed", v, 0, UINT64_MAX, "0 to 18446744073709551615");
      },
      help);
}

void add_threads_option(CLI::App* cmd, std::optional<int>& threads) {
  cmd->add_option_function<std::string>(
      "--threads",
      [&threads](const std::string& v) {
        threads = static_cast<int>(
            parse_whole_option("--threads", v, 0, kMaxThreadsOption, "0 (all cores) to 1024"));
      },
      "Worker threads (default: all cores)");
}

}  // namespace servolife
