#pragma once
// Command-line values, parsed by servolife rather than by CLI11's conversions and validators,
// so that every bad value (0, -5, 1e30, "ten", an overflow, a value outside its range, a name
// not in a list) is an InputError "OPTION VALUE what; allowed: ALLOWED" (exit 2, one format).
// Every helper sets the option's type name (with its unit) and shows its default in --help.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace servolife {

inline constexpr std::uint64_t kMaxSamplesOption = 1'000'000'000'000ULL;  // --samples
inline constexpr std::uint64_t kMaxThreadsOption = 1024;                  // --threads

// `text` as a whole number in [lo, hi]: decimal digits, or scientific notation whose value is
// exactly a whole number ("1e6"). Throws InputError "OPTION TEXT ...; allowed: ALLOWED".
std::uint64_t parse_whole_option(std::string_view option, const std::string& text, std::uint64_t lo,
                                 std::uint64_t hi, std::string_view allowed);
// `text` as a finite number in [lo, hi] (open ends when `open`). Same error format.
double parse_number_option(std::string_view option, const std::string& text, double lo, double hi,
                           std::string_view allowed, bool open = false);

// "HELP (default: DEFAULT)"; HELP alone when `deflt` is empty: a required option, which
// CLI11's --help marks REQUIRED.
std::string with_default(const std::string& help, const std::string& deflt);

// A whole-number option; `type` is its --help type name (e.g. "N", "SEED").
CLI::Option* add_whole_option(CLI::App* cmd, const std::string& name,
                              std::function<void(std::uint64_t)> set, std::uint64_t lo,
                              std::uint64_t hi, const std::string& allowed, const std::string& type,
                              const std::string& help, const std::string& deflt);
// A number option in [lo, hi] (open interval when `open`) of unit `unit` ("-": none).
CLI::Option* add_number_option(CLI::App* cmd, const std::string& name,
                               std::function<void(double)> set, double lo, double hi, bool open,
                               const std::string& allowed, const std::string& unit,
                               const std::string& help, const std::string& deflt);
// A comma-separated list of numbers in [lo, hi], as one command-line word (it never takes
// the next word: `--threads 1,2 CONFIG` leaves CONFIG to the positional).
CLI::Option* add_number_list_option(CLI::App* cmd, const std::string& name,
                                    std::function<void(std::vector<double>)> set, double lo,
                                    double hi, const std::string& allowed, const std::string& unit,
                                    const std::string& help, const std::string& deflt);
// A comma-separated list of names, as one command-line word.
CLI::Option* add_name_list_option(CLI::App* cmd, const std::string& name,
                                  std::vector<std::string>& target, const std::string& type,
                                  const std::string& help, const std::string& deflt);
// One of `allowed` (a positional when `name` has no leading '-').
CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name, std::string& target,
                               std::vector<std::string> allowed, const std::string& help,
                               const std::string& deflt);
CLI::Option* add_choice_option(CLI::App* cmd, const std::string& name,
                               std::optional<std::string>& target, std::vector<std::string> allowed,
                               const std::string& help, const std::string& deflt);

// The run options every sampling command shares, through parse_whole_option: --samples (1 to
// 1e12), --seed (0 to 2^64 - 1), --threads (0 = all cores, to 1024). The targets must outlive
// the parse (members of the command's option struct).
void add_samples_option(CLI::App* cmd, std::optional<std::uint64_t>& samples,
                        const std::string& help, const std::string& deflt = "monte_carlo.samples");
void add_seed_option(CLI::App* cmd, std::optional<std::uint64_t>& seed, const std::string& help);
void add_threads_option(CLI::App* cmd, std::optional<int>& threads);
void add_plan_option(CLI::App* cmd, std::optional<std::string>& plan, const std::string& help,
                     std::vector<std::string> allowed = {"monte_carlo", "lhs", "sobol"},
                     const std::string& deflt = "monte_carlo.plan");

}  // namespace servolife
