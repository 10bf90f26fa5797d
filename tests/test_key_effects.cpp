// The read record is right (engine/toml/reader.hpp: life_model_use): over every numeric key of
// the shipped life configs, a key the life model reads changes the Monte-Carlo lives when it
// is perturbed (by more than 1e-9 relative in a life, or a failure count or mode), and a key it
// says is inert changes none of them beyond rounding (1e-13 relative). Keys of [monte_carlo] and
// [[uncertainty.parameter]] (run settings) and the uncertain inputs' own file values (the
// distribution replaces them) are left out; so are arrays of numbers (their elements are
// checked against each other when read: Table 1's angles, the gain curve's points).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>
#include <catch2/catch.hpp>

#include "cli_support.hpp"
#include "engine/config/config.hpp"
#include "engine/config/override.hpp"
#include "engine/studies/sweep.hpp"
#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"

using namespace servolife;

namespace {

struct Leaf {
  std::string path;  // dotted, with [i] for array-of-tables elements
  double value = 0.0;
  bool integer = false;
};

void collect(const toml::table& t, const std::string& prefix, std::vector<Leaf>& out) {
  for (auto&& [k, v] : t) {
    const std::string p =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      collect(*sub, p, out);
    } else if (const auto* arr = v.as_array(); arr != nullptr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        collect(*arr->get(i)->as_table(), p + "[" + std::to_string(i) + "]", out);
      }
    } else if (const auto* i = v.as_integer()) {
      out.push_back({p, static_cast<double>(i->get()), true});
    } else if (const auto* f = v.as_floating_point()) {
      out.push_back({p, f->get(), false});
    }
  }
}

// The node at a path that collect() produced.
toml::node* node_at(toml::table& root, const std::string& path) {
  toml::node* n = &root;
  std::size_t start = 0;
  while (start <= path.size() && n != nullptr) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    std::string seg = path.substr(start, dot - start);
    std::optional<std::size_t> index;
    if (const auto open = seg.find('['); open != std::string::npos) {
      index = std::stoul(seg.substr(open + 1));
      seg = seg.substr(0, open);
    }
    n = n->as_table()->get(seg);
    if (n != nullptr && index) n = n->as_array()->get(*index);
    start = dot + 1;
  }
  return n;
}

// The config text with `path` set to `value` (nullopt: unchanged), through the same TOML
// serialisation either way.
std::string text_with(const std::string& source, const std::string& path,
                      std::optional<double> value, bool integer) {
  toml::table root = toml::parse(source);
  if (value) {
    toml::node* n = node_at(root, path);
    REQUIRE(n != nullptr);
    if (integer) {
      *n->as_integer() = static_cast<std::int64_t>(*value);
    } else {
      *n->as_floating_point() = *value;
    }
  }
  std::ostringstream os;
  os << root;
  return os.str();
}

struct Outcome {
  std::vector<double> lives;  // failure lives in index order
  std::vector<int> modes;
  std::string stats;  // summary.json's life block (censoring, B-lives, modes)
};

Outcome run_of(const Config& c) {
  const LifeRun r = run_life(c, RunOverrides{48, 7, 1, std::nullopt});
  Outcome o;
  const auto lives = r.result.accumulator.failure_lives();
  o.lives.assign(lives.begin(), lives.end());
  for (const auto m : r.result.accumulator.failure_modes()) o.modes.push_back(static_cast<int>(m));
  o.stats = life_stats_json(r.stats).dump();
  return o;
}

// More than a rounding difference (`tol` relative): a failure count or mode, or a life.
bool changed(const Outcome& a, const Outcome& b, double tol = 1e-9) {
  if (a.lives.size() != b.lives.size() || a.modes != b.modes) return true;
  for (std::size_t i = 0; i < a.lives.size(); ++i) {
    if (std::abs(a.lives[i] - b.lives[i]) > tol * std::max(std::abs(a.lives[i]), 1.0)) {
      return true;
    }
  }
  const auto censored = [](const std::string& s) {
    return nlohmann::json::parse(s)["failure_modes"]["censored"]["count"].get<std::uint64_t>();
  };
  return censored(a.stats) != censored(b.stats);
}

// Perturbations tried in turn: integers by one step, others by factors (or offsets from 0).
std::vector<double> perturbations(const Leaf& k) {
  if (k.integer) return {k.value + 1, k.value - 1};
  if (k.value == 0.0) return {0.01, 0.5};
  return {k.value * 1.01, k.value * 0.99, k.value * 0.1,
          k.value * 10.0, k.value * 0.01, k.value * 0.001};
}

void check_config(const std::string& file) {
  const Config base = load_config(file);
  const std::string source = test::read_file(file);
  const Outcome nominal =
      run_of(load_config_string(text_with(source, "", std::nullopt, false), file));
  std::vector<Leaf> leaves;
  collect(toml::parse(source), "", leaves);
  std::vector<std::string> wrong;
  int read = 0, inert = 0;
  for (const Leaf& k : leaves) {
    if (k.path.starts_with("monte_carlo.") || k.path.starts_with("uncertainty.")) continue;
    if (find_uncertain(base, k.path) != nullptr) continue;
    const KeyUse use = life_model_use(*base.document, k.path);
    REQUIRE(use.kind != KeyUse::Kind::not_read);  // every key of a loaded config is read
    const bool is_read = use.kind == KeyUse::Kind::read;
    (is_read ? read : inert)++;
    bool any_loaded = false, any_changed = false, any_moved = false;
    for (const double v : perturbations(k)) {
      Config c;
      try {
        c = load_config_string(text_with(source, k.path, v, k.integer), file);
      } catch (const InputError&) {
        continue;  // out of range or breaks a cross-field rule: try the next one
      }
      any_loaded = true;
      const Outcome o = run_of(c);
      any_changed |= changed(nominal, o);
      // An inert key may still move a life by rounding where it cancels mathematically
      // (nozzle_depth_mm: the jet area in a ratio); the model-choice ones change no bit.
      any_moved |= changed(nominal, o, 1e-13);
      if (is_read && any_changed) break;
    }
    if (!any_loaded) {
      wrong.push_back(k.path + ": no perturbation loads");
    } else if (is_read && !any_changed) {
      wrong.push_back(k.path + ": read, but no perturbation changes the lives");
    } else if (!is_read && any_moved) {
      wrong.push_back(k.path + ": inert (" + use.why + "), but a perturbation moves the lives");
    }
  }
  INFO(file << ": " << read << " keys read, " << inert << " inert");
  std::string list;
  for (const auto& w : wrong) list += w + "\n";
  INFO(list);
  CHECK(wrong.empty());
  CHECK(read > 40);
  CHECK(inert > 15);
}

}  // namespace

TEST_CASE("Every key the life model reads moves the lives, every inert key moves none",
          "[semantics][slow]") {
  for (const char* name :
       {"baseline.toml", "uq-baseline.toml", "paper-table3.toml", "example-my-valve.toml"}) {
    check_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + name);
  }
}
