// `servolife config-keys CONFIG... [--markdown|--json]`: every key the config readers ask for
// while loading the given configs (exactly as load_config does), with type, unit, allowed
// values and default, grouped by table; then the distributions an [[uncertainty.parameter]]
// takes and the inputs that may be uncertain. With several configs the keys are their union
// (first-seen order), so keys read only in some modes (a trajectory kind, a gain model) are
// listed too. scripts/gen-config-reference.sh writes docs/config-reference.md with it.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "distributions/parameter_distribution.hpp"
#include "engine/cli/cli.hpp"
#include "engine/config/config.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/toml/reader.hpp"

namespace servolife {

namespace {

struct ConfigKeysOptions {
  std::vector<std::string> configs;
  bool markdown = false;
  bool json = false;
};

// One key path, merged over every reader call and every config that asked for it.
struct MergedKey {
  std::string path;
  std::string table;               // dotted path of the enclosing table ("" at the top level)
  std::string key;                 // last component
  std::vector<std::string> types;  // in first-seen order; empty: only presence was asked
  std::vector<std::string> units;  // distinct, non-empty
  std::vector<std::pair<std::string, std::string>> allowed;  // (type, allowed), distinct
  std::string default_value;
  bool required_read = false;        // some typed read required the key
  bool presence_probe = false;       // some reader asked has(key) first (so the key is optional)
  std::vector<std::size_t> read_in;  // indices of the configs that asked for it

