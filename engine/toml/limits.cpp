#include "engine/toml/limits.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include <fmt/format.h>

#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

const char* file_kind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

InputError too_large(const std::string& name, std::string_view size) {
  return InputError(fmt::format("{}: the config is {} bytes; at most {} bytes (1 MiB) allowed",
                                name, size, kMaxConfigBytes));
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Length of the valid UTF-8 sequence at s[i] (0 if none).
std::size_t utf8_length(std::string_view s, std::size_t i) {
  const auto b = static_cast<unsigned char>(s[i]);
  std::size_t n = 0;
  if (b < 0x80) return 1;
  if ((b & 0xE0) == 0xC0 && b >= 0xC2)
    n = 2;
  else if ((b & 0xF0) == 0xE0)
    n = 3;
  else if ((b & 0xF8) == 0xF0 && b <= 0xF4)
    n = 4;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  }
  return n;
}

bool triple(std::string_view s, std::size_t i, char q) {
  return i + 2 < s.size() && s[i] == q && s[i + 1] == q && s[i + 2] == q;
}

// Skips a string starting at s[i] (a quote); returns the index after it. Multi-line strings
// count their newlines into `line`. An unterminated single-line string ends at the newline.
std::size_t skip_string(std::string_view s, std::size_t i, std::size_t& line) {
  const char q = s[i];
  const bool multi = triple(s, i, q);
  i += multi ? 3 : 1;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\\' && q == '"') {
      if (i + 1 < s.size() && s[i + 1] == '\n') ++line;
      i += 2;
      continue;
    }
    if (c == '\n') {
      if (!multi) return i;
      ++line;
    }
    if (c == q && (!multi || triple(s, i, q))) return i + (multi ? 3 : 1);
    ++i;
  }
  return s.size();
}

// The nesting scanner: depth of the root's keys is 1, of [a.b]'s keys 3, of x in
// `x = [[1]]`'s innermost elements 3, of keys in inline tables one more than the table.
class DepthScan {
 public:
  DepthScan(std::string_view s, const std::string& name) : s_(s), name_(name) {}

  void run() {
    bool line_start = true;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\n') {
        ++line_;
        ++i_;
        if (open_.empty()) line_start = true;
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
        continue;
      }
      if (c == '#') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
        continue;
      }
      if (line_start) {
        line_start = false;
        if (c == '[') {
          header();
          continue;
        }
        start_key(header_depth_);
      }
      if (in_key_) {
        key_char(c);
      } else {
        value_char(c);
      }
    }
  }

 private:
  void check(int depth) const {
    if (depth <= kMaxConfigDepth) return;
    throw InputError(fmt::format(
        "{}:{}: tables, dotted keys, arrays and inline tables are nested {} deep here; at most "
        "{} levels allowed",
        name_, line_, depth, kMaxConfigDepth));
  }

  void header() {
    int parts = 1;
    while (i_ < s_.size() && s_[i_] == '[') ++i_;
    while (i_ < s_.size() && s_[i_] != ']' && s_[i_] != '\n') {
      if (s_[i_] == '"' || s_[i_] == '\'') {
        i_ = skip_string(s_, i_, line_);
        continue;
      }
      if (s_[i_] == '.') check(++parts);
      ++i_;
    }
    header_depth_ = parts;
    check(parts);
    while (i_ < s_.size() && s_[i_] == ']') ++i_;
  }

  void start_key(int base) {
    in_key_ = true;
    key_base_ = base;
    key_parts_ = 1;
    check(base + 1);
  }

  void key_char(char c) {
    if (c == '"' || c == '\'') {
      i_ = skip_string(s_, i_, line_);
      return;
    }
    ++i_;
    if (c == '.') check(key_base_ + ++key_parts_);
    if (c == '=') {
      in_key_ = false;
      depth_ = key_base_ + key_parts_;
    }
    if (c == '}' && !open_.empty()) {  // an empty inline table: `x = {}`
      in_key_ = false;
      depth_ = open_.back().depth;
      open_.pop_back();
    }
  }

  void value_char(char c) {
    if (c == '"' || c == '\'') {
      i_ = skip_string(s_, i_, line_);
      return;
    }
    ++i_;
    if (c == '[' || c == '{') {
      open_.push_back({depth_, c});
      if (c == '{') {
        start_key(depth_);
      } else {
        check(++depth_);
      }
    } else if ((c == ']' || c == '}') && !open_.empty()) {
      depth_ = open_.back().depth;
      open_.pop_back();
    } else if (c == ',' && !open_.empty()) {
      if (open_.back().kind == '{') {
        start_key(open_.back().depth);
      } else {
        depth_ = open_.back().depth + 1;
      }
    }
  }

  struct Open {
    int depth;  // of the array or inline table itself
    char kind;  // '[' or '{'
  };

  std::string_view s_;
  const std::string& name_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  int header_depth_ = 0;
  bool in_key_ = false;
  int key_base_ = 0;
  int key_parts_ = 1;
  int depth_ = 0;
  std::vector<Open> open_;
};

}  // namespace

std::string read_config_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO must not wait for a writer.
  const Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) {
    throw InputError(fmt::format("{}: cannot open config file: {}", name, std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    throw InputError(fmt::format("{}: cannot stat config file: {}", name, std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(fmt::format("{}: is {}; a config must be a regular file of at most {} bytes",
                                 name, file_kind(st.st_mode), kMaxConfigBytes));
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxConfigBytes) {
    throw too_large(name, std::to_string(st.st_size));
  }
  std::string text(kMaxConfigBytes + 1, '\0');
  std::size_t got = 0;
  while (got < text.size()) {  // the file may grow while it is read: stop one byte over
    const ssize_t n = ::read(fd.get(), text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(fmt::format("{}: read failed: {}", name, std::strerror(errno)));
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > kMaxConfigBytes) throw too_large(name, "more than " + std::to_string(kMaxConfigBytes));
  text.resize(got);
  return text;
}

void check_config_text(std::string_view text, const std::string& name) {
  if (text.size() > kMaxConfigBytes) throw too_large(name, std::to_string(text.size()));
  DepthScan(text, name).run();
}

std::string bounded_text(std::string_view text, std::size_t max_chars) {
  std::string out;
  std::size_t shown = 0;
  std::size_t i = 0;
  while (i < text.size() && shown < max_chars) {
    const std::size_t n = utf8_length(text, i);
    const auto b = static_cast<unsigned char>(text[i]);
    if (n == 0 || b < 0x20 || b == 0x7F) {
      if (b == '\n') {
        out += "\\n";
      } else if (b == '\t') {
        out += "\\t";
      } else {
        out += fmt::format("\\x{:02X}", b);
      }
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
    ++shown;
  }
  if (i < text.size()) out += fmt::format("... ({} bytes)", text.size());
  return out;
}

std::string quoted_text(std::string_view text) {
  std::string out = '"' + bounded_text(text) + '"';
  return out;
}

}  // namespace servolife
