#include "engine/report_markdown.hpp"

#include <fmt/format.h>

#include "engine/report_charts.hpp"
#include "engine/report_studies.hpp"
#include "engine/report_tables.hpp"

namespace servolife {

namespace {

// A table cell: pipes escaped, no line breaks.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' ? ' ' : c;
    }
  }
  return out;
}

std::string table_markdown(const ReportTable& t, int level) {
  std::string out = fmt::format("{} {}\n\n", std::string(level, '#'), t.title);
  if (!t.rows.empty()) {
    const std::vector<std::string> header =
        t.header.empty() ? std::vector<std::string>{"item", "value"} : t.header;
    out += "|";
    for (const auto& h : header) out += fmt::format(" {} |", cell(h));
    out += "\n|";
    for (std::size_t j = 0; j < header.size(); ++j) out += "---|";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "|";
      for (const auto& c : row) out += fmt::format(" {} |", cell(c));
      out += "\n";
    }
    out += "\n";
  }
  if (!t.note.empty()) out += t.note + "\n\n";
  return out;
}

}  // namespace

std::string report_markdown(const ReportInputs& in, const std::vector<ReportFigure>& figures,
                            const std::vector<StudySection>& studies) {
  const nlohmann::json& s = in.summary;
  std::string out = fmt::format("# Reliability report: {}\n\n", json_text(s, "/config"));
  out += fmt::format(
      "servolife {}, {} samples, plan {}, seed {}; report generated {}. Figures: report.html "
      "beside this file.\n\n",
      json_text(s, "/servolife_version"), json_text(s, "/samples"), json_text(s, "/plan"),
      json_text(s, "/seed"), in.generated);
  out += table_markdown(summary_table(s), 2);
  out += "Lives in flights. B-lives are order statistics with distribution-free bounds.\n\n";
  const auto fits = fit_tables(s);
  for (std::size_t i = 0; i < fits.size(); ++i) out += table_markdown(fits[i], i == 0 ? 2 : 3);
  out += "## Figures (in report.html)\n\n";
  for (const auto& f : figures) {
    out += fmt::format("- **{}**{}: {}\n", f.title, f.svg.empty() ? " (not drawn)" : "", f.caption);
  }
  out += '\n';
  for (const auto& st : studies) {
    for (const auto& t : st.tables) out += table_markdown(t, 2);
    for (const auto& f : st.figures) {
      out += fmt::format("- figure **{}**{}: {}\n", f.title, f.svg.empty() ? " (not drawn)" : "",
                         f.caption);
    }
    out += '\n';
  }
  out += table_markdown(inputs_table(s), 2);
  out += table_markdown(metadata_table(in), 2);
  return out;
}

}  // namespace servolife
