#include "engine/cli/cli.hpp"

#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "engine/util/input_error.hpp"
#if SERVOLIFE_MPI
#include "engine/util/mpi_rank.hpp"
#include "engine/util/mpi_session.hpp"
#endif
#include "engine/util/signals.hpp"
#include "engine/util/version.hpp"

namespace servolife {

void register_commands(CLI::App& app) {
  register_run_command(app);
  register_life_command(app);
  register_replay_command(app);
  register_curves_command(app);
  register_step_command(app);
  register_sensitivity_command(app);
  register_threshold_command(app);
  register_config_keys_command(app);
  register_report_command(app);
  register_sobol_command(app);
  register_sweep_command(app);
  register_elasticity_command(app);
  register_require_command(app);
  register_bench_command(app);
}

namespace {

// Options renamed for one grammar: the old spelling is an error naming the new one (never a
// silent alias: --current was in A, --current-mA is in mA).
struct RenamedOption {
  const char* command;
  const char* old_name;
  const char* new_name;
  const char* why;
};
constexpr RenamedOption kRenamed[] = {
    {"step", "--current", "--current-mA", "the step current in mA, as demand.current_mA"},
    {"sensitivity", "--current", "--current-mA", "the step current in mA, as demand.current_mA"},
    {"sensitivity", "--params", "--param", "one name for the parameter option of every command"},
    {"elasticity", "--params", "--param", "one name for the config-path option of every command"},
    {"require", "--vary", "--param", "one name for the config-path option of every command"},
    {"sobol", "--base", "--samples", "one name for the sample count of every command"},
};

// Before CLI11 sees the arguments: an unknown command (even with --help after it) and an old
// option name are errors, not the main help or a confusing parse.
void check_arguments(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return;
  const std::string command = argv[1];
  if (command.empty() || command.front() == '-') return;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  if (std::find(names.begin(), names.end(), command) == names.end()) {
    throw InputError(
        fmt::format("unknown command '{}'; commands: {}", command, fmt::join(names, ", ")));
  }
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    for (const RenamedOption& r : kRenamed) {
      const std::string_view old = r.old_name;
      if (command != r.command) continue;
      if (arg == old ||
          (arg.size() > old.size() && arg.substr(0, old.size()) == old && arg[old.size()] == '=')) {
        throw InputError(
            fmt::format("{} {}: {} is now {} ({})", command, arg, old, r.new_name, r.why));
      }
    }
  }
}

// A CLI11 parse error (a missing required option, an unexpected argument) in servolife's
// format: one line naming the command, then where to look.
std::string parse_error_text(const CLI::App& app, const CLI::ParseError& e) {
  std::string command;
  for (const CLI::App* sub : app.get_subcommands()) command = sub->get_name();
  return fmt::format("{}{}; see servolife {}--help", command.empty() ? "" : command + ": ",
                     e.what(), command.empty() ? "" : command + " ");
}

}  // namespace

int run_cli(int argc, char** argv) {
  CLI::App app{
      "servolife: Monte-Carlo life of a deflector-jet pressure servo valve in "
      "contaminated oil"};
  app.set_version_flag("--version", std::string("servolife ") + kVersion);
  app.require_subcommand(0, 1);
  app.fallthrough(false);
  register_commands(app);
  try {
    check_arguments(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as ParseErrors with exit code 0 (CLI::Success and kin).
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "servolife: error: " << parse_error_text(app, e) << '\n';
    return kExitInputError;
  } catch (const InputError& e) {
    // Under mpirun an input error found by one rank alone (e.g. rank 0's output checks) must
    // end every rank, or the others wait for it in the distributed run: abort the job.
#if SERVOLIFE_MPI
    if (mpi_ranks() > 1) mpi_abort(fmt::format("error: {}", e.what()).c_str(), kExitInputError);
#endif
    std::cerr << "servolife: error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const CommandExit& e) {  // e.g. an interrupted run, its partial results written
    return e.code();
  }
  if (app.get_subcommands().empty()) {
    std::cout << app.help();
  }
  return 0;
}

}  // namespace servolife
