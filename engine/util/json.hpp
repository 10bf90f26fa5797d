#pragma once
// JSON and CSV output helpers: values that may be missing or non-finite, the output guard
// (no inf/NaN ever printed), CSV tables.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace servolife {

// A number, or null when it is not finite (JSON has no inf/NaN) or absent.
nlohmann::json number_or_null(double x);
nlohmann::json number_or_null(const std::optional<double>& x);

// The output guard: throws std::logic_error (an internal error, exit 1) naming the JSON
// pointer of the first non-finite number in `j` (nlohmann would silently print it as null).
// Values that may legitimately be absent are null already (number_or_null).
void require_finite_json(const nlohmann::json& j, std::string_view document);
// j.dump(indent) after require_finite_json.
std::string checked_dump(const nlohmann::json& j, std::string_view document, int indent = 2);

// CSV with a header row; all columns have the same length. Numbers in %.10g.
std::string csv_table(const std::vector<std::string>& header,
                      const std::vector<const std::vector<double>*>& columns);

}  // namespace servolife
