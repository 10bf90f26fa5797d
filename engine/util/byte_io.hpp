#pragma once
// Little-endian byte encoding for checkpoints and MPI messages: the one serialization of the
// run state (engine/mc/checkpoint.hpp). Doubles travel as their IEEE-754 bit patterns, so every
// value round-trips exactly (NaN payloads and signed zeros included).
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace servolife {

static_assert(std::endian::native == std::endian::little,
              "byte_io writes the host's byte order: little-endian hosts only");

// Malformed or truncated input (a corrupt checkpoint or message).
class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ByteWriter {
 public:
  template <class T>
  requires std::is_arithmetic_v<T>
  void put(T v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof(T));
  }
  void put_bool(bool v) { put<std::uint8_t>(v ? 1 : 0); }
  void put_string(std::string_view s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  template <class T>
  requires std::is_arithmetic_v<T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  requires std::is_arithmetic_v<T> T get() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  bool get_bool() {
    const auto b = get<std::uint8_t>();
    if (b > 1) throw DecodeError("bad boolean");
    return b == 1;
  }
  std::string get_string() {
    const std::uint64_t n = get_size(1);
    return std::string(take(n), n);
  }
  template <class T>
  requires std::is_arithmetic_v<T> std::vector<T> get_vector() {
    const std::uint64_t n = get_size(sizeof(T));
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));
    return v;
  }
  // An element count whose elements (each >= element_bytes) must fit in what is left.
  std::uint64_t get_size(std::size_t element_bytes) {
    const auto n = get<std::uint64_t>();
    if (element_bytes > 0 && n > remaining() / element_bytes) throw DecodeError("truncated");
    return n;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  void expect_end() const {
    if (remaining() != 0) throw DecodeError("trailing bytes");
  }

 private:
  const char* take(std::size_t n) {
    if (n > remaining()) throw DecodeError("truncated");
    const char* p = bytes_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace servolife
