#pragma once
// The result documents of a Monte-Carlo run: summary.json (schema in docs/running.md) and the
// readable summary printed on stdout.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config/config.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/stats/kaplan_meier.hpp"
#include "engine/stats/life_fit.hpp"
#include "engine/stats/life_statistics.hpp"

namespace servolife {

// A derived parameter of the run (engine/config/derived_params.hpp), as summary.json reports it.
struct DerivedParameterReport {
  std::string path, unit, formula;
  std::string source;          // "derived", "override" (the config writes it) or "uncertain"
  double value = 0.0;          // what the model uses (the nominal value when uncertain)
  double formula_value = 0.0;  // what the formula gives from the config's primaries
};

struct RunMetadata {
  std::string config;
  std::string config_sha256;
  std::string plan;
  std::uint64_t seed = 0;
  std::uint64_t requested_samples = 0;
  std::uint32_t erosion_particles = 0;
  std::uint32_t clamping_particles = 0;
  std::string trajectory;
  std::string version;
  std::uint32_t sample_revision = 0;  // kSampleRevision of the build that ran the samples
  std::vector<DerivedParameterReport> derived;
};

// ISO 8601 UTC, to the second ("2026-12-14T23:45:12Z"): summary.json's timing.finished_utc.
std::string utc_timestamp(std::chrono::system_clock::time_point t);

// The questions a user asks of a run (run --at, --b-lives, --one-sided, or [monte_carlo]
// at_flights, b_lives_percent, one_sided_confidence): R at mission times, B_p at chosen p, a
// one-sided lower bound beside the two-sided intervals.
struct LifeQuestions {
  std::vector<double> at_flights;   // flights, each within [0, horizon]
  std::vector<double> b_levels;     // fractions in (0, 1)
  std::optional<double> one_sided;  // level in (0.5, 1)
};

// Statistics with the reliability grid chosen from the data (0 to the largest failure life,
// capped at the horizon), B1, B10, B50 and the questions' levels.
LifeStatistics run_statistics(const RunResult& r, double confidence, const LifeQuestions& q = {});

// A B-life as JSON: {value, lower, upper, censored}, null where absent (summary.json's form).
nlohmann::json quantile_json(const LifeQuantile& q);
// summary.json's "life" object (statistics that need two samples are null below that).
nlohmann::json life_json(const LifeStatistics& s);
// summary.json's "statistics_source": which statistics come from the quantile sketch.
nlohmann::json statistics_source_json(const LifeStatistics& s);
// summary.json's "failure_modes" object.
nlohmann::json failure_modes_json(const LifeStatistics& s);

// Parametric fits, Kaplan-Meier and histogram of a run's lives (engine/stats/life_fit.hpp,
// engine/stats/kaplan_meier.hpp). They need the exact lives: past the accumulator's exact-storage
// cap (sketch only) the fits are omitted with that reason and the Kaplan-Meier curve and the
// histogram are empty.
struct LifeAnalysis {
  bool exact = true;
  LifeFitReport fits;
  KaplanMeier kaplan_meier;  // thinned to at most 500 steps (first and last kept), with band
  LifeHistogram histogram;
  std::uint64_t zero_lives = 0;
  std::uint64_t censored = 0;
};
LifeAnalysis analyze_lives(const RunResult& r, const LifeStatistics& s);

nlohmann::json summary_json(const RunMetadata& meta, const std::vector<UncertainInput>& inputs,
                            const RunResult& r, const LifeStatistics& s, const LifeAnalysis& a);

std::string summary_text(const RunMetadata& meta, const std::vector<UncertainInput>& inputs,
                         const RunResult& r, const LifeStatistics& s, const LifeAnalysis& a);

}  // namespace servolife
