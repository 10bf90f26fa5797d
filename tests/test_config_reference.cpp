// The generated config reference: docs/config-reference.md must be exactly what
// scripts/gen-config-reference.sh writes with the built binary (so the docs cannot drift from
// the readers), `servolife config-keys` reports the units/defaults the readers pass, the
// distribution table matches make_distribution, and TableReader records one KeyDoc per call.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "distributions/parameter_distribution.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/toml/reader.hpp"

using nlohmann::json;

namespace {

using servolife::test::kBinary;
using servolife::test::kSource;
using servolife::test::read_file;
using servolife::test::Result;
using servolife::test::run;
using servolife::test::temp_path;

const std::string kConfigs = SERVOLIFE_SOURCE_DIR "/configs/baseline.toml " SERVOLIFE_SOURCE_DIR
                                                  "/configs/uq-baseline.toml " SERVOLIFE_SOURCE_DIR
                                                  "/configs/paper-table3.toml";

json config_keys_json(const std::string& configs) {
  const Result r = run("config-keys --json " + configs);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

const json& key(const json& j, const std::string& path) {
  for (const json& k : j["keys"]) {
    if (k["path"] == path) return k;
  }
  FAIL("config-keys lists no key " << path);
  throw std::logic_error("unreachable");
}

bool has_key(const json& j, const std::string& path) {
  return std::any_of(j["keys"].begin(), j["keys"].end(),
                     [&](const json& k) { return k["path"] == path; });
}

}  // namespace

TEST_CASE("docs/config-reference.md is what scripts/gen-config-reference.sh writes", "[docs]") {
  const std::string build_dir = std::filesystem::path(kBinary).parent_path().string();
  const auto out = temp_path("config-reference.md");
  const std::string cmd =
      "bash " + kSource + "/scripts/gen-config-reference.sh " + build_dir + " " + out.string();
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string generated = read_file(out);
  std::filesystem::remove(out);
  const std::string committed = read_file(kSource + "/docs/config-reference.md");
  REQUIRE_FALSE(generated.empty());
  if (generated != committed) {
    // Name the first line that differs rather than printing both files.
    std::istringstream g(generated), c(committed);
    std::string gl, cl;
    int line = 0;
    while (true) {
      ++line;
      const bool more_g = static_cast<bool>(std::getline(g, gl));
      const bool more_c = static_cast<bool>(std::getline(c, cl));
      if (!more_g && !more_c) break;
      if (!more_g || !more_c || gl != cl) break;
    }
    FAIL_CHECK(
        "docs/config-reference.md is out of date: run "
        "scripts/gen-config-reference.sh BUILD_DIR (first difference at line "
        << line << ":\n  generated: " << gl << "\n  committed: " << cl << ")");
  }
}

TEST_CASE("config-keys reports the readers' units, ranges and defaults", "[docs]") {
  const json j = config_keys_json(kConfigs);
  CHECK(j["configs"] == json({"baseline.toml", "uq-baseline.toml", "paper-table3.toml"}));

  const json& ka = key(j, "valve.torque_motor.Ka");  // config_valve.cpp
  CHECK(ka["type"] == "number");
  CHECK(ka["unit"] == "N·m/rad");
  CHECK(ka["allowed"] == "(0, 1000000]");
  CHECK(ka["required"] == true);
  CHECK(ka["default"].is_null());
  CHECK(key(j, "clamping.geometry.clearance_um")["unit"] == "µm");
  CHECK(key(j, "valve.flow.Cv")["allowed"] == "(0, 1]");

  const json& samples = key(j, "monte_carlo.samples");  // config_monte_carlo.cpp: 10000
  CHECK(samples["type"] == "integer");
  CHECK(samples["required"] == false);
  CHECK(samples["default"] == "10000");
  CHECK(samples["read_in"] == json({"uq-baseline.toml"}));  // the only config with the table
  CHECK(key(j, "valve.spool.friction_model")["default"] == "\"constant\"");
  CHECK(key(j, "valve.spool.friction_model")["allowed"] == "\"constant\", \"coulomb\"");
  CHECK(key(j, "clamping.particles.fit_B")["default"] == "false");

  // Array-of-table paths are normalised; optional tables and has() probes are optional.
  CHECK(key(j, "mission.phase")["type"] == "array of tables");
  CHECK(key(j, "mission.phase[].duration_min")["unit"] == "min");
  CHECK(key(j, "uncertainty.parameter")["required"] == false);
  CHECK(key(j, "uncertainty.parameter[].path")["required"] == true);
  CHECK(key(j, "monte_carlo")["required"] == false);
  CHECK(key(j, "life.trajectory.max_class")["required"] == false);
  CHECK(key(j, "life.trajectory.reset_class")["type"] == "");  // only probed: set nowhere
  // A class is a name ("00") or a number.
  CHECK(key(j, "contamination.class")["type"] == "string or integer");
  // Mode-dependent keys: Markov-only keys come from the uq config alone.
  CHECK(key(j, "life.trajectory.p_up")["read_in"] == json({"uq-baseline.toml"}));

  for (const json& k : j["keys"]) {
    const std::string path = k["path"];
    INFO(path);
    CHECK(path.find("[0") == std::string::npos);
    CHECK_FALSE(k["read_in"].empty());
    // DEVELOPERS.md: every number read names its unit.
    if (k["type"] == "number" || k["type"] == "array of numbers") CHECK(k["unit"] != "");
  }
}

TEST_CASE("config-keys of one config lists only what its readers ask for", "[docs]") {
  const json j = config_keys_json(servolife::test::kBaseline);
  CHECK(has_key(j, "pilot_gain.eq32.e0_mm"));
  CHECK(has_key(j, "life.trajectory.step"));        // progressive
  CHECK_FALSE(has_key(j, "life.trajectory.p_up"));  // markov only
  CHECK_FALSE(has_key(j, "monte_carlo.samples"));   // no [monte_carlo] table
  const Result md = run("config-keys " + servolife::test::kBaseline);
  REQUIRE(md.exit_code == 0);
  CHECK_THAT(md.out, Catch::Contains("| `Ka` | number | N·m/rad | (0, 1000000] | required |\n"));
  CHECK_THAT(md.out, Catch::Contains("### `[[mission.phase]]`"));
}

TEST_CASE("the distribution table matches make_distribution", "[docs]") {
  const json j = config_keys_json(servolife::test::kBaseline);
  std::vector<std::string> dists;
  for (const json& d : j["distributions"]) dists.push_back(d["dist"]);
  const auto& names = servolife::distribution_kind_names();
  CHECK(dists == std::vector<std::string>(names.begin(), names.end()));

  // Values valid for every distribution that takes the parameter.
  const std::map<std::string, double> value = {
      {"value", 1.0},  {"mean", 1.0},  {"sd", 0.1},      {"mu", 0.0},   {"sigma", 0.5},
      {"median", 1.0}, {"gsd", 1.5},   {"lower", 0.0},   {"mode", 0.5}, {"upper", 2.0},
      {"shape", 2.0},  {"scale", 1.0}, {"location", 0.0}};
  for (const json& d : j["distributions"]) {
    const std::string dist = d["dist"];
    for (const json& set : d["parameter_sets"]) {
      servolife::DistributionParams p;
      for (const json& n : set) p[n.get<std::string>()] = value.at(n);
      INFO(dist << " with " << set.dump());
      CHECK_NOTHROW(servolife::make_distribution(dist, p));
      for (const auto& [n, v] : d["optional"].items()) {
        servolife::DistributionParams with = p;
        with[n] = value.at(n);
        CHECK_NOTHROW(servolife::make_distribution(dist, with));
      }
      // Any other parameter name is rejected, so the documented list is complete.
      for (const auto& [n, v] : value) {
        if (p.count(n) || d["optional"].contains(n)) continue;
        servolife::DistributionParams extra = p;
        extra[n] = v;
        INFO("plus " << n);
        CHECK_THROWS_AS(servolife::make_distribution(dist, extra), std::invalid_argument);
      }
    }
  }
}

TEST_CASE("config-keys lists the uncertain inputs", "[docs]") {
  const json j = config_keys_json(servolife::test::kBaseline);
  const auto& defs = servolife::input_definitions();
  REQUIRE(j["uncertain_inputs"].size() == defs.size());
  for (std::size_t i = 0; i < defs.size(); ++i) {
    CHECK(j["uncertain_inputs"][i]["path"] == std::string(defs[i].path));
    CHECK(j["uncertain_inputs"][i]["unit"] == std::string(defs[i].unit));
    CHECK(j["uncertain_inputs"][i]["allowed"] == defs[i].range.describe());
  }
}

TEST_CASE("config-keys --help and bad input", "[docs][cli]") {
  const Result help = run("config-keys --help");
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("--markdown"));
  const Result missing = run("config-keys " + kSource + "/configs/no-such.toml");
  CHECK(missing.exit_code == 2);
  CHECK(missing.out.empty());
  CHECK_THAT(missing.err, Catch::Contains("cannot open config file"));
  CHECK(run("config-keys --markdown --json " + servolife::test::kBaseline).exit_code == 2);
}

