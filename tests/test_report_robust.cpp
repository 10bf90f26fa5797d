// `servolife report` on summaries and samples.csv files at the edges (issue 25): axes over
// denormal, degenerate and huge ranges, Boost's overflow on extreme fit parameters, the
// runs whose statistics are null (1 and 2 samples, all censored, all lives 0), and strings
// that would inject HTML or Markdown into report.md. Every case must give a report (exit 0,
// every SVG well formed with finite coordinates; a figure that cannot be drawn says why),
// never a crash (exit -1), an internal error (exit 1) or a hang.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "engine/report/markdown.hpp"
#include "engine/report/samples.hpp"
#include "regex_support.hpp"
#include "test_report_xml.hpp"

using namespace servolife::test;
namespace fs = std::filesystem;

namespace {

const std::string kUq = SERVOLIFE_SOURCE_DIR "/configs/uq-baseline.toml";

// A small real run with samples.csv, shared by the cases that edit its summary.
const fs::path& base_run() {
  static const fs::path dir = [] {
    const fs::path d = temp_path("robust_base");
    fs::remove_all(d);
    const Result r =
        run("run " + kUq + " --samples 300 --threads 2 --samples-csv --out " + d.string());
    REQUIRE(r.exit_code == 0);
    return d;
  }();
  return dir;
}

nlohmann::json base_summary() {
  return nlohmann::json::parse(read_file(base_run() / "summary.json"));
}

struct Report {
  Result result;
  std::string html, md;
};

// `report` of a directory holding `summary` (JSON text) and, if given, samples.csv.
Report report_of(const std::string& name, const std::string& summary,
                 const std::string& samples_csv = "") {
  const fs::path d = temp_path("robust_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "summary.json") << summary;
  if (!samples_csv.empty()) std::ofstream(d / "samples.csv") << samples_csv;
  Report r{run("report " + d.string() + " --quiet"), "", ""};
  r.html = read_file(d / "report.html");
  r.md = read_file(d / "report.md");
  fs::remove_all(d);
  return r;
}

// Every SVG of the report parses and has only finite coordinates; no NaN or inf is printed.
void check_report(const Report& r) {
  INFO(r.result.err);
  REQUIRE(r.result.exit_code == 0);
  const auto svgs = svg_fragments(r.html);
  for (const auto& svg : svgs) {
    std::unique_ptr<XmlElement> root;
    REQUIRE_NOTHROW(root = parse_xml(svg));
    for (const char* tag : {"rect", "line", "circle", "path", "text"}) {
      for (const XmlElement* e : root->all(tag)) {
        for (const char* a :
             {"x", "y", "width", "height", "cx", "cy", "r", "x1", "y1", "x2", "y2"}) {
          if (e->attributes.count(a)) {
            INFO(tag << " " << a << "=" << e->attributes.at(a));
            CHECK(finite_number(e->attributes.at(a)));
          }
        }
      }
    }
    CHECK_FALSE(regex_contains(svg, R"([ ">](-?nan|-?inf)[ "<])"));
  }
  CHECK_FALSE(regex_contains(r.md, R"(\b(nan|inf)\b)"));
}

// The figure bullets of report.md: each drawn, or "(not drawn)" with a caption saying why.
void check_figure_notes(const std::string& md) {
  for (const auto& m : regex_find_all(md, R"(- \*\*([^*]+)\*\* \(not drawn\): ([^\n]*))")) {
    INFO(m[1] << ": " << m[2]);
    CHECK(regex_contains(m[2], R"(^(Missing|Not drawn|Not available))"));
  }
}

std::string rows_csv(const std::vector<std::string>& rows) {
  std::string out = "index,valve.x,life_flights,mode,censored,failure_class\n";
  for (const auto& r : rows) out += r + "\n";
  return out;
}

}  // namespace

TEST_CASE("reliability flights over a denormal, huge or degenerate range give a report",
          "[report][robust]") {
  for (const auto& flights : {std::vector<double>{0.0, 5e-324},
                              {-1e308, 1e308},
                              {1e308, 1.7976931348623157e308},
                              {7.0, 7.0},
                              {0.0, 0.0}}) {
    nlohmann::json s = base_summary();
    s.erase("kaplan_meier");  // the grid is drawn
    s["reliability"] = {
        {"flights", flights}, {"R", {1.0, 0.5}}, {"lower", {0.9, 0.4}}, {"upper", {1.0, 0.6}}};
    INFO(s["reliability"].dump());
    check_report(report_of("flights", s.dump()));
  }
}

TEST_CASE("extreme fit parameters and histogram edges give a report, not a Boost error",
          "[report][robust]") {
  nlohmann::json s = base_summary();
  s["life_fits"]["weibull"] = {{"fitted", true}, {"shape", 1e-300}, {"scale", 1e308}};
  s["life_fits"]["lognormal"] = {{"fitted", true}, {"mu", 700.0}, {"sigma", 1e-300}};
  s["life_histogram"]["edges"] = {-1e308, 0.0, 1e308};
  s["life_histogram"]["counts"] = {1e308, 5e-324};
  s["convergence"] = {{{"samples", 1}, {"mean", 1e308}, {"mean_lower", -1e308}},
                      {{"samples", 1e308}, {"mean", 5e-324}, {"mean_upper", 1e308}}};
  check_report(report_of("fits", s.dump()));
  // 1e400 is not a double: the document is refused (exit 2), naming the number.
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"\"scale\":1e+308", "\"scale\":1e400"},
        {"\"flights\":[0.0,", "\"flights\":[1e400,"}}) {
    std::string text = s.dump();
    REQUIRE(text.find(from) != std::string::npos);
    text.replace(text.find(from), from.size(), to);
    const Report bad = report_of("1e400", text);
    CHECK(bad.result.exit_code == 2);
    CHECK(bad.result.err.find("summary.json: not valid JSON") != std::string::npos);
    CHECK(bad.result.err.find("1e400") != std::string::npos);
  }
}

