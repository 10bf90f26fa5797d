#pragma once
// The tables of the reliability report (run metadata, summary, fits, inputs) as plain text
// cells, rendered by both the HTML and the Markdown writer so the two always agree.
#include <string>
#include <vector>

#include "engine/report/inputs.hpp"

namespace servolife {

struct ReportTable {
  std::string id;  // HTML anchor
  std::string title;
  std::vector<std::string> header;  // empty: a key-value table without a header row
  std::vector<std::vector<std::string>> rows;
  std::string note;  // shown under the table (or instead of it when rows is empty)
};

ReportTable metadata_table(const ReportInputs& in);
// Mean, sd, B1/B10/B50 with bounds, zero-life fraction, failure-mode shares, censoring.
ReportTable summary_table(const nlohmann::json& summary);
// life_fits: parameters with bounds, goodness of fit, B-lives with Fisher and LR bounds.
std::vector<ReportTable> fit_tables(const nlohmann::json& summary);
ReportTable inputs_table(const nlohmann::json& summary);
// The user's questions (run --at, --b-lives, --one-sided): R(N) at the mission times and B_p at
// the chosen p with their bounds; rows empty when summary.json has neither (older runs).
ReportTable questions_table(const nlohmann::json& summary);

}  // namespace servolife
