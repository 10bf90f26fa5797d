// The Monte-Carlo and life commands of the built binary (run, life, replay, curves): output
// documents, determinism across thread counts, and input errors (exit 2, nothing written).
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/util/sha256.hpp"
#include "engine/util/version.hpp"
#include "regex_support.hpp"

using nlohmann::json;
using namespace servolife::test;

namespace {
const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";
const std::string kPaper = SERVOLIFE_SOURCE_DIR "/configs/paper-table3.toml";

json summary_without_timing(const std::filesystem::path& dir) {
  json j = json::parse(read_file(dir / "summary.json"));
  j.erase("timing");
  return j;
}
}  // namespace

TEST_CASE("run: summary.json is identical for 1, 2 and 4 threads apart from timing", "[cli]") {
  std::string first;
  for (int threads : {1, 2, 4}) {
    const auto dir = temp_path("run_t" + std::to_string(threads));
    std::filesystem::remove_all(dir);
    const Result r = run("run " + kUq + " --samples 3000 --threads " + std::to_string(threads) +
                         " --out " + dir.string());
    REQUIRE(r.exit_code == 0);
    const std::string doc = summary_without_timing(dir).dump();
    if (first.empty()) first = doc;
    CHECK(doc == first);
    // The threads actually used: the request, capped by the cores oneTBB sees.
    const int used = json::parse(read_file(dir / "summary.json"))["timing"]["threads"];
    CHECK(used >= 1);
    CHECK(used <= threads);
    // The config is copied beside its results byte for byte (report and resume read it).
    CHECK(read_file(dir / "config.toml") == read_file(kUq));
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("run --json: the documented summary schema", "[cli]") {
  const auto dir = temp_path("run_json");
  std::filesystem::remove_all(dir);
  const Result r = run("run " + kUq + " --samples 2000 --json --samples-csv --out " + dir.string());
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);  // exactly one document on stdout
  for (const char* k : {"samples", "seed", "config_sha256", "plan", "life", "reliability",
                        "failure_modes", "censored_fraction", "convergence", "timing", "inputs"}) {
    CHECK(j.contains(k));
  }
  CHECK(j["samples"] == 2000);
  CHECK(j["config_sha256"].get<std::string>().size() == 64);
  CHECK(j["sample_revision"] == servolife::kSampleRevision);  // which runs it equals bit for bit
  for (const char* k : {"mean", "sd", "se"}) CHECK(j["life"][k].is_number());
  for (const char* k : {"b1", "b10", "b50"}) {
    CHECK(j["life"][k].contains("lower"));
    CHECK(j["life"][k].contains("upper"));
  }
  const auto& rel = j["reliability"];
  REQUIRE(rel["flights"].size() == rel["R"].size());
  CHECK(rel["R"][0].get<double>() == Approx(1.0).margin(0.2));  // R(0): only new-valve failures
  for (const char* k : {"seconds", "samples_per_s", "threads"}) CHECK(j["timing"].contains(k));
  // When the run finished, ISO 8601 UTC to the second, and this year (the clock of the
  // machine that ran the test, read after the run).
  const std::string finished = j["timing"]["finished_utc"].get<std::string>();
  CHECK(regex_full_match(finished, R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"));
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  CHECK(std::stoi(finished.substr(0, 4)) == tm.tm_year + 1900);
  CHECK(j["inputs"].size() == 14);  // the uq-baseline uncertainty set
  // samples.csv: a header and one row per sample, in index order.
  const std::string csv = read_file(dir / "samples.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 2001);
  CHECK(csv.rfind("index,clamping.geometry.clearance_um", 0) == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "samples.csv.tmp"));
  std::filesystem::remove_all(dir);
}

// The p0 line once said "G fitted to the positive lives" when nothing could be fitted.
TEST_CASE("run: the text summary's life-fit line says when no G is fitted", "[cli]") {
  const Result one = run("run " + kUq + " --samples 1");
  REQUIRE(one.exit_code == 0);
  CHECK_THAT(one.out, Catch::Contains("(0 zero lives); no G fitted (below)"));
  CHECK_THAT(one.out, !Catch::Contains("G fitted to the positive lives"));
  const Result many = run("run " + kUq + " --samples 300");
  REQUIRE(many.exit_code == 0);
  CHECK_THAT(many.out, Catch::Contains("G fitted to the positive lives"));
}

TEST_CASE("replay gives the same life as the run for that sample", "[cli]") {
  const auto dir = temp_path("run_replay");
  std::filesystem::remove_all(dir);
  REQUIRE(run("run " + kUq + " --samples 64 --samples-csv --out " + dir.string()).exit_code == 0);
  const std::string csv = read_file(dir / "samples.csv");
  // Row of sample 5: the life is the 4th field from the end.
  std::size_t pos = 0;
  for (int line = 0; line < 6; ++line) pos = csv.find('\n', pos) + 1;
  const std::string row = csv.substr(pos, csv.find('\n', pos) - pos);
  std::vector<std::string> fields;
  std::stringstream ss(row);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  REQUIRE(fields.front() == "5");
  const Result r = run("replay " + kUq + " --sample 5 --samples 64 --json");
  REQUIRE(r.exit_code == 0);
  const json t = json::parse(r.out);
  CHECK(t["inputs"].size() == 14);
  CHECK(t["result"]["life_flights"].get<double>() == std::stod(fields[fields.size() - 4]));
  std::filesystem::remove_all(dir);
}

TEST_CASE("replay DIR of an LHS run reproduces its samples.csv row exactly", "[cli]") {
  const auto dir = temp_path("run_replay_dir");
  std::filesystem::remove_all(dir);
  // uq-baseline's plan is lhs over the whole run: point i depends on N = 48.
  REQUIRE(
      run("run " + kUq + " --samples 48 --seed 5 --samples-csv --out " + dir.string()).exit_code ==
      0);
  std::vector<std::vector<std::string>> rows;
  {
    std::stringstream csv(read_file(dir / "samples.csv"));
    for (std::string line; std::getline(csv, line);) {
      std::vector<std::string> fields;
      std::stringstream ss(line);
      for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
      rows.push_back(fields);
    }
  }
  REQUIRE(rows.size() == 49);
  const std::vector<std::string>& header = rows[0];
  for (int i : {0, 17, 47}) {
    INFO("sample " << i);
    const Result r = run("replay " + dir.string() + " --sample " + std::to_string(i) + " --json");
    REQUIRE(r.exit_code == 0);
    const json t = json::parse(r.out);
    const std::vector<std::string>& row = rows[i + 1];
    REQUIRE(row.size() == header.size());
    CHECK(t["seed"] == 5);
    CHECK(t["plan"] == "lhs");
    const std::size_t n_inputs = header.size() - 5;  // index, inputs, life, mode, censored, class
    REQUIRE(t["inputs"].size() == n_inputs);
    for (std::size_t k = 1; k <= n_inputs; ++k) {
      INFO(header[k]);
      CHECK(t["inputs"][header[k]].get<double>() == std::stod(row[k]));  // bit for bit
    }
    CHECK(t["result"]["life_flights"].get<double>() == std::stod(row[n_inputs + 1]));
    CHECK(t["result"]["mode"] == row[n_inputs + 2]);
    CHECK(t["result"]["censored"].get<bool>() == (row[n_inputs + 3] == "1"));
    CHECK(t["result"]["failure_class"] == row[n_inputs + 4]);
  }
  // The CONFIG form without the run's N would draw another valve: refused.
  const Result no_n = run("replay " + kUq + " --sample 17 --seed 5");
  CHECK(no_n.exit_code == 2);
  CHECK_THAT(no_n.err, Catch::Contains("give --samples N"));
  CHECK(no_n.out.empty());
  // With the run's N the CONFIG form is the same sample.
  const json with_n =
      json::parse(run("replay " + kUq + " --sample 17 --seed 5 --samples 48 --json").out);
  CHECK(with_n["inputs"] ==
        json::parse(run("replay " + dir.string() + " --sample 17 --json").out)["inputs"]);
  // The directory fixes seed, plan and N; the sample must be one the run drew.
  const Result seed = run("replay " + dir.string() + " --sample 1 --seed 6");
  CHECK(seed.exit_code == 2);
  CHECK_THAT(seed.err, Catch::Contains("drop --seed"));
  const Result beyond = run("replay " + dir.string() + " --sample 48");
  CHECK(beyond.exit_code == 2);
  CHECK_THAT(beyond.err, Catch::Contains("--sample 48 is out of range; allowed: 0 to 47"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("life --json on the paper config", "[cli]") {
  const Result r = run("life " + kPaper + " --json");
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["levels"].size() == 3);
  for (const char* k : {"class", "sticking_force_N", "critical_pressure_gain_Pa_per_m",
                        "critical_erosion_length_m", "life_flights", "limiting_mode"}) {
    CHECK(j["levels"][0].contains(k));
  }
  CHECK(j["levels"][1]["life_flights"].get<double>() == Approx(9982).epsilon(0.01));  // Table 3
  CHECK(j["service_life_flights"].get<double>() == Approx(8857).epsilon(0.001));      // test_table3
  CHECK(j["trajectory"].is_string());
}

TEST_CASE("curves: Fig. 21 zeros outside the sensitive window", "[cli]") {
  const json j = json::parse(run("curves " + kBaseline + " clamping --vs diameter --json").out);
  const auto& y = j["y"];
  REQUIRE(y.size() == 10);  // 1..10 µm
  for (int d : {1, 2, 6, 7, 8, 9, 10}) CHECK(y[d - 1].get<double>() == 0.0);
  CHECK(y[2].get<double>() > 0.0);
  CHECK(run("curves " + kBaseline + " erosion --vs spacing").exit_code == 2);
}

TEST_CASE("run: bad input exits 2 with a clear message and writes nothing", "[cli]") {
  const auto dir = temp_path("run_bad");
  std::filesystem::remove_all(dir);
  const std::string out = " --out " + dir.string();
  Result r = run("run " + kUq + " --threads -1" + out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("--threads"));
  r = run("run " + kUq + " --samples 0" + out);
  CHECK(r.exit_code == 2);
  r = run("run " +
          bad_config("clamping.geometry.clearance_um\"", "clamping.geometry.clearence_um\"", kUq) +
          out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains(":") && Catch::Contains("did you mean") &&
                        Catch::Contains("clearance_um"));
  r = run("run " +
          bad_config("dist = \"uniform\"\nlower = 2.0\nupper = 4.0",
                     "dist = \"normal\"\nmean = 3.0\nsd = 0.5", kUq) +
          out);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("support") && Catch::Contains("clearance_um"));
  CHECK_FALSE(std::filesystem::exists(dir / "summary.json"));
}

TEST_CASE("run and the studies refuse an --out that cannot be a directory, before any sample",
          "[cli]") {
  // It was an internal error (exit 1, a std::filesystem message) after the config loaded.
  const auto file = temp_path("out_is_a_file");
  std::ofstream(file) << "kept\n";
  for (const std::string& cmd :
       {"run " + kUq + " --samples 100",
        "sweep " + kUq +
            " --param life.wear_density "
            "--values 7000 --samples 100",
        "elasticity " + kUq + " --samples 100", "sobol " + kUq + " --samples 8",
        "require " + kUq +
            " --b10 1000 --param life.trajectory.start_class --range 4,8 "
            "--samples 100"}) {
    INFO(cmd);
    Result r = run(cmd + " --out " + file.string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("--out " + file.string() +
                                      ": exists and is not a directory; allowed: a directory"));
    r = run(cmd + " --out " + (file / "sub").string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(file.string() + " is not a directory"));
  }
  CHECK(read_file(file) == "kept\n");
  std::filesystem::remove(file);
}

TEST_CASE("no arguments prints usage, --version", "[cli]") {
  Result r = run("");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("Usage") && Catch::Contains("run"));
  r = run("--version");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("servolife"));
}

TEST_CASE("run: sampled inputs that can break a cross-field condition are rejected at load",
          "[cli]") {
  // An eccentricity up to 3.5 µm against the 3 µm baseline clearance: some samples would have
  // e1 >= h, which the clamping model cannot evaluate. The upper end of the sampled range is
  // checked when the config is read (engine/config/model_conditions.cpp), so no sample runs
  // and the message names the input's line, the value at the end of its range and the
  // condition.
  const std::string config =
      bad_config("[contamination]",
                 "[[uncertainty.parameter]]\npath = \"clamping.geometry.eccentricity_um\"\n"
                 "dist = \"uniform\"\nlower = 0.5\nupper = 3.5\n\n[contamination]");
  const Result r = run("run " + config + " --samples 200 --seed 5");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("bad.toml:") &&
                        Catch::Contains("\"clamping.geometry.eccentricity_um\" = 3.5 µm") &&
                        Catch::Contains("must be below the clearance h = 3 µm"));
}

// ---- Run directories: another run's files, the lock, temporaries, interrupted states ----

namespace {

namespace fs = std::filesystem;

json manifest_of(const fs::path& dir) {
  return json::parse(read_file(dir / "manifest.json"));
}

// Holds DIR/.servolife.lock as a running servolife does (flock, its pid in the file).
class HeldLock {
 public:
  explicit HeldLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd_ = ::open((dir / ".servolife.lock").c_str(), O_RDWR | O_CREAT, 0666);
    REQUIRE(fd_ >= 0);
    REQUIRE(::flock(fd_, LOCK_EX | LOCK_NB) == 0);
    const std::string pid = std::to_string(::getpid()) + "\n";
    REQUIRE(::ftruncate(fd_, 0) == 0);
    REQUIRE(::write(fd_, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size()));
  }
  ~HeldLock() { ::close(fd_); }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

TEST_CASE("run: a directory holding another run's files is refused unless --force",
          "[cli][rundir]") {
  // Before manifests, a second run with fewer samples and no --samples-csv left the first
  // run's samples.csv beside its own summary: `report` then described both runs at once.
  const fs::path dir = temp_path("rundir_other");
  fs::remove_all(dir);
  REQUIRE(run("run " + kUq + " --samples 5000 --samples-csv --out " + dir.string()).exit_code == 0);
  const json first = manifest_of(dir);
  CHECK(first["state"] == "complete");
  CHECK(first["run"]["requested_samples"] == 5000);
  // Every file of the run is listed with its SHA-256 (the config's is the run's config SHA).
  for (const std::string name : {"config.toml", "summary.json", "samples.csv"}) {
    CHECK(first["files"][name] == servolife::sha256_hex(read_file(dir / name)));
  }
  CHECK(first["files"]["config.toml"] ==
        json::parse(read_file(dir / "summary.json"))["config_sha256"]);
  const std::string first_summary = read_file(dir / "summary.json");
  std::ofstream(dir / "notes.txt") << "the user's own file\n";

  const Result again = run("run " + kUq + " --samples 3000 --out " + dir.string());
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Catch::Contains("holds the files of another run: config.toml, "
                                        "manifest.json, samples.csv, summary.json"));
  CHECK_THAT(again.err, Catch::Contains("5000 samples") && Catch::Contains("--force"));
  CHECK(read_file(dir / "summary.json") == first_summary);  // nothing of it touched

  const Result forced = run("run " + kUq + " --samples 3000 --force --out " + dir.string());
  REQUIRE(forced.exit_code == 0);
  CHECK_FALSE(fs::exists(dir / "samples.csv"));  // the first run's, removed
  CHECK(json::parse(read_file(dir / "summary.json"))["samples"] == 3000);
  CHECK(read_file(dir / "notes.txt") == "the user's own file\n");  // never removed
  const json second = manifest_of(dir);
  CHECK(second["run"]["requested_samples"] == 3000);
  CHECK_FALSE(second["files"].contains("samples.csv"));
  CHECK(run("report " + dir.string() + " --quiet").exit_code == 0);
  CHECK(manifest_of(dir)["files"]["report.html"] ==
        servolife::sha256_hex(read_file(dir / "report.html")));

  // A samples.csv of another run copied in: `report` refuses it by name.
  const fs::path other = temp_path("rundir_other_b");
  fs::remove_all(other);
  REQUIRE(run("run " + kUq + " --samples 2000 --samples-csv --out " + other.string()).exit_code ==
          0);
  fs::copy_file(other / "samples.csv", dir / "samples.csv");
  const Result stranger = run("report " + dir.string() + " --quiet");
  CHECK(stranger.exit_code == 2);
  CHECK_THAT(stranger.err,
             Catch::Contains((dir / "samples.csv").string() + ": not a file of the run in"));

  // Files no manifest lists (a directory of an older servolife, or the user's own config
  // there): refused, and --force does not remove them either.
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << "# the user's config\n";
  const Result unlisted = run("run " + kUq + " --samples 1000 --force --out " + dir.string());
  CHECK(unlisted.exit_code == 2);
  CHECK_THAT(unlisted.err, Catch::Contains("config.toml is not listed as regular files of a run"));
  CHECK(read_file(dir / "config.toml") == "# the user's config\n");
  fs::remove_all(dir);
  fs::remove_all(other);
}

TEST_CASE("run and report: one process at a time in a run directory (exit 2 naming the pid)",
          "[cli][rundir]") {
  const fs::path dir = temp_path("rundir_lock");
  fs::remove_all(dir);
  REQUIRE(run("run " + kUq + " --samples 1000 --out " + dir.string()).exit_code == 0);
  const std::string summary = read_file(dir / "summary.json");
  {
    const HeldLock lock(dir);
    const std::string holder =
        "in use by another servolife process (pid " + std::to_string(::getpid()) + ",";
    const Result r = run("run " + kUq + " --samples 1000 --force --out " + dir.string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(holder));
    const Result resume = run("run --resume " + dir.string());
    CHECK(resume.exit_code == 2);
    CHECK_THAT(resume.err, Catch::Contains(holder));
    // `report` while a run holds the directory: refused (it would read a half-changed run).
    const Result report = run("report " + dir.string() + " --quiet");
    CHECK(report.exit_code == 2);
    CHECK_THAT(report.err, Catch::Contains(holder));
    CHECK(read_file(dir / "summary.json") == summary);
    CHECK_FALSE(fs::exists(dir / "report.html"));
  }
  CHECK(run("run " + kUq + " --samples 1000 --force --out " + dir.string()).exit_code == 0);
  fs::remove_all(dir);
}

TEST_CASE("run: temporaries never follow a symbolic link planted under a predictable name",
          "[cli][rundir]") {
  const fs::path dir = temp_path("rundir_symlink");
  const fs::path victim = temp_path("rundir_victim.txt");
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(victim) << "precious\n";
  for (const std::string name : {"summary.json", "config.toml", "checkpoint.bin", "manifest.json",
                                 "report.html", "report.md"}) {
    fs::create_symlink(victim, dir / (name + ".tmp"));
  }
  REQUIRE(
      run("run " + kUq + " --samples 3000 --checkpoint-every 1024 --report --out " + dir.string())
          .exit_code == 0);
  CHECK(read_file(victim) == "precious\n");
  CHECK(fs::is_symlink(dir / "summary.json.tmp"));  // not ours: left alone
  // No temporary of the run is left behind.
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    CHECK_FALSE((name.front() == '.' && name.ends_with(".tmp")));
  }
  // samples.csv.tmp is the one fixed name (a resumed run continues it): a link there is refused.
  const fs::path fresh = temp_path("rundir_symlink_csv");
  fs::remove_all(fresh);
  fs::create_directories(fresh);
  fs::create_symlink(victim, fresh / "samples.csv.tmp");
  const Result r = run("run " + kUq + " --samples 1000 --samples-csv --out " + fresh.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("samples.csv.tmp"));
  CHECK(read_file(victim) == "precious\n");
  fs::remove_all(dir);
  fs::remove_all(fresh);
  fs::remove(victim);
}

