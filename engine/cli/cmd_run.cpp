// `servolife run CONFIG`: the Monte-Carlo life distribution. Writes DIR/summary.json (and
// optionally DIR/samples.csv) and prints a readable summary (or the JSON with --json).
// SIGINT/SIGTERM stop it at a batch boundary with partial results (exit 130); with --out it
// leaves DIR/checkpoint.bin, and `run --resume DIR` finishes the run bit for bit as if it
// had never stopped.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "engine/cli/cli.hpp"
#include "engine/cli/study_command.hpp"
#include "engine/cli/values.hpp"
#include "engine/mc/checkpoint.hpp"
#include "engine/mc/mpi_run.hpp"
#include "engine/run/run_dir.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/run/samples_csv.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/output.hpp"
#include "engine/util/progress.hpp"
#include "engine/util/sha256.hpp"
#include "engine/util/signals.hpp"

namespace servolife {

namespace {

namespace fs = std::filesystem;

struct RunOptions : StudyOptions {
  bool samples_csv = false;
  bool report = false;
  std::uint64_t checkpoint_every = 0;
  std::string resume;
  bool force = false;
  std::optional<std::vector<double>> at;       // flights
  std::optional<std::vector<double>> b_lives;  // percent
  std::optional<double> one_sided;
};

// The questions asked of the run: the options, else [monte_carlo]'s keys. --at beyond the
// horizon is refused before the run (the samples are censored there).
LifeQuestions life_questions(const RunOptions& o, const MonteCarloSettings& mc, double horizon) {
  LifeQuestions q;
  q.at_flights = o.at ? *o.at : mc.at_flights;
  if (o.at) {
    if (const std::string why = mission_flights_violation(*o.at, horizon); !why.empty()) {
      throw InputError(fmt::format("--at {}: {}", fmt::join(*o.at, ","), why));
    }
  }
  for (double pct : o.b_lives ? *o.b_lives : mc.b_lives_percent) q.b_levels.push_back(pct / 100.0);
  if (o.one_sided) {
    q.one_sided = o.one_sided;
  } else if (mc.one_sided_confidence > 0.0) {
    q.one_sided = mc.one_sided_confidence;
  }
  return q;
}

// --resume DIR: the checkpoint, and the options it implies (config, seed, plan, N, output).
std::optional<Checkpoint> apply_resume(RunOptions& o) {
  if (o.resume.empty()) return std::nullopt;
  if (!o.out.empty() && fs::path(o.out) != fs::path(o.resume)) {
    throw InputError(
        fmt::format("--resume {} writes into {}; drop --out {}", o.resume, o.resume, o.out));
  }
  o.out = o.resume;
  Checkpoint ck = read_checkpoint(checkpoint_path(o.resume));
  // Checkpoints written before the plan had one spelling.
  if (ck.header.identity.plan == "latin_hypercube") ck.header.identity.plan = "lhs";
  if (o.config.empty()) o.config = (fs::path(o.resume) / "config.toml").string();
  if (!o.seed) o.seed = ck.header.identity.seed;
  if (!o.plan) o.plan = ck.header.identity.plan;
  if (!o.samples) o.samples = ck.header.identity.requested_samples;
  const bool had_csv = ck.header.samples_csv_bytes > 0;
  if (o.samples_csv && !had_csv) {
    throw InputError(fmt::format("--samples-csv: the run in {} wrote no samples.csv", o.resume));
  }
  o.samples_csv = had_csv;
  return ck;
}

// Refuse to resume a checkpoint of another run (exit 2), naming each difference.
void check_same_run(const Checkpoint& ck, const RunIdentity& now, const std::string& dir) {
  const std::vector<std::string> diffs = identity_differences(ck.header.identity, now);
  if (diffs.empty()) return;
  std::string text;
  for (const auto& d : diffs) text += "\n  " + d;
  throw InputError(
      fmt::format("{}: the checkpoint is of another run; cannot resume:{}", dir, text));
}

void report_interruption(const RunOptions& o, const RunResult& r, const PreparedRun& run,
                         int signal) {
  std::string where = o.out.empty() ? std::string(" (no --out: nothing saved)")
                                    : fmt::format(
                                          "; partial results in {}/summary.json; "
                                          "continue with: servolife run --resume {}",
                                          o.out, o.out);
  std::cerr << fmt::format("servolife: interrupted by signal {} after {} of {} samples{}\n", signal,
                           r.accumulator.count(), run.settings.stopping.samples, where);
}

// The final manifest: every file the run left, with its checksum.
void write_final_manifest(const fs::path& dir, const RunIdentity& identity, bool interrupted,
                          const std::string& summary_bytes, const SamplesCsv* csv) {
  RunManifest m;
  m.identity = identity;
  m.state = interrupted ? RunState::interrupted : RunState::complete;
  m.set("config.toml", identity.config_sha256);  // the SHA-256 of the config text it holds
  m.set("summary.json", sha256_hex(summary_bytes));
  if (csv) m.set("samples.csv", csv->sha256());
  if (interrupted) m.set("checkpoint.bin", file_sha256(checkpoint_path(dir)));
  write_manifest(dir, m);
}

void run_monte_carlo(RunOptions o) {
  const bool root = is_output_rank();
  if (o.force && !o.resume.empty()) {
    throw InputError("--force starts a new run and --resume continues one: give one of them");
  }
  // Rank 0 holds the run directory for the whole run: the lock before anything in it is read.
  std::optional<RunDirLock> lock;
  if (root && !o.resume.empty() && fs::is_directory(o.resume)) lock.emplace(o.resume, "run");
  const std::optional<Checkpoint> ck = apply_resume(o);
  if (o.config.empty()) throw InputError("run: give a CONFIG file or --resume DIR");
  if (o.checkpoint_every > 0 && o.out.empty()) throw InputError("--checkpoint-every needs --out");
  if (o.force && o.out.empty()) throw InputError("--force needs --out DIR");
  const Config c = load_config(o.config);
  if (o.report && o.out.empty()) throw InputError("--report needs --out DIR");
  if (o.samples_csv && o.out.empty()) throw InputError("--samples-csv needs --out DIR");
  if (root) check_output_dir(o.out);
  PreparedRun run = prepare_run(c, {o.samples, o.seed, o.threads, o.plan});
  const LifeQuestions questions = life_questions(o, run.mc, run.settings.horizon);
  const RunIdentity identity =
      run_identity(run.meta.plan, run.meta.requested_samples, run.settings);
  if (ck) {
    check_same_run(*ck, identity, o.resume);
    if (root) check_run_dir_for_resume(o.out, ck->header.identity);
    run.meta.config = ck->header.config;  // as the run that started reported it
    run.settings.resume = &ck->state;
  }
  const bool writes = root && !o.out.empty();
  std::unique_ptr<SamplesCsv> csv;
  if (writes && ck && o.samples_csv) {  // checked before anything in DIR changes
    csv = std::make_unique<SamplesCsv>(fs::path(o.out) / "samples.csv", run,
                                       ck->header.samples_csv_bytes, ck->header.samples_csv_sha256);
  }
  if (writes) {
    if (!ck) {
      create_output_dir(o.out);
      lock.emplace(o.out, "run");
      clear_for_new_run(o.out, o.force);
    }
    // Written first: until the final manifest, DIR's files are those of an unfinished run.
    write_manifest(o.out, running_manifest(identity));
    if (csv) csv->reopen();
    if (o.samples_csv && !ck)
      csv = std::make_unique<SamplesCsv>(fs::path(o.out) / "samples.csv", run);
    // The config as read, beside its results: `report` and `--resume` work from DIR alone.
    if (!ck) write_file_atomic(fs::path(o.out) / "config.toml", c.source_text);
    if (csv) {
      run.settings.on_sample = [&csv](std::uint64_t i, const SampleResult& r) { csv->add(i, r); };
    }
    const CheckpointHeader header{identity, run.meta.config, 0, {}};
    run.settings.checkpoint_every = o.checkpoint_every;
    run.settings.on_checkpoint = [&csv, header, dir = o.out](const PipelineState& state) {
      CheckpointHeader h = header;
      if (csv) {
        h.samples_csv_bytes = csv->flush();
        h.samples_csv_sha256 = csv->sha256();
      }
      write_checkpoint(checkpoint_path(dir), h, state);
    };
  }
  const StopSignalGuard signals;
  run.settings.stop_flag = &signals.flag();
  TerminalProgress progress(stderr, o.progress);
  const RunResult result = execute_run_distributed(run, &progress);
  const bool interrupted = result.stop_reason == StopReason::interrupted;
  const LifeStatistics stats = run_statistics(result, run.mc.confidence, questions);
  const LifeAnalysis life = analyze_lives(result, stats);
  nlohmann::json summary = summary_json(run.meta, run.inputs, result, stats, life);
  summary["interrupted"] = interrupted;
  const std::string summary_bytes = summary.dump(2) + "\n";
  if (writes) {
    write_file_atomic(fs::path(o.out) / "summary.json", summary_bytes);
    if (csv) csv->commit();
    std::error_code ec;
    if (!interrupted) fs::remove(checkpoint_path(o.out), ec);  // the run is complete
    write_final_manifest(o.out, identity, interrupted, summary_bytes, csv.get());
  }
  if (root && o.json) {
    std::cout << summary_bytes;
  } else if (root) {
    std::cout << summary_text(run.meta, run.inputs, result, stats, life);
    if (!o.out.empty()) std::cout << fmt::format("wrote {}/summary.json\n", o.out);
  }
  if (interrupted) {
    if (root) report_interruption(o, result, run, signals.signal());
    throw CommandExit(kExitInterrupted);
  }
  if (o.report && root) write_report(o.out, std::nullopt, o.json);
}

}  // namespace

void register_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Monte-Carlo life distribution: sampled particles and uncertain inputs through the "
      "oneTBB pipeline (and over MPI ranks under mpirun, when built with SERVOLIFE_MPI)");
  StudyOptionText text("Number of samples N (with plan sobol a power of two)", "summary.json");
  text.config_help = "TOML config file (with --resume: default DIR/config.toml)";
  text.config_required = false;
  text.out_help = "Directory for summary.json, config.toml (and samples.csv)";
  add_study_options(cmd, *o, text);
  cmd->add_flag("--samples-csv", o->samples_csv, "Also write DIR/samples.csv (one row a sample)");
  cmd->add_flag("--report", o->report, "Also write DIR/report.html and DIR/report.md");
  add_whole_option(
      cmd, "--checkpoint-every", [o](std::uint64_t v) { o->checkpoint_every = v; }, 1,
      kMaxSamplesOption, "1 to 1e12", "K",
      "Write DIR/checkpoint.bin every K samples (rounded up to a batch boundary; an "
      "interrupted run with --out always writes one)",
      "only when interrupted");
  cmd->add_option("--resume", o->resume,
                  with_default("Continue the run saved in DIR (DIR/checkpoint.bin, "
                               "DIR/config.toml); the result equals the uninterrupted run's",
                               "none"))
      ->type_name("DIR");
  cmd->add_flag("--force", o->force,
                "Into a --out DIR holding another run's files: remove them first (only the "
                "files DIR/manifest.json lists); without it such a run is refused");
  add_number_list_option(
      cmd, "--at", [o](std::vector<double> v) { o->at = std::move(v); }, 0.0, 1e12,
      "0 to the horizon (flights)", "flights",
      "R(N) with its bounds at these flights, comma-separated (summary.json \"at\")",
      "monte_carlo.at_flights");
  add_number_list_option(
      cmd, "--b-lives",
      [o](std::vector<double> v) {
        for (double p : v) {
          if (!(p > 0.0 && p < 100.0)) {
            throw InputError(
                fmt::format("--b-lives {}: {} is out of range; allowed: 0 < p < 100 "
                            "(percent)",
                            fmt::join(v, ","), p));
          }
        }
        o->b_lives = std::move(v);
      },
      0.0, 100.0, "0 < p < 100 (percent)", "%",
      "B_p at these p (percent), comma-separated, besides B1, B10, B50 (summary.json "
      "\"b_lives\")",
      "monte_carlo.b_lives_percent");
  add_number_option(
      cmd, "--one-sided", [o](double v) { o->one_sided = v; }, 0.5, 1.0, true, "0.5 < level < 1",
      "-", "Also a one-sided lower bound at this level on every B-life and on R at --at",
      "monte_carlo.one_sided_confidence, else none");
  cmd->callback([o] { run_monte_carlo(*o); });
}

}  // namespace servolife
