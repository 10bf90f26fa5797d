#include "engine/run/run_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/util/byte_io.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/sha256.hpp"

namespace servolife {

namespace fs = std::filesystem;

namespace {

// Everything `run` (and `report` into a run directory) writes there.
constexpr std::array<std::string_view, 8> kRunFiles = {
    "config.toml",    "summary.json", "samples.csv", "samples.csv.tmp",
    "checkpoint.bin", "report.html",  "report.md",   kManifestFile};
// What `report` reads (and checks against the manifest).
constexpr std::array<std::string_view, 3> kReportInputs = {"config.toml", "summary.json",
                                                           "samples.csv"};

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

std::string hex_of(std::string_view bytes) {
  std::string out;
  out.reserve(2 * bytes.size());
  for (const char c : bytes) out += fmt::format("{:02x}", static_cast<unsigned char>(c));
  return out;
}

std::optional<std::string> bytes_of_hex(std::string_view hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    unsigned v = 0;
    for (const char c : hex.substr(i, 2)) {
      v <<= 4;
      if (c >= '0' && c <= '9') {
        v |= static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= static_cast<unsigned>(c - 'a' + 10);
      } else {
        return std::nullopt;
      }
    }
    out += static_cast<char>(v);
  }
  return out;
}

RunState state_of(std::string_view s) {
  if (s == "running") return RunState::running;
  if (s == "interrupted") return RunState::interrupted;
  if (s == "complete") return RunState::complete;
  throw DecodeError(fmt::format("state '{}' (allowed: running, interrupted, complete)", s));
}

}  // namespace

bool is_run_file(std::string_view name) {
  for (const auto n : kRunFiles) {
    if (n == name) return true;
  }
  return false;
}

std::string_view to_string(RunState s) {
  switch (s) {
    case RunState::running:
      return "running";
    case RunState::interrupted:
      return "interrupted";
    case RunState::complete:
      return "complete";
  }
  return "?";
}

RunDirLock::RunDirLock(const fs::path& dir, std::string_view command) {
  const fs::path path = dir / kLockFile;
  const int raw = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (raw < 0) {
    throw InputError(fmt::format("{}: {}: cannot open the lock file: {}", command, path.string(),
                                 std::error_code(errno, std::generic_category()).message()));
  }
  fd_ = FileDescriptor(raw);
  if (::flock(fd_.get(), LOCK_EX | LOCK_NB) != 0) {
    std::array<char, 32> buf{};
    const ssize_t n = ::pread(fd_.get(), buf.data(), buf.size() - 1, 0);
    std::string holder = n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : "";
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    throw InputError(fmt::format(
        "{}: {} is in use by another servolife process (pid {}, holding {}); allowed: one "
        "process at a time in a run directory: wait for it, or use another directory",
        command, dir.string(), holder.empty() ? "unknown" : holder, path.string()));
  }
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::ftruncate(fd_.get(), 0) != 0 ||
      ::pwrite(fd_.get(), pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    throw InputError(fmt::format("{}: {}: cannot write the lock file", command, path.string()));
  }
}

const RunManifest::File* RunManifest::find(std::string_view name) const {
  for (const File& f : files) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

void RunManifest::set(std::string_view name, std::optional<std::string> sha256) {
  for (File& f : files) {
    if (f.name == name) {
      f.sha256 = std::move(sha256);
      return;
    }
  }
  files.push_back({std::string(name), std::move(sha256)});
}

std::string RunManifest::describe() const {
  return fmt::format("seed {}, {} samples, plan {}, config SHA-256 {:.12}…, {}", identity.seed,
                     identity.requested_samples, identity.plan, identity.config_sha256,
                     to_string(state));
}

std::optional<RunManifest> read_manifest(const fs::path& dir) {
  const fs::path path = dir / kManifestFile;
  if (!present(path)) return std::nullopt;
  const FileDescriptor fd = open_regular(path, O_RDONLY);
  const std::string text = read_text_file(path, "manifest");
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.value("servolife_manifest", 0) != 1) throw DecodeError("not a servolife manifest");
    RunManifest m;
    m.state = state_of(j.at("state").get<std::string>());
    const auto bytes = bytes_of_hex(j.at("identity").get<std::string>());
    if (!bytes) throw DecodeError("identity is not hexadecimal");
    ByteReader r(*bytes);
    m.identity = read_identity(r);
    r.expect_end();
    for (const auto& [name, sha] : j.at("files").items()) {
      if (!is_run_file(name)) throw DecodeError(fmt::format("'{}' is not a run file", name));
      m.set(name, sha.is_null() ? std::nullopt : std::optional(sha.get<std::string>()));
    }
    return m;
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: not a valid run manifest: {}", path.string(), e.what()));
  }
}