TEST_CASE("report: a run killed before its last rename, or files of two runs, are refused",
          "[cli][rundir]") {
  const fs::path dir = temp_path("rundir_killed");
  fs::remove_all(dir);
  REQUIRE(run("run " + kUq + " --samples 2000 --seed 5 --out " + dir.string()).exit_code == 0);
  // The state a SIGKILL between config.toml and summary.json leaves (the test hook kills the
  // process just before summary.json's rename): the new run's config, no summary of it.
  const std::string env = "exec env SERVOLIFE_TEST_KILL_BEFORE_RENAME=summary.json ";
  const std::string cmd = env + kBinary + " run " + kUq +
                          " --samples 3000 --seed 7 --force --out " + dir.string() +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(WTERMSIG(status) == SIGKILL);
  CHECK(manifest_of(dir)["state"] == "running");
  CHECK(manifest_of(dir)["run"]["seed"] == 7);
  CHECK_FALSE(fs::exists(dir / "summary.json"));  // the other run's was removed first
  const Result report = run("report " + dir.string() + " --quiet");
  CHECK(report.exit_code == 2);
  CHECK_THAT(report.err, Catch::Contains("the run has not finished"));
  CHECK_FALSE(fs::exists(dir / "report.html"));

  // Constructed: a complete run's directory with another config.toml, or another run's
  // summary.json, put beside the other files.
  REQUIRE(run("run " + kUq + " --samples 2000 --force --out " + dir.string()).exit_code == 0);
  const fs::path other = temp_path("rundir_killed_b");
  fs::remove_all(other);
  REQUIRE(run("run " + kUq + " --samples 2000 --seed 9 --out " + other.string()).exit_code == 0);
  const std::string config = read_file(dir / "config.toml");
  std::ofstream(dir / "config.toml") << config << "# edited\n";
  const Result config_report = run("report " + dir.string() + " --quiet");
  CHECK(config_report.exit_code == 2);
  CHECK_THAT(config_report.err,
             Catch::Contains((dir / "config.toml").string() + ": not the file of the run"));
  std::ofstream(dir / "config.toml") << config;
  fs::copy_file(other / "summary.json", dir / "summary.json", fs::copy_options::overwrite_existing);
  const Result summary_report = run("report " + dir.string() + " --quiet");
  CHECK(summary_report.exit_code == 2);
  CHECK_THAT(summary_report.err,
             Catch::Contains((dir / "summary.json").string() + ": not the file of the run"));
  fs::remove_all(dir);
  fs::remove_all(other);
}
