#include "engine/run/samples_csv.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <iterator>

#include <fmt/format.h>

#include "distributions/parameter_distribution.hpp"
#include "engine/util/input_error.hpp"
#include "models/failure_mode.hpp"

namespace servolife {

namespace {

constexpr std::size_t kBufferBytes = 1 << 16;

}  // namespace

SamplesCsv::SamplesCsv(const std::filesystem::path& path, const PreparedRun& run)
    : path_(path),
      tmp_(path.string() + ".tmp"),
      fd_(create_exclusive(tmp_)),
      fresh_(true),
      run_(run),
      cursor_(*run.plan) {
  buffer_ = "index";
  for (const auto& in : run.inputs)
    fmt::format_to(std::back_inserter(buffer_), ",{}", in.definition->path);
  buffer_ += ",life_flights,mode,censored,failure_class\n";
}

SamplesCsv::SamplesCsv(const std::filesystem::path& path, const PreparedRun& run,
                       std::uint64_t bytes, const std::string& sha256)
    : path_(path), tmp_(path.string() + ".tmp"), run_(run), cursor_(*run.plan) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::symlink_status(tmp_, ec).type() == fs::file_type::not_found) {
    if (fs::symlink_status(path_, ec).type() == fs::file_type::not_found) {
      throw InputError(
          fmt::format("{}: missing; the checkpoint has {} bytes of it", path_.string(), bytes));
    }
    from_final_ = true;
  }
  const fs::path& source = from_final_ ? path_ : tmp_;
  fd_ = open_regular(source, O_RDWR);
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0 || static_cast<std::uint64_t>(st.st_size) < bytes) {
    throw InputError(fmt::format("{}: {} bytes, shorter than the checkpoint's {}", source.string(),
                                 st.st_size, bytes));
  }
  // The rows the checkpoint covers must be the rows it recorded: never a splice of two runs.
  std::string buf(kBufferBytes, '\0');
  for (std::uint64_t done = 0; done < bytes;) {
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), bytes - done));
    const ssize_t n = ::pread(fd_.get(), buf.data(), want, static_cast<off_t>(done));
    if (n <= 0) throw InputError(fmt::format("{}: read failed", source.string()));
    hash_.update(std::string_view(buf.data(), static_cast<std::size_t>(n)));
    done += static_cast<std::uint64_t>(n);
  }
  if (hash_.hex() != sha256) {
    throw InputError(fmt::format(
        "{}: its first {} bytes are not the rows the checkpoint recorded (SHA-256 differs): "
        "rows of another run; cannot resume",
        source.string(), bytes));
  }
  bytes_ = bytes;
}

void SamplesCsv::reopen() {
  if (from_final_) std::filesystem::rename(path_, tmp_);  // the open descriptor follows it
  from_final_ = false;
  if (::ftruncate(fd_.get(), static_cast<off_t>(bytes_)) != 0 ||
      ::lseek(fd_.get(), static_cast<off_t>(bytes_), SEEK_SET) < 0) {
    throw InputError(fmt::format("{}: cannot cut to {} bytes", tmp_.string(), bytes_));
  }
}

void SamplesCsv::add(std::uint64_t index, const SampleResult& r) {
  auto out = std::back_inserter(buffer_);
  fmt::format_to(out, "{}", index);
  if (!run_.inputs.empty()) {
    u_.resize(run_.plan->dimensions());
    cursor_.fill(run_.settings.seed, index, u_);
    for (std::size_t j = 0; j < u_.size(); ++j) {
      fmt::format_to(out, ",{}", quantile(run_.inputs[j].distribution, u_[j]));
    }
  }
  fmt::format_to(out, ",{},{},{},{}\n", r.life, to_string(r.mode), r.censored ? 1 : 0,
                 class_name(r.failure_class));
  if (buffer_.size() >= kBufferBytes) write_out();
}

void SamplesCsv::write_out() {
  write_all(fd_.get(), buffer_, tmp_);
  hash_.update(buffer_);
  bytes_ += buffer_.size();
  buffer_.clear();
}

std::uint64_t SamplesCsv::flush() {
  write_out();
  return bytes_;
}

void SamplesCsv::commit() {
  write_out();
  if (::fsync(fd_.get()) != 0) throw InputError(fmt::format("{}: fsync failed", tmp_.string()));
  fd_ = FileDescriptor();
  std::filesystem::rename(tmp_, path_);
}

SamplesCsv::~SamplesCsv() {
  // A new file not committed (the run threw): no half-written file stays. A resumed file
  // keeps the rows its checkpoint covers, and a process that dies leaves samples.csv.tmp:
  // a resumed run continues either.
  if (fd_.get() >= 0 && fresh_) {
    fd_ = FileDescriptor();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

}  // namespace servolife