void write_manifest(const fs::path& dir, const RunManifest& m) {
  ByteWriter w;
  write_identity(w, m.identity);
  nlohmann::json files = nlohmann::json::object();
  for (const auto& f : m.files) files[f.name] = f.sha256 ? nlohmann::json(*f.sha256) : nullptr;
  const nlohmann::json j = {{"servolife_manifest", 1},
                            {"state", to_string(m.state)},
                            {"run",
                             {{"config_sha256", m.identity.config_sha256},
                              {"seed", m.identity.seed},
                              {"plan", m.identity.plan},
                              {"requested_samples", m.identity.requested_samples},
                              {"sample_revision", m.identity.sample_revision},
                              {"batch_size", m.identity.batch_size}}},
                            {"identity", hex_of(w.bytes())},
                            {"files", files}};
  write_file_atomic(dir / kManifestFile, j.dump(2) + "\n");
}

RunManifest running_manifest(const RunIdentity& identity) {
  RunManifest m;
  m.identity = identity;
  m.set("config.toml", identity.config_sha256);
  for (const auto name : {"summary.json", "samples.csv", "samples.csv.tmp", "checkpoint.bin"}) {
    m.set(name, std::nullopt);
  }
  return m;
}

std::string file_sha256(const fs::path& path) {
  const FileDescriptor fd = open_regular(path, O_RDONLY);
  Sha256 h;
  std::string buf(1 << 16, '\0');
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(fmt::format("{}: read failed", path.string()));
    if (n == 0) break;
    h.update(std::string_view(buf.data(), static_cast<std::size_t>(n)));
  }
  return h.hex();
}

void clear_for_new_run(const fs::path& dir, bool force) {
  std::vector<std::string> found;
  std::vector<fs::path> temporaries;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (is_run_file(name)) found.push_back(name);
    if (is_temporary_name(name) && is_run_file(temporary_base(name))) {
      temporaries.push_back(entry.path());
    }
  }
  if (ec) throw InputError(fmt::format("--out {}: cannot list: {}", dir.string(), ec.message()));
  std::sort(found.begin(), found.end());
  if (found.empty()) return;
  const std::optional<RunManifest> m = read_manifest(dir);
  const std::string whose = m ? fmt::format(" (manifest.json: {})", m->describe()) : "";
  if (!force) {
    const bool unfinished = m && m->state != RunState::complete;
    throw InputError(fmt::format(
        "--out {}: holds the files of another run: {}{}; allowed: a new or empty directory, or "
        "--force to remove that run's files first{}",
        dir.string(), join(found), whose,
        unfinished ? fmt::format(" (or continue it: servolife run --resume {})", dir.string())
                   : ""));
  }
  std::vector<std::string> keep;
  for (const auto& name : found) {
    const fs::file_type type = fs::symlink_status(dir / name, ec).type();
    const bool removable = type == fs::file_type::regular || type == fs::file_type::symlink;
    if (name != kManifestFile && (!m || !m->find(name) || !removable)) keep.push_back(name);
  }
  if (!keep.empty()) {
    throw InputError(fmt::format(
        "--out {} --force: {} {} not listed as regular files of a run in {}/manifest.json "
        "(written before run manifests, or not by servolife); --force removes only those: "
        "remove {} yourself or use another --out",
        dir.string(), join(keep), keep.size() == 1 ? "is" : "are", dir.string(),
        keep.size() == 1 ? "it" : "them"));
  }
  for (const auto& name : found) {
    if (name != kManifestFile) fs::remove(dir / name, ec);
    if (ec)
      throw InputError(fmt::format("{}: cannot remove: {}", (dir / name).string(), ec.message()));
  }
  for (const auto& t : temporaries) fs::remove(t, ec);
  fs::remove(dir / kManifestFile, ec);  // last: until here the directory says whose files these are
  if (ec)
    throw InputError(
        fmt::format("{}/manifest.json: cannot remove: {}", dir.string(), ec.message()));
}

