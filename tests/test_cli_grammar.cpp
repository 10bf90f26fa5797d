// The command-line grammar through the binary: one error format, renamed options, lists as
// one word, types and defaults in --help, unknown commands, one plan spelling, Sobol sample
// counts; replay of a run directory; the progress line of the study commands.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace servolife::test;
using json = nlohmann::json;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";
const std::string kIshigami = SERVOLIFE_SOURCE_DIR "/configs/ishigami.toml";

const std::vector<std::string> kCommands = {
    "run",         "life",   "replay", "curves", "step",       "sensitivity", "threshold",
    "config-keys", "report", "sobol",  "sweep",  "elasticity", "require",     "bench"};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, sep);) out.push_back(f);
  return out;
}

// One line, servolife's prefix, exit 2, nothing on stdout.
void check_one_error(const Result& r, const std::vector<std::string>& expects) {
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(r.err.rfind("servolife: error: ", 0) == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  for (const auto& e : expects) CHECK_THAT(r.err, Catch::Contains(e));
}

}  // namespace

TEST_CASE("every command-line error is one servolife line naming option, value and range",
          "[cli]") {
  struct Case {
    std::string args;
    std::vector<std::string> expects;
  };
  const std::string b = kBaseline;
  const std::vector<Case> cases = {
      // CLI11 said "Value 60 not in range 0.000000 to 1.000000" for this one.
      {"step " + b + " --current-mA 6e4", {"--current-mA 6e4 is out of range", "allowed: 0 <"}},
      {"step " + b + " --model quadratic", {"--model \"quadratic\"", "allowed: nonlinear, linear"}},
      {"threshold " + b + " --param kp --friction -1", {"--friction -1", "allowed: >= 0"}},
      {"threshold " + b + " --param kp --friction 7,x", {"--friction", "\"x\" is not a number"}},
      {"curves " + b + " wear", {"model \"wear\"", "allowed: erosion, clamping, gain"}},
      {"elasticity " + kUq + " --step 2", {"--step 2 is out of range", "allowed: 0 < h < 1"}},
      {"require " + kUq + " --b10 x --param life.wear_density --range 1,2",
       {"--b10 x is not a number"}},
      {"sobol " + kIshigami + " --bootstrap 1e6", {"--bootstrap 1e6", "allowed: 0 to 100000"}},
      {"sobol " + kIshigami + " --output y", {"--output \"y\"", "life, log_life, b10_indicator"}},
      {"bench --threads 1,x", {"--threads", "\"x\" is not a number"}},
      {"bench --threads 0", {"--threads 0", "allowed: 1 to 1024"}},
      {"bench --repeat 0", {"--repeat 0 is out of range", "allowed: 1 to 1000"}},
      // CLI11's own errors (a missing option, an extra argument) in the same format.
      {"sweep " + kUq + " --values 1,2", {"sweep: --param is required", "servolife sweep --help"}},
      {"life " + b + " extra", {"life: ", "extra"}},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    check_one_error(run(c.args), c.expects);
  }
}

TEST_CASE("old option names are errors naming the new one", "[cli]") {
  const std::string b = kBaseline;
  // --current was in A: 0.01 must not be read as 0.01 mA (nor 10 mA as 10 A) silently.
  check_one_error(run("step " + b + " --current 0.01"), {"--current is now --current-mA", "mA"});
  check_one_error(run("step " + b + " --current=0.01"), {"--current-mA"});
  check_one_error(run("sensitivity " + b + " --current 0.01"), {"--current-mA"});
  check_one_error(run("sensitivity " + b + " --params kp"), {"--params is now --param"});
  check_one_error(run("elasticity " + kUq + " --params life.wear_density"),
                  {"--params is now --param"});
  check_one_error(run("require " + kUq + " --b10 1 --vary life.wear_density --range 1,2"),
                  {"--vary is now --param"});
  check_one_error(run("sobol " + kIshigami + " --base 64"), {"--base is now --samples"});
  check_one_error(run("run " + kUq + " --plan mc --samples 10"), {"--plan \"mc\"", "monte_carlo"});
  check_one_error(run("run " + kUq + " --plan latin_hypercube --samples 10"), {"write lhs"});
}

TEST_CASE("step current-mA is in mA: 60 mA is the config's demand", "[cli]") {
  // baseline.toml: demand.current_mA = 60 (Fig. 3); the default and --current-mA 60 are one
  // response, and 30 mA demands half the pressure (the demand scales with the current).
  const Result a = run("step " + kBaseline + " --json");
  const Result b = run("step " + kBaseline + " --current-mA 60 --json");
  const Result h = run("step " + kBaseline + " --current-mA 30 --json");
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  REQUIRE(h.exit_code == 0);
  CHECK(json::parse(b.out)["current_A"].get<double>() == Approx(0.060).epsilon(1e-12));
  CHECK(json::parse(a.out)["final_pressure_Pa"] == json::parse(b.out)["final_pressure_Pa"]);
  CHECK(json::parse(h.out)["demand_pressure_Pa"].get<double>() ==
        Approx(0.5 * json::parse(a.out)["demand_pressure_Pa"].get<double>()).epsilon(1e-12));
}

TEST_CASE("an unknown command is an error even with --help", "[cli]") {
  for (const std::string args : {"rare --help", "rare", "rare --samples 5"}) {
    INFO(args);
    check_one_error(run(args), {"unknown command 'rare'", "commands: run, life"});
  }
  CHECK(run("--help").exit_code == 0);
  CHECK(run("sweep --help").exit_code == 0);
}