  bool required() const { return required_read && !presence_probe; }
  bool is_table() const {
    return std::find_if(types.begin(), types.end(), [](const std::string& t) {
             return t == "table" || t == "array of tables";
           }) != types.end();
  }
  bool is_array_of_tables() const {
    return std::find(types.begin(), types.end(), "array of tables") != types.end();
  }
};

template <class T>
void add_unique(std::vector<T>& v, const T& x) {
  if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (const auto& s : v) {
    if (!out.empty()) out += sep;
    out += s;
  }
  return out;
}

void merge(std::vector<MergedKey>& keys, const std::vector<KeyDoc>& docs, std::size_t config) {
  for (const KeyDoc& d : docs) {
    auto it = std::find_if(keys.begin(), keys.end(),
                           [&](const MergedKey& k) { return k.path == d.path; });
    if (it == keys.end()) {
      MergedKey k;
      k.path = d.path;
      const auto dot = d.path.rfind('.');
      k.table = dot == std::string::npos ? "" : d.path.substr(0, dot);
      k.key = dot == std::string::npos ? d.path : d.path.substr(dot + 1);
      keys.push_back(std::move(k));
      it = std::prev(keys.end());
    }
    MergedKey& k = *it;
    add_unique(k.read_in, config);
    if (d.query == KeyDoc::Query::has) {
      k.presence_probe = true;
      continue;
    }
    if (!d.type.empty()) add_unique(k.types, d.type);
    if (d.query == KeyDoc::Query::is_text) continue;
    if (!d.unit.empty()) add_unique(k.units, d.unit);
    add_unique(k.allowed, std::make_pair(d.type, d.allowed));
    if (k.default_value.empty()) k.default_value = d.default_value;
    k.required_read = k.required_read || d.required;
  }
}

// The parameters of each `dist` of an [[uncertainty.parameter]] (make_distribution's list in
// distributions/parameter_distribution.hpp; tests/test_config_reference.cpp checks it there).
struct DistributionDoc {
  std::string dist;
  std::vector<std::vector<std::string>> parameter_sets;       // alternatives; give exactly one
  std::vector<std::pair<std::string, std::string>> optional;  // name, value when absent
  std::string meaning;
};

const std::vector<DistributionDoc>& distribution_docs() {
  static const std::vector<DistributionDoc> docs = {
      {"fixed", {{"value"}}, {}, "a point mass at value"},
      {"normal", {{"mean", "sd"}}, {}, "normal with mean and standard deviation sd > 0"},
      {"lognormal",
       {{"mu", "sigma"}, {"median", "gsd"}, {"mean", "sd"}},
       {},
       "ln X normal(mu, sigma); or median = e^mu and geometric sd gsd = e^sigma > 1; or the "
       "mean and sd of X"},
      {"uniform", {{"lower", "upper"}}, {}, "uniform on [lower, upper]"},
      {"triangular", {{"lower", "mode", "upper"}}, {}, "triangular, lower <= mode <= upper"},
      {"truncated_normal",
       {{"mean", "sd"}},
       {{"lower", "-inf"}, {"upper", "+inf"}},
       "normal(mean, sd) restricted to [lower, upper]"},
      {"weibull",
       {{"shape", "scale"}},
       {{"location", "0"}},
       "F(x) = 1 - exp(-((x - location)/scale)^shape)"},
  };
  return docs;
}

bool is_distribution_parameter(const std::string& name) {
  for (const DistributionDoc& d : distribution_docs()) {
    for (const auto& set : d.parameter_sets) {
      if (std::find(set.begin(), set.end(), name) != set.end()) return true;
    }
    for (const auto& [n, v] : d.optional) {
      if (n == name) return true;
    }
  }
  return false;
}

constexpr std::string_view kUncertainTable = "uncertainty.parameter[]";

// ---- Markdown ----

std::string cell(std::string s) {
  std::string out;
  for (const char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

std::string config_name(const std::string& file) {
  return std::filesystem::path(file).filename().string();
}

std::string read_in_text(const MergedKey& k, const std::vector<std::string>& configs) {
  if (k.read_in.size() == configs.size()) return "all";
  std::vector<std::string> names;
  for (const std::size_t i : k.read_in) names.push_back(config_name(configs[i]));
  return join(names, ", ");
}

std::string type_text(const MergedKey& k) {
  return k.types.empty() ? "—" : join(k.types, " or ");
}

std::string default_text(const MergedKey& k) {
  if (k.required()) return "required";
  return k.default_value.empty() ? "optional" : k.default_value;
}

// What the typed reads allow; with several types (a class: 7 or "00") each says its own, and a
// type whose read names no allowed values is checked by the reader after reading.
std::string allowed_text(const MergedKey& k) {
  std::vector<std::string> parts;
  for (const std::string& type : k.types) {
    std::vector<std::string> of_type;
    for (const auto& [t, allowed] : k.allowed) {
      if (t == type && !allowed.empty()) add_unique(of_type, allowed);
    }
    if (k.types.size() == 1) {
      if (!of_type.empty()) parts.push_back(join(of_type, "; "));
    } else {
      parts.push_back(fmt::format("{}: {}", type,
                                  of_type.empty() ? "checked by the reader" : join(of_type, "; ")));
    }
  }
  if (!parts.empty()) return join(parts, "; ");
  // The reader takes any string here; the values are checked after reading.
  if (k.path == std::string(kUncertainTable) + ".dist") return "see Distributions below";
  if (k.path == std::string(kUncertainTable) + ".path") return "see Uncertain inputs below";
  return "";
}

std::string group_of(const MergedKey& k) {
  return k.is_table() ? (k.is_array_of_tables() ? k.path + "[]" : k.path) : k.table;
}

std::string parent_group(const std::string& group) {
  const auto dot = group.rfind('.');
  return dot == std::string::npos ? "" : group.substr(0, dot);
}

// Groups in tree order: each table followed by its sub-tables, siblings in first-seen order.
void add_group_tree(const std::vector<std::string>& seen, const std::string& parent,
                    std::vector<std::string>& out) {
  for (const std::string& g : seen) {
    if (g.empty() || parent_group(g) != parent) continue;
    out.push_back(g);
    add_group_tree(seen, g, out);
  }
}

void print_table_heading(std::ostream& os, const MergedKey* table, const std::string& name,
                         const std::vector<std::string>& configs) {
  if (name.empty()) {
    os << "### Top level\n\n";
    return;
  }
  const bool array = table != nullptr && table->is_array_of_tables();
  std::string shown = name;
  if (array && shown.size() > 2 && shown.ends_with("[]")) shown.resize(shown.size() - 2);
  os << fmt::format("### `{}{}{}`\n\n", array ? "[[" : "[", shown, array ? "]]" : "]");
  if (table != nullptr) {
    std::string what = fmt::format("{}, {}", array ? "Array of tables" : "Table",
                                   table->required() ? "required" : "optional");
    if (configs.size() > 1) what += fmt::format("; read in: {}", read_in_text(*table, configs));
    os << what << ".\n\n";
  }
}

void print_markdown_keys(std::ostream& os, const std::vector<MergedKey>& keys,
                         const std::vector<std::string>& configs) {
  const bool several = configs.size() > 1;
  // Groups: every table (by its path; an array of tables by "path[]") and the top level, in
  // first-seen order of the table or of its first key.
  std::vector<std::string> seen;
  for (const MergedKey& k : keys) add_unique(seen, group_of(k));
  std::vector<std::string> groups;
  if (std::find(seen.begin(), seen.end(), "") != seen.end()) groups.push_back("");
  add_group_tree(seen, "", groups);
  std::vector<std::string> names;
  for (const auto& c : configs) names.push_back("`" + config_name(c) + "`");
  os << "## Config keys\n\n"
     << fmt::format(
            "Every key the config readers ask for while loading {}, grouped by table, in the "
            "order the readers ask. *Default* is `required`, the value used when the key is "
            "absent, or `optional` when the reader works the value out itself (see "
            "`engine/config_*.cpp`); a required key of an optional table is required when the "
            "table is given. *Type* `—`: the reader only asks whether the key is present, and "
            "no config listed here sets it.{}\n\n",
            join(names, ", "),
            several ? " *Read in*: the configs whose reading asks for the key; a key read in "
                      "only some of them belongs to a mode those configs select (e.g. "
                      "`life.trajectory.kind`, `pilot_gain.model`)."
                    : "");
  for (const std::string& g : groups) {
    const auto table_it = std::find_if(keys.begin(), keys.end(), [&](const MergedKey& k) {
      return k.is_table() && group_of(k) == g;
    });
    print_table_heading(os, table_it == keys.end() ? nullptr : &*table_it, g, configs);
    std::vector<const MergedKey*> rows;
    // The free keys of [[uncertainty.parameter]] (named by `dist`) share one row.
    bool distribution_row = false;
    MergedKey distribution_keys;
    for (const MergedKey& k : keys) {
      if (k.table != g || k.is_table()) continue;
      if (g == kUncertainTable && is_distribution_parameter(k.key)) {
        distribution_row = true;
        for (const std::size_t i : k.read_in) add_unique(distribution_keys.read_in, i);
        continue;
      }
      rows.push_back(&k);
    }
    const bool has_subtables = std::any_of(
        keys.begin(), keys.end(), [&](const MergedKey& k) { return k.is_table() && k.table == g; });
    if (rows.empty() && !distribution_row) {
      os << (has_subtables ? "Sub-tables only.\n\n"
                           : "No config listed here sets this table, so its keys are not "
                             "listed: see its reader in `engine/config_*.cpp`.\n\n");
      continue;
    }
    os << (several ? "| Key | Type | Unit | Allowed | Default | Read in |\n"
                     "|---|---|---|---|---|---|\n"
                   : "| Key | Type | Unit | Allowed | Default |\n|---|---|---|---|---|\n");
    for (const MergedKey* k : rows) {
      os << fmt::format("| `{}` | {} | {} | {} | {} |", cell(k->key), cell(type_text(*k)),
                        cell(join(k->units, " or ")), cell(allowed_text(*k)),
                        cell(default_text(*k)));
      if (several) os << " " << cell(read_in_text(*k, configs)) << " |";
      os << "\n";
    }
    if (distribution_row) {
      os << "| *parameters of `dist`* | number | see Distributions below | see "
            "Distributions below | per `dist` |";
      if (several) {
        std::sort(distribution_keys.read_in.begin(), distribution_keys.read_in.end());
        os << " " << cell(read_in_text(distribution_keys, configs)) << " |";
      }
      os << "\n";
    }
    os << "\n";
  }
}

void print_markdown_distributions(std::ostream& os) {
  os << "## Distributions of `[[uncertainty.parameter]]`\n\n"
        "`dist` names the distribution; its parameters are keys of the same table, in the unit "
        "of the config key named by `path`, except `mu` (the natural log of a value in that "
        "unit) and `sigma`, `gsd` and `shape` (dimensionless). Where there are alternatives, "
        "give exactly one set.\n\n"
        "| `dist` | Parameters | Optional (value when absent) | Meaning |\n|---|---|---|---|\n";
  for (const DistributionDoc& d : distribution_docs()) {
    std::vector<std::string> sets;
    for (const auto& s : d.parameter_sets) {
      std::vector<std::string> quoted;
      for (const auto& n : s) quoted.push_back("`" + n + "`");
      sets.push_back(join(quoted, ", "));
    }
    std::vector<std::string> optional;
    for (const auto& [n, v] : d.optional) optional.push_back(fmt::format("`{}` ({})", n, v));
    os << fmt::format("| `{}` | {} | {} | {} |\n", d.dist, cell(join(sets, " or ")),
                      cell(join(optional, ", ")), cell(d.meaning));
  }
  os << "\n";
}

void print_markdown_inputs(std::ostream& os) {
  os << "## Uncertain inputs\n\n"
        "The config keys an `[[uncertainty.parameter]]` may name as `path` "
        "(`engine/config/uncertain_inputs.cpp`). A distribution's values are in the key's unit and "
        "its "
        "support must lie in the allowed range.\n\n"
        "| `path` | Unit | Allowed |\n|---|---|---|\n";
  for (const InputDefinition& d : input_definitions()) {
    os << fmt::format("| `{}` | {} | {} |\n", d.path, cell(std::string(d.unit)),
                      cell(d.range.describe()));
  }
}

// ---- JSON ----

nlohmann::json keys_json(const std::vector<MergedKey>& keys,
                         const std::vector<std::string>& configs) {
  nlohmann::json out = nlohmann::json::array();
  for (const MergedKey& k : keys) {
    nlohmann::json read_in = nlohmann::json::array();
    for (const std::size_t i : k.read_in) read_in.push_back(config_name(configs[i]));
    out.push_back({{"path", k.path},
                   {"table", k.table},
                   {"key", k.key},
                   {"type", join(k.types, " or ")},
                   {"unit", join(k.units, " or ")},
                   {"allowed", allowed_text(k)},
                   {"required", k.required()},
                   {"default", k.default_value.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json(k.default_value)},
                   {"read_in", read_in}});
  }
  return out;
}

nlohmann::json distributions_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const DistributionDoc& d : distribution_docs()) {
    nlohmann::json optional = nlohmann::json::object();
    for (const auto& [n, v] : d.optional) optional[n] = v;
    out.push_back({{"dist", d.dist},
                   {"parameter_sets", d.parameter_sets},
                   {"optional", optional},
                   {"meaning", d.meaning}});
  }
  return out;
}

nlohmann::json inputs_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const InputDefinition& d : input_definitions()) {
    out.push_back({{"path", std::string(d.path)},
                   {"unit", std::string(d.unit)},
                   {"allowed", d.range.describe()}});
  }
  return out;
}

