#pragma once
// Numeric overrides of a config for sensitivity studies (sweep, elasticity, require): one
// value at a dotted config path, validated exactly like input.
//
// - A path that is one of the config's uncertain inputs ([[uncertainty.parameter]] path) is
//   fixed at the value: its distribution becomes fixed(value), checked against the key's range
//   (as every sampled value is). The other inputs keep their distributions (conditional
//   statistics), and the plan keeps its dimensions, so the other inputs' plan points are the
//   same in every run (common random numbers).
// - Any other path is written into the parsed TOML document (tables created as needed; an
//   array-of-tables element as `mission.phase[4].duration_min`), and the whole document is read
//   again by the section readers, reject_unused and validate(): an unknown path gets the usual
//   "unknown key (did you mean ...)" error, a value out of range the reader's error. Every
//   InputError is prefixed with "PATH = VALUE".
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/config/config.hpp"

namespace servolife {

struct ConfigOverride {
  std::string path;
  double value = 0.0;  // in the unit of the key at `path`
};

// Apply the overrides to `base` (loaded from base.source_text) and validate. Throws InputError.
Config apply_overrides(const Config& base, std::span<const ConfigOverride> overrides);

// The uncertain input of `base` at `path`, or nullptr.
const UncertainParameter* find_uncertain(const Config& base, std::string_view path);

// The numeric value written at `path` in the config text (nullopt when the key is absent);
// InputError when present but not a number.
std::optional<double> config_number(const Config& base, std::string_view path);

// True when the value at `path` is a TOML integer (classes, counts).
bool config_value_is_integer(const Config& base, std::string_view path);

// "v1,v2,..." as numbers; InputError naming `option` and the bad item.
std::vector<double> parse_number_list(std::string_view text, std::string_view option);

}  // namespace servolife
