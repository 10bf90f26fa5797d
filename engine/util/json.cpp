#include "engine/util/json.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace servolife {

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json number_or_null(const std::optional<double>& x) {
  return x ? number_or_null(*x) : nlohmann::json(nullptr);
}

namespace {

// Depth-first search for a non-finite number; returns its JSON pointer ("" when none).
std::string first_non_finite(const nlohmann::json& j, const std::string& pointer) {
  if (j.is_number_float()) {
    return std::isfinite(j.get<double>()) ? std::string() : (pointer.empty() ? "/" : pointer);
  }
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      std::string found = first_non_finite(value, pointer + "/" + key);
      if (!found.empty()) return found;
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string found = first_non_finite(j[i], fmt::format("{}/{}", pointer, i));
      if (!found.empty()) return found;
    }
  }
  return {};
}

}  // namespace

void require_finite_json(const nlohmann::json& j, std::string_view document) {
  const std::string at = first_non_finite(j, "");
  if (!at.empty()) {
    throw std::logic_error(fmt::format(
        "{}: field {} is not a finite number (NaN/Inf); refusing to write it", document, at));
  }
}

std::string checked_dump(const nlohmann::json& j, std::string_view document, int indent) {
  require_finite_json(j, document);
  return j.dump(indent);
}

std::string csv_table(const std::vector<std::string>& header,
                      const std::vector<const std::vector<double>*>& columns) {
  assert(header.size() == columns.size() && !columns.empty());
  std::string out;
  for (std::size_t j = 0; j < header.size(); ++j) out += (j ? "," : "") + header[j];
  out += '\n';
  const std::size_t rows = columns[0]->size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j) {
      assert(columns[j]->size() == rows);
      const double v = (*columns[j])[i];
      if (!std::isfinite(v)) {  // the output guard, as for JSON (require_finite_json)
        throw std::logic_error(
            fmt::format("CSV column {} row {}: {} is not a finite number", header[j], i, v));
      }
      out += fmt::format("{}{:.10g}", j ? "," : "", v);
    }
    out += '\n';
  }
  return out;
}

}  // namespace servolife
