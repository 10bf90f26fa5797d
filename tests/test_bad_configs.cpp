// The bad-config corpus (tests/configs/bad/, made by its generate.py from the shipped configs,
// one defect each) and absurd command-line values: every case must exit with code 2 (bad
// input), print a message containing every "# expect:" fragment of its header (file:line where
// the parser knows it, the key path, the value, what is allowed), and write nothing to --out.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using servolife::test::kBaseline;
using servolife::test::kSource;
using servolife::test::temp_path;

namespace {

const fs::path kCorpus = fs::path(kSource) / "tests" / "configs" / "bad";

struct Case {
  fs::path file;
  std::vector<std::string> expects;
};

// "# expect: ..." lines of the case's header (of NAME.expect for raw cases such as the empty
// file and binary garbage, which cannot carry a header).
std::vector<std::string> expectations(const fs::path& file) {
  fs::path source = file;
  if (fs::path sidecar = fs::path(file).replace_extension(".expect"); fs::exists(sidecar)) {
    source = sidecar;
  }
  std::ifstream in(source, std::ios::binary);
  std::vector<std::string> out;
  const std::string tag = "# expect: ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(tag, 0) == 0) out.push_back(line.substr(tag.size()));
  }
  return out;
}

std::vector<Case> corpus() {
  std::vector<Case> cases;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (entry.path().extension() == ".toml") {
      cases.push_back({entry.path(), expectations(entry.path())});
    }
  }
  std::sort(cases.begin(), cases.end(),
            [](const Case& a, const Case& b) { return a.file < b.file; });
  return cases;
}

// 'text' for the shell (the paths here hold no quote).
std::string shell_quoted(const std::string& text) {
  std::string out;
  out.reserve(text.size() + 2);
  out.push_back('\'');
  out.append(text);
  out.push_back('\'');
  return out;
}

// Nothing was created in DIR (it may not even exist).
bool nothing_written(const fs::path& dir) {
  return !fs::exists(dir) || fs::is_empty(dir);
}

void check_rejected(const std::string& args, const std::vector<std::string>& expects,
                    const fs::path& out_dir) {
  const auto r = servolife::test::run_limited(args, 30);  // 30 s: a FIFO once blocked forever
  INFO("servolife " << args << "\nexit " << r.exit_code << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  for (const auto& e : expects) CHECK_THAT(r.err, Catch::Contains(e));
  CHECK_THAT(r.err, !Catch::Contains("internal error"));
  CHECK(r.err.size() < 2000);  // one line: a quoted value or key is cut to a bounded prefix
  CHECK(nothing_written(out_dir));
  CHECK(r.out.empty());
}

}  // namespace

TEST_CASE("the bad-config corpus is large and every case states its expectation") {
  const auto cases = corpus();
  CHECK(cases.size() >= 50);
  for (const auto& c : cases) {
    INFO(c.file.filename().string());
    CHECK(c.expects.size() >= 2);  // at least the location and what is wrong
  }
}

TEST_CASE("every bad config is rejected by run, life and step with a precise message") {
  for (const auto& c : corpus()) {
    DYNAMIC_SECTION(c.file.filename().string()) {
      const fs::path out = temp_path("bad_out_" + c.file.stem().string());
      fs::remove_all(out);
      const std::string quoted = shell_quoted(c.file.string());
      const std::string out_arg = " --out " + shell_quoted(out.string());
      check_rejected("run " + quoted + " --samples 100" + out_arg, c.expects, out);
      check_rejected("run " + quoted + " --samples 100 --samples-csv" + out_arg, c.expects, out);
      check_rejected("life " + quoted, c.expects, out);
      check_rejected("step " + quoted, c.expects, out);
      fs::remove_all(out);
    }
  }
}

