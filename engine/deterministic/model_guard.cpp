#include "engine/deterministic/model_guard.hpp"

#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "engine/toml/reader.hpp"
#include "engine/util/input_error.hpp"

namespace servolife {

namespace {

// file:line of a dotted path in the config's text (of its deepest present table if absent).
std::string location(const std::shared_ptr<TomlDocument>& doc, const std::string& path) {
  std::optional<TableReader> t(std::in_place, doc);
  std::string_view rest = path;
  for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
    std::optional<TableReader> sub = t->optional_table(rest.substr(0, dot));
    if (!sub) return t->line_of({});
    t = std::move(sub);
    rest = rest.substr(dot + 1);
  }
  if (t->has(rest)) return t->line_of(rest);
  if (std::optional<TableReader> sub = t->optional_table(rest)) return sub->line_of({});
  return t->line_of({});
}

}  // namespace

namespace {

std::shared_ptr<TomlDocument> reparse(const Config& c) {
  try {
    return parse_toml_string(c.source_text, c.source);
  } catch (const std::exception&) {
    return nullptr;  // a config built in memory: name the keys without lines
  }
}

// "FILE:LINE: key 'PATH'" of the first path, the standard head of an input error.
std::string key_head(const Config& c, const std::string& path) {
  const auto doc = reparse(c);
  return fmt::format("{}: key '{}'", doc ? location(doc, path) : c.source, path);
}

}  // namespace

std::string key_locations(const Config& c, const std::vector<std::string>& paths) {
  const auto doc = reparse(c);
  std::string out;
  for (const std::string& p : paths) {
    if (!out.empty()) out += ", ";
    out += doc ? fmt::format("'{}' ({})", p, location(doc, p)) : fmt::format("'{}'", p);
  }
  return out;
}

void throw_model_input_error(const Config& c, const ModelError& e, std::string_view what,
                             const std::vector<std::string>& inputs) {
  switch (e.kind()) {
    case ModelFailure::solver_steps:
      throw InputError(fmt::format(
          "{}: {}: {}: the tolerances are too tight, or the valve too stiff for the explicit "
          "solver (its fastest modes: {}); allowed: tolerances and valve parameters that the "
          "Dormand-Prince 5(4) solver meets within its step limit (also {})",
          key_head(c, "solver.abs_tol"), what, e.what(),
          key_locations(c, {"valve.torque_motor.Ja", "valve.spool.mv", "valve.flow.Vt"}),
          key_locations(c, {"solver.rel_tol"})));
    case ModelFailure::horizon:
      throw InputError(fmt::format(
          "{}: {}: {}: the horizon is too short for this valve (Eq. 49 is not judged on an "
          "unsettled response); allowed: a horizon_s over which the response settles within "
          "64 x horizon_s",
          key_head(c, "solver.horizon_s"), what, e.what()));
    case ModelFailure::series_length:
      throw InputError(
          fmt::format("{}: {}: {} (with {}); allowed: a series of at most 2^20 + 1 "
                      "samples",
                      key_head(c, "solver.output_step_s"), what, e.what(),
                      key_locations(c, {"solver.horizon_s"})));
    case ModelFailure::non_finite:
      break;
  }
  throw InputError(fmt::format(
      "{}: {}: {} (overflow or an undefined result); it is computed from the inputs {}; "
      "allowed: values for which it is finite",
      c.source, what, e.what(), key_locations(c, inputs)));
}

const std::vector<std::string>& step_response_inputs() {
  static const std::vector<std::string> inputs = {"valve.torque_motor",
                                                  "valve.jet_amplifier",
                                                  "valve.spool",
                                                  "valve.flow",
                                                  "valve.linear",
                                                  "demand",
                                                  "solver"};
  return inputs;
}

void require_finite(double value, std::string_view quantity) {
  if (!std::isfinite(value)) {
    throw ModelError(ModelFailure::non_finite,
                     fmt::format("{} is {}", quantity, model_number(value)));
  }
}

}  // namespace servolife
