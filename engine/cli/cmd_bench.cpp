// `servolife bench [CONFIG...]`: throughput of the real Monte-Carlo pipeline (run_samples on
// the config's evaluator and plan) at each thread count, and where a sample's time goes.
//  - Throughput: per config and thread count, one warm-up run (a tenth of the samples, at
//    least one batch), then `repeat` timed runs of N samples, interleaved across the thread
//    counts; the median and the best of their samples/s (accumulated samples / run_samples'
//    elapsed time), the speed-up over the first thread count and the parallel efficiency
//    (speed-up / thread ratio) of each. On a machine shared with other load the best run is
//    the steadier estimate of what the engine does.
//  - Independent threads: beside each timed run above one thread, the same samples split into
//    contiguous ranges evaluated by plain std::threads with nothing shared (independent_rate):
//    the machine's own speed-up on this work, against which the pipeline's is judged (on a VM
//    two vCPUs need not give two cores' worth).
//  - Stage shares: a separate single-thread pass over the same N samples, batch by batch as
//    the pipeline does (plan points, LifeEvaluator::evaluate_timed, summarize, merge_batch),
//    with a steady_clock read at every stage boundary inside the sample (the evaluator's
//    template instantiation with clock reads; the timed runs use the one without) and around
//    the plan fill and the accumulation of each batch. The measured cost of one clock read is
//    subtracted from every interval. The throughput runs are not instrumented.
#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/cli/cli.hpp"
#include "engine/cli/values.hpp"
#include "engine/config/config.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/run/life_evaluator.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/version.hpp"

namespace servolife {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchOptions {
  std::vector<std::string> configs;
  std::vector<int> threads{1, 2};
  std::uint64_t samples = 200'000;
  int repeat = 5;
  bool json = false;
};

// Stage names in report order: the evaluator's stages, then the two outside it.
constexpr std::array<const char*, kSampleStages + 1> kStageNames = {
    "parameters", "erosion", "clamping", "critical_values", "walk", "accumulation"};

struct ThroughputPoint {
  int threads = 0;
  std::vector<double> samples_per_s;  // each timed run
  double median = 0.0;
  double best = 0.0;  // the fastest run: the one least slowed by the machine's other load
  // The same samples split statically over `threads` plain threads (independent_rate), for
  // thread counts above 1: what the machine's cores give on this work with nothing shared.
  std::vector<double> independent_per_s;
  double independent_median = 0.0;
  double independent_best = 0.0;
};

struct StageReport {
  std::uint64_t samples = 0;
  double clock_read_s = 0.0;                        // cost of one steady_clock read
  std::array<double, kSampleStages + 1> seconds{};  // corrected for the clock reads
  double plan_seconds = 0.0;                        // plan points, part of "parameters"
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Mean cost of one Clock::now() [s], over a loop of reads.
double clock_read_cost() {
  constexpr int kReads = 200'000;
  const Clock::time_point t0 = Clock::now();
  Clock::time_point last = t0;
  for (int i = 0; i < kReads; ++i) last = Clock::now();
  return std::chrono::duration<double>(last - t0).count() / kReads;
}

PreparedRun prepared(const Config& c, std::uint64_t samples, int threads) {
  RunOverrides o;
  o.samples = samples;
  o.threads = threads;
  PreparedRun run = prepare_run(c, o);
  run.settings.stopping = StoppingRule::fixed(samples);  // no target-based early stop
  return run;
}

// Samples [first, last) batch by batch as the pipeline's stages do (plan fill, evaluate,
// summarize, merge), on the calling thread, into its own accumulator.
std::uint64_t evaluate_range(const PreparedRun& run, std::uint64_t first, std::uint64_t last) {
  const LifeEvaluator& evaluator = *run.evaluator;
  const std::size_t batch = run.settings.batch_size;
  const std::size_t D = evaluator.dimensions();
  const AccumulatorSettings acc_settings = accumulator_settings(run.settings);
  Accumulator acc(acc_settings);
  PlanCursor cursor = run.plan->cursor();
  BatchScratch scratch;
  BatchSummary summary;
  std::vector<double> u(batch * D);
  std::vector<SampleResult> out(batch);
  for (std::uint64_t b = first; b < last; b += batch) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(batch, last - b));
    const std::span<double> ub(u.data(), n * D);
    const std::span<SampleResult> ob(out.data(), n);
    cursor.fill(run.settings.seed, b, ub);
    evaluator.evaluate(run.settings.seed, b, ub, ob, scratch);
    acc.summarize(ob, summary);
    acc.merge_batch(summary);
  }
  return acc.count();
}

