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
#include <utility>
#include <vector>

#include "engine/run/run_setup.hpp"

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

// "HELP (default: DEFAULT)"; "HELP (required)" when `deflt` is empty.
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

// The options of the study commands (run, sobol, sweep, elasticity, require), registered in
// one place by add_study_options: CONFIG --samples --seed --threads --plan --json --out
// --progress.
struct StudyOptions {
  std::string config;
  std::optional<std::uint64_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::optional<std::string> plan;
  bool json = false;
  std::string out;
  bool progress = false;

  RunOverrides overrides() const { return {samples, seed, threads, plan}; }
};

struct StudyOptionText {
  StudyOptionText(std::string samples, std::string out)
      : samples_help(std::move(samples)), out_file(std::move(out)) {}
  std::string samples_help;  // what N counts, e.g. "Samples per point"
  std::string out_file;      // the document written into --out DIR, e.g. "sweep.json"
  std::string samples_default = "monte_carlo.samples";
  std::vector<std::string> plans = {"monte_carlo", "lhs", "sobol"};
  std::string plan_default = "monte_carlo.plan";
  std::string config_help = "TOML config file";
  bool config_required = true;
  std::string out_help;  // default: "Directory for OUT_FILE"
};

void add_study_options(CLI::App* cmd, StudyOptions& o, const StudyOptionText& text);

}  // namespace servolife
