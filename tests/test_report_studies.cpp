// `servolife report DIR` with sensitivity studies in DIR: small real studies through the
// binary (sobol of the Ishigami function, a 2-point sweep, an elasticity/tornado run and a
// requirement search on uq-baseline), then the new report sections: every study SVG
// well-formed with finite coordinates and data, the Sobol bar lengths proportional to
// sobol.json's indices, and report.md carrying the studies' numbers.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/report/studies.hpp"
#include "regex_support.hpp"
#include "test_report_xml.hpp"

using namespace servolife::test;
namespace fs = std::filesystem;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";
const std::string kIshigami = SERVOLIFE_SOURCE_DIR "/configs/ishigami.toml";

// A run of uq-baseline plus a sweep, elasticity and requirement in the same DIR.
const fs::path& uq_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_path("report_studies_uq");
    fs::remove_all(d);
    const std::string out = " --out " + d.string();
    REQUIRE(run("run " + kUq + " --samples 1000" + out).exit_code == 0);
    REQUIRE(run("sweep " + kUq + " --param life.trajectory.start_class --values 5,7 --samples 500" +
                out)
                .exit_code == 0);
    REQUIRE(run("elasticity " + kUq + " --samples 500" + out).exit_code == 0);
    REQUIRE(run("require " + kUq +
                " --b10 2000 --confidence 0.9 --param life.trajectory.start_class --range 4,8 "
                "--samples 500" +
                out)
                .exit_code == 0);
    REQUIRE(run("report " + d.string() + " --quiet --date 2026-12-14").exit_code == 0);
    return d;
  }();
  return dir;
}

// A run plus a Sobol study of the Ishigami function (the run gives the report its summary).
const fs::path& sobol_dir() {
  static const fs::path dir = [] {
    const fs::path d = temp_path("report_studies_sobol");
    fs::remove_all(d);
    REQUIRE(run("run " + kUq + " --samples 500 --out " + d.string()).exit_code == 0);
    REQUIRE(run("sobol " + kIshigami + " --samples 512 --out " + d.string()).exit_code == 0);
    REQUIRE(run("report " + d.string() + " --quiet --date 2026-12-14").exit_code == 0);
    return d;
  }();
  return dir;
}

nlohmann::json json_of(const fs::path& file) {
  return nlohmann::json::parse(read_file(file));
}

// The <figure id="ID"> SVG of report.html, parsed.
std::unique_ptr<XmlElement> figure_svg(const std::string& html, const std::string& id) {
  const auto pos = html.find("<figure id=\"" + id + "\"");
  REQUIRE(pos != std::string::npos);
  const auto start = html.find("<svg", pos), end = html.find("</svg>", pos);
  REQUIRE(start < end);
  std::unique_ptr<XmlElement> root;
  REQUIRE_NOTHROW(root = parse_xml(html.substr(start, end + 6 - start)));
  return root;
}

// Finite coordinates everywhere and some plotted data (path with >= 2 points, a bar, a dot).
void check_svg(const XmlElement& root) {
  REQUIRE(root.name == "svg");
  for (const char* tag : {"rect", "line", "circle", "text"}) {
    for (const XmlElement* e : root.all(tag)) {
      for (const char* a : {"x", "y", "width", "height", "cx", "cy", "x1", "y1", "x2", "y2"}) {
        if (e->attributes.count(a)) {
          INFO(tag << " " << a << "=" << e->attributes.at(a));
          CHECK(finite_number(e->attributes.at(a)));
        }
      }
    }
  }
  const XmlElement& data = data_group(root);
  int plotted = static_cast<int>(data.all("circle").size());
  const std::string point = R"([ML](-?[0-9.]+) (-?[0-9.]+))";
  for (const XmlElement* p : data.all("path")) {
    const std::string& d = p->attributes.at("d");
    CHECK(d.find("nan") == std::string::npos);
    plotted += regex_find_all(d, point).size() >= 2;
  }
  for (const XmlElement* r : data.all("rect")) plotted += std::stod(r->attributes.at("width")) > 0;
  CHECK(plotted > 0);
}

}  // namespace

TEST_CASE("report draws Sobol bars whose lengths are the indices of sobol.json") {
  const std::string html = read_file(sobol_dir() / "report.html");
  const nlohmann::json s = json_of(sobol_dir() / "sobol.json");
  const auto svg = figure_svg(html, "sobol-indices");
  check_svg(*svg);
  // Bars in series order (S1 of every input, then ST), inputs sorted by ST descending.
  std::vector<nlohmann::json> rows(s["inputs"].begin(), s["inputs"].end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a["ST"].template get<double>() > b["ST"].template get<double>();
  });
  // The random history W (sobol.json's streams) is the last bar of each series.
  nlohmann::json w = s["streams"];
  w["path"] = "random history W (streams)";
  rows.push_back(w);
  const auto rects = data_group(*svg).all("rect");
  REQUIRE(rects.size() == 2 * rows.size());
  // Pixels per index unit from the longest bar; every bar's length must match its index to
  // pixel rounding (the SVG writes coordinates to 0.1 px: tolerance 0.5 px).
  const double top_st = rows[0]["ST"].get<double>();
  const double px = std::stod(rects[rows.size()]->attributes.at("width")) / top_st;
  REQUIRE(px > 50);  // a visible scale
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < 2; ++k) {
      const double v = rows[i][k == 0 ? "S1" : "ST"].get<double>();
      INFO(rows[i]["path"] << (k == 0 ? " S1 " : " ST ") << v);
      CHECK(std::stod(rects[k * rows.size() + i]->attributes.at("width")) ==
            Approx(std::abs(v) * px).margin(0.5));
    }
  }
  rows.pop_back();
  CHECK(html.find("base N = 512") != std::string::npos);
  CHECK(html.find("S_W =") != std::string::npos);  // the streams share is reported
  // report.md: the Sobol table with each input's S1 and ST to 3 decimals.
  const std::string md = read_file(sobol_dir() / "report.md");
  for (const auto& r : rows) {
    const std::string cells = fmt::format("| {} | {} | {:.3f} [", r["path"].get<std::string>(),
                                          r["unit"].get<std::string>(), r["S1"].get<double>());
    INFO(cells);
    CHECK(md.find(cells) != std::string::npos);
    CHECK(md.find(fmt::format("{:.3f} [{:.3f}, {:.3f}]", r["ST"].get<double>(),
                              r["ST_lower"].get<double>(), r["ST_upper"].get<double>())) !=
          std::string::npos);
  }
  // The fixed-history column and the history's own row (Ishigami has none: exactly 0).
  CHECK(md.find("S1 at a fixed history") != std::string::npos);
  CHECK(md.find("| random history W (streams) |  | 0.000 [0.000, 0.000] | 0.000 [0.000, "
                "0.000] | — |") != std::string::npos);
}

