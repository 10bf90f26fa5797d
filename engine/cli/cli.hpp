#pragma once
// The servolife command line (CLI11). Each command lives in its own engine/cmd_*.cpp and
// registers itself here; commands print one JSON document on stdout with --json.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace servolife {

// Build the whole command tree.
void register_commands(CLI::App& app);

// Commands (one file each).
void register_step_command(CLI::App& app);
void register_sensitivity_command(CLI::App& app);
void register_threshold_command(CLI::App& app);
void register_life_command(CLI::App& app);
void register_run_command(CLI::App& app);
void register_replay_command(CLI::App& app);
void register_curves_command(CLI::App& app);
void register_config_keys_command(CLI::App& app);
void register_report_command(CLI::App& app);

// The reliability report of run directory `dir` (engine/cli/cmd_report.cpp; also `run --report`).
void write_report(const std::string& dir, const std::optional<std::string>& date, bool quiet);
void register_sobol_command(CLI::App& app);
void register_sweep_command(CLI::App& app);
void register_elasticity_command(CLI::App& app);
void register_require_command(CLI::App& app);
void register_bench_command(CLI::App& app);

// Run the program: parse, dispatch, map errors to exit codes (0 ok, 2 input error).
int run_cli(int argc, char** argv);

}  // namespace servolife
