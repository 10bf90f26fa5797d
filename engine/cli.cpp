#include "engine/cli.hpp"

#include <exception>
#include <iostream>

#include <fmt/format.h>

#include "engine/input_error.hpp"
#if SERVOLIFE_MPI
#include "engine/mpi_rank.hpp"
#include "engine/mpi_session.hpp"
#endif
#include "engine/signals.hpp"
#include "engine/version.hpp"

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

int run_cli(int argc, char** argv) {
  CLI::App app{
      "servolife: Monte-Carlo life of a deflector-jet pressure servo valve in "
      "contaminated oil"};
  app.set_version_flag("--version", std::string("servolife ") + kVersion);
  app.require_subcommand(0, 1);
  app.fallthrough(false);
  register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive as ParseErrors with exit code 0 (CLI::Success and kin).
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInputError;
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
