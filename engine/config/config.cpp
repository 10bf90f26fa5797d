#include "engine/config/config.hpp"

#include <fmt/format.h>

#include "engine/config/derived_params.hpp"
#include "engine/config/renamed_keys.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/toml/limits.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/output.hpp"
#include "engine/util/sha256.hpp"

namespace servolife {

namespace {

// The trajectory sets the class of every interval of the life model.
void explain_contamination(TomlDocument& doc) {
  const auto kind = doc.choices.find("life.trajectory.kind");
  const std::string where = kind == doc.choices.end() ? "" : " (" + kind->second + ")";
  for (auto& [path, why] : doc.inert) {
    if (!path.starts_with("contamination.")) continue;
    why = fmt::format(
        "the life model follows [life.trajectory]{}, whose start_class (or class list) sets "
        "the class of each interval; [contamination] is read by the single-class commands "
        "(curves, the report's figures)",
        where);
  }
}

// Every [[uncertainty.parameter]] path must be a key the life model reads. An input that is
// another parameterisation of a key (eccentricity_fraction of eccentricity_um) needs that key
// read, and then makes it inert.
void check_uncertain_paths(Config& c, TomlDocument& doc) {
  for (const UncertainParameter& p : c.uncertainty) {
    const std::string_view replaced = replaced_key(p.path);
    if (replaced.empty()) continue;
    if (life_model_use(doc, replaced).kind == KeyUse::Kind::read) {
      doc.model_reads.erase(std::string(replaced));
      doc.inert[std::string(replaced)] = fmt::format(
          "the uncertain input \"{}\" ({}) sets it (e1 = fraction·h per sample)", p.path, p.where);
    }
  }
  for (const UncertainParameter& p : c.uncertainty) {
    if (find_input(p.path) == nullptr) continue;  // resolve_uncertain_inputs: "did you mean"
    const std::string_view replaced = replaced_key(p.path);
    if (!replaced.empty()) {
      if (doc.inert.count(std::string(replaced)) == 0) {
        require_life_model_reads(c, replaced,
                                 fmt::format("{}: key 'uncertainty.parameter.path': \"{}\" sets "
                                             "'{}', which",
                                             p.where, p.path, replaced));
      }
      continue;
    }
    require_life_model_reads(
        c, p.path, fmt::format("{}: key 'uncertainty.parameter.path': \"{}\"", p.where, p.path));
  }
}

// A derived value the life model reads makes the life model read its primaries too, even those
// read as inert for their own section (Ph is step-response only, but sets Δp = Ph − Pr).
void mark_derived_primaries(const std::vector<DerivedValue>& derived, TomlDocument& doc) {
  for (const DerivedValue& d : derived) {
    if (d.overridden) continue;
    if (life_model_use(doc, d.definition->path).kind != KeyUse::Kind::read) continue;
    for (const std::string_view p : d.definition->primaries) {
      doc.inert.erase(std::string(p));
      doc.model_reads.insert(std::string(p));
    }
  }
}

}  // namespace

void require_life_model_reads(const Config& c, std::string_view path, std::string_view where) {
  if (c.document == nullptr) return;
  const KeyUse use = life_model_use(*c.document, path);
  if (use.kind == KeyUse::Kind::read) return;
  throw InputError(fmt::format("{} is not read by the life model: {}",
                               where.empty() ? fmt::format("key '{}'", path) : std::string(where),
                               use.why));
}

Config read_config_document(const std::shared_ptr<TomlDocument>& doc) {
  for (const RenamedKey& r : renamed_keys()) {
    doc->renamed[std::string(r.old_path)] = {std::string(r.new_path), std::string(r.why)};
  }
  const TableReader root(doc);
  Config c;
  c.source = doc->file;
  c.valve = read_valve(root.table("valve"));
  c.demand = read_demand(root.table("demand"));
  c.criteria = read_criteria(root.table("criteria"));
  c.solver = read_solver(root.table("solver").not_in_life_model(std::string(kStepResponseOnly)));
  // The reason is completed once the trajectory is read (explain_contamination).
  c.contamination =
      read_contamination(root.table("contamination").not_in_life_model("the trajectory"));
  c.mission = read_mission(root.table("mission"));
  c.life = read_life(root.table("life"));
  c.clamping = read_clamping(root.table("clamping"));
  c.erosion = read_erosion(root.table("erosion"));
  c.gain = read_pilot_gain(root.table("pilot_gain"));
  if (const auto mc = root.optional_table("monte_carlo")) {
    c.monte_carlo = read_monte_carlo(*mc);
    const std::string why =
        mission_flights_violation(c.monte_carlo.at_flights, c.life.trajectory.horizon);
    if (!why.empty()) mc->fail("at_flights", why);
  }
  if (const auto u = root.optional_table("uncertainty")) c.uncertainty = read_uncertainty(*u);
  explain_contamination(*doc);
  c.derived = resolve_derived(c);
  mark_derived_primaries(c.derived, *doc);
  root.reject_unused();
  validate(c, root);
  c.document = doc;
  check_uncertain_paths(c, *doc);
  // Reports bad paths and supports now, and cross-field conditions that a sample can break.
  validate_sampled_inputs(c, resolve_uncertain_inputs(c.uncertainty));
  return c;
}

Config load_config(const std::filesystem::path& file) {
  return load_config_string(read_config_file(file), file.string());
}

Config load_config_string(std::string_view text, const std::string& name) {
  Config c = read_config_document(parse_toml_string(text, name));
  c.sha256 = sha256_hex(text);
  c.source_text = std::string(text);
  return c;
}

Config load_config_recording(const std::filesystem::path& file, std::vector<KeyDoc>* keys) {
  const std::string text = read_config_file(file);
  const auto doc = parse_toml_string(text, file.string());
  Config c = read_config_document(doc);  // the read path of load_config
  c.sha256 = sha256_hex(text);
  c.source_text = text;
  if (keys != nullptr) *keys = std::move(doc->key_docs);
  return c;
}

}  // namespace servolife
