#include "engine/report/html.hpp"

#include <fmt/format.h>

#include "engine/report/charts.hpp"
#include "engine/report/studies.hpp"
#include "engine/report/svg_plot.hpp"
#include "engine/report/tables.hpp"

namespace servolife {

namespace {

using svg::escape_xml;

constexpr const char* kStyle = R"css(
:root { --ink: #1b1f24; --muted: #5b6470; --line: #d9dde3; --accent: #0072B2; --bg: #f5f6f8; }
* { box-sizing: border-box; }
body { margin: 0; background: var(--bg); color: var(--ink);
       font: 14px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue",
             "DejaVu Sans", Arial, sans-serif; }
main { max-width: 1240px; margin: 0 auto; padding: 24px 28px 40px; }
header { border-bottom: 3px solid var(--accent); padding-bottom: 10px; margin-bottom: 18px; }
h1 { font-size: 24px; margin: 0 0 4px; }
h2 { font-size: 18px; margin: 28px 0 10px; border-bottom: 1px solid var(--line);
     padding-bottom: 4px; }
h3 { font-size: 15px; margin: 18px 0 6px; }
.sub { color: var(--muted); margin: 0; }
nav { font-size: 13px; margin: 8px 0 0; }
nav a { color: var(--accent); text-decoration: none; margin-right: 14px; }
.cards { display: grid; grid-template-columns: repeat(6, 1fr); gap: 12px; margin: 14px 0; }
.card { background: #fff; border: 1px solid var(--line); border-radius: 6px; padding: 10px 12px; }
.card .k { color: var(--muted); font-size: 12px; text-transform: uppercase; letter-spacing: .04em; }
.card .v { font-size: 22px; font-weight: 650; margin: 2px 0; font-variant-numeric: tabular-nums; }
.card .i { color: var(--muted); font-size: 12px; font-variant-numeric: tabular-nums; }
table { border-collapse: collapse; background: #fff; border: 1px solid var(--line);
        font-variant-numeric: tabular-nums; margin: 6px 0; }
th, td { padding: 5px 10px; border-bottom: 1px solid var(--line); text-align: left;
         vertical-align: top; }
th { background: #eef1f4; font-weight: 600; font-size: 13px; }
table.kv td:first-child { color: var(--muted); white-space: nowrap; }
td.code { font-family: ui-monospace, "DejaVu Sans Mono", monospace; font-size: 12px;
          word-break: break-all; }
.note { color: var(--muted); font-size: 13px; margin: 4px 0 10px; max-width: 1000px; }
.missing { color: #8a4b00; background: #fff7e6; border: 1px solid #f0d49a; border-radius: 6px;
           padding: 10px 12px; font-size: 13px; }
.grid { display: grid; grid-template-columns: 1fr 1fr; gap: 16px; }
figure { margin: 0; background: #fff; border: 1px solid var(--line); border-radius: 6px;
         padding: 8px; }
figure svg { width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: 12.5px; padding: 4px 6px 2px; }
.single { max-width: 900px; }
.cols { display: grid; grid-template-columns: 1fr 1fr; gap: 16px; align-items: start; }
footer { color: var(--muted); font-size: 12px; margin-top: 30px; border-top: 1px solid var(--line);
         padding-top: 8px; }
@media print { body { background: #fff; } figure, table { break-inside: avoid; } }
)css";

std::string table_html(const ReportTable& t, bool with_title = true) {
  std::string out =
      with_title ? fmt::format("<h3 id=\"{}\">{}</h3>\n", t.id, escape_xml(t.title)) : "";
  if (!t.rows.empty()) {
    out += t.header.empty() ? "<table class=\"kv\">\n" : "<table>\n<thead><tr>";
    for (const auto& h : t.header) out += fmt::format("<th>{}</th>", escape_xml(h));
    if (!t.header.empty()) out += "</tr></thead>\n";
    out += "<tbody>\n";
    for (const auto& row : t.rows) {
      out += "<tr>";
      for (std::size_t j = 0; j < row.size(); ++j) {
        const bool code = t.header.empty() && row[0] == "config SHA-256" && j == 1;
        out += fmt::format("{}{}</td>", code ? "<td class=\"code\">" : "<td>", escape_xml(row[j]));
      }
      out += "</tr>\n";
    }
    out += "</tbody></table>\n";
  }
  if (!t.note.empty()) {
    out += fmt::format("<p class=\"{}\">{}</p>\n", t.rows.empty() ? "missing" : "note",
                       escape_xml(t.note));
  }
  return out;
}

std::string card(const std::string& key, const std::string& value, const std::string& detail) {
  return fmt::format(
      "<div class=\"card\"><div class=\"k\">{}</div><div class=\"v\">{}</div>"
      "<div class=\"i\">{}</div></div>\n",
      escape_xml(key), escape_xml(value), escape_xml(detail));
}

std::string b_card(const nlohmann::json& s, const std::string& key, const std::string& label) {
  const std::string p = fmt::format("/life/{}", key);
  const auto v = json_number(s, p + "/value");
  const auto lo = json_number(s, p + "/lower"), hi = json_number(s, p + "/upper");
  return card(label, v ? format_flights(v) : "> horizon",
              fmt::format("flights, [{}, {}]", lo ? format_flights(lo) : "0",
                          hi ? format_flights(hi) : "beyond horizon"));
}

std::string cards_html(const nlohmann::json& s) {
  const auto share = [&](const char* m) {
    return format_percent(json_number(s, fmt::format("/failure_modes/{}/share", m)), 1);
  };
  std::string out = "<div class=\"cards\">\n";
  out += card("mean life", format_flights(json_number(s, "/life/mean")),
              fmt::format("flights, [{}, {}]", format_flights(json_number(s, "/life/mean_lower")),
                          format_flights(json_number(s, "/life/mean_upper"))));
  out += b_card(s, "b1", "B1 life");
  out += b_card(s, "b10", "B10 life");
  out += b_card(s, "b50", "B50 life");
  if (const auto z = zero_life(s)) {
    out += card(
        "fail at installation", format_percent(z->fraction, 1),
        fmt::format("life 0, [{}, {}]", format_percent(z->lower, 1), format_percent(z->upper, 1)));
  }
  const auto pct = [&](const char* m) {
    const auto v = json_number(s, fmt::format("/failure_modes/{}/share", m));
    return v ? fmt::format("{:.1f}", 100 * *v) : std::string("—");
  };
  out += card("erosion / clamping [%]", fmt::format("{} / {}", pct("erosion"), pct("clamping")),
              fmt::format("of the samples; censored {}", share("censored")));
  out += "</div>\n";
  return out;
}

// Inline SVG in HTML takes its namespace from the parser: drop the xmlns attribute so the
// document holds no URL at all.
std::string inline_svg(std::string svg) {
  const std::string ns = " xmlns=\"http://www.w3.org/2000/svg\"";
  if (const auto pos = svg.find(ns); pos != std::string::npos) svg.erase(pos, ns.size());
  return svg;
}

std::string figure_html(const ReportFigure& f) {
  if (f.svg.empty()) {
    return fmt::format(
        "<figure id=\"{}\"><figcaption><strong>{}</strong></figcaption><p "
        "class=\"missing\">{}</p></figure>\n",
        f.id, escape_xml(f.title), escape_xml(f.caption));
  }
  return fmt::format("<figure id=\"{}\">\n{}<figcaption>{}</figcaption></figure>\n", f.id,
                     inline_svg(f.svg), escape_xml(f.caption));
}

}  // namespace

std::string report_html(const ReportInputs& in, const std::vector<ReportFigure>& figs,
                        const std::vector<StudySection>& studies) {
  const nlohmann::json& s = in.summary;
  const std::string config = json_text(s, "/config");
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += fmt::format("<title>servolife reliability report: {}</title>\n", escape_xml(config));
  out += fmt::format("<style>{}</style>\n</head>\n<body>\n<main>\n", kStyle);
  out += fmt::format(
      "<header><h1>Reliability report: servo-valve life</h1><p class=\"sub\">{} · {} samples · "
      "plan {} · seed {} · servolife {} · report generated {}</p>\n",
      escape_xml(config), escape_xml(json_text(s, "/samples")), escape_xml(json_text(s, "/plan")),
      escape_xml(json_text(s, "/seed")), escape_xml(json_text(s, "/servolife_version")),
      escape_xml(in.generated));
  out +=
      "<nav><a href=\"#summary\">Summary</a><a href=\"#figures\">Figures</a><a "
      "href=\"#fits\">Fits</a>";
  for (const auto& st : studies)
    out += fmt::format("<a href=\"#{}\">{}</a>", st.id, escape_xml(st.title));
  out += "<a href=\"#inputs\">Inputs</a><a href=\"#run\">Run</a></nav></header>\n";
  out += "<section id=\"summary\"><h2>Summary</h2>\n";
  out += cards_html(s);
  out += table_html(summary_table(s), false);
  if (const ReportTable q = questions_table(s); !q.rows.empty()) out += table_html(q, true);
  out +=
      "<p class=\"note\">Lives in flights. B-lives are order statistics of the sampled lives "
      "with distribution-free bounds; a B-life beyond the horizon is censored.</p>\n";
  out += "</section>\n<section id=\"figures\"><h2>Figures</h2>\n<div class=\"grid\">\n";
  for (const auto& f : figs) out += figure_html(f);
  out += "</div>\n</section>\n<section id=\"fits\"><h2>Fitted life distributions</h2>\n";
  for (const auto& t : fit_tables(s)) out += table_html(t, t.id != "fits");
  out += "</section>\n";
  for (const auto& st : studies) {
    out += fmt::format("<section id=\"{}\"><h2>{}</h2>\n", st.id, escape_xml(st.title));
    if (!st.figures.empty()) {
      out += st.figures.size() > 1 ? "<div class=\"grid\">\n" : "<div class=\"single\">\n";
      for (const auto& f : st.figures) out += figure_html(f);
      out += "</div>\n";
    }
    for (const auto& t : st.tables) out += table_html(t, false);
    out += "</section>\n";
  }
  out += "<section id=\"inputs\"><h2>Uncertain inputs</h2>\n" + table_html(inputs_table(s), false);
  out += "</section>\n<section id=\"run\"><h2>Run</h2>\n";
  out += table_html(metadata_table(in), false);
  out += "</section>\n";
  out += fmt::format(
      "<footer>Generated by servolife {} from {}. Self-contained: inline SVG and "
      "CSS, no scripts or external resources.</footer>\n",
      escape_xml(json_text(s, "/servolife_version")),
      escape_xml(in.dir.string() + "/summary.json"));
  out += "</main>\n</body>\n</html>\n";
  return out;
}

}  // namespace servolife