TEST_CASE("absurd command-line values are rejected with what is allowed") {
  struct ArgCase {
    std::string args;
    std::vector<std::string> expects;
  };
  const std::string base = shell_quoted(kBaseline);
  const std::vector<ArgCase> cases = {
      {"run " + base + " --samples 0", {"--samples", "0", "allowed: 1 to 1e12"}},
      {"run " + base + " --samples 1e30", {"--samples", "1e30", "allowed: 1 to 1e12"}},
      {"run " + base + " --samples 99999999999999999999999",
       {"--samples", "99999999999999999999999", "allowed: 1 to 1e12"}},
      {"run " + base + " --samples -5", {"--samples", "-5", "allowed: 1 to 1e12"}},
      {"run " + base + " --samples ten", {"--samples", "ten", "allowed: 1 to 1e12"}},
      {"run " + base + " --threads -3", {"--threads", "-3", "allowed: 0 (all cores) to 1024"}},
      {"run " + base + " --threads 100000",
       {"--threads", "100000", "allowed: 0 (all cores) to 1024"}},
      {"run " + base + " --seed -1", {"--seed", "-1", "allowed: 0 to"}},
      // 2^64 in scientific notation: double(UINT64_MAX) rounds up to 2^64 itself, which was
      // then cast to an integer (undefined; it ran with seed 0).
      {"run " + base + " --seed 1.8446744073709551616e19",
       {"--seed", "is out of range", "allowed: 0 to"}},
      {"run " + base + " --plan bogus", {"--plan", "bogus", "allowed: monte_carlo, lhs, sobol"}},
      {"run " + base + " --plan mc", {"--plan", "mc", "write monte_carlo"}},
      {"replay " + base + " --sample 0 --plan bogus",
       {"--plan", "bogus", "monte_carlo, lhs, sobol"}},
      {"replay " + base + " --sample 0 --samples 0", {"--samples", "0", "allowed: 1 to 1e12"}},
      {"replay " + base + " --sample -1", {"--sample -1", "allowed: 0 to"}},
      {"replay " + base + " --sample 1e40", {"--sample 1e40", "allowed: 0 to"}},
      {"step " + base + " --current-mA -1", {"--current-mA", "-1", "allowed: 0 < current"}},
      {"step " + base + " --current-mA 60000", {"--current-mA", "60000", "allowed: 0 < current"}},
      {"step " + base + " --model quadratic", {"--model", "quadratic", "nonlinear", "linear"}},
      {"threshold " + base + " --param Kt", {"--param", "Kt", "kp", "Ff1"}},
      {"curves " + base + " erosion --vs colour", {"--vs colour", "allowed"}},
  };
  for (const auto& c : cases) {
    const fs::path out = temp_path("bad_args_out");
    fs::remove_all(out);
    const bool has_out = c.args.rfind("run ", 0) == 0;  // only run writes files
    check_rejected(c.args + (has_out ? " --out " + shell_quoted(out.string()) : ""), c.expects,
                   out);
  }
}

// Inputs too big, too deep or not files at all are made here, not kept in the corpus: FIFOs,
// directories and devices cannot be committed, and the huge ones would weigh megabytes.
TEST_CASE("special, huge and deeply nested config files are refused by run, life and step") {
  const fs::path dir = temp_path("special_configs");
  fs::remove_all(dir);
  fs::create_directories(dir / "a_directory.toml");
  REQUIRE(::mkfifo((dir / "a_fifo.toml").c_str(), 0600) == 0);
  const auto write = [&dir](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
    return (dir / name).string();
  };
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i) dotted += ".a";
  std::string header = "[a";
  for (int i = 0; i < 100000; ++i) header += ".a";
  const std::string baseline = servolife::test::read_file(kBaseline);
  struct Special {
    std::string file;
    std::vector<std::string> expects;
  };
  const std::vector<Special> cases = {
      {(dir / "a_directory.toml").string(), {"a_directory.toml: is a directory", "regular file"}},
      {(dir / "a_fifo.toml").string(), {"a_fifo.toml: is a FIFO", "regular file"}},
      {"/dev/zero", {"/dev/zero: is a character device", "at most 1048576 bytes"}},
      {write("nest_dotted_key_50k.toml", dotted + " = 1\n"),
       {"nest_dotted_key_50k.toml:1: ", "at most 32 levels allowed"}},
      {write("nest_table_header_100k.toml", header + "]\n"),
       {"nest_table_header_100k.toml:1: ", "at most 32 levels allowed"}},
      {write("nest_array_100k.toml", "x = " + std::string(100000, '[') + "\n"),
       {"nest_array_100k.toml:1: ", "at most 32 levels allowed"}},
      {write("huge_file.toml", baseline + "# " + std::string(50u << 20, 'x') + "\n"),
       {"huge_file.toml: the config is", "at most 1048576 bytes (1 MiB) allowed"}},
      {write("huge_string_value.toml", servolife::test::read_file(kBaseline).replace(
                                           baseline.find("standard = \"GJB420B\""), 20,
                                           "standard = \"" + std::string(1000000, 'S') + "\"")),
       {"huge_string_value.toml:", "contamination.standard", "... (1000000 bytes)\""}},
  };
  for (const auto& c : cases) {
    const fs::path out = dir / "out";
    const std::string quoted = shell_quoted(c.file);
    const auto started = std::chrono::steady_clock::now();
    check_rejected("run " + quoted + " --samples 100 --out " + shell_quoted(out.string()),
                   c.expects, out);
    check_rejected("life " + quoted, c.expects, out);
    check_rejected("step " + quoted, c.expects, out);
    // A FIFO once blocked forever and /dev/zero grew to gigabytes: refused at once.
    CHECK(std::chrono::steady_clock::now() - started < std::chrono::seconds(30));
  }
  fs::remove_all(dir);
}