TEST_CASE("samples.csv with inputs and lives of +-1e308 or denormals gives a report",
          "[report][robust]") {
  nlohmann::json s = base_summary();
  s.erase("life_histogram");  // the histogram comes from samples.csv
  s["samples"] = 4;
  for (const auto& rows :
       {std::vector<std::string>{"0,-1e308,1e308,erosion,0,7", "1,1e308,5e-324,clamping,0,7",
                                 "2,0,0,clamping,0,7", "3,1,1,none,1,"},
        {"0,5e-324,5e-324,erosion,0,7", "1,0,1e-320,erosion,0,7", "2,1e-310,2e-310,erosion,0,7",
         "3,2e-310,0,none,1,"},
        {"0,1,7,erosion,0,7", "1,1,7,erosion,0,7"}}) {
    INFO(rows.front());
    const Report r = report_of("csv", s.dump(), rows_csv(rows));
    check_report(r);
    check_figure_notes(r.md);
  }
}

TEST_CASE("an unusable samples.csv is named in the report with its line", "[report][robust]") {
  const Report r = report_of("csv_bad", base_summary().dump(),
                             rows_csv({"0,1,7,erosion,0,7", "1,1,x,erosion,0,7"}));
  check_report(r);
  CHECK(r.md.find("samples.csv line 3: life_flights is not a finite number") != std::string::npos);
}

TEST_CASE("runs whose statistics are null still give a report that says what is missing",
          "[report][robust]") {
  const auto config = [](const std::string& name,
                         const std::vector<std::pair<std::string, std::string>>& edits) {
    std::string text = read_file(kBaseline);
    for (const auto& [from, to] : edits) {
      const auto at = text.find(from);
      REQUIRE(at != std::string::npos);
      text.replace(at, from.size(), to);
    }
    const fs::path p = temp_path(name + ".toml");
    std::ofstream(p) << text;
    return p.string();
  };
  struct Case {
    std::string name, config, samples;
  };
  const std::vector<Case> cases = {
      {"one", kUq, "1"},
      {"two", kUq, "2"},
      // The baseline (fixed inputs) with every life beyond a 1-flight horizon: no failure,
      // B-lives censored, no fit, no input varies.
      {"censored", config("censored", {{"horizon_flights = 1.0e6", "horizon_flights = 1"}}), "50"},
      // A friction limit no valve meets: the valves fail at installation (life 0).
      {"zero", config("zero", {{"max_friction_N = 165.0", "max_friction_N = 1e-6"}}), "50"}};
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path d = temp_path("robust_null_" + c.name);
    fs::remove_all(d);
    const Result r = run("run " + c.config + " --samples " + c.samples +
                         " --threads 2 --samples-csv --report --out " + d.string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    Report rep{r, read_file(d / "report.html"), read_file(d / "report.md")};
    check_report(rep);
    check_figure_notes(rep.md);
    const auto s = nlohmann::json::parse(read_file(d / "summary.json"));
    if (c.name == "one") CHECK(s["life"]["mean_lower"].is_null());
    if (c.name == "censored") CHECK(s["censored_fraction"].get<double>() == 1.0);
    if (c.name == "zero") CHECK(s["life"]["b50"]["value"].get<double>() == 0.0);
    fs::remove_all(d);
  }
}

