// Generated mutants of every shipped config (configs/*.toml), made here at test time so that
// they follow the configs as they change: every key line gets a misspelt key, every other one
// one more defect in turn (wrong type, NaN, ±inf, a duplicate, a quoted dotted key), every
// config invalid UTF-8, and every third numeric key the extremes of a double or an int64. Each
// mutant goes through `run`, `step` and `life` (the analytic configs through `sobol`, the only
// command that reads them), under a 30 s limit: exit 2 with a message naming the file, the defect's
// line and the key; never a signal, a hang, or output. Extreme values the ranges allow may also run
// (exit 0).
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace servolife::test;

namespace {

// One `key = value` line of a config, with the full dotted path of its key.
struct KeyLine {
  std::size_t index = 0;  // 0-based line index
  std::string path;       // "mission.phase[2].name"
  std::string key;
  std::size_t key_begin = 0;
  std::size_t value_begin = 0;
  std::size_t value_end = 0;
  char kind = 'n';  // 'n' float, 'i' integer, 's' string, 'b' boolean, 'a' array
};

bool bare_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// The single-line scalar and array values of the config (inline tables and multi-line arrays
// are left alone).
std::vector<KeyLine> key_lines(const std::vector<std::string>& lines) {
  std::vector<KeyLine> out;
  std::string table;
  std::vector<std::pair<std::string, int>> array_counts;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    std::size_t p = l.find_first_not_of(" \t");
    if (p == std::string::npos || l[p] == '#') continue;
    if (l[p] == '[') {
      const bool array = l.compare(p, 2, "[[") == 0;
      const std::size_t open = p + (array ? 2 : 1);
      const std::string name = l.substr(open, l.find(']', open) - open);
      table = name;
      if (array) {
        auto it = std::find_if(array_counts.begin(), array_counts.end(),
                               [&](const auto& e) { return e.first == name; });
        if (it == array_counts.end()) it = array_counts.insert(array_counts.end(), {name, 0});
        table = name + "[" + std::to_string(it->second++) + "]";
      }
      continue;
    }
    KeyLine k;
    k.index = i;
    k.key_begin = p;
    while (p < l.size() && bare_char(l[p])) ++p;
    k.key = l.substr(k.key_begin, p - k.key_begin);
    p = l.find_first_not_of(" \t", p);
    if (k.key.empty() || p == std::string::npos || l[p] != '=') continue;
    p = l.find_first_not_of(" \t", p + 1);
    if (p == std::string::npos) continue;
    k.value_begin = p;
    if (l[p] == '"') {
      k.kind = 's';
      k.value_end = l.find('"', p + 1) + 1;
      if (k.value_end == 0) continue;
    } else if (l[p] == '[') {
      k.kind = 'a';
      k.value_end = l.find(']', p) + 1;
      if (k.value_end == 0) continue;
    } else if (l[p] == '{') {
      continue;
    } else {
      std::size_t e = p;
      while (e < l.size() && l[e] != ' ' && l[e] != '\t' && l[e] != '#') ++e;
      const std::string v = l.substr(p, e - p);
      k.value_end = e;
      if (v == "true" || v == "false") {
        k.kind = 'b';
      } else if (v.find_first_not_of("0123456789+-_") == std::string::npos) {
        k.kind = 'i';
      } else if (v.find_first_not_of("0123456789+-_.eE") == std::string::npos) {
        k.kind = 'n';
      } else {
        continue;  // dates and the like: none in the shipped configs
      }
    }
    k.path = table.empty() ? k.key : table + "." + k.key;
    out.push_back(std::move(k));
  }
  return out;
}

struct Mutant {
  std::string name;
  std::string text;
  std::vector<std::string> expects;  // fragments of stderr ({file} is the mutant's name)
  bool may_load = false;             // an extreme value the key's range allows
};

std::string with_value(const std::vector<std::string>& lines, const KeyLine& k,
                       const std::string& value) {
  std::vector<std::string> l = lines;
  l[k.index] = l[k.index].substr(0, k.value_begin) + value + l[k.index].substr(k.value_end);
  return join_lines(l);
}

// A wrong-typed value for each kind (a class accepts a string or an integer in [0, 12]).
std::string wrong_type(const KeyLine& k) {
  switch (k.kind) {
    case 's':
      return "-7";
    case 'b':
      return "\"yes\"";
    case 'a':
      return "\"[1, 2]\"";
    default:
      return "\"12x\"";
  }
}

