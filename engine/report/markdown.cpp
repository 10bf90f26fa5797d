#include "engine/report/markdown.hpp"

#include <cctype>

#include <fmt/format.h>

#include "engine/report/charts.hpp"
#include "engine/report/studies.hpp"
#include "engine/report/tables.hpp"

namespace servolife {

namespace {

bool word_char(unsigned char c) {
  return std::isalnum(c) != 0 || c >= 0x80;
}

}  // namespace

std::string markdown_text(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const char next = i + 1 < s.size() ? s[i + 1] : '\0';
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':  // no tag, comment or autolink can start (a lone '>' is text)
        out += "&lt;";
        break;
      case '\\':
      case '`':
      case '*':
      case '~':
      case '|':
      case '#':
        out += '\\';
        out += c;
        break;
      case '_':
        // Inside a word an underscore is never emphasis (valve.jet_amplifier.kp stays as is).
        if (i == 0 || !word_char(static_cast<unsigned char>(s[i - 1])) ||
            !word_char(static_cast<unsigned char>(next))) {
          out += '\\';
        }
        out += c;
        break;
      case ']':
        // "](", "][" and "]:" make links and link definitions; "[flights]" alone is text.
        if (next == '(' || next == '[' || next == ':') out += '\\';
        out += c;
        break;
      case '\n':
      case '\r':
      case '\t':
        out += ' ';
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) out += c;  // no control chars
    }
  }
  return out;
}

namespace {

std::string table_markdown(const ReportTable& t, int level) {
  std::string out = fmt::format("{} {}\n\n", std::string(level, '#'), markdown_text(t.title));
  if (!t.rows.empty()) {
    const std::vector<std::string> header =
        t.header.empty() ? std::vector<std::string>{"item", "value"} : t.header;
    out += "|";
    for (const auto& h : header) out += fmt::format(" {} |", markdown_text(h));
    out += "\n|";
    for (std::size_t j = 0; j < header.size(); ++j) out += "---|";
    out += "\n";
    for (const auto& row : t.rows) {
      out += "|";
      for (const auto& c : row) out += fmt::format(" {} |", markdown_text(c));
      out += "\n";
    }
    out += "\n";
  }
  if (!t.note.empty()) out += markdown_text(t.note) + "\n\n";
  return out;
}

}  // namespace

std::string report_markdown(const ReportInputs& in, const std::vector<ReportFigure>& figures,
                            const std::vector<StudySection>& studies) {
  const nlohmann::json& s = in.summary;
  const auto text = [&s](const char* pointer) { return markdown_text(json_text(s, pointer)); };
  std::string out = fmt::format("# Reliability report: {}\n\n", text("/config"));
  out += fmt::format(
      "servolife {}, {} samples, plan {}, seed {}; report generated {}. Figures: report.html "
      "beside this file.\n\n",
      text("/servolife_version"), text("/samples"), text("/plan"), text("/seed"),
      markdown_text(in.generated));
  out += table_markdown(summary_table(s), 2);
  out += "Lives in flights. B-lives are order statistics with distribution-free bounds.\n\n";
  if (const ReportTable q = questions_table(s); !q.rows.empty()) out += table_markdown(q, 3);
  const auto fits = fit_tables(s);
  for (std::size_t i = 0; i < fits.size(); ++i) out += table_markdown(fits[i], i == 0 ? 2 : 3);
  out += "## Figures (in report.html)\n\n";
  for (const auto& f : figures) {
    out += fmt::format("- **{}**{}: {}\n", markdown_text(f.title),
                       f.svg.empty() ? " (not drawn)" : "", markdown_text(f.caption));
  }
  out += '\n';
  for (const auto& st : studies) {
    for (const auto& t : st.tables) out += table_markdown(t, 2);
    for (const auto& f : st.figures) {
      out += fmt::format("- figure **{}**{}: {}\n", markdown_text(f.title),
                         f.svg.empty() ? " (not drawn)" : "", markdown_text(f.caption));
    }
    out += '\n';
  }
  out += table_markdown(inputs_table(s), 2);
  out += table_markdown(metadata_table(in), 2);
  return out;
}

}  // namespace servolife