TEST_CASE("a summary with every nullable field null gives a report", "[report][robust]") {
  nlohmann::json s = base_summary();
  for (const char* p : {"/life/mean_lower", "/life/mean_upper", "/life/sd", "/life/se",
                        "/life_fits/preferred", "/horizon_flights"}) {
    s[nlohmann::json::json_pointer(p)] = nullptr;
  }
  for (const char* b : {"b1", "b10", "b50"}) {
    s["life"][b] = {{"value", nullptr}, {"lower", nullptr}, {"upper", nullptr}, {"censored", true}};
  }
  for (auto& c : s["convergence"]) {
    c["se"] = c["mean_lower"] = c["mean_upper"] = nullptr;
    c["b10"] = {{"value", nullptr}, {"lower", nullptr}, {"upper", nullptr}, {"censored", true}};
  }
  for (const char* f : {"weibull", "lognormal"}) {
    if (!s["life_fits"][f].value("fitted", false)) continue;
    for (const char* k : {"shape_lr_lower", "shape_lr_upper", "scale_lr_lower", "scale_lr_upper",
                          "mu_lr_lower", "mu_lr_upper", "sigma_lr_lower", "sigma_lr_upper"}) {
      if (s["life_fits"][f].contains(k)) s["life_fits"][f][k] = nullptr;
    }
    for (auto& b : s["life_fits"][f]["b_lives"]) b["lr_lower"] = b["lr_upper"] = nullptr;
  }
  s["reliability"] = {{"flights", nlohmann::json::array()},
                      {"R", nlohmann::json::array()},
                      {"lower", nlohmann::json::array()},
                      {"upper", nlohmann::json::array()}};
  s["kaplan_meier"] = nlohmann::json::array();
  const Report r = report_of("nulls", s.dump());
  check_report(r);
  check_figure_notes(r.md);
  CHECK(r.md.find("| mean life [flights] |") != std::string::npos);
}

TEST_CASE("Markdown escaping: no raw HTML, links or table breaks from summary strings",
          "[report][robust]") {
  using servolife::markdown_text;
  CHECK(markdown_text("<script>alert(1)</script>") == "&lt;script>alert(1)&lt;/script>");
  CHECK(markdown_text("[x](javascript:alert(1))") == "[x\\](javascript:alert(1))");
  CHECK(markdown_text("![i](http://e/x.png) [r]: http://e") ==
        "![i\\](http://e/x.png) [r\\]: http://e");
  CHECK(markdown_text("a|b\nc\r\td") == "a\\|b c  d");
  CHECK(markdown_text("*bold* `code` ~~s~~ # h \\") ==
        "\\*bold\\* \\`code\\` \\~\\~s\\~\\~ \\# h \\\\");
  CHECK(markdown_text("valve.jet_amplifier.kp _em_ B10 life [flights]") ==
        "valve.jet_amplifier.kp \\_em\\_ B10 life [flights]");
  CHECK(markdown_text("&lt;") == "&amp;lt;");
  CHECK(markdown_text(std::string("a\x01\x7f"
                                  "b")) == "ab");

  nlohmann::json s = base_summary();
  const std::string evil = "<script>alert(1)</script>|[x](javascript:alert(1))\n# head";
  s["config"] = evil;
  s["plan"] = evil;
  s["seed"] = evil;
  s["servolife_version"] = evil;
  s["stop_reason"] = evil;
  s["inputs"] = {{{"path", evil}, {"unit", evil}, {"distribution", evil}}};
  s["life_fits"]["weibull"] = {{"fitted", false}, {"reason", evil}};
  s["life_fits"]["fitted_on"] = evil;
  const Report r = report_of("evil", s.dump());
  check_report(r);
  CHECK(r.md.find("<script") == std::string::npos);
  CHECK_FALSE(regex_contains(r.md, R"([^\\]\]\(javascript)"));  // only as "\\]("
  CHECK(r.md.find("\n# head") == std::string::npos);
  CHECK(r.md.find("&lt;script>") != std::string::npos);
  CHECK(r.html.find("<script") == std::string::npos);
  // Every table row keeps its column count: an injected | is escaped.
  for (const auto& m :
       regex_find_all(r.md, R"(\n(\| config key \|[^\n]*)\n\|---\|---\|---\|\n(\|[^\n]*))")) {
    CHECK(regex_find_all(m[2], R"((^|[^\\])\|)").size() == 4);
  }
}