std::vector<Mutant> mutants_of(const std::string& config) {
  const std::string text = read_file(fs::path(kSource) / "configs" / config);
  const std::vector<std::string> lines = split_lines(text);
  const std::vector<KeyLine> keys = key_lines(lines);
  REQUIRE(keys.size() >= 5);
  const std::string stem = fs::path(config).stem().string();
  std::vector<Mutant> out;
  std::size_t numeric = 0;
  for (std::size_t n = 0; n < keys.size(); ++n) {
    const KeyLine& k = keys[n];
    const std::string at = "{file}:" + std::to_string(k.index + 1) + ":";
    const std::string id = stem + "_" + std::to_string(k.index + 1) + "_";
    {  // a misspelt key: missing and named beside it, or unknown with "did you mean"
      std::vector<std::string> l = lines;
      const std::size_t end = k.key_begin + k.key.size();
      l[k.index] = l[k.index].substr(0, end) + "q" + l[k.index].substr(end);
      // A distribution's parameter (a key beside `dist`) is named at its line with the
      // distribution's allowed names instead of a "did you mean".
      const std::string table = k.path.substr(0, k.path.size() - k.key.size());
      const bool dist_parameter =
          k.key != "dist" && k.key != "path" && k.key != "name" && k.key != "coefficient" &&
          std::any_of(keys.begin(), keys.end(),
                      [&](const KeyLine& d) { return d.path == table + "dist"; });
      out.push_back(
          {id + "typo",
           join_lines(l),
           {at, k.key + "q'",
            dist_parameter ? std::string("(allowed: ") : "did you mean '" + k.key + "'"}});
    }
    const bool number = k.kind == 'n' || k.kind == 'i';
    // One more defect on every other key line, the kinds in turn (the CI cost: each mutant
    // is three runs of the binary).
    const bool every_line = keys.size() < 24;  // a small config: every kind on few lines
    switch (every_line ? n % 6 : (n % 2 == 1 ? 6 : n / 2 % 6)) {
      case 0:
        out.push_back({id + "type", with_value(lines, k, wrong_type(k)), {at, "'" + k.path + "'"}});
        break;
      case 1:
        if (number) {
          out.push_back({id + "nan", with_value(lines, k, "nan"), {at, "'" + k.path + "'"}});
        } else {
          out.push_back(
              {id + "type", with_value(lines, k, wrong_type(k)), {at, "'" + k.path + "'"}});
        }
        break;
      case 2:
        out.push_back(
            {id + "inf", with_value(lines, k, number ? "inf" : "-inf"), {at, "'" + k.path + "'"}});
        break;
      case 3: {
        std::vector<std::string> l = lines;
        l.insert(l.begin() + static_cast<std::ptrdiff_t>(k.index) + 1, l[k.index]);
        out.push_back(
            {id + "duplicate",
             join_lines(l),
             {"{file}:" + std::to_string(k.index + 2) + ":", "TOML syntax error", k.key}});
        break;
      }
      case 4: {
        std::vector<std::string> l = lines;
        l[k.index].replace(k.key_begin, k.key.size(), "\"" + k.key + "." + k.key + "\"");
        out.push_back({id + "quoted", join_lines(l), {at, "key \"" + k.key + "." + k.key + "\""}});
        break;
      }
      case 5:
        out.push_back({id + "minus_inf",
                       with_value(lines, k, number ? "-inf" : "nan"),
                       {at, "'" + k.path + "'"}});
        break;
      default:  // every other line of a large config: the misspelling only
        break;
    }
    // Every third numeric key: the extremes of a double or an int64 (the solvers' limits on
    // what a range allows are checked by test_extreme_configs.cpp).
    if (number && numeric++ % 3 == 0) {
      const std::array<const char*, 2> floats = {"5e-324", "1e308"};
      const std::array<const char*, 2> ints = {"9223372036854775807", "-9223372036854775808"};
      for (int v = 0; v < 2; ++v) {
        const std::string value =
            k.kind == 'i' ? ints[static_cast<std::size_t>(v)] : floats[static_cast<std::size_t>(v)];
        Mutant m{id + "extreme" + std::to_string(v), with_value(lines, k, value), {at}, true};
        out.push_back(std::move(m));
      }
    }
  }
  {  // invalid UTF-8 in a string value
    const auto s =
        std::find_if(keys.begin(), keys.end(), [](const KeyLine& k) { return k.kind == 's'; });
    REQUIRE(s != keys.end());
    out.push_back({stem + "_invalid_utf8",
                   with_value(lines, *s, "\"bad \xFF\xFE byte\""),
                   {"{file}:" + std::to_string(s->index + 1) + ":", "TOML syntax error"}});
  }
  return out;
}

