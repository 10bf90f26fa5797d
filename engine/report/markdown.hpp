#pragma once
// The Markdown summary of the reliability report (DIR/report.md): the same tables as the
// HTML report, and the figure captions (what is shown, or what is missing).
#include <string>
#include <string_view>
#include <vector>

#include "engine/report/charts.hpp"
#include "engine/report/inputs.hpp"
#include "engine/report/studies.hpp"

namespace servolife {

// Text for report.md: every string that reaches the Markdown goes through it. HTML is
// escaped as entities (& and <: no raw tag such as <script> survives), Markdown syntax with a
// backslash (\ ` * ~ | #, an underscore that is not inside a word, the ] of "](", "][",
// "]:"), line breaks become spaces and control characters are dropped.
std::string markdown_text(std::string_view text);

// figures and studies as for report_html.
std::string report_markdown(const ReportInputs& in, const std::vector<ReportFigure>& figures,
                            const std::vector<StudySection>& studies);

}  // namespace servolife
