#pragma once
// The reliability report as one self-contained HTML file: inline CSS and SVG only, no
// scripts, no external resources (opens offline).
#include <string>
#include <vector>

#include "engine/report/charts.hpp"
#include "engine/report/inputs.hpp"
#include "engine/report/studies.hpp"

namespace servolife {

// figures: report_figures(in); studies: study_sections(in.studies) (built once per report,
// shared with report_markdown).
std::string report_html(const ReportInputs& in, const std::vector<ReportFigure>& figures,
                        const std::vector<StudySection>& studies);

}  // namespace servolife
