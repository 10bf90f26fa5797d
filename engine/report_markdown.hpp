#pragma once
// The Markdown summary of the reliability report (DIR/report.md): the same tables as the
// HTML report, and the figure captions (what is shown, or what is missing).
#include <string>
#include <vector>

#include "engine/report_charts.hpp"
#include "engine/report_inputs.hpp"
#include "engine/report_studies.hpp"

namespace servolife {

// figures and studies as for report_html.
std::string report_markdown(const ReportInputs& in, const std::vector<ReportFigure>& figures,
                            const std::vector<StudySection>& studies);

}  // namespace servolife
