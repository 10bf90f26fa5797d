#pragma once
// Report sections for the sensitivity studies in a run directory: DIR/sobol.json (Sobol
// indices), DIR/elasticity.json (tornado chart and elasticities), DIR/sweep.json (curves
// against the swept value) and DIR/require.json (the requirement boundary). Each file is
// optional; a present file that is not JSON is an InputError.
#include <string>
#include <vector>

#include "engine/report/charts.hpp"
#include "engine/report/inputs.hpp"
#include "engine/report/tables.hpp"

namespace servolife {

// StudyInputs and load_study_inputs are declared in report_inputs.hpp.

// One section per study present: its figures and tables (Markdown uses the tables).
struct StudySection {
  std::string id;  // HTML anchor
  std::string title;
  std::vector<ReportFigure> figures;
  std::vector<ReportTable> tables;
};

std::vector<StudySection> study_sections(const StudyInputs& s);

// A study document's text parsed (InputError naming `file` when it is not a JSON object).
nlohmann::json parse_study(const std::string& text, const std::filesystem::path& file);

}  // namespace servolife