// What is wrong with the outcome of `servolife COMMAND mutant` (empty: nothing).
std::string verdict(const Mutant& m, const fs::path& file, const std::string& command,
                    const Result& r, const fs::path& out) {
  if (r.exit_code >= 128) return "killed by a signal or the 30 s limit";
  if (r.err.find("internal error") != std::string::npos) return "an internal error";
  if (r.err.size() >= 2000) return "a message over 2000 bytes";
  if (m.may_load && r.exit_code == 0) return {};
  if (r.exit_code != 2) return "exit " + std::to_string(r.exit_code) + ", not 2";
  const std::string name = file.filename().string();
  if (r.err.find(name) == std::string::npos) return "the message does not name the file";
  if (m.may_load) return {};
  for (std::string e : m.expects) {
    if (const auto p = e.find("{file}"); p != std::string::npos) e.replace(p, 6, name);
    if (r.err.find(e) == std::string::npos) return "the message lacks \"" + e + "\"";
  }
  if (!r.out.empty()) return "output on stdout";
  if (fs::exists(out) && !fs::is_empty(out)) return "files in --out";
  (void)command;
  return {};
}

// Runs every command on the mutant; true when all outcomes were right (one CHECK each).
bool check_mutant(const Mutant& m, const fs::path& file, const std::string& command) {
  const fs::path out = temp_path("mutant_out");
  fs::remove_all(out);
  const std::string args =
      command == "run" ? "run '" + file.string() + "' --samples 20 --out '" + out.string() + "'"
      : command == "sobol"
          ? "sobol '" + file.string() + "' --samples 16 --bootstrap 0 --out '" + out.string() + "'"
          : command + " '" + file.string() + "'";
  const Result r = run_limited(args, 30);
  const std::string wrong = verdict(m, file, command, r, out);
  fs::remove_all(out);
  INFO("servolife " << args << "\n  " << wrong << "; exit " << r.exit_code
                    << "; stderr: " << r.err.substr(0, 400));
  CHECK(wrong.empty());
  return wrong.empty();
}

// The mutant files stay in the temporary directory when one fails, for a look at them.
void check_config(const std::string& config, const std::vector<std::string>& commands) {
  const std::vector<Mutant> mutants = mutants_of(config);
  const fs::path dir = temp_path("mutants_" + fs::path(config).stem().string());
  fs::create_directories(dir);
  bool all_right = true;
  for (const Mutant& m : mutants) {
    const fs::path file = dir / (m.name + ".toml");
    std::ofstream(file, std::ios::binary) << m.text;
    // A plain loop, not a section per mutant: Catch re-runs the test case from its top for
    // every section.
    for (const auto& c : commands) all_right = check_mutant(m, file, c) && all_right;
  }
  if (all_right) fs::remove_all(dir);
}

}  // namespace

TEST_CASE("mutants of configs/baseline.toml are refused by run, step and life") {
  check_config("baseline.toml", {"run", "step", "life"});
}

TEST_CASE("mutants of configs/uq-baseline.toml are refused by run, step and life") {
  check_config("uq-baseline.toml", {"run", "step", "life"});
}

TEST_CASE("mutants of configs/paper-table3.toml are refused by run, step and life") {
  check_config("paper-table3.toml", {"run", "step", "life"});
}

TEST_CASE("mutants of configs/example-my-valve.toml are refused by run, step and life") {
  check_config("example-my-valve.toml", {"run", "step", "life"});
}

TEST_CASE("mutants of the analytic configs are refused by sobol") {
  check_config("ishigami.toml", {"sobol"});
  check_config("linear.toml", {"sobol"});
}

TEST_CASE("every shipped config has mutants of every kind") {
  std::size_t total = 0;
  const std::vector<std::string> covered = {"baseline.toml",     "uq-baseline.toml",
                                            "paper-table3.toml", "example-my-valve.toml",
                                            "ishigami.toml",     "linear.toml"};
  for (const auto& entry : fs::directory_iterator(fs::path(kSource) / "configs")) {
    if (entry.path().extension() != ".toml") continue;
    INFO("a new shipped config needs its TEST_CASE above: " << entry.path().filename().string());
    CHECK(std::find(covered.begin(), covered.end(), entry.path().filename().string()) !=
          covered.end());
    const auto m = mutants_of(entry.path().filename().string());
    for (const char* kind : {"_typo", "_type", "_inf", "_duplicate", "_quoted", "_invalid_utf8"}) {
      INFO(entry.path().filename().string() << " " << kind);
      CHECK(std::any_of(m.begin(), m.end(),
                        [&](const Mutant& x) { return x.name.find(kind) != std::string::npos; }));
    }
    total += m.size();
  }
  CHECK(total >= 400);
}