void run_config_keys(const ConfigKeysOptions& o) {
  std::vector<MergedKey> keys;
  for (std::size_t i = 0; i < o.configs.size(); ++i) {
    std::vector<KeyDoc> docs;
    load_config_recording(o.configs[i], &docs);
    merge(keys, docs, i);
  }
  if (o.json) {
    nlohmann::json configs = nlohmann::json::array();
    for (const auto& c : o.configs) configs.push_back(config_name(c));
    const nlohmann::json j = {{"configs", configs},
                              {"keys", keys_json(keys, o.configs)},
                              {"distributions", distributions_json()},
                              {"uncertain_inputs", inputs_json()}};
    std::cout << j.dump(2) << '\n';
    return;
  }
  print_markdown_keys(std::cout, keys, o.configs);
  print_markdown_distributions(std::cout);
  print_markdown_inputs(std::cout);
}

}  // namespace

void register_config_keys_command(CLI::App& app) {
  auto opts = std::make_shared<ConfigKeysOptions>();
  CLI::App* cmd = app.add_subcommand(
      "config-keys",
      "Every config key the readers ask for (type, unit, allowed values, default), the "
      "distributions of [[uncertainty.parameter]] and the uncertain inputs; several configs "
      "give the union of their keys");
  cmd->add_option("config", opts->configs, "TOML config file(s)")->type_name("FILE...")->required();
  auto* md = cmd->add_flag("--markdown", opts->markdown, "Print Markdown tables (the default)");
  auto* js = cmd->add_flag("--json", opts->json, "Print one JSON document on stdout");
  md->excludes(js);
  cmd->callback([opts] { run_config_keys(*opts); });
}

}  // namespace servolife
