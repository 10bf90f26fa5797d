#include "engine/run/run_setup.hpp"

#include <bit>

#include <fmt/format.h>

#include "engine/config/model_setup.hpp"
#include "engine/mc/mpi_run.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/version.hpp"

namespace servolife {

namespace {

PlanKind plan_kind(const std::string& name) {
  if (const auto kind = plan_kind_from(name)) return *kind;
  const char* hint = name == "mc"                ? " (write monte_carlo)"
                     : name == "latin_hypercube" ? " (write lhs)"
                                                 : "";
  throw InputError(
      fmt::format("--plan \"{}\" is not a plan{}; allowed: monte_carlo, lhs, sobol", name, hint));
}

bool power_of_two(std::uint64_t n) {
  return n != 0 && (n & (n - 1)) == 0;
}

StoppingRule stopping_rule(const MonteCarloSettings& mc) {
  const StoppingSettings& s = mc.stopping;
  StoppingRule rule = StoppingRule::fixed(mc.samples);
  if (s.target_rel_se_mean > 0.0) {
    rule = StoppingRule::mean_se(s.target_rel_se_mean, s.max_samples);
  } else if (s.target_rel_halfwidth_b10 > 0.0) {
    rule = StoppingRule::b10_half_width(s.target_rel_halfwidth_b10, s.max_samples, mc.confidence);
  } else {
    return rule;
  }
  rule.min_samples = mc.samples;
  return rule;
}

}  // namespace

PreparedRun prepare_run(const Config& c, const RunOverrides& o) {
  PreparedRun run;
  run.mc = c.monte_carlo;
  if (o.samples) {
    if (*o.samples < 1 || *o.samples > 1'000'000'000'000ULL) {
      throw InputError(fmt::format("--samples {} is out of range; allowed: 1 to 1e12", *o.samples));
    }
    run.mc.samples = *o.samples;
    if (run.mc.stopping.max_samples != 0 && run.mc.stopping.max_samples < *o.samples) {
      run.mc.stopping.max_samples = *o.samples;
    }
  }
  if (o.seed) run.mc.seed = *o.seed;
  if (o.plan) run.mc.plan = *o.plan;
  const PlanKind kind = plan_kind(run.mc.plan);
  int threads = 0;
  if (o.threads) {
    if (*o.threads < 0 || *o.threads > 1024) {
      throw InputError(
          fmt::format("--threads {} is out of range; allowed: 0 (all cores) to 1024", *o.threads));
    }
    threads = *o.threads;
  }

  run.inputs = resolve_uncertain_inputs(c.uncertainty);
  SampleModel nominal = nominal_sample_model(c, run.inputs);
  LifeEvaluatorSettings es;
  es.erosion_particles = run.mc.erosion_particles;
  es.clamping_particles = run.mc.clamping_particles;
  run.evaluator = std::make_unique<LifeEvaluator>(std::move(nominal), run.inputs, es);

  const StoppingRule rule = stopping_rule(run.mc);
  // A Sobol sequence is balanced only over 2^m points: refuse any other fixed count.
  if (kind == PlanKind::sobol && rule.criterion == StopCriterion::fixed_samples &&
      !power_of_two(run.mc.samples)) {
    throw InputError(fmt::format(
        "{} {} with plan sobol: a Sobol plan needs a power of two samples; allowed: 2^m, "
        "e.g. {} or {}",
        o.samples ? "--samples" : c.source + ": monte_carlo.samples", run.mc.samples,
        std::uint64_t{1} << (63 - std::countl_zero(run.mc.samples)),
        std::uint64_t{1} << (64 - std::countl_zero(run.mc.samples))));
  }
  // One Latin hypercube over the whole run when its size is known and not too large.
  std::uint64_t lhs_block = SamplingPlan::kDefaultLhsBlock;
  if (rule.criterion == StopCriterion::fixed_samples &&
      run.mc.samples <= SamplingPlan::kMaxLhsBlock) {
    lhs_block = run.mc.samples;
  }
  run.plan = std::make_unique<SamplingPlan>(kind, run.inputs.size(), lhs_block);

  RunSettings& s = run.settings;
  s.seed = run.mc.seed;
  s.batch_size = run.mc.batch_size;
  s.threads = threads;
  s.stopping = rule;
  s.horizon = c.life.trajectory.horizon;
  s.exact_storage_cap = run.mc.exact_storage_cap;
  if (run.mc.stopping.wall_time_limit > 0.0) s.wall_time_limit_s = run.mc.stopping.wall_time_limit;
  s.trace_confidence = run.mc.confidence;
  s.config_sha256 = c.sha256;

  RunMetadata& m = run.meta;
  m.config = c.source;
  m.config_sha256 = c.sha256;
  m.plan = std::string(to_string(kind));
  m.seed = run.mc.seed;
  m.requested_samples = run.mc.samples;
  m.erosion_particles = run.mc.erosion_particles;
  m.clamping_particles = run.mc.clamping_particles;
  m.trajectory = describe_trajectory(c.life.trajectory);
  m.version = kVersion;
  m.sample_revision = kSampleRevision;
  for (const DerivedValue& d : c.derived) {
    m.derived.push_back({std::string(d.definition->path), std::string(d.definition->unit),
                         std::string(d.definition->formula), derived_source(d, c),
                         d.value * d.definition->to_key_unit,
                         d.formula_value * d.definition->to_key_unit});
  }
  return run;
}

namespace {

InputError sample_failure(const PreparedRun& run, const SampleError& e) {
  // The replay command with the run's N and plan: an LHS point depends on N.
  return InputError(
      sample_failure_message(e, run.meta.config) +
      fmt::format(" --samples {} --plan {}", run.meta.requested_samples, run.meta.plan));
}

}  // namespace

RunResult execute_run(const PreparedRun& run, ProgressSink* progress) {
  try {
    return run_samples(run.settings, *run.evaluator, *run.plan, progress);
  } catch (const SampleError& e) {
    throw sample_failure(run, e);
  }
}

RunResult execute_run_distributed(const PreparedRun& run, ProgressSink* progress) {
  try {
    return run_samples_distributed(run.settings, *run.evaluator, *run.plan, progress);
  } catch (const SampleError& e) {
    throw sample_failure(run, e);
  }
}

}  // namespace servolife