// The run's samples split into `threads` contiguous ranges of whole batches, each evaluated by
// its own std::thread (evaluate_range: no TBB, no token, no shared accumulator) and timed by
// it; the sum of the threads' samples/s: what this machine's cores give on this work when
// they run at once with nothing shared (each thread's rate over its own time, so that one
// finishing early does not count as idle). Below the thread ratio times the 1-thread rate
// by whatever the cores share: caches, memory bandwidth, on a VM the host's other load.
double independent_rate(const PreparedRun& run, int threads) {
  const std::uint64_t samples = run.settings.stopping.samples;
  const std::uint64_t batch = run.settings.batch_size;
  const std::uint64_t batches = (samples + batch - 1) / batch;
  std::vector<double> rates(static_cast<std::size_t>(threads), 0.0);
  std::vector<std::thread> pool;
  std::uint64_t total = 0;
  for (int t = 0; t < threads; ++t) {
    const auto k = static_cast<std::uint64_t>(t);
    const std::uint64_t first = std::min(samples, batches * k / threads * batch);
    const std::uint64_t last = std::min(samples, batches * (k + 1) / threads * batch);
    total += last - first;
    pool.emplace_back([&run, &rates, t, first, last] {
      const Clock::time_point t0 = Clock::now();
      const std::uint64_t n = evaluate_range(run, first, last);
      rates[static_cast<std::size_t>(t)] = static_cast<double>(n) / seconds_since(t0);
    });
  }
  for (std::thread& th : pool) th.join();
  assert(total == samples);
  double sum = 0.0;
  for (double r : rates) sum += r;
  return sum;
}

// Every thread count's warm-up, then the timed runs interleaved (1, 2, 1, 2, ...), so that a
// change of the machine's other load during the measurement falls on every thread count
// alike instead of on the last one measured.
std::vector<ThroughputPoint> measure_throughput(const Config& c, const BenchOptions& o) {
  std::vector<ThroughputPoint> points;
  std::vector<PreparedRun> runs;
  const std::uint64_t warm = std::max<std::uint64_t>(o.samples / 10, 1024);
  for (int threads : o.threads) {
    const PreparedRun warm_run = prepared(c, warm, threads);
    run_samples(warm_run.settings, *warm_run.evaluator, *warm_run.plan);
    ThroughputPoint point;
    point.threads = threads;
    points.push_back(std::move(point));
    runs.push_back(prepared(c, o.samples, threads));
  }
  for (int r = 0; r < o.repeat; ++r) {
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const RunResult result = run_samples(runs[k].settings, *runs[k].evaluator, *runs[k].plan);
      points[k].samples_per_s.push_back(static_cast<double>(result.accumulator.count()) /
                                        result.elapsed_s);
      if (points[k].threads > 1) {
        points[k].independent_per_s.push_back(independent_rate(runs[k], points[k].threads));
      }
    }
  }
  for (ThroughputPoint& p : points) {
    p.median = median(p.samples_per_s);
    p.best = *std::max_element(p.samples_per_s.begin(), p.samples_per_s.end());
    if (!p.independent_per_s.empty()) {
      p.independent_median = median(p.independent_per_s);
      p.independent_best =
          *std::max_element(p.independent_per_s.begin(), p.independent_per_s.end());
    }
  }
  return points;
}