TEST_CASE("TableReader records one KeyDoc per reader call", "[docs][config]") {
  const auto doc = servolife::parse_toml_string(R"(
[a]
x = 2.0
[[a.item]]
n = 1
[[a.item]]
n = 2
)",
                                                "t.toml");
  const servolife::TableReader root(doc);
  const auto a = root.table("a");
  CHECK(a.number("x", "m", servolife::Range::positive()) == 2.0);
  CHECK(a.number_or("y", 3.0, "s") == 3.0);  // calls has() and number(): still one record
  CHECK_FALSE(a.has("z"));
  for (const auto& item : a.array_of_tables("item")) item.integer("n");
  const auto& d = doc->key_docs;
  REQUIRE(d.size() == 7);  // a, x, y, z, item, item[].n twice
  CHECK(d[0].path == "a");
  CHECK(d[0].type == "table");
  CHECK(d[1].path == "a.x");
  CHECK(d[1].unit == "m");
  CHECK(d[1].allowed == "> 0");
  CHECK(d[1].required);
  CHECK(d[2].path == "a.y");
  CHECK_FALSE(d[2].required);
  CHECK(d[2].default_value == "3");
  CHECK(d[2].allowed == "any finite number");
  CHECK(d[3].path == "a.z");
  CHECK(d[3].query == servolife::KeyDoc::Query::has);
  CHECK(d[4].type == "array of tables");
  CHECK(d[5].path == "a.item[].n");
  CHECK(d[6].path == "a.item[].n");
  CHECK(doc->record_depth == 0);
  CHECK_THROWS(a.number_or("x", 1.0, "m", servolife::Range::closed(5.0, 6.0)));  // out of range
  CHECK(doc->record_depth == 0);  // unwound by the throw
  CHECK(d.size() == 8);
}
