// `mpirun -np K servolife run` (built with -DSERVOLIFE_MPI=ON): summary.json and samples.csv
// byte for byte those of one process (apart from `timing`) for 2 and 3 ranks at 1 and 2
// threads, with a fixed N and with a stopping target; a killed rank fails the job without
// a hang and --resume from rank 0's last checkpoint completes it identically. The expected
// outputs are the single-process runs of the same config and seed.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using namespace servolife::test;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

// mpirun in a sandbox: no ssh agent, shared memory and self transports, more ranks than
// cores, as root in CI.
std::string mpirun(int ranks) {
  std::string cmd = std::string("env OMPI_MCA_plm_rsh_agent= OMPI_MCA_btl=self,vader ") +
                    SERVOLIFE_MPIEXEC + " --oversubscribe -np " + std::to_string(ranks);
  if (::geteuid() == 0) cmd += " --allow-run-as-root";
  return cmd + " " + kBinary;
}

// Run a shell command; exit code (-1 if it did not exit normally).
int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// summary.json without its `timing` object (the only timing-dependent part).
std::string without_timing(const fs::path& summary) {
  std::string text = read_file(summary);
  const auto start = text.find("  \"timing\": {");
  REQUIRE(start != std::string::npos);
  const auto end = text.find("}", start);
  text.erase(start, end + 1 - start);
  return text;
}

void check_same_outputs(const fs::path& a, const fs::path& b) {
  CHECK(without_timing(a / "summary.json") == without_timing(b / "summary.json"));
  if (fs::exists(a / "samples.csv")) {
    CHECK(read_file(a / "samples.csv") == read_file(b / "samples.csv"));
  }
}

}  // namespace

TEST_CASE("mpirun -np 2 and 3 give the single-process outputs byte for byte", "[mpi]") {
  const std::string target =
      bad_config("max_samples = 0 ", "max_samples = 60000 ",
                 bad_config("target_rel_se_mean = 0.0 ", "target_rel_se_mean = 0.004 ", kUq));
  const fs::path target_config = temp_path("mpi_target.toml");
  fs::copy_file(target, target_config, fs::copy_options::overwrite_existing);
  struct Case {
    std::string config;
    std::string args;
  };
  const Case cases[] = {{kUq, "--samples 20000 --samples-csv"},
                        {target_config.string(), "--samples 4096"}};
  for (const Case& c : cases) {
    const fs::path single = temp_path("mpi_single");
    fs::remove_all(single);
    REQUIRE(shell(kBinary + " run " + c.config + " " + c.args + " --threads 2 --out " +
                  single.string() + " >/dev/null") == 0);
    for (const int ranks : {2, 3}) {
      for (const int threads : {1, 2}) {
        const fs::path dir = temp_path("mpi_" + std::to_string(ranks));
        fs::remove_all(dir);
        INFO(c.config << " " << c.args << ": " << ranks << " ranks x " << threads << " threads");
        REQUIRE(shell(mpirun(ranks) + " run " + c.config + " " + c.args + " --threads " +
                      std::to_string(threads) + " --out " + dir.string() + " >/dev/null") == 0);
        check_same_outputs(single, dir);
        fs::remove_all(dir);
      }
    }
    fs::remove_all(single);
  }
  fs::remove(target_config);
}

namespace {

// The pid of MPI rank `rank` among the children of `mpirun_pid` (its environment says).
pid_t rank_pid(pid_t mpirun_pid, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != mpirun_pid) continue;
    const std::string env = read_file(entry.path() / "environ");
    if (env.find(want + '\0') != std::string::npos) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

}  // namespace

