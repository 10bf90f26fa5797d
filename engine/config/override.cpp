#include "engine/config/override.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/config/uncertain_inputs.hpp"
#include "engine/toml/limits.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

// One step of a dotted path: a key, and an array index for `key[i]`.
struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

std::vector<PathStep> split_path(std::string_view path) {
  // The config's own limits: an override may not build a deeper table than a file could.
  const auto parts = 1 + std::count(path.begin(), path.end(), '.');
  constexpr std::size_t kMaxPathChars = 256;
  if (parts > kMaxConfigDepth || path.size() > kMaxPathChars) {
    throw InputError(
        fmt::format("path {} has {} keys and {} characters; at most {} keys and {} "
                    "characters allowed",
                    quoted_text(path), parts, path.size(), kMaxConfigDepth, kMaxPathChars));
  }
  std::vector<PathStep> steps;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    std::string_view seg = path.substr(start, dot - start);
    PathStep step;
    if (const auto open = seg.find('['); open != std::string_view::npos && seg.back() == ']') {
      const std::string_view digits = seg.substr(open + 1, seg.size() - open - 2);
      std::size_t i = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), i);
      if (ec != std::errc{} || end != digits.data() + digits.size()) {
        throw InputError(fmt::format("path \"{}\": \"{}\" is not a key or key[index]", path, seg));
      }
      step.index = i;
      seg = seg.substr(0, open);
    }
    if (seg.empty()) throw InputError(fmt::format("path \"{}\" has an empty key", path));
    step.key = std::string(seg);
    steps.push_back(std::move(step));
    start = dot + 1;
  }
  return steps;
}

// The table that holds the last key of `steps` (created when `create`), or nullptr.
toml::table* parent_table(toml::table& root, const std::vector<PathStep>& steps,
                          std::string_view path, bool create) {
  toml::table* t = &root;
  for (std::size_t s = 0; s + 1 < steps.size(); ++s) {
    toml::node* n = t->get(steps[s].key);
    if (n == nullptr) {
      if (!create || steps[s].index) return nullptr;
      t->insert_or_assign(steps[s].key, toml::table{});
      n = t->get(steps[s].key);
    }
    if (steps[s].index) {
      toml::array* a = n->as_array();
      if (a == nullptr || *steps[s].index >= a->size() || !a->get(*steps[s].index)->is_table()) {
        throw InputError(fmt::format("path \"{}\": \"{}\" has no table at index {}", path,
                                     steps[s].key, *steps[s].index));
      }
      n = a->get(*steps[s].index);
    }
    t = n->as_table();
    if (t == nullptr) {
      throw InputError(fmt::format("path \"{}\": \"{}\" is not a table", path, steps[s].key));
    }
  }
  return t;
}

const toml::node* find_node(const toml::table& root, std::string_view path) {
  const auto steps = split_path(path);
  auto& mutable_root = const_cast<toml::table&>(root);  // create = false: nothing is modified
  const toml::table* t = parent_table(mutable_root, steps, path, false);
  if (t == nullptr) return nullptr;
  const toml::node* n = t->get(steps.back().key);
  if (n != nullptr && steps.back().index) {
    const toml::array* a = n->as_array();
    n = (a != nullptr && *steps.back().index < a->size()) ? a->get(*steps.back().index) : nullptr;
  }
  return n;
}

void write_value(toml::table& root, std::string_view path, double value) {
  const auto steps = split_path(path);
  if (steps.back().index) {
    throw InputError(
        fmt::format("path \"{}\": an override names a key, not an array element", path));
  }
  toml::table* t = parent_table(root, steps, path, true);
  if (const toml::node* old = t->get(steps.back().key)) {
    if (!old->is_number()) {
      const char* kind = old->is_table()     ? "table"
                         : old->is_array()   ? "array"
                         : old->is_string()  ? "string"
                         : old->is_boolean() ? "boolean"
                                             : "date/time";
      throw InputError(fmt::format("path \"{}\" holds a {}, not a number", path, kind));
    }
  }
  // A whole value is written as a TOML integer (integer keys, classes), anything else as a
  // float: the key's reader then accepts or rejects it as it would in a file.
  if (value == std::round(value) && std::abs(value) < 9.0e15) {
    t->insert_or_assign(steps.back().key, static_cast<std::int64_t>(value));
  } else {
    t->insert_or_assign(steps.back().key, value);
  }
}