// The instrumented single-thread pass (see the file comment).
StageReport measure_stages(const Config& c, std::uint64_t samples) {
  const PreparedRun run = prepared(c, samples, 1);
  const LifeEvaluator& evaluator = *run.evaluator;
  StageReport report;
  report.samples = samples;
  report.clock_read_s = clock_read_cost();
  const std::size_t batch = run.settings.batch_size;
  const std::size_t D = evaluator.dimensions();
  const AccumulatorSettings acc_settings = accumulator_settings(run.settings);
  Accumulator acc(acc_settings);
  const Accumulator binner(acc_settings);
  PlanCursor cursor = run.plan->cursor();
  BatchScratch scratch;
  BatchSummary summary;
  std::vector<double> u(batch * D);
  std::vector<SampleResult> out(batch);
  StageTimes times;
  double accumulation = 0.0;
  std::uint64_t batches = 0;
  for (std::uint64_t first = 0; first < samples; first += batch) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(batch, samples - first));
    const std::span<double> ub(u.data(), n * D);
    const std::span<SampleResult> ob(out.data(), n);
    const Clock::time_point t0 = Clock::now();
    cursor.fill(run.settings.seed, first, ub);
    report.plan_seconds += seconds_since(t0);
    evaluator.evaluate_timed(run.settings.seed, first, ub, ob, scratch, times);
    const Clock::time_point t1 = Clock::now();
    binner.summarize(ob, summary);
    acc.merge_batch(summary);
    accumulation += seconds_since(t1);
    ++batches;
  }
  const double read = report.clock_read_s;
  for (std::size_t k = 0; k < kSampleStages; ++k) {
    report.seconds[k] = std::max(0.0, times.seconds[k] - static_cast<double>(times.laps[k]) * read);
  }
  // The plan fill and the evaluator's first interval of each batch share the read at t0.
  report.plan_seconds = std::max(0.0, report.plan_seconds - static_cast<double>(batches) * read);
  report.seconds[0] += report.plan_seconds;
  report.seconds[kSampleStages] = std::max(0.0, accumulation - static_cast<double>(batches) * read);
  return report;
}

nlohmann::json config_json(const std::string& path, const std::vector<ThroughputPoint>& points,
                           const StageReport& stages) {
  nlohmann::json j;
  j["config"] = path;
  nlohmann::json tp = nlohmann::json::array();
  const ThroughputPoint& base = points.front();
  for (const ThroughputPoint& p : points) {
    const double speedup = p.median / base.median;
    const double best_speedup = p.best / base.best;
    tp.push_back({{"threads", p.threads},
                  {"samples_per_s", p.median},
                  {"runs_samples_per_s", p.samples_per_s},
                  {"speedup", speedup},
                  {"efficiency", speedup * base.threads / p.threads},
                  {"best_samples_per_s", p.best},
                  {"best_speedup", best_speedup},
                  {"best_efficiency", best_speedup * base.threads / p.threads}});
    if (!p.independent_per_s.empty()) {
      tp.back()["independent"] = {{"samples_per_s", p.independent_median},
                                  {"runs_samples_per_s", p.independent_per_s},
                                  {"best_samples_per_s", p.independent_best},
                                  {"speedup", p.independent_median / base.median},
                                  {"pipeline_fraction", p.median / p.independent_median}};
    }
  }
  j["throughput"] = tp;
  double total = 0.0;
  for (double s : stages.seconds) total += s;
  nlohmann::json st;
  st["samples"] = stages.samples;
  st["threads"] = 1;
  st["us_per_sample"] = 1e6 * total / static_cast<double>(stages.samples);
  st["clock_read_ns"] = 1e9 * stages.clock_read_s;
  nlohmann::json shares, per_sample;
  for (std::size_t k = 0; k < kStageNames.size(); ++k) {
    shares[kStageNames[k]] = total > 0.0 ? stages.seconds[k] / total : 0.0;
    per_sample[kStageNames[k]] = 1e6 * stages.seconds[k] / static_cast<double>(stages.samples);
  }
  st["share"] = shares;
  st["us_per_sample_by_stage"] = per_sample;
  st["plan_us_per_sample"] = 1e6 * stages.plan_seconds / static_cast<double>(stages.samples);
  j["stages"] = st;
  return j;
}

