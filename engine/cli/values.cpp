#include "engine/cli/values.hpp"

#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "engine/config/override.hpp"
#include "engine/util/input_error.hpp"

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

double parse_number_option(std::string_view option, const std::string& text, double lo, double hi,
                           std::string_view allowed, bool open) {
  const auto fail = [&](std::string_view what) -> double {
    throw InputError(fmt::format("{} {} {}; allowed: {}", option, text, what, allowed));
  };
  if (text.empty()) return fail("is empty");
  double v = 0.0;
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, v);
  if (ec == std::errc::result_out_of_range) return fail("is out of range");
  if (ec != std::errc() || end != last || !std::isfinite(v)) return fail("is not a number");
  const bool inside = open ? (v > lo && v < hi) : (v >= lo && v <= hi);
  if (!inside) return fail("is out of range");
  return v;
}

std::string with_default(const std::string& help, const std::string& deflt) {
  return deflt.empty() ? help : fmt::format("{} (default: {})", help, deflt);
}

namespace {

std::string type_with_unit(const std::string& type, const std::string& unit) {
  return unit.empty() || unit == "-" ? type : fmt::format("{} [{}]", type, unit);
}

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string item = text.substr(start, comma - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (!item.empty()) out.push_back(std::move(item));
    start = comma + 1;
  }
  return out;
}

std::string choice_value(const std::string& name, const std::string& v,
                         const std::vector<std::string>& allowed) {
  for (const auto& a : allowed) {
    if (v == a) return v;
  }
  throw InputError(
      fmt::format("{} \"{}\" is not allowed; allowed: {}", name, v, fmt::join(allowed, ", ")));
}

}  // namespace

CLI::Option* add_whole_option(CLI::App* cmd, const std::string& name,
                              std::function<void(std::uint64_t)> set, std::uint64_t lo,
                              std::uint64_t hi, const std::string& allowed, const std::string& type,
                              const std::string& help, const std::string& deflt) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, set = std::move(set), lo, hi, allowed](const std::string& v) {
            set(parse_whole_option(name, v, lo, hi, allowed));
          },
          with_default(help, deflt))
      ->type_name(type);
}

CLI::Option* add_number_option(CLI::App* cmd, const std::string& name,
                               std::function<void(double)> set, double lo, double hi, bool open,
                               const std::string& allowed, const std::string& unit,
                               const std::string& help, const std::string& deflt) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, set = std::move(set), lo, hi, open, allowed](const std::string& v) {
            set(parse_number_option(name, v, lo, hi, allowed, open));
          },
          with_default(help, deflt))
      ->type_name(type_with_unit("NUMBER", unit));
}

CLI::Option* add_number_list_option(CLI::App* cmd, const std::string& name,
                                    std::function<void(std::vector<double>)> set, double lo,
                                    double hi, const std::string& allowed, const std::string& unit,
                                    const std::string& help, const std::string& deflt) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, set = std::move(set), lo, hi, allowed](const std::string& v) {
            std::vector<double> values = parse_number_list(v, name);
            for (double x : values) {
              if (x < lo || x > hi) {
                throw InputError(
                    fmt::format("{} {}: {} is out of range; allowed: {}", name, v, x, allowed));
              }
            }
            set(std::move(values));
          },
          with_default(help, deflt))
      ->type_name(type_with_unit("LIST", unit));
}

CLI::Option* add_name_list_option(CLI::App* cmd, const std::string& name,
                                  std::vector<std::string>& target, const std::string& type,
                                  const std::string& help, const std::string& deflt) {
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, &target](const std::string& v) {
            target = split_names(v);
            if (target.empty()) {
              throw InputError(
                  fmt::format("{} \"{}\" is empty; give comma-separated names", name, v));
            }
          },
          with_default(help, deflt))
      ->type_name(type);
}

namespace {

// Both overloads: `target` is a std::string or a std::optional<std::string>.
template <typename Target>
CLI::Option* add_choice(CLI::App* cmd, const std::string& name, Target& target,
                        std::vector<std::string> allowed, const std::string& help,
                        const std::string& deflt) {
  const std::string type = fmt::format("{{{}}}", fmt::join(allowed, ","));
  return cmd
      ->add_option_function<std::string>(
          name,
          [name, &target, allowed = std::move(allowed)](const std::string& v) {
            target = choice_value(name, v, allowed);
          },
          with_default(help, deflt))
      ->type_name(type);
}

}  // namespace

CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name, std::string& target,
                               std::vector<std::string> allowed, const std::string& help,
                               const std::string& deflt) {
  return add_choice(cmd, name, target, std::move(allowed), help, deflt);
}

CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name,
                               std::optional<std::string>& target, std::vector<std::string> allowed,
                               const std::string& help, const std::string& deflt) {
  return add_choice(cmd, name, target, std::move(allowed), help, deflt);
}

void add_samples_option(CLI::App* cmd, std::optional<std::uint64_t>& samples,
                        const std::string& help, const std::string& deflt) {
  add_whole_option(
      cmd, "--samples", [&samples](std::uint64_t v) { samples = v; }, 1, kMaxSamplesOption,
      "1 to 1e12", "N", help, deflt);
}

void add_seed_option(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help) {
  add_whole_option(
      cmd, "--seed", [&seed](std::uint64_t v) { seed = v; }, 0, UINT64_MAX,
      "0 to 18446744073709551615", "SEED", help, "monte_carlo.seed");
}

void add_threads_option(CLI::App* cmd, std::optional<int>& threads) {
  add_whole_option(
      cmd, "--threads", [&threads](std::uint64_t v) { threads = static_cast<int>(v); }, 0,
      kMaxThreadsOption, "0 (all cores) to 1024", "T", "Worker threads, 0: all cores", "0");
}

void add_plan_option(CLI::App* cmd, std::optional<std::string>& plan, const std::string& help,
                     std::vector<std::string> allowed, const std::string& deflt) {
  // Not add_choice_option: the plan's own parser names the spelling an old name should take.
  const std::string type = fmt::format("{{{}}}", fmt::join(allowed, ","));
  cmd->add_option_function<std::string>(
         "--plan",
         [&plan, allowed = std::move(allowed)](const std::string& v) {
           for (const auto& a : allowed) {
             if (v == a) {
               plan = v;
               return;
             }
           }
           const char* hint = v == "mc"                ? " (write monte_carlo)"
                              : v == "latin_hypercube" ? " (write lhs)"
                                                       : "";
           throw InputError(fmt::format("--plan \"{}\" is not a plan{}; allowed: {}", v, hint,
                                        fmt::join(allowed, ", ")));
         },
         with_default(help, deflt))
      ->type_name(type);
}

}  // namespace servolife