// The option entries of a --help text: a line "  --name TYPE ... description", joined with
// the next line when CLI11 moved the description there (a long name and type).
std::vector<std::string> option_entries(const std::string& help) {
  std::vector<std::string> entries;
  for (const std::string& line : split(help, '\n')) {
    if (line.rfind("  --", 0) == 0) {
      entries.push_back(line);
    } else if (!entries.empty() && line.rfind("   ", 0) == 0) {
      entries.back() += " " + line;
    }
  }
  return entries;
}

TEST_CASE("help shows every option's type and default, never TEXT for a number", "[cli]") {
  for (const auto& command : kCommands) {
    const Result r = run(command + " --help");
    INFO(command);
    REQUIRE(r.exit_code == 0);
    for (const std::string& entry : option_entries(r.out)) {
      if (entry.rfind("  --help", 0) == 0) continue;
      INFO(entry);
      const auto words = split(entry.substr(2), ' ');
      REQUIRE(words.size() >= 2);
      if (words[1].empty() || words[1] == "Excludes:") continue;  // a flag: no value, no type
      CHECK(words[1] != "TEXT");
      CHECK(words[1] != "UINT");
      CHECK(words[1] != "FLOAT");
      const bool described = entry.find("(default: ") != std::string::npos ||
                             entry.find(" REQUIRED") != std::string::npos;
      CHECK(described);
      // Required once, by CLI11's REQUIRED: "REQUIRED ... (required)" said it twice.
      CHECK(entry.find("(required)") == std::string::npos);
    }
  }
  const std::string step = run("step --help").out;
  CHECK_THAT(step, Catch::Contains("--current-mA NUMBER [mA]"));
  CHECK_THAT(step, Catch::Contains("(default: demand.current_mA)"));
}

TEST_CASE("the study commands share one set of options", "[cli]") {
  for (const std::string command : {"run", "sobol", "sweep", "elasticity", "require"}) {
    const std::string help = run(command + " --help").out;
    INFO(command);
    for (const char* option : {"--samples N", "--seed SEED", "--threads T", "--plan {", "--json",
                               "--out DIR", "--progress"}) {
      CHECK_THAT(help, Catch::Contains(option));
    }
  }
}

TEST_CASE("bench --threads 1,2 CONFIG keeps CONFIG as the config", "[cli]") {
  // It used to read CONFIG as a third thread count ("--threads: could not convert").
  const Result r = run("bench --threads 1,2 " + kBaseline + " --samples 512 --repeat 1 --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["configs"].size() == 1);
  CHECK(j["configs"][0]["throughput"].size() == 2);
}

TEST_CASE("one plan spelling: lhs in, lhs out", "[cli]") {
  const Result r = run("run " + kUq + " --samples 64 --json");  // uq-baseline: plan = "lhs"
  REQUIRE(r.exit_code == 0);
  CHECK(json::parse(r.out)["plan"] == "lhs");
  CHECK_THAT(run("run " + kUq + " --samples 64").out, Catch::Contains("lhs"));
  const Result mc = run("run " + kUq + " --samples 64 --plan monte_carlo --json");
  REQUIRE(mc.exit_code == 0);
  CHECK(json::parse(mc.out)["plan"] == "monte_carlo");
}

TEST_CASE("plan sobol needs a power of two samples", "[cli]") {
  check_one_error(run("run " + kUq + " --plan sobol --samples 1000"),
                  {"--samples 1000 with plan sobol", "power of two", "512 or 1024"});
  check_one_error(run("sobol " + kIshigami + " --samples 1000"),
                  {"--samples 1000 with --plan sobol", "512 or 1024"});
  CHECK(run("run " + kUq + " --plan sobol --samples 64").exit_code == 0);
  CHECK(run("sobol " + kIshigami + " --samples 1000 --plan monte_carlo --bootstrap 0").exit_code ==
        0);
}

TEST_CASE("study commands show progress on stderr with --progress, stdout JSON unchanged",
          "[cli]") {
  struct Case {
    std::string args;
    std::string head;  // the progress line's start
  };
  const std::vector<Case> cases = {
      {"sweep " + kUq + " --param life.wear_density --values 7000,8000 --samples 512",
       "sweep run 1/2"},
      {"elasticity " + kUq + " --no-inputs --param life.wear_density --samples 512",
       "elasticity run 1/3"},
      {"require " + kUq +
           " --b10 1000 --param life.trajectory.start_class --range 4,8 "
           "--samples 512",
       "require run 1/<="},
      {"sobol " + kIshigami + " --samples 4096 --bootstrap 0", "sobol  "},
      {"run " + kUq + " --samples 512", " / 512 samples"},
  };
  for (const auto& c : cases) {
    INFO(c.args);
    const Result quiet = run(c.args + " --json");
    const Result shown = run(c.args + " --json --progress");
    REQUIRE(quiet.exit_code == 0);
    REQUIRE(shown.exit_code == 0);
    CHECK(quiet.err.empty());  // stderr is not a terminal here
    CHECK_THAT(shown.err, Catch::Contains(c.head));
    CHECK_THAT(shown.err, Catch::Contains(" samples"));
    CHECK_THAT(shown.err, Catch::Contains("/s"));
    if (c.head.rfind("run", 0) != 0 && c.args.rfind("run ", 0) != 0) {
      CHECK_THAT(shown.err, Catch::Contains("ETA"));  // the time left of the whole study
    }
    json a = json::parse(quiet.out), b = json::parse(shown.out);
    a.erase("timing");
    b.erase("timing");
    CHECK(a == b);
  }
}