std::string config_text(const nlohmann::json& j) {
  std::string s = fmt::format(
      "{}\n  threads  samples/s  speed-up  efficiency  |  best run  speed-up  "
      "(median and best of {} interleaved runs)\n",
      j["config"].get<std::string>(), j["throughput"][0]["runs_samples_per_s"].size());
  for (const auto& p : j["throughput"]) {
    s += fmt::format("  {:>7}  {:>9.0f}  {:>7.2f}x  {:>9.0f} %  |  {:>8.0f}  {:>7.2f}x\n",
                     p["threads"].get<int>(), p["samples_per_s"].get<double>(),
                     p["speedup"].get<double>(), 100.0 * p["efficiency"].get<double>(),
                     p["best_samples_per_s"].get<double>(), p["best_speedup"].get<double>());
  }
  for (const auto& p : j["throughput"]) {
    if (!p.contains("independent")) continue;
    const auto& ind = p["independent"];
    s += fmt::format(
        "  {} independent threads (the samples split, no TBB; sum of their rates): {:.0f} (best "
        "{:.0f}), "
        "{:.2f}x the median {}-thread rate; the pipeline reaches {:.0f} % of it\n",
        p["threads"].get<int>(), ind["samples_per_s"].get<double>(),
        ind["best_samples_per_s"].get<double>(), ind["speedup"].get<double>(),
        j["throughput"][0]["threads"].get<int>(), 100.0 * ind["pipeline_fraction"].get<double>());
  }
  const auto& st = j["stages"];
  s += fmt::format("  stages (1 thread, instrumented pass, {:.2f} us/sample):\n",
                   st["us_per_sample"].get<double>());
  for (const char* name : kStageNames) {
    s += fmt::format("    {:<16} {:>5.1f} %  {:>6.3f} us\n", name,
                     100.0 * st["share"][name].get<double>(),
                     st["us_per_sample_by_stage"][name].get<double>());
  }
  return s;
}

void check_options(const BenchOptions& o) {
  if (o.samples == 0) throw InputError("--samples: must be >= 1");
  if (o.repeat < 1) throw InputError(fmt::format("--repeat {}: must be >= 1", o.repeat));
  if (o.threads.empty()) throw InputError("--threads: give at least one thread count");
  for (int t : o.threads) {
    if (t < 1) throw InputError(fmt::format("--threads {}: thread counts must be >= 1", t));
  }
  for (const std::string& c : o.configs) {
    if (!std::filesystem::exists(c)) throw InputError(fmt::format("{}: no such config file", c));
  }
}

void run_bench(BenchOptions o) {
  if (o.configs.empty()) o.configs = {"configs/uq-baseline.toml", "configs/baseline.toml"};
  check_options(o);
  nlohmann::json doc;
  doc["servolife_version"] = kVersion;
  doc["hardware_threads"] = std::thread::hardware_concurrency();
  doc["samples"] = o.samples;
  doc["repeat"] = o.repeat;
  doc["configs"] = nlohmann::json::array();
  for (const std::string& path : o.configs) {
    const Config c = load_config(path);
    const std::vector<ThroughputPoint> points = measure_throughput(c, o);
    const StageReport stages = measure_stages(c, o.samples);
    nlohmann::json j = config_json(path, points, stages);
    if (!o.json) std::cout << config_text(j) << std::flush;
    doc["configs"].push_back(std::move(j));
  }
  if (o.json) std::cout << doc.dump(2) << '\n';
}

}  // namespace

void register_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Throughput of the Monte-Carlo pipeline (samples/s per thread count, median of repeats "
      "after a warm-up; speed-up, efficiency) and the time share of each stage of a sample "
      "(separate single-thread pass with a steady_clock read at each stage boundary, the "
      "cost of a read subtracted; the timed runs carry no timing code)");
  cmd->add_option("configs", o->configs,
                  "Config files (default: configs/uq-baseline.toml configs/baseline.toml, "
                  "relative to the working directory)")
      ->type_name("FILE...");
  // One word (a list), so that `--threads 1,2 CONFIG` leaves CONFIG to the positional.
  add_number_list_option(
      cmd, "--threads",
      [o](const std::vector<double>& v) {
        o->threads.clear();
        for (double t : v) {
          if (t != std::floor(t)) {
            throw InputError(
                fmt::format("--threads {}: not a whole number; allowed: 1 to 1024", t));
          }
          o->threads.push_back(static_cast<int>(t));
        }
      },
      1.0, static_cast<double>(kMaxThreadsOption), "1 to 1024", "-",
      "Thread counts, comma-separated", "1,2");
  add_whole_option(
      cmd, "--samples", [o](std::uint64_t v) { o->samples = v; }, 1, kMaxSamplesOption, "1 to 1e12",
      "N", "Samples per timed run and in the stage pass", "200000");
  add_whole_option(
      cmd, "--repeat", [o](std::uint64_t v) { o->repeat = static_cast<int>(v); }, 1, 1000,
      "1 to 1000", "R", "Timed runs per thread count", "5");
  cmd->add_flag("--json", o->json, "Print one JSON document (schema in docs/performance.md)");
  cmd->callback([o] { run_bench(*o); });
}

}  // namespace servolife
