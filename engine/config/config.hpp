#pragma once
// The validated, plain configuration of a run. Parsed once from TOML by load_config();
// engine code reads these structs, never the raw document.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/config/clamping.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/config/erosion.hpp"
#include "engine/config/life.hpp"
#include "engine/config/monte_carlo.hpp"
#include "models/mission.hpp"
#include "models/valve_params.hpp"

namespace servolife {

class TableReader;

// Why the step-response keys (valve dynamics, solver, the settling and overshoot criteria) are
// inert for the Monte-Carlo life model.
inline constexpr std::string_view kStepResponseOnly =
    "the life model takes kp_crit from the static force balance of Eq. 49 (the spool at rest on "
    "the supply edge), not from a step response: the key is read by step, threshold and "
    "sensitivity";
struct KeyDoc;
struct TomlDocument;

struct Config {
  std::string source;       // the file it came from
  std::string sha256;       // hash of the file's bytes, for run metadata
  std::string source_text;  // the file's bytes as read (copied to DIR/config.toml by run)

  ValveParams valve{};
  Demand demand{};
  FailureCriteria criteria{};
  SolverSettings solver{};
  ContaminationSettings contamination{};
  MissionProfile mission{};
  LifeSettings life{};
  ClampingConfig clamping{};         // [clamping]: spool clamping (Eqs. 33-48)
  ErosionParams erosion{};           // [erosion]: boss erosion rate (Sec. 5.1, Eq. 29)
  PilotGainModel gain{};             // [pilot_gain]: erosion length -> pressure gain (Eqs. 30-32)
  MonteCarloSettings monte_carlo{};  // [monte_carlo] (optional: defaults)
  std::vector<UncertainParameter> uncertainty;  // [[uncertainty.parameter]] (optional)
  std::vector<DerivedValue> derived;            // derived_params.hpp: derived or overridden
  // The parsed document with its read record (TomlDocument::model_reads/inert): which keys the
  // life model reads, for study paths (config_override) and uncertain inputs.
  std::shared_ptr<const TomlDocument> document;
};

// InputError unless the Monte-Carlo life model reads `path` as configured (study paths and
// [[uncertainty.parameter]] paths): "key 'PATH' is not read by the life model: WHY". `where`
// prefixes the message (file:line of the uncertain input; empty for a study path).
void require_life_model_reads(const Config& c, std::string_view path, std::string_view where);

// Parse, read every section, reject unknown keys, then validate(). Throws InputError.
Config load_config(const std::filesystem::path& file);
Config load_config_string(std::string_view text, const std::string& name);
// load_config that also hands back every key the readers asked for (`servolife config-keys`).
Config load_config_recording(const std::filesystem::path& file, std::vector<KeyDoc>* keys);
// The read path of load_config on an already parsed document (every section reader,
// reject_unused, validate, uncertain inputs); source/sha256/source_text are left empty.
// engine/config/override.cpp edits the document before reading it (sweeps, inversions).
Config read_config_document(const std::shared_ptr<TomlDocument>& doc);

// Section readers (one per config table, each in its own engine/config_*.cpp).
ValveParams read_valve(const TableReader& t);
Demand read_demand(const TableReader& t);
FailureCriteria read_criteria(const TableReader& t);
SolverSettings read_solver(const TableReader& t);

// The cross-field conditions of engine/config/model_conditions.hpp (Ka > Km, e1 < h, a stable
// linear model, ...) on the fixed values: the first violated row's message at its key's
// file:line (`reader` locates keys). Run after resolve_derived.
void validate(const Config& config, const TableReader& reader);
// The same rows for every valve the uncertain inputs can sample: each row is checked at the
// corners of its inputs' sampled ranges (their quantiles at the clamped ends of u). Throws
// InputError naming the input's file:line, the corner values and the row's message.
struct UncertainInput;
void validate_sampled_inputs(const Config& config, const std::vector<UncertainInput>& inputs);

}  // namespace servolife