// A study path must be a key the life model reads as configured: an inert key (read for other
// commands, or superseded by a model choice) is refused with the reason; a key no reader asks
// for is refused naming its table's model choice when it is a model input (p_up of a
// progressive trajectory), else the document's re-read reports it as an unknown key.
void check_life_model_reads(const Config& base, std::string_view path) {
  if (base.document == nullptr) return;
  const KeyUse use = life_model_use(*base.document, path);
  if (use.kind == KeyUse::Kind::inert ||
      (use.kind == KeyUse::Kind::not_read && find_input(path) != nullptr)) {
    require_life_model_reads(base, path, {});
  }
}

std::shared_ptr<TomlDocument> parse_base(const Config& base) {
  return parse_toml_string(base.source_text, base.source);
}

}  // namespace

const UncertainParameter* find_uncertain(const Config& base, std::string_view path) {
  for (const UncertainParameter& p : base.uncertainty) {
    if (p.path == path) return &p;
  }
  return nullptr;
}

Config apply_overrides(const Config& base, std::span<const ConfigOverride> overrides) {
  const auto doc = parse_base(base);
  std::string prefix;
  for (const ConfigOverride& o : overrides) {
    prefix += fmt::format("{}{} = {}", prefix.empty() ? "" : ", ", bounded_text(o.path), o.value);
    if (!std::isfinite(o.value)) {
      throw InputError(fmt::format("{}: the value must be a finite number", prefix));
    }
  }
  try {
    for (const ConfigOverride& o : overrides) {
      if (find_uncertain(base, o.path) == nullptr) {
        check_life_model_reads(base, o.path);
        write_value(doc->root, o.path, o.value);
      } else if (const toml::node* n = find_node(doc->root, o.path);
                 n != nullptr && n->is_integer() && o.value != std::round(o.value)) {
        // A sampled integer key (a class) is rounded when sampled; a fixed value must be whole.
        throw InputError(
            fmt::format("key '{}': expected an integer, got {} (the key holds a "
                        "whole number; only its sampled values are rounded)",
                        o.path, o.value));
      }
    }
    Config c = read_config_document(doc);
    for (const ConfigOverride& o : overrides) {
      for (UncertainParameter& p : c.uncertainty) {
        if (p.path == o.path) p.distribution = ParameterDistribution::fixed(o.value);
      }
    }
    // The fixed value against the key's range and the cross-field rules, as in load_config.
    validate_sampled_inputs(c, resolve_uncertain_inputs(c.uncertainty));
    c.source = base.source;
    c.source_text = base.source_text;
    c.sha256 = base.sha256;
    return c;
  } catch (const InputError& e) {
    // A key the override created has no line in the file: drop the empty location.
    std::string what = e.what();
    const std::string no_line = base.source + ":0:0: ";
    if (const auto at = what.find(no_line); at != std::string::npos) what.erase(at, no_line.size());
    throw InputError(fmt::format("{}: {}", prefix, what));
  } catch (const std::invalid_argument& e) {  // ParameterDistribution::fixed
    throw InputError(fmt::format("{}: {}", prefix, e.what()));
  }
}

std::optional<double> config_number(const Config& base, std::string_view path) {
  const auto doc = parse_base(base);
  const toml::node* n = find_node(doc->root, path);
  if (n == nullptr) return std::nullopt;
  if (!n->is_number()) throw InputError(fmt::format("path \"{}\" does not hold a number", path));
  return n->value<double>();
}

bool config_value_is_integer(const Config& base, std::string_view path) {
  const auto doc = parse_base(base);
  const toml::node* n = find_node(doc->root, path);
  return n != nullptr && n->is_integer();
}

std::vector<double> parse_number_list(std::string_view text, std::string_view option) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string item(text.substr(start, comma - start));
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    double v = 0.0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc{} || end != item.data() + item.size() ||
        !std::isfinite(v)) {
      throw InputError(
          fmt::format("{}: \"{}\" is not a number (expected a comma-separated list "
                      "of numbers, e.g. 4,5,6)",
                      option, item));
    }
    out.push_back(v);
    start = comma + 1;
  }
  return out;
}

}  // namespace servolife