TEST_CASE("samples.csv is thinned to every k-th row in bounded memory", "[report][robust]") {
  using servolife::read_samples_csv;
  std::string csv = "index,a,life_flights,mode,censored,failure_class\n";
  for (int i = 0; i < 100; ++i) {
    csv += fmt::format("{},{},{},erosion,{},7\n", i, i, i % 10 == 9 ? 500 : i, i % 10 == 9 ? 1 : 0);
  }
  {
    // 100 rows announced, at most 10 kept: every 10th row, rows 0, 10, ..., 90.
    std::istringstream in(csv);
    const auto r = read_samples_csv(in, "s.csv", 100, true, 10, 10);
    REQUIRE(r.lives);
    CHECK(r.lives->rows == 100);
    CHECK(r.lives->censored == 10);
    CHECK(r.lives->zero_life == 1);  // row 0
    CHECK(r.lives->max_failure_life == 98.0);
    CHECK(r.lives->rank.stride == 10);
    REQUIRE(r.lives->rank.life.size() == 10);
    for (std::size_t k = 0; k < 10; ++k)
      CHECK(r.lives->rank.inputs[0][k] == 10.0 * static_cast<double>(k));
    // The histogram of the 89 positive failure lives: width nice(98/40) = 2, 49 bins.
    REQUIRE(r.lives->histogram);
    double total = 0;
    for (double c : r.lives->histogram->counts) total += c;
    CHECK(total == 89.0);
    CHECK(r.lives->histogram->edges[1] == 2.0);
  }
  {
    // 1 row announced but 100 in the file: the stride doubles while reading (1, 2, 4, 8,
    // 16), at most 2 x 4 rows are ever held, and the rows kept are every 16th.
    std::istringstream in(csv);
    const auto r = read_samples_csv(in, "s.csv", 1, false, 4, 4);
    REQUIRE(r.lives);
    CHECK(r.lives->scatter.stride == 16);
    REQUIRE(r.lives->scatter.life.size() == 7);  // rows 0, 16, ..., 96
    for (std::size_t k = 0; k < 7; ++k)
      CHECK(r.lives->scatter.inputs[0][k] == 16.0 * static_cast<double>(k));
    CHECK_FALSE(r.lives->histogram);
  }
  {
    std::istringstream in("index,a,life_flights,censored\r\n0,1,5,0\r\n1,2,6,0");  // no newline
    const auto r = read_samples_csv(in, "s.csv", 2, false);
    REQUIRE(r.lives);
    CHECK(r.lives->rows == 2);
    CHECK(r.lives->rank.inputs[0] == std::vector<double>{1.0, 2.0});
    CHECK(r.lives->rank.life == std::vector<double>{5.0, 6.0});
  }
  const auto note = [](const std::string& text) {
    std::istringstream in(text);
    const auto r = read_samples_csv(in, "s.csv", 1, true);
    CHECK_FALSE(r.lives);
    return r.note;
  };
  CHECK(note("") == "s.csv is empty");
  CHECK(note("index,a\n") == "s.csv line 1: no life_flights and censored columns after the index");
  CHECK(note("index,a,life_flights,censored\n0,1,2\n") ==
        "s.csv line 2: 3 cells, the header has 4");
  CHECK(note("index,a,life_flights,censored\n0,nan,2,0\n") ==
        "s.csv line 2: a is not a finite number");
  CHECK(
      note("index,a,life_flights,censored\n0,1," + std::string(servolife::kMaxSamplesLine, '1')) ==
      "s.csv line 2: longer than 1048576 bytes");
}