TEST_CASE("report draws the tornado, sweep curves and requirement of the studies in DIR") {
  const std::string html = read_file(uq_dir() / "report.html");
  for (const char* id : {"tornado-chart", "sweep-curves", "sweep-modes"}) {
    INFO(id);
    check_svg(*figure_svg(html, id));
  }
  for (const char* id : {"id=\"sobol\"", "id=\"tornado\"", "id=\"sweep\"", "id=\"requirement\""}) {
    INFO(id);
    CHECK((html.find(id) != std::string::npos) == (std::string(id) != "id=\"sobol\""));
  }
  // Tornado: one bar per series and uncertain input (two series), around the base mean.
  const nlohmann::json e = json_of(uq_dir() / "elasticity.json");
  std::size_t tornado_rows = 0;
  for (const auto& r : e["rows"]) tornado_rows += r["tornado"].is_object();
  CHECK(data_group(*figure_svg(html, "tornado-chart")).all("rect").size() == 2 * tornado_rows);
  CHECK(html.find("mean life [flights]") != std::string::npos);
  // Sweep axis labelled with the path and its unit.
  CHECK(html.find("life.trajectory.start_class [class]") != std::string::npos);

  const std::string md = read_file(uq_dir() / "report.md");
  // Sweep table: each point's mean life (format_flights: whole flights).
  const nlohmann::json w = json_of(uq_dir() / "sweep.json");
  REQUIRE(w["points"].size() == 2);
  for (const auto& p : w["points"]) {
    const std::string row =
        fmt::format("| {} | {:.0f} |", p["value"].get<double>(), p["mean"].get<double>());
    INFO(row);
    CHECK(md.find(row) != std::string::npos);
  }
  // Elasticity table: E(mean) to 3 significant digits where defined.
  for (const auto& r : e["rows"]) {
    if (!r["elasticity_mean"].is_number()) continue;
    const std::string cell = fmt::format("| {} | ", r["path"].get<std::string>());
    const auto pos = md.find(cell);
    REQUIRE(pos != std::string::npos);
    const std::string line = md.substr(pos, md.find('\n', pos) - pos);
    INFO(line);
    CHECK(line.find(fmt::format("| {:.3g} |", r["elasticity_mean"].get<double>())) !=
          std::string::npos);
  }
  // Requirement: the boundary value and its bound, and the failing neighbour.
  const nlohmann::json q = json_of(uq_dir() / "require.json");
  REQUIRE(q["status"] == "found");
  CHECK(md.find(fmt::format("| boundary value | {:.4g} | {:.0f} |", q["value"].get<double>(),
                            q["at_value"]["bound"].get<double>())) != std::string::npos);
  CHECK(md.find(fmt::format("| failing neighbour | {:.4g} | {:.0f} |",
                            q["failing_neighbour"]["value"].get<double>(),
                            q["failing_neighbour"]["bound"].get<double>())) != std::string::npos);
}

TEST_CASE("report of a DIR with studies but no summary.json is an input error") {
  const fs::path d = temp_path("report_studies_only");
  fs::remove_all(d);
  REQUIRE(
      run("sobol " + kIshigami + " --samples 64 --bootstrap 20 --out " + d.string()).exit_code ==
      0);
  const Result r = run("report " + d.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("summary.json") != std::string::npos);
  CHECK(r.err.find("sensitivity studies") != std::string::npos);
  CHECK_FALSE(fs::exists(d / "report.html"));
}

TEST_CASE("the requirement section names require.json's searched path, also from a vary document") {
  // require.json names it "param" (the option's name); servolife before named it "vary".
  for (const char* key : {"param", "vary"}) {
    servolife::StudyInputs s;
    s.require = nlohmann::json{{key, "life.trajectory.start_class"},
                               {"status", "never_met"},
                               {"range", {4, 8}},
                               {"b_level", 0.1},
                               {"target_flights", 2000.0},
                               {"requirement_confidence", 0.9}};
    const auto sections = servolife::study_sections(s);
    INFO(key);
    REQUIRE(sections.size() == 1);
    REQUIRE(sections[0].tables.size() == 1);
    CHECK_THAT(sections[0].tables[0].note,
               Catch::Contains("never met over life.trajectory.start_class = 4 to 8"));
    CHECK(sections[0].tables[0].header[1] == "life.trajectory.start_class");
  }
}
