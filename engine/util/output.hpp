#pragma once
// Safe output. A file is written to a fresh temporary in its directory (".NAME.XXXXXXXX.tmp",
// created with O_EXCL and no symbolic link followed, so nothing planted there is written
// through), flushed to disk and renamed over NAME, so a reader sees the old or the new file,
// never half of one, and a killed process leaves at most a stray temporary.
#include <filesystem>
#include <string>
#include <string_view>

#include <fcntl.h>

namespace servolife {

void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// A temporary's name as write_file_atomic makes them (".summary.json.0123abcd.tmp"), and the
// name it stands for ("summary.json").
bool is_temporary_name(std::string_view name);
std::string temporary_base(std::string_view name);

// An owned POSIX file descriptor (closed on destruction).
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor();
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.release()) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  int release();

 private:
  int fd_ = -1;
};

// A new file for writing, created exclusively: InputError naming the path if anything
// (a file, a symbolic link) already has the name.
FileDescriptor create_exclusive(const std::filesystem::path& path);
// An existing regular file, never through a symbolic link (`flags`: O_RDONLY, O_RDWR, …).
FileDescriptor open_regular(const std::filesystem::path& path, int flags);
// All of `bytes` to fd; InputError naming `path` on failure.
void write_all(int fd, std::string_view bytes, const std::filesystem::path& path);

// An output directory (--out) that can be created and written: InputError naming the
// option, the path and the reason otherwise (an existing file there, a parent that is a
// file, no write permission). Creates nothing, so a run refused later leaves no trace; the
// commands call it before their first sample.
void check_output_dir(const std::filesystem::path& dir, std::string_view option = "--out");

// Creates the directory (and its parents); InputError with the reason when it cannot.
void create_output_dir(const std::filesystem::path& dir, std::string_view option = "--out");

// The whole file as bytes; InputError naming the file if it cannot be read.
std::string read_text_file(const std::filesystem::path& path, std::string_view what = "file");

}  // namespace servolife
