#pragma once
// Config-error tests: the shipped baseline's text, one value replaced, and the InputError
// message a load gives ("" when it loads).
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "engine/config/override.hpp"
#include "engine/util/input_error.hpp"

namespace servolife::test {

inline const std::string kBaselineConfig =
    std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml";

inline std::string baseline_text() {
  std::ifstream in(kBaselineConfig);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `text` with the first `from` replaced by `to` (which must be present).
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

// The message of applying `path = value` to `c` ("" when it applies).
inline std::string override_error(const Config& c, const std::string& path, double value) {
  const ConfigOverride o{path, value};
  try {
    apply_overrides(c, {&o, 1});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline std::string error_of(const std::string& text) {
  try {
    load_config_string(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace servolife::test