void check_run_dir_for_report(const fs::path& dir) {
  const std::optional<RunManifest> m = read_manifest(dir);
  if (!m) return;
  if (m->state == RunState::running) {
    throw InputError(fmt::format(
        "{}: the run has not finished ({}/manifest.json: {}): it is running or was killed; "
        "continue it with servolife run --resume {} (if it left a checkpoint.bin) or re-run it "
        "with --force",
        dir.string(), dir.string(), m->describe(), dir.string()));
  }
  for (const auto name : kReportInputs) {
    const fs::path path = dir / name;
    const RunManifest::File* f = m->find(name);
    const bool here = present(path);
    if (here && (!f || !f->sha256)) {
      throw InputError(fmt::format(
          "{}: not a file of the run in {}/manifest.json ({}): another run's file; remove it or "
          "re-run with --force",
          path.string(), dir.string(), m->describe()));
    }
    if (!f || !f->sha256) continue;
    if (!here) {
      throw InputError(
          fmt::format("{}: missing; {}/manifest.json lists it (an incomplete run "
                      "directory)",
                      path.string(), dir.string()));
    }
    if (file_sha256(path) != *f->sha256) {
      throw InputError(fmt::format(
          "{}: not the file of the run in {}/manifest.json ({}): its SHA-256 differs from the "
          "recorded {:.12}… (a file of another run, or changed since)",
          path.string(), dir.string(), m->describe(), *f->sha256));
    }
  }
}

RunManifest check_run_dir_for_resume(const fs::path& dir, const RunIdentity& ck) {
  const std::optional<RunManifest> m = read_manifest(dir);
  const std::string checkpoint = (dir / "checkpoint.bin").string();
  if (!m) {
    throw InputError(fmt::format(
        "{}: no manifest.json beside it: not the run directory of the run it checkpoints; "
        "cannot resume",
        checkpoint));
  }
  if (m->state == RunState::complete) {
    throw InputError(fmt::format(
        "{}: {}/manifest.json records a complete run ({}): this checkpoint is not of it; "
        "cannot resume",
        checkpoint, dir.string(), m->describe()));
  }
  const std::vector<std::string> diffs =
      identity_differences(m->identity, ck, "manifest.json", "checkpoint.bin");
  if (!diffs.empty()) {
    std::string text;
    for (const auto& d : diffs) text += "\n  " + d;
    throw InputError(fmt::format(
        "{}: a checkpoint of another run than the one {}/manifest.json records; cannot resume:{}",
        checkpoint, dir.string(), text));
  }
  const fs::path config = dir / "config.toml";
  if (present(config) && file_sha256(config) != m->identity.config_sha256) {
    throw InputError(fmt::format(
        "{}: not the config of the run in {}/manifest.json (SHA-256 differs from {:.12}…); "
        "cannot resume",
        config.string(), dir.string(), m->identity.config_sha256));
  }
  return *m;
}

void add_report_to_manifest(const fs::path& dir) {
  std::optional<RunManifest> m = read_manifest(dir);
  if (!m) return;
  for (const auto name : {"report.html", "report.md"}) m->set(name, file_sha256(dir / name));
  write_manifest(dir, *m);
}

}  // namespace servolife
