#include "engine/util/output.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

std::string errno_text(int err) {
  return std::error_code(err, std::generic_category()).message();
}

// The test hook of a process killed between a file's write and its rename (tests of the
// states a SIGKILL leaves): SERVOLIFE_TEST_KILL_BEFORE_RENAME=NAME kills the process there
// for the file named NAME.
void test_kill_point(const std::filesystem::path& path) {
  const char* name = std::getenv("SERVOLIFE_TEST_KILL_BEFORE_RENAME");
  if (name != nullptr && path.filename() == name) ::raise(SIGKILL);
}

}  // namespace

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

int FileDescriptor::release() {
  return std::exchange(fd_, -1);
}

FileDescriptor create_exclusive(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    throw InputError(fmt::format("{}: cannot create{}: {}", path.string(),
                                 err == EEXIST ? " (something already has this name)" : "",
                                 errno_text(err)));
  }
  return FileDescriptor(fd);
}

FileDescriptor open_regular(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(fmt::format("{}: cannot open{}: {}", path.string(),
                                 err == ELOOP ? " (a symbolic link: not followed)" : "",
                                 errno_text(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(fmt::format("{}: not a regular file", path.string()));
  }
  return FileDescriptor(fd);
}

void write_all(int fd, std::string_view bytes, const std::filesystem::path& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      throw InputError(fmt::format("{}: write failed: {}", path.string(), errno_text(errno)));
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
}

bool is_temporary_name(std::string_view name) {
  // ".NAME.XXXXXXXX.tmp" (temporary_path below).
  constexpr std::size_t kTail = 1 + 8 + 4;  // ".XXXXXXXX.tmp"
  if (name.size() < 1 + 1 + kTail || name.front() != '.' || !name.ends_with(".tmp")) return false;
  const std::string_view mid = name.substr(name.size() - kTail, 9);
  if (mid.front() != '.') return false;
  for (const char c : mid.substr(1)) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

std::string temporary_base(std::string_view name) {
  return std::string(name.substr(1, name.size() - 1 - 13));
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) {
      throw InputError(fmt::format("{}: cannot create directory: {}", path.parent_path().string(),
                                   ec.message()));
    }
  }
  // A fresh name in the target directory, created exclusively (O_EXCL, no symbolic link
  // followed): nothing planted under a predictable name is ever written through.
  thread_local std::mt19937_64 names{std::random_device{}() ^
                                     static_cast<std::uint64_t>(::getpid())};
  fs::path tmp;
  FileDescriptor fd;
  for (int attempt = 0;; ++attempt) {
    tmp = path.parent_path() /
          fmt::format(".{}.{:08x}.tmp", path.filename().string(), names() & 0xffffffffU);
    const int raw = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (raw >= 0) {
      fd = FileDescriptor(raw);
      break;
    }
    if (errno != EEXIST || attempt == 100) {
      throw InputError(
          fmt::format("{}: cannot create a temporary: {}", tmp.string(), errno_text(errno)));
    }
  }
  try {
    write_all(fd.get(), content, tmp);
    if (::fsync(fd.get()) != 0) {
      throw InputError(fmt::format("{}: fsync failed: {}", tmp.string(), errno_text(errno)));
    }
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fd = FileDescriptor();
  test_kill_point(path);
  // rename replaces the name itself (a symbolic link there is replaced, not followed).
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(fmt::format("{}: cannot rename into place: {}", path.string(), ec.message()));
  }
}

void check_output_dir(const std::filesystem::path& dir, std::string_view option) {
  namespace fs = std::filesystem;
  if (dir.empty()) return;
  std::error_code ec;
  // The directory itself, else its nearest existing ancestor, which the run would create in.
  const fs::path target = fs::absolute(dir, ec);
  fs::path existing = target;
  while (!existing.empty() && !fs::exists(existing, ec)) {
    if (existing == existing.parent_path()) break;
    existing = existing.parent_path();
  }
  const auto refuse = [&](std::string_view why) {
    return InputError(
        fmt::format("{} {}: {}; allowed: a directory that exists or can be created, "
                    "and can be written",
                    option, dir.string(), why));
  };
  if (!fs::is_directory(existing, ec)) {
    throw refuse(existing == target ? "exists and is not a directory"
                                    : fmt::format("{} is not a directory", existing.string()));
  }
  if (::access(existing.c_str(), W_OK | X_OK) != 0) {
    throw refuse(fmt::format("{} is not writable", existing.string()));
  }
}

void create_output_dir(const std::filesystem::path& dir, std::string_view option) {
  check_output_dir(dir, option);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw InputError(
        fmt::format("{} {}: cannot create the directory: {}", option, dir.string(), ec.message()));
  }
}

std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open {}", path.string(), what));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("{}: read failed", path.string()));
  return text.str();
}

}  // namespace servolife
