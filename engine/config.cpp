#include "engine/config.hpp"

#include <fmt/format.h>

#include "engine/input_error.hpp"
#include "engine/output.hpp"
#include "engine/sha256.hpp"
#include "engine/toml_limits.hpp"
#include "engine/toml_reader.hpp"
#include "engine/uncertain_inputs.hpp"

namespace servolife {

Config read_config_document(const std::shared_ptr<TomlDocument>& doc) {
  const TableReader root(doc);
  Config c;
  c.source = doc->file;
  c.valve = read_valve(root.table("valve"));
  c.demand = read_demand(root.table("demand"));
  c.criteria = read_criteria(root.table("criteria"));
  c.solver = read_solver(root.table("solver"));
  c.contamination = read_contamination(root.table("contamination"));
  c.mission = read_mission(root.table("mission"));
  c.life = read_life(root.table("life"));
  c.clamping = read_clamping(root.table("clamping"));
  c.erosion = read_erosion(root.table("erosion"));
  c.gain = read_pilot_gain(root.table("pilot_gain"));
  if (const auto mc = root.optional_table("monte_carlo")) c.monte_carlo = read_monte_carlo(*mc);
  if (const auto u = root.optional_table("uncertainty")) c.uncertainty = read_uncertainty(*u);
  root.reject_unused();
  validate(c, root);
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
