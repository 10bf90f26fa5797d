#pragma once
// Everything a Monte-Carlo run needs, built from a validated config and the command line.
#include <memory>
#include <optional>
#include <string>

#include "engine/config/config.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/run/life_evaluator.hpp"
#include "engine/run/summary.hpp"

namespace servolife {

// Command-line overrides of [monte_carlo].
struct RunOverrides {
  std::optional<std::uint64_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<int> threads;
  std::optional<std::string> plan;  // "monte_carlo" | "lhs" | "sobol"
  // Not an override: where a study's runs (run_life) report their progress; may be null.
  StudyProgress* progress = nullptr;
};

struct PreparedRun {
  MonteCarloSettings mc;
  std::vector<UncertainInput> inputs;
  std::unique_ptr<LifeEvaluator> evaluator;
  std::unique_ptr<SamplingPlan> plan;
  RunSettings settings;
  RunMetadata meta;
};

// Throws InputError for bad overrides.
PreparedRun prepare_run(const Config& c, const RunOverrides& o);

// Run it; a failed sample becomes an InputError naming the sample, the seed and the replay
// command.
RunResult execute_run(const PreparedRun& run, ProgressSink* progress);
// The same over the MPI ranks of an mpirun job (run_samples_distributed); without MPI the
// same as execute_run.
RunResult execute_run_distributed(const PreparedRun& run, ProgressSink* progress);

}  // namespace servolife
