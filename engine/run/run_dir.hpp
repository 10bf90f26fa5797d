#pragma once
// A run directory (`run --out DIR`): an exclusive lock for the whole run, and DIR/manifest.json,
// the record of which run the directory holds and which files are its own.
//
// manifest.json: {"servolife_manifest": 1, "state": "running" | "interrupted" | "complete",
//   "run": {config_sha256, seed, plan, requested_samples, sample_revision, batch_size} (to
//   read), "identity": the RunIdentity's bytes (engine/mc/checkpoint.hpp) in hex (exact, compared),
//   "files": {NAME: SHA-256 of the file, or null while the run may be writing it}}.
// A run writes it first ("running", listing every name it may write) and last (the final
// state, each file with its checksum), so files of a run that died are recognisably
// incomplete. `report` and `run --resume` check the files against it; `run --force` removes
// only the files it lists.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/mc/checkpoint.hpp"
#include "engine/util/output.hpp"

namespace servolife {

inline constexpr std::string_view kManifestFile = "manifest.json";
inline constexpr std::string_view kLockFile = ".servolife.lock";

// A name `run` or `report` writes in a run directory (manifest.json included).
bool is_run_file(std::string_view name);

// flock(LOCK_EX) on DIR/.servolife.lock (created if absent, never through a symbolic link),
// held until destruction; the holder's pid is written into the file. Another holder: an
// InputError naming its pid ("`command`: DIR is in use by …"). The file stays (removing a lock
// file races with the next locker).
class RunDirLock {
 public:
  RunDirLock(const std::filesystem::path& dir, std::string_view command);

 private:
  FileDescriptor fd_;
};

enum class RunState { running, interrupted, complete };
std::string_view to_string(RunState s);

struct RunManifest {
  RunState state = RunState::running;
  RunIdentity identity;
  struct File {
    std::string name;
    std::optional<std::string> sha256;  // nullopt: may be being written
  };
  std::vector<File> files;

  const File* find(std::string_view name) const;
  void set(std::string_view name, std::optional<std::string> sha256);  // add or replace
  // "seed 7, 5000 samples, plan mc, complete": which run it is, for messages.
  std::string describe() const;
};

// DIR/manifest.json; nullopt when there is none. InputError naming the file if malformed.
std::optional<RunManifest> read_manifest(const std::filesystem::path& dir);
void write_manifest(const std::filesystem::path& dir, const RunManifest& m);

// The manifest a run writes before its first file: `state` running, config.toml with its
// checksum (the config's SHA-256), and every other name the run may write, unchecked.
RunManifest running_manifest(const RunIdentity& identity);

// SHA-256 of a file, read in pieces; InputError naming it if it cannot be read.
std::string file_sha256(const std::filesystem::path& path);

// A new run into DIR (its lock held): no file of another run may stay beside the new ones.
// Without `force`, InputError naming the run files present; with it, the files the manifest
// lists (and stray temporaries of them) are removed, manifest last. A run file the manifest
// does not list (or a directory without a manifest) is never removed: InputError naming it.
void clear_for_new_run(const std::filesystem::path& dir, bool force);

// `report DIR`: config.toml, summary.json and samples.csv must be files of the run the
// manifest records (listed, with that checksum), and the run must have ended (complete or
// interrupted). Without a manifest (a directory written before manifests, or by hand) nothing
// is checked.
void check_run_dir_for_report(const std::filesystem::path& dir);

// `run --resume DIR`: the manifest must record an unfinished run of the checkpoint's identity,
// and DIR/config.toml must be that run's. InputError naming the file and what differs.
RunManifest check_run_dir_for_resume(const std::filesystem::path& dir, const RunIdentity& ck);

// After `report` wrote report.html and report.md: list them in the manifest (if any).
void add_report_to_manifest(const std::filesystem::path& dir);

}  // namespace servolife