TEST_CASE("a killed rank fails the job without a hang, and --resume completes it", "[mpi]") {
  const fs::path single = temp_path("mpi_kill_single");
  const fs::path dir = temp_path("mpi_kill");
  fs::remove_all(single);
  fs::remove_all(dir);
  const std::string args = " run " + kUq + " --samples 100000 --threads 1 --samples-csv --out ";
  REQUIRE(shell(kBinary + args + single.string() + " >/dev/null") == 0);

  const fs::path err = temp_path("mpi_kill_stderr.txt");
  const pid_t launcher = ::fork();
  REQUIRE(launcher >= 0);
  if (launcher == 0) {
    ::setpgid(0, 0);
    const std::string cmd = "exec " + mpirun(2) + args + dir.string() +
                            " --checkpoint-every 4096 >/dev/null 2>" + err.string();
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for rank 0's first checkpoint, then kill rank 1 outright.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(dir / "checkpoint.bin") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  REQUIRE(fs::exists(dir / "checkpoint.bin"));
  const pid_t victim = rank_pid(launcher, 1);
  REQUIRE(victim > 0);
  REQUIRE(::kill(victim, SIGKILL) == 0);
  // The job must end by itself, with an error, well within a minute.
  int status = 0;
  bool ended = false;
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < limit) {
    if (::waitpid(launcher, &status, WNOHANG) == launcher) {
      ended = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!ended) {
    ::kill(-launcher, SIGKILL);
    ::waitpid(launcher, &status, 0);
  }
  REQUIRE(ended);
  CHECK(!(WIFEXITED(status) && WEXITSTATUS(status) == 0));
  const std::string message = read_file(err);
  CHECK_THAT(message, Catch::Contains("rank 1") && Catch::Contains("signal 9"));
  CHECK_FALSE(fs::exists(dir / "summary.json"));

  // Resume (as 2 ranks again) from rank 0's checkpoint: the single-process outputs.
  REQUIRE(fs::exists(dir / "checkpoint.bin"));
  REQUIRE(shell(mpirun(2) + " run --resume " + dir.string() + " --threads 1 >/dev/null") == 0);
  check_same_outputs(single, dir);
  fs::remove_all(single);
  fs::remove_all(dir);
  fs::remove(err);
}

TEST_CASE("sobol and sweep under mpirun -np 2 give the single-process JSON", "[mpi]") {
  // The studies go through run_samples_distributed like `run`; only `timing` may differ.
  struct Case {
    std::string command, file;
  };
  const Case cases[] = {
      {"sobol " + kSource + "/configs/ishigami.toml --samples 2048 --bootstrap 50", "sobol.json"},
      {"sweep " + kUq + " --param life.trajectory.start_class --values 5,7 --samples 3000",
       "sweep.json"}};
  for (const Case& c : cases) {
    INFO(c.command);
    const fs::path single = temp_path("mpi_study_single"), multi = temp_path("mpi_study_np2");
    fs::remove_all(single);
    fs::remove_all(multi);
    REQUIRE(shell(kBinary + " " + c.command + " --threads 2 --out " + single.string() +
                  " >/dev/null") == 0);
    REQUIRE(shell(mpirun(2) + " " + c.command + " --threads 1 --out " + multi.string() +
                  " >/dev/null") == 0);
    nlohmann::json a = nlohmann::json::parse(read_file(single / c.file));
    nlohmann::json b = nlohmann::json::parse(read_file(multi / c.file));
    a.erase("timing");
    b.erase("timing");
    CHECK(a.dump() == b.dump());
    fs::remove_all(single);
    fs::remove_all(multi);
  }
}

TEST_CASE("an input error one rank alone finds ends the whole job with exit 2, no hang", "[mpi]") {
  // Rank 0 alone checks --out (it alone writes); the other ranks are already waiting for
  // batches. Before the abort they waited for ever (timeout's 124 here).
  const fs::path file = temp_path("mpi_out_is_a_file");
  std::ofstream(file) << "not a directory\n";
  const fs::path err = temp_path("mpi_input_error_stderr.txt");
  const std::string tail = " 2>" + err.string() + " >/dev/null";
  const std::string timeout = "timeout 60 ";
  CHECK(shell(timeout + mpirun(2) + " run " + kUq + " --samples 1000 --out " + file.string() +
              tail) == 2);
  CHECK_THAT(read_file(err),
             Catch::Contains("--out " + file.string() + ": exists and is not a directory"));
  CHECK(shell(timeout + mpirun(2) + " sweep " + kUq +
              " --param life.wear_density --values 7000 --samples 1000 --out " + file.string() +
              tail) == 2);
  CHECK_THAT(read_file(err), Catch::Contains("exists and is not a directory"));
  // Found by every rank: refused the same way.
  CHECK(shell(timeout + mpirun(2) + " run " + kUq + " --samples 1000 --samples-csv" + tail) == 2);
  CHECK_THAT(read_file(err), Catch::Contains("--samples-csv needs --out DIR"));
  CHECK(read_file(file) == "not a directory\n");
  fs::remove(file);
  fs::remove(err);
}

TEST_CASE("ranks that read another config or options are refused by name with exit 2", "[mpi]") {
  // MPMD: rank 0 and rank 1 are given different command lines, as a node with a stale copy
  // of the config (or another build) would run. Each field that differs is named, as the
  // checkpoint's resume check names them (engine/mc/checkpoint.hpp's RunIdentity).
  const fs::path other = temp_path("mpi_other_config.toml");
  fs::copy_file(bad_config("Bv = 60.0 ", "Bv = 61.0 ", kUq), other,
                fs::copy_options::overwrite_existing);
  const fs::path err = temp_path("mpi_disagree_stderr.txt");
  const std::string tail = " 2>" + err.string() + " >/dev/null";
  const std::string timeout = "timeout 60 ";
  const std::string args = " --samples 2000";
  const std::string rank1 = " : -np 1 " + kBinary + " run ";
  CHECK(shell(timeout + mpirun(1) + " run " + kUq + args + rank1 + other.string() + args + tail) ==
        2);
  const std::string text = read_file(err);
  CHECK_THAT(text, Catch::Contains("rank 1: the ranks disagree on the run"));
  CHECK_THAT(text, Catch::Contains("config SHA-256: rank 0 "));
  CHECK_THAT(text, !Catch::Contains("seed:"));
  CHECK(shell(timeout + mpirun(1) + " run " + kUq + args + rank1 + kUq + args + " --seed 8" +
              tail) == 2);
  CHECK_THAT(read_file(err), Catch::Contains("seed: rank 0 20261214, this rank 8"));
  CHECK_THAT(read_file(err), !Catch::Contains("config SHA-256:"));
  // Another plan with as many dimensions (uq-baseline's is lhs): the rank would fill its
  // batches from Monte-Carlo points; the dimension count alone could not tell.
  CHECK(shell(timeout + mpirun(1) + " run " + kUq + args + rank1 + kUq + args +
              " --plan monte_carlo" + tail) == 2);
  CHECK_THAT(read_file(err), Catch::Contains("plan: rank 0 lhs, this rank monte_carlo"));
  fs::remove(other);
  fs::remove(err);
}

TEST_CASE("under mpirun, rank 0 holds the run directory's lock: a held lock ends the job",
          "[mpi][rundir]") {
  const fs::path dir = temp_path("mpi_lock");
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Held as a running servolife holds it (flock, its pid in the file).
  const int fd = ::open((dir / ".servolife.lock").c_str(), O_RDWR | O_CREAT, 0666);
  REQUIRE(fd >= 0);
  REQUIRE(::flock(fd, LOCK_EX | LOCK_NB) == 0);
  const std::string pid = std::to_string(::getpid()) + "\n";
  REQUIRE(::write(fd, pid.data(), pid.size()) == static_cast<ssize_t>(pid.size()));
  const fs::path err = temp_path("mpi_lock_stderr.txt");
  const std::string run_cmd = "timeout 60 " + mpirun(2) + " run " + kUq +
                              " --samples 2000 --threads 1 --out " + dir.string();
  CHECK(shell(run_cmd + " 2>" + err.string() + " >/dev/null") == 2);
  CHECK_THAT(read_file(err), Catch::Contains("in use by another servolife process (pid " +
                                             std::to_string(::getpid())));
  CHECK_FALSE(fs::exists(dir / "summary.json"));
  ::close(fd);
  // Released: the job runs, and rank 0 alone wrote the manifest of a complete run.
  CHECK(shell(run_cmd + " >/dev/null 2>&1") == 0);
  CHECK_THAT(read_file(dir / "manifest.json"), Catch::Contains("\"state\": \"complete\""));
  fs::remove_all(dir);
  fs::remove(err);
}
