// SIGINT/SIGTERM to a running `servolife run`: it stops at a batch boundary, writes a valid
// partial summary.json (interrupted, not reproducible) with a samples.csv of as many rows,
// exits 130, and `run --resume DIR` then ends with the summary.json and samples.csv of the
// uninterrupted run, byte for byte apart from `timing` (the reference is that run itself).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace servolife::test;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";
constexpr std::uint64_t kSamples = 100000;  // a few seconds: long enough to be interrupted

std::vector<std::string> run_args(const fs::path& dir) {
  return {kBinary, "run",   kUq,          "--samples",     std::to_string(kSamples), "--threads",
          "2",     "--out", dir.string(), "--samples-csv", "--checkpoint-every",     "4096"};
}

// Start the binary (stdout and stderr to /dev/null); its pid.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    FILE* null = std::fopen("/dev/null", "w");
    ::dup2(::fileno(null), 1);
    ::dup2(::fileno(null), 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Exit code of the child, -signal if a signal killed it.
int wait_exit(pid_t pid) {
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

bool wait_for_file(const fs::path& p, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(p)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

nlohmann::json without_timing(const fs::path& summary) {
  nlohmann::json j = nlohmann::json::parse(read_file(summary));
  j.erase("timing");
  return j;
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// Interrupt a run with `sig` after its first checkpoint; check the partial outputs.
void interrupt_run(const fs::path& dir, int sig) {
  fs::remove_all(dir);
  const pid_t pid = spawn(run_args(dir));
  REQUIRE(wait_for_file(dir / "checkpoint.bin", std::chrono::seconds(120)));
  REQUIRE(::kill(pid, sig) == 0);
  REQUIRE(wait_exit(pid) == 130);
  const nlohmann::json j = nlohmann::json::parse(read_file(dir / "summary.json"));
  CHECK(j["interrupted"] == true);
  CHECK(j["reproducible"] == false);
  CHECK(j["stop_reason"] == "interrupted");
  const std::uint64_t done = j["samples"];
  CHECK(done >= 4096);
  CHECK(done < kSamples);
  CHECK(done % 1024 == 0);  // a batch boundary (batch_size 1024 in uq-baseline.toml)
  CHECK(j["requested_samples"] == kSamples);
  CHECK(lines(read_file(dir / "samples.csv")) == done + 1);  // header + one row a sample
  CHECK(fs::exists(dir / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(dir / "samples.csv.tmp"));
}

}  // namespace

TEST_CASE("SIGINT and SIGTERM stop a run with partial results, and --resume completes it",
          "[interrupt][cli]") {
  const fs::path ref = temp_path("interrupt_ref");
  fs::remove_all(ref);
  std::vector<std::string> args = run_args(ref);
  args.resize(args.size() - 2);  // no checkpoints in the reference
  REQUIRE(wait_exit(spawn(args)) == 0);
  const nlohmann::json expected = without_timing(ref / "summary.json");
  CHECK(expected["interrupted"] == false);
  const std::string expected_csv = read_file(ref / "samples.csv");

  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path dir = temp_path(sig == SIGINT ? "interrupt_int" : "interrupt_term");
    interrupt_run(dir, sig);
    // Resume on another thread count: still the same bits.
    const Result r = run("run --resume " + dir.string() + " --threads 1");
    REQUIRE(r.exit_code == 0);
    CHECK(without_timing(dir / "summary.json") == expected);
    CHECK(read_file(dir / "samples.csv") == expected_csv);
    CHECK_FALSE(fs::exists(dir / "checkpoint.bin"));  // removed once the run is complete
    fs::remove_all(dir);
  }
  fs::remove_all(ref);
}

TEST_CASE("a run killed outright resumes from its last periodic checkpoint", "[interrupt][cli]") {
  // SIGKILL: no handler, no partial summary; the checkpoint and samples.csv.tmp remain and the
  // resumed run cuts samples.csv.tmp back to the checkpoint's rows.
  const fs::path ref = temp_path("kill_ref");
  const fs::path dir = temp_path("kill");
  fs::remove_all(ref);
  fs::remove_all(dir);
  std::vector<std::string> args = run_args(ref);
  args.resize(args.size() - 2);
  REQUIRE(wait_exit(spawn(args)) == 0);
  const pid_t pid = spawn(run_args(dir));
  REQUIRE(wait_for_file(dir / "checkpoint.bin", std::chrono::seconds(120)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // rows past the checkpoint
  REQUIRE(::kill(pid, SIGKILL) == 0);
  REQUIRE(wait_exit(pid) == -SIGKILL);
  CHECK_FALSE(fs::exists(dir / "summary.json"));
  REQUIRE(fs::exists(dir / "samples.csv.tmp"));
  const Result r = run("run --resume " + dir.string());
  REQUIRE(r.exit_code == 0);
  CHECK(without_timing(dir / "summary.json") == without_timing(ref / "summary.json"));
  CHECK(read_file(dir / "samples.csv") == read_file(ref / "samples.csv"));
  fs::remove_all(ref);
  fs::remove_all(dir);
}
