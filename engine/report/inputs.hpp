#pragma once
// What a report is made from: the run directory written by `servolife run --out DIR`
// (summary.json, config.toml, optionally samples.csv), read and checked once.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/config/config.hpp"
#include "engine/report/samples.hpp"

namespace servolife {

// The sensitivity studies written into the same DIR (servolife sobol/elasticity/sweep/require
// --out DIR), each optional; read by load_study_inputs (engine/report/studies.cpp).
struct StudyInputs {
  std::optional<nlohmann::json> sobol, elasticity, sweep, require;
  bool empty() const { return !sobol && !elasticity && !sweep && !require; }
};
// InputError when a present study file is not a JSON object.
StudyInputs load_study_inputs(const std::filesystem::path& dir);

struct ReportInputs {
  std::filesystem::path dir;
  nlohmann::json summary;              // DIR/summary.json, checked by load_report_inputs
  std::optional<Config> config;        // DIR/config.toml, if present and valid
  std::string config_note;             // why `config` is empty
  std::optional<SampleLives> samples;  // DIR/samples.csv, streamed (engine/report/samples.hpp)
  std::string samples_note;            // why `samples` is empty
  StudyInputs studies;
  std::string run_date;   // when summary.json was written (UTC)
  std::string generated;  // when the report was made (UTC, or as given)
};

// Read DIR. InputError naming the file and what is wrong when summary.json is missing, not
// JSON, or lacks a field every report needs (sample count, life mean, the B-life objects,
// reliability, modes); every field that may be null (docs/running.md "summary.json") is optional.
ReportInputs load_report_inputs(const std::filesystem::path& dir, std::string generated);

// A JSON document the report reads (summary.json, a study's JSON): InputError naming `file`
// when it is not JSON or nested deeper than kMaxReportJsonDepth.
inline constexpr int kMaxReportJsonDepth = 64;
nlohmann::json parse_report_json(const std::string& text, const std::filesystem::path& file);

// summary.json's text parsed and checked as load_report_inputs does (`file` names it in the
// InputError).
nlohmann::json parse_summary(const std::string& text, const std::filesystem::path& file);

// summary.json's life_histogram when it has one to draw (the report then needs no histogram
// from samples.csv).
const nlohmann::json* summary_histogram(const nlohmann::json& summary);

// The report date: `date` if given, else SOURCE_DATE_EPOCH (seconds, reproducible builds
// convention), else now; as "YYYY-MM-DD HH:MM UTC". InputError for a malformed epoch.
std::string report_date(const std::optional<std::string>& date);

// Lives of 0: valves that fail at installation in their starting oil. From life_fits when
// the run fitted distributions, else from the reliability grid's R(0) and its bounds.
struct ZeroLife {
  double fraction = 0;
  std::optional<double> lower, upper, count;
};
std::optional<ZeroLife> zero_life(const nlohmann::json& summary);

// Field access for the report writers: a finite number at a JSON pointer, or empty.
std::optional<double> json_number(const nlohmann::json& j, const std::string& pointer);
// The object/array at a pointer, or nullptr if absent or of another type.
const nlohmann::json* json_object(const nlohmann::json& j, const std::string& pointer);
const nlohmann::json* json_array(const nlohmann::json& j, const std::string& pointer);
// The boolean at a pointer, or `otherwise` if absent or not a boolean.
bool json_bool(const nlohmann::json& j, const std::string& pointer, bool otherwise);
std::string json_text(const nlohmann::json& j, const std::string& pointer,
                      const std::string& otherwise = "not recorded");

// Number formatting shared by the HTML and Markdown reports.
std::string format_flights(const std::optional<double>& v);  // "14294", "—" if empty
std::string format_percent(const std::optional<double>& share, int decimals = 1);
std::string format_general(const std::optional<double>& v, int significant = 4);

}  // namespace servolife
